# A corridor 2.4 m wide: drywall on the right, a glass wall on the left ending at a metal door
# frame, a chair leg behind the glass. The robot drives 3 m along +x, turns on the spot, and
# comes back on a gentle arc so the left-looking radar sees both walls. Odometry drifts.
name: corridor_glass
objects:
  - {type: wall, name: drywall_right, from: [-1.0, -1.2], to: [6.0, -1.2], z_min_m: 0.0, z_max_m: 2.5, material: drywall}
  - {type: wall, name: glass_left, from: [-0.5, 1.2], to: [3.5, 1.2], z_min_m: 0.0, z_max_m: 2.2, material: glass}
  - {type: bar, name: door_frame_1, x: 3.52, y: 1.2, radius_m: 0.02, z_min_m: 0.0, z_max_m: 2.2, material: metal}
  - {type: bar, name: door_frame_2, x: 4.42, y: 1.2, radius_m: 0.02, z_min_m: 0.0, z_max_m: 2.2, material: metal}
  - {type: wall, name: drywall_left, from: [4.44, 1.2], to: [6.0, 1.2], z_min_m: 0.0, z_max_m: 2.5, material: drywall}
  - {type: bar, name: chair_leg_behind_glass, x: 2.0, y: 1.7, radius_m: 0.012, z_min_m: 0.0, z_max_m: 0.45, material: metal}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 3.0, speed_mps: 0.2}
    - {type: turn, angle_deg: 180, rate_deg_s: 30}
    - {type: arc, radius_m: 1.5, angle_deg: 15, speed_mps: 0.2}
    - {type: straight, length_m: 1.5, speed_mps: 0.2}
odometry_noise: {translation_per_m: 0.005, yaw_deg_per_m: 0.2}
