%YAML:1.0
---
# stereoped depth template bank
stereoped_template_bank: 1
kind: single
template_size: 8
full_body_aspect: 3.8000000000000000e-01
calibration:
   bias: 7.
   slope: -20.
   fitted: 0
range_edges_m:
   []
ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿsilhouette_scores:
   []
templates:
   -
      label: synthetic
      samples: 3
      mean: !!opencv-matrix
         rows: 8
         cols: 8
         dt: f
         data: !ICAgICAgICAgICAgICAgAAAAAAAAAAAAAAAAAAAAAAAAgD8AAYAML:1.0
---
# stereoped depth template bank
stereoped_template_bank: 1
kind: single
template_size: 8
full_body_aspect: 3.8000000000000000e-01
calibration:
   bias: 7.
   slope: -20.
   fitted: 0
range_edges_m:
   []
ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿsilhouette_scores:
   []
templates:
   -
      label: synthetic
      samples: 3
      mean: !!opencv-matrix
         rows: 8
         cols: 8
         dt: f
         data: !ICAgICAgICAgICAgICAgAAAAAAAAAAAAAAAAAAAAAAAAgD8AAAAA
            AAAAAAAAAAAAAAAAAAAAAAAAAAAAAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAAA
            AACAPwAAgD8AAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAAAAACAPwAAgD8AAAA
            AAAAAAAAAAAAAAAAAAAAAAAAAAAAAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAAA
            AACAPwAAgD8AAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAAAAAACAPwAAgD8AAIA/
            AAAAAAAAAAAAAAAAAAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AAAAAAAAAAAAAAAA
            AACAPwAAgD8AAIA/AACAPwAAgD8AAAAAAAAAAAAAAAAAAIA/AACAPwAAgD8AAIA/
            AACAPwAAAAAAAAAAAAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AAAAAA==
      has_weight: 0
training_config: fuzz seed
