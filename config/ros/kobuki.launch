<!-- The thesis's Kobuki set-up: octo_server as the ROS node on config/ric60a_kobuki.yaml, mapping
     /omniradar_node/radar_raw with /odom and /tf, publishing octomap_server's topics.
       ROS_PACKAGE_PATH=$PWD/config/ros:$ROS_PACKAGE_PATH roslaunch config/ros/kobuki.launch rviz:=true
     The map is saved under `out` (relative to ROS_HOME, roslaunch's working folder) on SIGINT or
     `rosnode kill /octo_server`. -->
<launch>
  <arg name="config" default="$(dirname)/../ric60a_kobuki.yaml"/>
  <arg name="out" default="maps/kobuki"/>
  <arg name="extra" default=""/>  <!-- further octo_server options, e.g. a set of ros.publish_rate_hz -->
  <arg name="rviz" default="false"/>
  <node name="octo_server" pkg="omniradar_mapper" type="octo_server" output="screen" required="true"
        args="--config $(arg config) --source ros --out $(arg out) $(arg extra)"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(dirname)/octo_server.rviz"/>
</launch>
