# cone_projection: reprojection geometry, detections -> weighted world points. Pure computation.
add_library(cone_projection
  src/option_keys.cpp
  src/side2d.cpp
  src/sample_split.cpp
  src/side_choice.cpp
  src/forward2d.cpp
  src/track_fusion.cpp
  src/bearing_spread.cpp
  src/track_side.cpp
  src/pair_fusion.cpp
  src/pass_alignment.cpp
  src/sensor_window.cpp
  src/trig_roots.cpp
  src/circle3.cpp
  src/ring3d.cpp
  src/arc_voxels.cpp
  src/circle_meeting.cpp
  src/two_sensor3d.cpp
  src/free_space_stencil.cpp
  src/free_space.cpp
)
target_include_directories(cone_projection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cone_projection PUBLIC doppler)
# Boost.Math (header only): Brent's minimiser for the closest points of two circles.
find_package(Boost 1.71 REQUIRED)
target_link_libraries(cone_projection PRIVATE Boost::headers)
radar_set_target_options(cone_projection)
# Its AddressSanitizer copy cone_projection_asan, linked only by the soak test (cmake/RadarAsan.cmake); keep last.
radar_asan_clone(cone_projection)
