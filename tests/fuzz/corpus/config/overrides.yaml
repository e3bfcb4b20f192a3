# a run configuration overriding a few fields of several sections
detector:
  min_score: 0.1
  nms_iou: 0.4
  scales: [0.9, 1.0, 1.1]
ground:
  mode: fixed
  camera_height_m: 1.25
  pitch_deg: 2.0
