# Angle-sensitivity calibration (thesis 4.7.5): a strong point reflector 0.7 m from the robot;
# the robot turns once on the spot, so the radar (on a lever arm) sweeps its beam past it.
# Use with: radar_calibrate --config config/default.yaml --source sim:config/scenes/calibration_turn.yaml --range 0.45:0.95
name: calibration_turn
objects:
  - {type: point, name: retroreflector, x: 0.0, y: 0.8, z: 0.2, rcs_m2: 0.05}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: turn, angle_deg: 360, rate_deg_s: 20}
