# Metrics: detection (recall/FPPI, LAMR, where misses were lost), disparity, binary classifiers.
stereoped_add_library(stereoped_eval
  SOURCES
    evaluation.cc
    miss_attribution.cc
    disparity_metrics.cc
    binary_metrics.cc
  PUBLIC_DEPS stereoped_pipeline stereoped_io opencv_core
  PRIVATE_DEPS stereoped_common opencv_imgproc nlohmann_json::nlohmann_json)
