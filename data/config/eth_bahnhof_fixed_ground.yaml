# The ETH Bahnhof platform as a robot: a fixed ground plane instead of one estimated per frame.
# The plane is this front-end's own: the mean of `stereoped run --ground estimated` on frames
# 0-5 (rectified left camera frame, x right, y down, z forward). The plane published with the
# RWTH tracker (normal (0.00897, -0.99953, -0.02929), 0.964 m) is about 1 degree of roll away
# from it in this rectified frame and, used fixed, loses 2 of 19 people on frames 1-5.
# Use: stereoped run --config data/config/eth_bahnhof_fixed_ground.yaml ...
ground:
  mode: fixed
  camera_height_m: 0.973
  pitch_deg: 1.17
  roll_deg: 0.95
