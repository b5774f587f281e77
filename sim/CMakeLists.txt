# radar_sim: the built-in simulator, a frame source beside the others: scenes and their loader,
# materials, occlusion, the echo model, profile and raw rendering, trajectories, the sensor rig,
# ground truth, odometry drift and the sim: source.
add_library(radar_sim
  src/option_keys.cpp
  src/echo_model.cpp
  src/materials.cpp
  src/occlusion.cpp
  src/odometry_drift.cpp
  src/profile_render.cpp
  src/random_layout.cpp
  src/raw_sim.cpp
  src/scene_keys.cpp
  src/scene_loader.cpp
  src/sensor_rig.cpp
  src/source.cpp
  src/trajectory.cpp
  src/truth_recorder.cpp
)
target_include_directories(radar_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(radar_sim PUBLIC radar_signal radar_core PRIVATE radar_config yaml-cpp)
radar_set_target_options(radar_sim)
radar_asan_clone(radar_sim)
