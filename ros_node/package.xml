<?xml version="1.0"?>
<!-- For roslaunch and rospack: stereoped_node installed as a catkin package would be. -->
<package format="2">
  <name>stereoped</name>
  <version>0.1.0</version>
  <description>Real-time stereo pedestrian detector (depth templates + jointDeep verifier) as a ROS 1 node.</description>
  <maintainer email="stereoped@localhost">stereoped</maintainer>
  <license>see the project README</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>message_filters</depend>
</package>
