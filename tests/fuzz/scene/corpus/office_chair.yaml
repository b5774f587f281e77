# An office chair (five thin metal legs in a 0.3 m star around a central column) and a desk
# leg. The robot passes the chair along +x, turns left on the spot and drives past the desk
# leg. The radar mount comes from the configuration.
name: office_chair
objects:
  - {type: bar, name: chair_leg_1, x: 1.5, y: 1.1, radius_m: 0.012, z_min_m: 0.03, z_max_m: 0.12, material: metal}
  - {type: bar, name: chair_leg_2, x: 1.2147, y: 0.8927, radius_m: 0.012, z_min_m: 0.03, z_max_m: 0.12, material: metal}
  - {type: bar, name: chair_leg_3, x: 1.3237, y: 0.5573, radius_m: 0.012, z_min_m: 0.03, z_max_m: 0.12, material: metal}
  - {type: bar, name: chair_leg_4, x: 1.6763, y: 0.5573, radius_m: 0.012, z_min_m: 0.03, z_max_m: 0.12, material: metal}
  - {type: bar, name: chair_leg_5, x: 1.7853, y: 0.8927, radius_m: 0.012, z_min_m: 0.03, z_max_m: 0.12, material: metal}
  - {type: bar, name: chair_column, x: 1.5, y: 0.8, radius_m: 0.025, z_min_m: 0.12, z_max_m: 0.5, material: metal}
  - {type: bar, name: desk_leg, x: 2.6, y: 1.0, radius_m: 0.02, z_min_m: 0.0, z_max_m: 0.72, material: metal}
  - {type: wall, name: back_wall, from: [-0.5, 2.4], to: [4.0, 2.4], z_min_m: 0.0, z_max_m: 2.5, material: drywall}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 3.0, speed_mps: 0.2}
    - {type: turn, angle_deg: 90, rate_deg_s: 30}
    - {type: straight, length_m: 1.2, speed_mps: 0.2}
