# Forward-looking test scene (tests/test_forward_tracks.cpp): metal cans on both sides of the
# path at 0.35-1.0 m lateral offsets; only the DOA tells their side. A mirror image of any can
# across the path (y -> -y) is a ghost.
name: forward_two_sided
objects:
  - {type: cylinder, name: can_l1, x: 1.5, y: 0.5, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_r1, x: 2.0, y: -0.45, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_l2, x: 2.6, y: 0.8, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_r2, x: 3.2, y: -0.7, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_l3, x: 3.8, y: 0.35, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
  - {type: cylinder, name: can_r3, x: 4.4, y: -1.0, radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 4.2, speed_mps: 0.15}
