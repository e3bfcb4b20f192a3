stereoped_add_library(stereoped_app
  SOURCES
    config_fields.cc
    pipeline_config.cc
    timing.cc
    sequence.cc
    idl.cc
    evaluation.cc
    plot.cc
    output_files.cc
    frame_pipeline.cc
    frame_record.cc
    miss_attribution.cc
    visualization.cc
    logging.cc
    subcommand.cc
    dispatcher.cc
    run_command.cc
    train_templates_command.cc
    calibrate_command.cc
    eval_command.cc
    hog_people.cc
    hog_detect_command.cc
    pascal_annotation.cc
    verifier_training_set.cc
    train_verifier_command.cc
    stereo_eval_command.cc
    annotated_frames.cc
    bank_training.cc
    comparison.cc
    study_plot.cc
    compare_command.cc
    run_records.cc
    decision_fit.cc
    fit_decision_command.cc
  PUBLIC_DEPS stereoped_verifier stereoped_detector stereoped_groundplane stereoped_stereo stereoped_calib opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs opencv_objdetect yaml-cpp nlohmann_json::nlohmann_json
               CLI11::CLI11 spdlog::spdlog)

target_compile_definitions(stereoped_app PRIVATE
    STEREOPED_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(stereoped main.cc)
target_link_libraries(stereoped PRIVATE stereoped_app stereoped_build_flags)
