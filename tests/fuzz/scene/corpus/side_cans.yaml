# Default demo: the robot drives 4 m straight along +x at 0.2 m/s; the radar (mounted by the
# configuration, looking to the left at yaw 90 deg) passes four metal can towers, a plastic
# bottle and a drywall wall parallel to the path. Format: radar_io/include/radar_io/scene.hpp.
name: side_cans
objects:
  - {type: cylinder, name: can_1, x: 0.7, y: 0.55, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_2, x: 1.4, y: 1.3, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: bottle, x: 2.0, y: 0.8, radius_m: 0.04, z_min_m: 0.0, z_max_m: 0.3, material: plastic}
  - {type: cylinder, name: can_3, x: 2.6, y: 0.9, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_4, x: 3.3, y: 1.7, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: wall, name: drywall, from: [-0.5, 2.2], to: [4.5, 2.2], z_min_m: 0.0, z_max_m: 2.5, material: drywall}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 4.0, speed_mps: 0.2}
