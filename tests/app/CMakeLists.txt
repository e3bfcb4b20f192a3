stereoped_add_test(app config SOURCES config_test.cc DEPS stereoped_app)
target_compile_definitions(test_app_config PRIVATE STEREOPED_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
stereoped_add_test(app idl SOURCES idl_test.cc DEPS stereoped_app)
stereoped_add_test(app timing SOURCES timing_test.cc DEPS stereoped_app nlohmann_json::nlohmann_json)
stereoped_add_test(app run_command SOURCES run_command_test.cc
    DEPS stereoped_app opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
stereoped_add_test(app evaluation SOURCES evaluation_test.cc
    DEPS stereoped_app nlohmann_json::nlohmann_json)
stereoped_add_test(app eval_command SOURCES eval_command_test.cc
    DEPS stereoped_app opencv_imgcodecs nlohmann_json::nlohmann_json)
stereoped_add_test(app calibrate_command SOURCES calibrate_command_test.cc
    DEPS stereoped_app stereoped_calib stereoped_stereo opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
stereoped_add_test(app hog_detect SOURCES hog_detect_test.cc DEPS stereoped_app)
stereoped_add_test(app detector_bahnhof SOURCES detector_bahnhof_test.cc DEPS stereoped_app)
target_compile_definitions(test_app_detector_bahnhof PRIVATE STEREOPED_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
stereoped_add_test(app corrupted_input SOURCES corrupted_input_test.cc
    DEPS stereoped_app opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
target_compile_definitions(test_app_corrupted_input PRIVATE STEREOPED_BINARY="$<TARGET_FILE:stereoped>")
add_dependencies(test_app_corrupted_input stereoped)
stereoped_add_test(app verifier_training SOURCES verifier_training_test.cc DEPS stereoped_app)
target_compile_definitions(test_app_verifier_training PRIVATE STEREOPED_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
stereoped_add_test(app stereo_eval_command SOURCES stereo_eval_command_test.cc
    DEPS stereoped_app stereoped_stereo opencv_imgcodecs nlohmann_json::nlohmann_json)
stereoped_add_test(app compare_command SOURCES compare_command_test.cc
    DEPS stereoped_app opencv_imgcodecs nlohmann_json::nlohmann_json)
stereoped_add_test(app study_plot SOURCES study_plot_test.cc DEPS stereoped_app)
stereoped_add_test(app decision_fit SOURCES decision_fit_test.cc DEPS stereoped_app)
stereoped_add_test(app miss_attribution SOURCES miss_attribution_test.cc DEPS stereoped_app)
