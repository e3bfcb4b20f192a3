# stereoped fit-decision: the fused rule's weights (verifier/decision_rule.h)
# command: stereoped fit-decision --run /tmp/train_models/fit_bahnhof --annotations /work/main/../shared/data/eth_bahnhof/annotations/bahnhof-annot.idl --negative-run /tmp/train_models/fit_kitti --out data/config/decision_fit.yaml --log-level warn
# 119 verified candidates (16 people) from 5 annotated + 10 people-free frames; 3 on people without a match left out; mean log-loss 0.0420
decision:
  rule: fused
  fused_bias: 0.957402
  fused_depth_weight: 0.271564
  fused_appearance_weight: 0.830864
