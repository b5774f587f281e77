# The ROS 1 node (`octo_server --source ros`, README "ROS node"), at the edge: nothing outside this
# folder links roscpp.
#   octo_ros_io  C++17 (ROS headers compile only as C++17, cmake/RosbagStorage.cmake): roscpp, tf2 and
#                topic_tools behind a plain C++ interface (include/octo_server/ros/node.hpp)
#   octo_ros     C++20: the radar source fed by the node, the map publisher, the run loop
# octomap_msgs is not in Debian: its message and service files are shipped in octomap_msgs/ (octomap_msgs'
# own definitions) and Debian's gencpp generates their C++ headers at build time.
include(RosbagStorage)
find_package(PkgConfig REQUIRED)
# Debian's roscpp (libroscpp-dev), tf2 (libtf2-ros-dev) and topic_tools (libtopic-tools-dev): pkg-config files.
pkg_check_modules(ROSCPP REQUIRED IMPORTED_TARGET roscpp tf2 tf2_ros topic_tools)
find_program(OMNI_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH REQUIRED)  # python3-gencpp
find_path(OMNI_STD_MSGS_DIR Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH REQUIRED)
find_path(OMNI_GEOMETRY_MSGS_DIR Point.msg PATHS /usr/share/geometry_msgs/msg NO_DEFAULT_PATH REQUIRED)

set(OCTOMAP_MSGS_SRC ${CMAKE_CURRENT_SOURCE_DIR}/octomap_msgs)
set(OCTOMAP_MSGS_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(OCTOMAP_MSGS_HEADERS)
foreach(def msg/Octomap.msg srv/GetOctomap.srv srv/BoundingBoxQuery.srv)
  get_filename_component(name ${def} NAME_WE)
  set(outs ${OCTOMAP_MSGS_GEN}/octomap_msgs/${name}.h)
  if(def MATCHES "\\.srv$")
    list(APPEND outs ${OCTOMAP_MSGS_GEN}/octomap_msgs/${name}Request.h ${OCTOMAP_MSGS_GEN}/octomap_msgs/${name}Response.h)
  endif()
  add_custom_command(OUTPUT ${outs}
    COMMAND ${Python3_EXECUTABLE} ${OMNI_GENCPP} ${OCTOMAP_MSGS_SRC}/${def} -p octomap_msgs
            -o ${OCTOMAP_MSGS_GEN}/octomap_msgs -e /usr/share/gencpp -I octomap_msgs:${OCTOMAP_MSGS_SRC}/msg
            -I std_msgs:${OMNI_STD_MSGS_DIR} -I geometry_msgs:${OMNI_GEOMETRY_MSGS_DIR}
    DEPENDS ${OCTOMAP_MSGS_SRC}/${def} ${OCTOMAP_MSGS_SRC}/msg/Octomap.msg
    COMMENT "gencpp octomap_msgs/${name}" VERBATIM)
  list(APPEND OCTOMAP_MSGS_HEADERS ${outs})
endforeach()
add_custom_target(octomap_msgs_cpp DEPENDS ${OCTOMAP_MSGS_HEADERS})

add_library(octo_ros_io STATIC
  src/io/node.cpp
  src/io/publish.cpp
  src/io/raw_publisher.cpp
)
add_dependencies(octo_ros_io octomap_msgs_cpp)
target_include_directories(octo_ros_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(octo_ros_io SYSTEM PRIVATE ${OCTOMAP_MSGS_GEN})
# The bag adapter's RadarEcho message and its decoder (radar_io/bag/src/ros/): one definition and one
# decoding of every ROS message the project reads, for bags and topics alike.
target_include_directories(octo_ros_io PRIVATE ${PROJECT_SOURCE_DIR}/radar_io/bag/src/ros)
target_include_directories(octo_ros_io PUBLIC $<TARGET_PROPERTY:radar_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(octo_ros_io PUBLIC Eigen3::Eigen PRIVATE radar_bag_ros omni_rosbag PkgConfig::ROSCPP)
set_target_properties(octo_ros_io PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(octo_ros_io PRIVATE -Wall -Wextra -Wno-sign-conversion)

add_library(octo_ros
  src/detections.cpp
  src/source.cpp
  src/tf_poses.cpp
  src/publisher.cpp
  src/run.cpp
)
target_include_directories(octo_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(octo_ros PUBLIC octo_live radar_link PRIVATE octo_ros_io nlohmann_json::nlohmann_json)
radar_set_target_options(octo_ros)
