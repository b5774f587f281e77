# Forward-looking test scene (tests/test_forward_tracks.cpp): one metal can almost straight
# ahead, 0.3 m off the path and 3.2 m ahead of a radar mounted 0.15 m forward of the base
# (config/forward.yaml). At the start its v_D / v_R = cos(alpha) = 3.2 / sqrt(3.2^2 + 0.3^2)
# = 0.996: noise takes single fits above 1. The robot stops 0.2 m before passing it.
name: forward_straight_ahead
objects:
  - {type: cylinder, name: can_ahead, x: 3.35, y: 0.3, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 3.0, speed_mps: 0.2}
