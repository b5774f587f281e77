# Forward-looking test scene (tests/test_forward_tracks.cpp): one metal can on the radar's path
# line (config/forward.yaml mounts the radar on the centre line), 4.35 m from the start; the robot
# stops 1.2 m short of it. Its bearing never leaves the direction of travel: no DOA can tell its
# side, and every detection's ratio is clamped at 1.
name: forward_on_path
objects:
  - {type: cylinder, name: can_on_path, x: 4.35, y: 0.0, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 3.0, speed_mps: 0.2}
