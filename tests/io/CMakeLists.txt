stereoped_add_test(io rig_io SOURCES rig_io_test.cc DEPS stereoped_io opencv_calib3d)
stereoped_add_test(io kitti_calib SOURCES kitti_calib_test.cc DEPS stereoped_io stereoped_stereo opencv_imgproc)
stereoped_add_test(io idl SOURCES idl_test.cc DEPS stereoped_io)
stereoped_add_test(io frame_source SOURCES frame_source_test.cc DEPS stereoped_io stereoped_common)
stereoped_add_test(io pair_writers SOURCES pair_writers_test.cc
    DEPS stereoped_io stereoped_common opencv_imgproc)

if(STEREOPED_ROSBAG_FOUND)
  stereoped_add_test(io bag_source OWN_BINARY SOURCES bag_source_test.cc
      DEPS stereoped_io ${STEREOPED_ROS_LIBRARIES})
  target_include_directories(test_io_bag_source SYSTEM PRIVATE ${STEREOPED_ROSBAG_INCLUDE}
      ${STEREOPED_SENSOR_MSGS_INCLUDE} ${STEREOPED_PLUGINLIB_INCLUDE}
      ${STEREOPED_CLASS_LOADER_INCLUDE} ${STEREOPED_RCPPUTILS_INCLUDE}
      ${STEREOPED_RCUTILS_INCLUDE} ${STEREOPED_AMENT_INDEX_INCLUDE})
  stereoped_add_test(io ros1_bag_writer OWN_BINARY SOURCES ros1_bag_writer_test.cc
      DEPS stereoped_io ${STEREOPED_ROS_LIBRARIES})
  target_include_directories(test_io_ros1_bag_writer SYSTEM PRIVATE ${STEREOPED_ROSBAG_INCLUDE}
      ${STEREOPED_SENSOR_MSGS_INCLUDE} ${STEREOPED_PLUGINLIB_INCLUDE}
      ${STEREOPED_CLASS_LOADER_INCLUDE} ${STEREOPED_RCPPUTILS_INCLUDE}
      ${STEREOPED_RCUTILS_INCLUDE} ${STEREOPED_AMENT_INDEX_INCLUDE})
endif()
# The one test that links OpenCV's imgcodecs, to compare io/image_codec.h with it.
stereoped_add_test(io image_codec OWN_BINARY SOURCES image_codec_test.cc
    DEPS stereoped_io opencv_imgcodecs opencv_imgproc ZLIB::ZLIB)
stereoped_add_test(io manifest SOURCES manifest_test.cc DEPS stereoped_io)
stereoped_add_test(io pose_file SOURCES pose_file_test.cc DEPS stereoped_io)
stereoped_add_test(io kitti_times SOURCES kitti_times_test.cc DEPS stereoped_io)
stereoped_add_test(io onnx_input SOURCES onnx_input_test.cc DEPS stereoped_io)
stereoped_add_test(io data_dirs SOURCES data_dirs_test.cc DEPS stereoped_io)
# rosbag2 (MCAP, sqlite3, CDR, the ROS 2 image messages and CameraInfo rigs): always built.
stereoped_add_test(io rosbag2_fixtures SOURCES rosbag2_fixtures_test.cc DEPS stereoped_io)
stereoped_add_test(io mcap_writer SOURCES mcap_writer_test.cc DEPS stereoped_io)
stereoped_add_test(io rosbag2_faults SOURCES rosbag2_faults_test.cc
    DEPS stereoped_io stereoped_calib SQLite::SQLite3)
# ROS 1 bags read by our own reader: always built, on the bags rosbag_storage wrote for the fuzz
# corpus (plain, lz4 and bz2 chunks) and the inputs that once broke a reader.
stereoped_add_test(io ros1_bag_reader OWN_BINARY SOURCES ros1_bag_reader_test.cc
    DEPS stereoped_io stereoped_calib)
target_compile_definitions(test_io_ros1_bag_reader PRIVATE
    STEREOPED_ROS1_BAGS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/ros1_bag")
