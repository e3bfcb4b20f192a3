add_library(stereoped_test_support STATIC support/test_data.cc)
target_include_directories(stereoped_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(stereoped_test_support PRIVATE
    STEREOPED_DATA_DIR_COMPILED="${STEREOPED_DATA_DIR}")
target_link_libraries(stereoped_test_support PUBLIC GTest::gtest stereoped_build_flags)

add_subdirectory(calib)
add_subdirectory(stereo)
add_subdirectory(groundplane)
add_subdirectory(detector)
add_subdirectory(verifier)
add_subdirectory(app)
add_subdirectory(fuzz)
