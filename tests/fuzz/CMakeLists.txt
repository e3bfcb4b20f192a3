# The parsers' libFuzzer targets (STEREOPED_BUILD_FUZZERS, clang: the asan and fuzz presets; run
# them with scripts/fuzz.sh), and in every test build a replay of each target over its committed
# corpus (corpus/<target>/: seeds and every input that once crashed), so no fix regresses.
set(STEREOPED_FUZZ_TARGETS
    eth_proto_rig eth_cal_rig opencv_yaml_rig idl config template_bank predecessor_template
    jointdeep_weights image kitti_calib_rig kitti_times pose_file manifest mcap ros2_messages
    ros1_messages ros1_bag rosbag2_sqlite rosbag2_metadata)
set(STEREOPED_FUZZ_DEPS_eth_proto_rig stereoped_io)
set(STEREOPED_FUZZ_DEPS_mcap stereoped_io)
set(STEREOPED_FUZZ_DEPS_ros2_messages stereoped_io)
set(STEREOPED_FUZZ_DEPS_ros1_messages stereoped_io)
set(STEREOPED_FUZZ_DEPS_ros1_bag stereoped_io)
set(STEREOPED_FUZZ_DEPS_rosbag2_sqlite stereoped_io)
set(STEREOPED_FUZZ_DEPS_rosbag2_metadata stereoped_io)
set(STEREOPED_FUZZ_DEPS_image stereoped_io)
set(STEREOPED_FUZZ_DEPS_eth_cal_rig stereoped_io)
set(STEREOPED_FUZZ_DEPS_opencv_yaml_rig stereoped_io)
set(STEREOPED_FUZZ_DEPS_idl stereoped_io)
set(STEREOPED_FUZZ_DEPS_kitti_calib_rig stereoped_io)
set(STEREOPED_FUZZ_DEPS_kitti_times stereoped_io)
set(STEREOPED_FUZZ_DEPS_pose_file stereoped_io)
set(STEREOPED_FUZZ_DEPS_manifest stereoped_io)
set(STEREOPED_FUZZ_DEPS_config stereoped_pipeline)
set(STEREOPED_FUZZ_DEPS_template_bank stereoped_detector)
set(STEREOPED_FUZZ_DEPS_predecessor_template stereoped_detector)
set(STEREOPED_FUZZ_DEPS_jointdeep_weights stereoped_verifier)

# Each target's entry point is compiled once, for its fuzzer and for its corpus replay; the
# replay's test is compiled once for all targets (the corpus folder comes from the environment).
if(STEREOPED_BUILD_TESTS)
  add_library(fuzz_corpus_replay OBJECT corpus_replay_test.cc)
  target_link_libraries(fuzz_corpus_replay PRIVATE GTest::gtest stereoped_build_flags)
endif()
foreach(target ${STEREOPED_FUZZ_TARGETS})
  add_library(fuzz_${target}_entry OBJECT ${target}_fuzzer.cc)
  target_include_directories(fuzz_${target}_entry PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${target}_entry PRIVATE ${STEREOPED_FUZZ_DEPS_${target}}
                                                     stereoped_build_flags)
  if(STEREOPED_BUILD_FUZZERS)
    add_executable(fuzz_${target} $<TARGET_OBJECTS:fuzz_${target}_entry>)
    target_link_libraries(fuzz_${target} PRIVATE ${STEREOPED_FUZZ_DEPS_${target}} stereoped_build_flags)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
  if(STEREOPED_BUILD_TESTS)
    stereoped_add_test(fuzz ${target}_corpus OWN_BINARY
        SOURCES $<TARGET_OBJECTS:fuzz_${target}_entry> $<TARGET_OBJECTS:fuzz_corpus_replay>
        DEPS ${STEREOPED_FUZZ_DEPS_${target}})
    stereoped_append_test_property(fuzz/${target}_corpus ENVIRONMENT
        "STEREOPED_FUZZ_CORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  endif()
endforeach()
# The generated seeds (see seed_writer.cc); not part of the suite.
if(STEREOPED_BUILD_TESTS)
  add_executable(fuzz_seed_writer seed_writer.cc)
  target_include_directories(fuzz_seed_writer PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_seed_writer PRIVATE stereoped_io stereoped_pipeline
      opencv_imgproc stereoped_build_flags)
endif()

if(STEREOPED_BUILD_TESTS)
  stereoped_add_test(fuzz findings SOURCES findings_test.cc
      DEPS stereoped_app stereoped_io)
  target_compile_definitions(test_fuzz PRIVATE
      STEREOPED_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endif()
