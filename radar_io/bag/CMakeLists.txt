# radar_bag_ros: the ROS 1 bag adapter on Debian's rosbag_storage (reader.hpp, writer.hpp). Its
# units include ROS headers, which compile only as C++17 (see cmake/RosbagStorage.cmake); its
# public headers are plain C++.
include(RosbagStorage)
add_library(radar_bag_ros STATIC
  src/ros/codec.cpp
  src/ros/message_decoder.cpp
  src/ros/scan.cpp
  src/ros/reader.cpp
  src/ros/writer.cpp
)
target_include_directories(radar_bag_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# radar_core's headers (plain values) but not its C++20 requirement: radar_bag links radar_core.
target_include_directories(radar_bag_ros PUBLIC $<TARGET_PROPERTY:radar_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(radar_bag_ros PUBLIC Eigen3::Eigen PRIVATE omni_rosbag)
set_target_properties(radar_bag_ros PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# radar_set_target_options() would ask for C++20; the same warnings, set here.
target_compile_options(radar_bag_ros PRIVATE -Wall -Wextra -Wconversion -Wno-sign-conversion)
radar_asan_clone(radar_bag_ros)

# radar_bag: bag:FILE.bag on top of it (C++20): the poses of a recording, the BagSource.
add_library(radar_bag
  src/option_keys.cpp
  src/poses.cpp
  src/source.cpp
  src/source_report.cpp
)
target_include_directories(radar_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_bag PUBLIC radar_bag_ros radar_pose radar_signal radar_core)
radar_set_target_options(radar_bag)
radar_asan_clone(radar_bag)
