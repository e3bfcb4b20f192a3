stereoped_add_library(stereoped_calib
  SOURCES
    stereo_rig.cc
    number_parsing.cc
    text_proto.cc
    eth_proto_rig.cc
    eth_cal_rig.cc
    opencv_yaml_rig.cc
    kitti_calib_rig.cc
    rig_reader.cc
    board_detection.cc
    stereo_calibration.cc
  PUBLIC_DEPS opencv_core
  PRIVATE_DEPS opencv_calib3d opencv_imgproc)
