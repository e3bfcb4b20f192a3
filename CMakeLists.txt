cmake_minimum_required(VERSION 3.22)
project(stereoped VERSION 0.1.0 LANGUAGES CXX)

# The real data lives outside the repository (research-only licences); tests and
# benchmarks read it from here. The environment variable of the same name wins at run time.
set(STEREOPED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Root of the shared real data (eth_bahnhof/, opencv_samples/, ...)")
# AUTO: when GoogleTest (Google Benchmark) is installed, so that the detector builds with the
# `core` packages of scripts/install_deps.sh alone; ON: required.
set(STEREOPED_BUILD_TESTS AUTO CACHE STRING "Build the GoogleTest suite: ON, OFF or AUTO (when found)")
set(STEREOPED_BUILD_BENCHMARKS AUTO CACHE STRING
    "Build the Google Benchmark programs: ON, OFF or AUTO (when found)")
set_property(CACHE STEREOPED_BUILD_TESTS PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE STEREOPED_BUILD_BENCHMARKS PROPERTY STRINGS AUTO ON OFF)
option(STEREOPED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STEREOPED_SANITIZE_THREAD "Build with ThreadSanitizer (the threaded frame loop's tests)" OFF)
option(STEREOPED_BUILD_ROS_NODE "Build stereoped_node (ROS 1) when roscpp is found" ON)
option(STEREOPED_BUILD_ROS2_NODE "Build stereoped_ros2_node (ROS 2 on Cyclone DDS) when found" ON)
option(STEREOPED_BUILD_FUZZERS "Build the parsers' libFuzzer targets (clang; the fuzz preset)" OFF)
option(STEREOPED_FAST_BUILD "Compile each library as a few unity units, and link with lld when
       the compiler can (off: one object per source file, as clang-tidy reads them)" ON)
option(STEREOPED_NATIVE "Build every target for the build machine's CPU (-march=native); the
       default is portable, with run-time dispatch of the verifier's hot loop" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d features2d objdetect ximgproc
             dnn)
# PNG and JPEG are decoded with libpng and libjpeg-turbo directly (io/image_codec.h says why).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
# libdeflate inflates the common PNGs (8-bit RGB) about twice as fast as zlib (io/png_fast_path.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# rosbag2 bags (io/rosbag2_source.h), always built: sqlite3 for the .db3 storage, zstd and lz4
# (the LZ4 frame API, lz4frame.h) for MCAP chunks. scripts/install_deps.sh core installs them.
find_package(SQLite3 REQUIRED)
pkg_check_modules(LIBZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LIBLZ4 REQUIRED IMPORTED_TARGET liblz4)
# ROS 1 bags (io/ros1_bag_reader.h), always built: bz2 for their bz2 chunks (lz4 above for the
# others).
find_package(BZip2 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2 REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Warnings and sanitizers go through one interface target, never through global flags.
add_library(stereoped_build_flags INTERFACE)
target_compile_options(stereoped_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(STEREOPED_NATIVE)
  # One instruction set for every target, so that no two objects disagree on Eigen's code.
  target_compile_options(stereoped_build_flags INTERFACE -march=native)
endif()
if(STEREOPED_FAST_BUILD)
  # lld links the sanitizer build's tests about 4x faster than ld.bfd. Build tree only: an
  # installed stereoped imposes no linker on its users.
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld STEREOPED_HAVE_LLD)
  if(STEREOPED_HAVE_LLD)
    target_link_options(stereoped_build_flags INTERFACE $<BUILD_INTERFACE:-fuse-ld=lld>)
  endif()
endif()
# A program records only the shared libraries it calls: a test of the detector does not load
# Ceres' or yaml-cpp's, and no program loads an OpenCV module it does not use (each start costs
# the dynamic loader about 1 ms per library under the sanitizers).
target_link_options(stereoped_build_flags INTERFACE $<BUILD_INTERFACE:-Wl,--as-needed>)
if(STEREOPED_SANITIZE)
  target_compile_options(stereoped_build_flags INTERFACE
      -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stereoped_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(STEREOPED_SANITIZE_THREAD)
  if(STEREOPED_SANITIZE)
    message(FATAL_ERROR "ThreadSanitizer and AddressSanitizer do not mix: one build each")
  endif()
  target_compile_options(stereoped_build_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(stereoped_build_flags INTERFACE -fsanitize=thread)
endif()
if(STEREOPED_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STEREOPED_BUILD_FUZZERS needs clang++ (libFuzzer): use the fuzz preset")
  endif()
  # Coverage feedback from the parsers only (cmake/fuzz_coverage.allowlist says why); the
  # targets link -fsanitize=fuzzer.
  target_compile_options(stereoped_build_flags INTERFACE -fsanitize=fuzzer-no-link
      -fsanitize-coverage-allowlist=${PROJECT_SOURCE_DIR}/cmake/fuzz_coverage.allowlist)
endif()

include(GNUInstallDirs)
include(cmake/StereopedHelpers.cmake)

# Bottom to top; each folder is one library and may only use those above it here.
# Below everything: the helpers every library shares.
add_subdirectory(common)
# The stages:
add_subdirectory(calib)
add_subdirectory(stereo)
add_subdirectory(groundplane)
add_subdirectory(detector)
add_subdirectory(verifier)
add_subdirectory(tracker)    # people on the ground plane, frame to frame
# Around them, by concern:
add_subdirectory(eval)       # metrics, on plain boxes
add_subdirectory(io)         # file formats and sources
add_subdirectory(pipeline)   # the embeddable frame loop, its config, the decision rule
add_subdirectory(stereoped)  # the public interface (stereoped/stereoped.h)
add_subdirectory(training)   # banks, verifier, decision fit
add_subdirectory(reports)    # comparison, studies, plots, overlays
add_subdirectory(app)        # the subcommands
add_subdirectory(ros_node)   # the ROS 1 node, when ROS is found
add_subdirectory(ros2_node)  # the ROS 2 node on Cyclone DDS, when Cyclone is found

# The project's own data (banks, weights, configs): installed under share/stereoped, and in the
# build tree linked at the same place relative to the binary (bin/../share/stereoped), so that
# io::ProjectDataDir() finds it the same way in both.
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stereoped)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/stereoped)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data ${PROJECT_BINARY_DIR}/share/stereoped SYMBOLIC)
endif()

if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/stereoped-shared-data AND EXISTS ${STEREOPED_DATA_DIR})
  file(CREATE_LINK ${STEREOPED_DATA_DIR} ${PROJECT_BINARY_DIR}/share/stereoped-shared-data SYMBOLIC)
endif()

# find_package(stereoped) -> stereoped::stereoped, the public interface alone.
include(CMakePackageConfigHelpers)
install(EXPORT stereopedTargets NAMESPACE stereoped:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoped)
configure_package_config_file(cmake/stereopedConfig.cmake.in
    ${PROJECT_BINARY_DIR}/stereopedConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoped
    PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stereopedConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stereopedConfig.cmake ${PROJECT_BINARY_DIR}/stereopedConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoped)

# From here on STEREOPED_BUILD_TESTS and STEREOPED_BUILD_BENCHMARKS are ON or OFF.
if(STEREOPED_BUILD_TESTS STREQUAL "AUTO")
  find_package(GTest)
  set(STEREOPED_BUILD_TESTS ON)
  if(NOT GTest_FOUND)
    set(STEREOPED_BUILD_TESTS OFF)
    message(STATUS "stereoped: no GoogleTest, so no test suite (scripts/install_deps.sh dev "
                   "installs it; -DSTEREOPED_BUILD_TESTS=ON requires it)")
  endif()
elseif(STEREOPED_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(STEREOPED_BUILD_BENCHMARKS STREQUAL "AUTO")
  find_package(benchmark QUIET)
  set(STEREOPED_BUILD_BENCHMARKS ON)
  if(NOT benchmark_FOUND)
    set(STEREOPED_BUILD_BENCHMARKS OFF)
    message(STATUS "stereoped: no Google Benchmark, so no benchmarks (scripts/install_deps.sh "
                   "dev installs it; -DSTEREOPED_BUILD_BENCHMARKS=ON requires it)")
  endif()
elseif(STEREOPED_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(STEREOPED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(STEREOPED_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(STEREOPED_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
