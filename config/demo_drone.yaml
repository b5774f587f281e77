# A simulated drone with one LEFT-looking radar flying three passes (headings 0, 120, 240 deg at
# 0.8, 1.4 and 2.0 m) around metal poles and a drywall panel; 3D cone-rim reprojection.
#   octo_server --config config/demo_drone.yaml
# Keys not given here keep their built-in defaults; `octo_server --help` lists every key.
# Override any key with --set KEY=VALUE, e.g. --set sim.receivers=3.

source:
  uri: sim:scenes/drone_poles.yaml  # built-in simulator; the path is relative to this file

radar:
  # Omniradar RIC60A constants (docs/frames-and-signs.md#sensor-constants)
  sample_rate_hz: 25.0e6   # ADC sample rate per channel (Hz)
  bandwidth_hz: 7.0e9      # bandwidth of one half sweep (Hz): range resolution c / 2B = 2.14 cm
  carrier_hz: 60.0e9       # carrier (Hz): wavelength 5.0 mm
  rx_spacing_m: 1.16e-3    # Rx2 sits this far along the sensor's +y (m)
  t_sweep_s: 0.005         # whole triangular sweep, rising + falling half (s)
  max_range_m: 4.0         # range bins kept up to here (m)
  mount:                   # drone body (base_footprint) -> radar (REP 103: x forward, y left, z up)
    x: 0.0                 # forward of the body centre (m)
    y: 0.05                # to the left (m)
    z: -0.05               # below the body centre (m); the body flies at the trajectory's z
    roll_deg: 0.0          # about the boresight (deg)
    pitch_deg: 0.0         # positive tilts the boresight down (deg)
    yaw_deg: 90.0          # boresight heading, counter-clockwise: 90 looks LEFT (deg)
  inverted: false          # true if mounted upside down (negates the DOA)

sim:
  seed: 1                  # simulator random seed
  level: profile           # profile: complex range profiles; raw: packed echoes
  receivers: 2             # 3 adds Rx3 along the sensor's +z (elevation DOA, thesis fig. 3.3b)

doppler:
  # the thesis's defaults (docs/command-line.md)
  accumulation_distance_m: 0.02  # radar travel binned into one range line (m)
  mean: harmonic                 # how the sweeps of a bin are averaged
  d_mute_m: 0.30                 # mute crosstalk and body echo below this range (m)
  value_search_area_per_m: 500.0 # ValueSearchArea 5 /cm: allowed |ln(I_k / I_k-1)| per metre
  loc_search_area: 2.0           # LocSearchArea 2 v_R: allowed range change per metre travelled

geometry:
  mode: ring3d             # a detection lies on a circle about the radar's velocity (cone rim)
  fov_azimuth_deg: 80.0    # half-angle of the azimuth field of view about the boresight (deg)
  fov_elevation_deg: 15.0  # half-angle in elevation (deg): clips the rim to the fan beam
  ring_elevation_sigma_deg: 1.0  # a detection's evidence along its rim: Gaussian in elevation about the
                           # beam plane (vertical structures echo from the radar's height); measured on
                           # 20 random layouts (docs/quality.md): F1 0.418 (off), 0.502 (3), 0.560 (2), 0.661 (1)
  free_space: false        # measured (radar_quality seeds 1-20, session 9): F1 0.743 off, 0.727 with it (solid,
                           # below), 0.724 with the shell samples; this scene's report F1 0.961 in all three
  free_space_every_lines: 4  # free space every 4th line (8 cm of travel) with 4 lines' weight: 1/4 of the work
  free_space_solid: true   # when on: every voxel of the free region by whole OcTree blocks, not shell samples
  free_space_weight: 0.0025  # per voxel and line (solid): free space lowers ring3d's recall, so it stays off

map:
  resolution_m: 0.025      # voxel edge (m), just above the 2.14 cm range resolution
  slice_z_min_m: 0.5       # z band of the 2D navigation slice, world frame (m): the band the
  slice_z_max_m: 2.3       # three passes cover (0.8-2.0 m flight heights, +-0.3 m of beam)

output:
  prefix: maps/drone       # writes maps/drone.bt, .ot, .pcd, _slice.pgm/.yaml, _report.json
  progress_interval_s: 1.0 # period of the progress line (s)
