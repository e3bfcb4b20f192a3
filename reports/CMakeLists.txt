# What people look at: the variant comparison and its studies, where misses were lost, plots,
# overlays, the HOG peer.
stereoped_add_library(stereoped_reports
  SOURCES
    bar_plot.cc
    hog_people.cc
    matplotlib_plots.cc
    plot.cc
    study_plot.cc
    visualization.cc
    comparison.cc
    batch_report.cc
    track_drawing.cc
    miss_attribution.cc
  PUBLIC_DEPS stereoped_training stereoped_eval stereoped_pipeline stereoped_io opencv_core
              opencv_objdetect
  PRIVATE_DEPS stereoped_common opencv_imgproc nlohmann_json::nlohmann_json spdlog::spdlog)
