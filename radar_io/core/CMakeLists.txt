# radar_core: value types, mount, poses, the range axis and window kernel, the echo message, the
# source and sink interfaces, the ground-truth type. Eigen only.
add_library(radar_core
  src/ground_truth.cpp
  src/mileage.cpp
  src/option_keys.cpp
  src/radar_option_keys.cpp
  src/range_axis.cpp
  src/stamped_transform.cpp
  src/sweep_feed.cpp
)
target_include_directories(radar_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)  # the sweep feed's counters are shared with a reader thread
target_link_libraries(radar_core PUBLIC Eigen3::Eigen Threads::Threads)
radar_set_target_options(radar_core)
radar_asan_clone(radar_core)
