# Forward-looking obstacle scene: the robot drives 4.5 m straight along +x at 0.2 m/s and a
# radar looking straight ahead (configured in config/forward.yaml) sees obstacles on BOTH sides
# of its path; only the DOA tells left from right. Format: radar_io/include/radar_io/scene.hpp.
name: forward_obstacles
objects:
  - {type: cylinder, name: can_left_1, x: 1.6, y: 0.45, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_right_1, x: 2.2, y: -0.6, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_left_2, x: 3.1, y: 0.9, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: bar, name: chair_leg_right, x: 3.6, y: -0.35, radius_m: 0.012, z_min_m: 0.0, z_max_m: 0.45, material: metal}
  - {type: cylinder, name: can_right_2, x: 4.4, y: -1.0, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: bar, name: chair_leg_left, x: 4.8, y: 0.5, radius_m: 0.012, z_min_m: 0.0, z_max_m: 0.45, material: metal}
  - {type: wall, name: glass_left, from: [0.5, 1.6], to: [5.5, 1.6], z_min_m: 0.0, z_max_m: 2.0, material: glass}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 4.5, speed_mps: 0.2}
