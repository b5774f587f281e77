# cone_projection: reprojection geometry, detections -> weighted world points. Pure computation.
add_library(cone_projection
  src/side2d.cpp
  src/sample_split.cpp
)
target_include_directories(cone_projection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cone_projection PUBLIC doppler)
radar_set_target_options(cone_projection)
