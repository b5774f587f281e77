<?xml version="1.0"?>
<!-- Makes this folder a ROS package (ROS_PACKAGE_PATH=.../config/ros) so that roslaunch can start
     octo_server as a node: see kobuki.launch and README "ROS node". -->
<package format="2">
  <name>omniradar_mapper</name>
  <version>0.1.0</version>
  <description>octo_server as a ROS 1 node: the launch file and RViz configuration of the Kobuki set-up.</description>
  <maintainer email="omniradar@example.org">omniradar mapper</maintainer>
  <license>BSD</license>
  <exec_depend>rviz</exec_depend>
</package>
