# Two-sensor demo (config/demo_two_sensor.yaml): one drone carries two left-looking radars 0.5 m
# apart vertically, the upper one tilted 8 deg down and the lower one 8 deg up, so that their
# beams cross about 1.8 m to the left. A target seen by both lies on two circles whose
# intersection gives its height. The drone flies a counter-clockwise triangle (inradius 1.8 m,
# headings 0, 120, 240 deg at heights 1.2, 1.4, 1.3 m) around three metal poles, three small
# point reflectors hanging at 1.1-1.4 m and a drywall panel, all 0.8-3.6 m from the passes.
# radar_mounts are the TRUE mounts; the configuration's radar.mount / radar.mount2 are the
# mapper's belief (equal here; change one with --set to study a calibration error).
# Format: radar_io/include/radar_io/scene.hpp.
name: drone_two_sensor
objects:
  - {type: cylinder, name: pole_1, x: -0.9, y: -0.3, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.5, material: metal}
  - {type: cylinder, name: pole_2, x: 0.8, y: -0.5, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.5, material: metal}
  - {type: cylinder, name: pole_3, x: 0.1, y: 0.9, radius_m: 0.04, z_min_m: 0.0, z_max_m: 2.5, material: metal}
  - {type: point, name: reflector_1, x: -0.2, y: -0.6, z: 1.1, rcs_m2: 0.01}
  - {type: point, name: reflector_2, x: 0.6, y: 0.4, z: 1.4, rcs_m2: 0.01}
  - {type: point, name: reflector_3, x: -0.7, y: 0.7, z: 1.25, rcs_m2: 0.01}
  - {type: wall, name: drywall_panel, from: [-0.7, 1.8], to: [0.7, 1.8], z_min_m: 0.0, z_max_m: 2.5, material: drywall}
trajectory:
  start: {x: -3.1177, y: -1.8, z: 1.2, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 6.2354, speed_mps: 0.4}          # pass 1: heading 0, z 1.2
    - {type: turn, angle_deg: 120, rate_deg_s: 30, dz_m: 0.2}
    - {type: straight, length_m: 6.2354, speed_mps: 0.4}          # pass 2: heading 120, z 1.4
    - {type: turn, angle_deg: 120, rate_deg_s: 30, dz_m: -0.1}
    - {type: straight, length_m: 6.2354, speed_mps: 0.4}          # pass 3: heading 240, z 1.3
radar_mounts:
  - {x: 0.0, y: 0.05, z: 0.25, yaw_deg: 90, pitch_deg: 8}      # sensor 0: upper, tilted down
  - {x: 0.0, y: 0.05, z: -0.25, yaw_deg: 90, pitch_deg: -8}    # sensor 1: lower, tilted up
