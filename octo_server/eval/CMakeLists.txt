# octo_eval: the map's quality against the simulator's truth, the comparison with a lidar map and
# its overlay PNG (libpng, a palette image: no text to render).
add_library(octo_eval
  src/lidar_compare.cpp
  src/lidar_overlay.cpp
  src/nearest_points.cpp
  src/observed_region.cpp
  src/quality.cpp
)
target_include_directories(octo_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(PNG REQUIRED)
target_link_libraries(octo_eval PUBLIC octo_map radar_core PRIVATE octo_export PNG::PNG)
radar_set_target_options(octo_eval)
radar_asan_clone(octo_eval)
