# Every file format and source: rig files (ETH proto / cam*.cal, KITTI calib.txt, OpenCV YAML),
# rosbag2 bags (MCAP over zstd and lz4, sqlite3) and ROS 1 bags (plain, lz4 and bz2 chunks), both
# always built with no ROS needed, MCAP files of ROS 2 messages (`run --mcap`),
# stereo sequences, .idl and PASCAL annotations, KITTI disparity PNGs, an ONNX model's input,
# atomic output files, and the writers of converted pairs (a side-by-side video, a ROS bag with
# CameraInfo from the rig's rectification, hence stereo/). The template bank and the jointDeep weights files are read beside their
# types (detector/template_bank_io.h, verifier/jointdeep_weights_io.h).
stereoped_add_library(stereoped_io
  SOURCES
    number_parsing.cc
    kitti_times.cc
    text_proto.cc
    eth_proto_rig.cc
    eth_cal_rig.cc
    opencv_yaml_rig.cc
    kitti_calib_rig.cc
    rig_reader.cc
    image_codec.cc
    png_fast_path.cc
    image_file.cc
    sequence.cc
    idl.cc
    pascal_annotation.cc
    annotated_frames.cc
    output_files.cc
    frame_source.cc
    kitti_disparity_io.cc
    data_dirs.cc
    manifest.cc
    pose_file.cc
    onnx_input.cc
    frame_range.cc
    pair_writer.cc
    video_pair_writer.cc
    ros_stereo_output.cc
    stamp_pairing.cc
    crc32.cc
    cdr_reader.cc
    cdr_writer.cc
    mcap_reader.cc
    mcap_writer.cc
    rosbag2_sqlite.cc
    rosbag2_metadata.cc
    rosbag2_reader.cc
    ros2_image_msgs.cc
    ros2_output_msgs.cc
    camera_info_rig.cc
    rosbag2_source.cc
    decompress.cc
    ros1_bag_reader.cc
    bag_source.cc
  PUBLIC_DEPS stereoped_calib stereoped_common opencv_core
  PRIVATE_DEPS stereoped_stereo opencv_imgproc PNG::PNG JPEG::JPEG PkgConfig::LIBDEFLATE yaml-cpp
    Threads::Threads SQLite::SQLite3 PkgConfig::LIBZSTD PkgConfig::LIBLZ4 ZLIB::ZLIB BZip2::BZip2)

# Writing ROS 1 bags (`convert --bag`, and the tests' bags), when Debian's librosbag-dev and
# libsensor-msgs-dev are installed: rosbag_storage writes them. Reading needs neither
# (bag_source.cc, ros1_bag_reader.cc).
# Its headers include pluginlib, class_loader, rcpputils, rcutils and ament_index_cpp, each
# installed under its own folder of /usr/include.
find_path(STEREOPED_ROSBAG_INCLUDE rosbag/bag.h)
find_path(STEREOPED_SENSOR_MSGS_INCLUDE sensor_msgs/Image.h)
find_path(STEREOPED_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(STEREOPED_CLASS_LOADER_INCLUDE class_loader/multi_library_class_loader.hpp
    PATH_SUFFIXES class_loader)
find_path(STEREOPED_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(STEREOPED_RCUTILS_INCLUDE rcutils/shared_library.h PATH_SUFFIXES rcutils)
find_path(STEREOPED_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp
    PATH_SUFFIXES ament_index_cpp)
set(_stereoped_ros_libraries rosbag_storage roscpp_serialization rostime cpp_common
    console_bridge boost_filesystem class_loader)
set(STEREOPED_ROSBAG_FOUND ON)
foreach(v STEREOPED_ROSBAG_INCLUDE STEREOPED_SENSOR_MSGS_INCLUDE STEREOPED_PLUGINLIB_INCLUDE
          STEREOPED_CLASS_LOADER_INCLUDE STEREOPED_RCPPUTILS_INCLUDE STEREOPED_RCUTILS_INCLUDE
          STEREOPED_AMENT_INDEX_INCLUDE)
  if(NOT ${v})
    set(STEREOPED_ROSBAG_FOUND OFF)
  endif()
endforeach()
set(_stereoped_ros_library_paths)
foreach(lib IN LISTS _stereoped_ros_libraries)
  find_library(STEREOPED_ROS_LIB_${lib} ${lib})
  if(NOT STEREOPED_ROS_LIB_${lib})
    set(STEREOPED_ROSBAG_FOUND OFF)
  endif()
  list(APPEND _stereoped_ros_library_paths ${STEREOPED_ROS_LIB_${lib}})
endforeach()
set(STEREOPED_ROSBAG_FOUND ${STEREOPED_ROSBAG_FOUND} PARENT_SCOPE)
set(STEREOPED_ROS_LIBRARIES ${_stereoped_ros_library_paths} PARENT_SCOPE)
if(STEREOPED_ROSBAG_FOUND)
  message(STATUS "stereoped: ROS 1 bag writer enabled (rosbag_storage)")
  target_sources(stereoped_io PRIVATE ros1_bag_writer.cc)
  # An object of its own, not in a unity unit with other writers: only the programs that write
  # bags (the subcommands) link it and load rosbag_storage (13 more libraries).
  set_source_files_properties(ros1_bag_writer.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  # SYSTEM: the ROS headers are not ours to warn about.
  target_include_directories(stereoped_io SYSTEM PRIVATE ${STEREOPED_ROSBAG_INCLUDE}
      ${STEREOPED_SENSOR_MSGS_INCLUDE} ${STEREOPED_PLUGINLIB_INCLUDE}
      ${STEREOPED_CLASS_LOADER_INCLUDE} ${STEREOPED_RCPPUTILS_INCLUDE}
      ${STEREOPED_RCUTILS_INCLUDE} ${STEREOPED_AMENT_INDEX_INCLUDE})
  target_link_libraries(stereoped_io PRIVATE ${_stereoped_ros_library_paths})
else()
  message(STATUS "stereoped: no ROS 1 bag writer (install librosbag-dev libsensor-msgs-dev)")
  target_sources(stereoped_io PRIVATE ros1_bag_writer_unavailable.cc)
endif()
