# Debian's ROS 1 bag library (librosbag-storage-dev) and the message headers the bag adapter
# reads (libnav-msgs-dev, libtf2-msgs-dev), found once and offered as one interface target:
#
#   omni_rosbag   include folders (pluginlib, class_loader, ament_index_cpp, rcpputils, rcutils)
#                 and libraries (rosbag_storage, roscpp_serialization, rostime, cpp_common)
#
# find_package(rosbag_storage) pulls in pluginlib, whose CMake code needs Debian's own Python
# (another python3 first on PATH lacks ament_package): it is chosen here, so a plain
# `cmake -S . -B build` works; -DPython3_EXECUTABLE=... still overrides it. The ROS headers only compile as C++17 (gencpp uses std::allocator<void>::rebind, gone in
# C++20), so the translation units that include them live in their own C++17 library
# (radar_io/bag/src/ros/); everything else sees plain C++ headers.
if(TARGET omni_rosbag)
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python, for the ROS CMake modules")
endif()
find_package(rosbag_storage QUIET)
if(NOT rosbag_storage_FOUND)
  message(FATAL_ERROR
    "rosbag_storage not found: install librosbag-storage-dev (scripts/setup); Python3_EXECUTABLE "
    "(${Python3_EXECUTABLE}) must be Debian's /usr/bin/python3, which has ament_package")
endif()
# Plain library packages: their catkin configs work without catkin.
find_package(roscpp_serialization REQUIRED)
find_package(rostime REQUIRED)
find_package(cpp_common REQUIRED)

# The message packages' CMake configs need catkin's genmsg; their headers are all we use.
find_path(OMNI_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
find_path(OMNI_TF2_MSGS_INCLUDE_DIR tf2_msgs/TFMessage.h)
if(NOT OMNI_NAV_MSGS_INCLUDE_DIR OR NOT OMNI_TF2_MSGS_INCLUDE_DIR)
  message(FATAL_ERROR "nav_msgs/tf2_msgs headers not found: install libnav-msgs-dev and libtf2-msgs-dev")
endif()

add_library(omni_rosbag INTERFACE)
target_include_directories(omni_rosbag SYSTEM INTERFACE
  ${rosbag_storage_INCLUDE_DIRS} ${roscpp_serialization_INCLUDE_DIRS} ${rostime_INCLUDE_DIRS}
  ${cpp_common_INCLUDE_DIRS} ${OMNI_NAV_MSGS_INCLUDE_DIR} ${OMNI_TF2_MSGS_INCLUDE_DIR})
target_link_libraries(omni_rosbag INTERFACE
  ${rosbag_storage_LIBRARIES} ${roscpp_serialization_LIBRARIES} ${rostime_LIBRARIES} ${cpp_common_LIBRARIES})
