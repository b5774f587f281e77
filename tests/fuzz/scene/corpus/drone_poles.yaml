# Drone demo (config/demo_drone.yaml): a drone flies a counter-clockwise triangle around a
# cluster of metal poles, a short bollard and a drywall panel, with a left-looking radar that
# always faces the cluster. The three sides are three passes at headings 0, 120 and 240 deg and
# heights 0.8, 1.4 and 2.0 m; at each corner it turns 120 deg on the spot while climbing 0.6 m.
# The triangle's inradius is 2 m (the cluster's centre is 2 m from every side), so every object
# lies 0.8-3.5 m from the passes, inside the radar's 4 m. The poles span all three heights (their
# echo comes from the drone's height); the drone flies over the 1 m bollard on passes 2 and 3
# (its top edge echoes then). Odometry is exact. Format: radar_io/include/radar_io/scene.hpp.
name: drone_poles
objects:
  - {type: cylinder, name: pole_1, x: -1.2, y: -0.6, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.6, material: metal}
  - {type: cylinder, name: pole_2, x: 0.9, y: -0.9, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.6, material: metal}
  - {type: cylinder, name: pole_3, x: 0.0, y: 0.2, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.6, material: metal}
  - {type: cylinder, name: pole_4, x: -0.9, y: 0.8, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.6, material: metal}
  - {type: cylinder, name: bollard, x: 1.0, y: 0.3, radius_m: 0.06, z_min_m: 0.0, z_max_m: 1.0, material: metal}
  - {type: wall, name: drywall_panel, from: [-0.6, 1.5], to: [0.9, 1.5], z_min_m: 0.0, z_max_m: 2.6, material: drywall}
trajectory:
  start: {x: -3.4641, y: -2.0, z: 0.8, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 6.9282, speed_mps: 0.4}          # pass 1: heading 0, z 0.8
    - {type: turn, angle_deg: 120, rate_deg_s: 30, dz_m: 0.6}
    - {type: straight, length_m: 6.9282, speed_mps: 0.4}          # pass 2: heading 120, z 1.4
    - {type: turn, angle_deg: 120, rate_deg_s: 30, dz_m: 0.6}
    - {type: straight, length_m: 6.9282, speed_mps: 0.4}          # pass 3: heading 240, z 2.0
