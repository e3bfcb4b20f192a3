# Speed is measured here, never asserted in tests. Run single-threaded: the budget is one core.
function(stereoped_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark stereoped_build_flags)
  target_compile_definitions(${name} PRIVATE STEREOPED_DATA_DIR_COMPILED="${STEREOPED_DATA_DIR}")
endfunction()

stereoped_add_benchmark(stereo_benchmark stereoped_stereo opencv_imgcodecs opencv_imgproc)
stereoped_add_benchmark(groundplane_benchmark stereoped_groundplane stereoped_stereo opencv_imgcodecs)
stereoped_add_benchmark(verifier_benchmark stereoped_verifier opencv_imgcodecs)
stereoped_add_benchmark(hog_benchmark stereoped_app opencv_imgcodecs)
stereoped_add_benchmark(stereo_variants_benchmark stereoped_app stereoped_stereo opencv_imgcodecs opencv_imgproc)
stereoped_add_benchmark(detector_benchmark stereoped_detector stereoped_groundplane stereoped_stereo opencv_imgcodecs)
target_compile_definitions(detector_benchmark PRIVATE STEREOPED_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
