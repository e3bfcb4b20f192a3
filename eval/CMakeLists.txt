# Metrics: detection (recall/FPPI, LAMR, where misses were lost), tracking (CLEAR-MOT, IDF1),
# disparity, binary classifiers.
stereoped_add_library(stereoped_eval
  SOURCES
    evaluation.cc
    miss_attribution.cc
    disparity_metrics.cc
    binary_metrics.cc
    mot_metrics.cc
  PUBLIC_DEPS stereoped_pipeline stereoped_io opencv_core
  PRIVATE_DEPS stereoped_common opencv_imgproc nlohmann_json::nlohmann_json)
# dlib's Hungarian method (header only), for the one-to-one matches of the tracking metrics.
target_include_directories(stereoped_eval SYSTEM PRIVATE ${STEREOPED_DLIB_INCLUDE})
