# Learning from annotated frames: template banks, the verifier (training set and trainer) and the
# fused decision rule.
stereoped_add_library(stereoped_training
  SOURCES
    template_training.cc
    bank_training.cc
    jointdeep_trainer.cc
    positive_rendering.cc
    box_jitter.cc
    run_records.cc
    run_candidates.cc
    verifier_training_set.cc
    verifier_figures.cc
    decision_fit.cc
  PUBLIC_DEPS stereoped_pipeline stereoped_eval stereoped_io stereoped_detector stereoped_verifier
              opencv_core
  PRIVATE_DEPS stereoped_common Eigen3::Eigen opencv_imgproc nlohmann_json::nlohmann_json
               spdlog::spdlog)
