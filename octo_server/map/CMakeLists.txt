# octo_map: the OctoMap OcTree with the radar's log-odds updates and hit directions, the 2D slice.
add_library(octo_map
  src/option_keys.cpp
  src/miss_batch.cpp
  src/free_region.cpp
  src/radar_map.cpp
  src/slice.cpp
)
target_include_directories(octo_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(octo_map SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(octo_map PUBLIC radar_core ${OCTOMAP_LIBRARIES})
radar_set_target_options(octo_map)
radar_asan_clone(octo_map)
