# radar_pose: pose streams, tracks and filters, the pose-line format.
add_library(radar_pose
  src/filter.cpp
  src/lines.cpp
  src/stream.cpp
  src/track.cpp
)
target_include_directories(radar_pose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_pose PUBLIC radar_core)
radar_set_target_options(radar_pose)
radar_asan_clone(radar_pose)
