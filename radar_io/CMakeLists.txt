# radar_io: sources of frames (simulator now; raw decoding, bags, USB, TCP later) and scene truth.
add_library(radar_io
  src/ground_truth.cpp
  src/materials.cpp
  src/yaml_fields.cpp
  src/scene_loader.cpp
  src/trajectory.cpp
  src/echo_model.cpp
  src/occlusion.cpp
  src/profile_render.cpp
  src/odometry_drift.cpp
  src/truth_recorder.cpp
  src/sim_source.cpp
)
target_include_directories(radar_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_io PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
radar_set_target_options(radar_io)
