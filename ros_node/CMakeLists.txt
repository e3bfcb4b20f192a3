# stereoped_node, the detector as a ROS 1 node: built when Debian's roscpp, message_filters,
# std_msgs and visualization_msgs are found beside the bag support (io/CMakeLists.txt), and
# STEREOPED_BUILD_ROS_NODE is on (scripts/install_deps.sh installs them all).
if(NOT STEREOPED_BUILD_ROS_NODE)
  return()
endif()
find_path(STEREOPED_ROSCPP_INCLUDE ros/ros.h)
find_path(STEREOPED_MESSAGE_FILTERS_INCLUDE message_filters/synchronizer.h)
find_path(STEREOPED_STD_MSGS_INCLUDE std_msgs/String.h)
find_path(STEREOPED_VISUALIZATION_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
find_path(STEREOPED_XMLRPCPP_INCLUDE XmlRpcValue.h PATH_SUFFIXES xmlrpcpp)
find_path(STEREOPED_CV_BRIDGE_INCLUDE cv_bridge/cv_bridge.h)
set(_found ${STEREOPED_ROSBAG_FOUND})
foreach(v STEREOPED_ROSCPP_INCLUDE STEREOPED_MESSAGE_FILTERS_INCLUDE STEREOPED_STD_MSGS_INCLUDE
          STEREOPED_VISUALIZATION_MSGS_INCLUDE STEREOPED_XMLRPCPP_INCLUDE
          STEREOPED_CV_BRIDGE_INCLUDE)
  if(NOT ${v})
    set(_found OFF)
  endif()
endforeach()
set(_libs)
foreach(lib roscpp rosconsole xmlrpcpp message_filters roscpp_serialization rostime cpp_common
            boost_system boost_thread cv_bridge)
  find_library(STEREOPED_ROS_NODE_LIB_${lib} ${lib})
  if(NOT STEREOPED_ROS_NODE_LIB_${lib})
    set(_found OFF)
  endif()
  list(APPEND _libs ${STEREOPED_ROS_NODE_LIB_${lib}})
endforeach()
if(NOT _found)
  message(STATUS "stereoped: no ROS node (install libroscpp-dev libmessage-filters-dev "
                 "libstd-msgs-dev libvisualization-msgs-dev libcv-bridge-dev and the bag "
                 "packages)")
  return()
endif()
message(STATUS "stereoped: ROS 1 node stereoped_node enabled")

# The node is a client of the public interface alone (stereoped::stereoped) and of cv_bridge
# (its images' conversion).
stereoped_add_library(stereoped_ros_node
  SOURCES node_logic.cc
  PUBLIC_DEPS stereoped::stereoped ${_libs} ${STEREOPED_ROS_LIBRARIES}
  PRIVATE_DEPS Eigen3::Eigen spdlog::spdlog)
# SYSTEM: the ROS headers are not ours to warn about.
target_include_directories(stereoped_ros_node SYSTEM PUBLIC ${STEREOPED_ROSCPP_INCLUDE}
    ${STEREOPED_MESSAGE_FILTERS_INCLUDE} ${STEREOPED_STD_MSGS_INCLUDE}
    ${STEREOPED_VISUALIZATION_MSGS_INCLUDE} ${STEREOPED_XMLRPCPP_INCLUDE}
    ${STEREOPED_SENSOR_MSGS_INCLUDE} ${STEREOPED_CV_BRIDGE_INCLUDE})

add_executable(stereoped_node stereoped_node.cc)
target_link_libraries(stereoped_node PRIVATE stereoped_ros_node stereoped_build_flags)
set_target_properties(stereoped_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# As catkin lays a package out: the node in lib/stereoped/, package.xml and launch/ in
# share/stereoped/, and catkin's marker file .catkin in PREFIX, which makes PREFIX a workspace
# where roslaunch looks for lib/stereoped/stereoped_node (with PREFIX/share on ROS_PACKAGE_PATH
# and PREFIX on CMAKE_PREFIX_PATH, as a catkin workspace's setup.bash sets them).
# Installed beside libstereoped.so's folder: found through $ORIGIN/.. wherever the prefix is.
set_target_properties(stereoped_node PROPERTIES INSTALL_RPATH "\$ORIGIN/..")
install(TARGETS stereoped_node RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/stereoped)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/stereoped)
install(DIRECTORY launch DESTINATION ${CMAKE_INSTALL_DATADIR}/stereoped)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/catkin_marker "")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/catkin_marker DESTINATION . RENAME .catkin)
