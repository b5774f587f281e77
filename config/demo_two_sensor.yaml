# A simulated drone with TWO left-looking radars 0.5 m apart vertically (upper tilted 8 deg down,
# lower 8 deg up) flying three passes around poles, point reflectors and a drywall panel;
# a target seen by both radars is placed where their two cone rims intersect.
#   octo_server --config config/demo_two_sensor.yaml
# Keys not given here keep their built-in defaults; `octo_server --help` lists every key.
# The scene holds the TRUE mounts (radar_mounts); these are the mapper's belief of them.

source:
  uri: sim:scenes/drone_two_sensor.yaml  # built-in simulator; the path is relative to this file

radar:
  # Omniradar RIC60A constants (docs/frames-and-signs.md#sensor-constants)
  sample_rate_hz: 25.0e6   # ADC sample rate per channel (Hz)
  bandwidth_hz: 7.0e9      # bandwidth of one half sweep (Hz): range resolution c / 2B = 2.14 cm
  carrier_hz: 60.0e9       # carrier (Hz): wavelength 5.0 mm
  rx_spacing_m: 1.16e-3    # Rx2 sits this far along the sensor's +y (m)
  t_sweep_s: 0.005         # whole triangular sweep, rising + falling half (s)
  max_range_m: 4.0         # range bins kept up to here (m)
  mount:                   # sensor 0, the upper radar: drone body -> radar (REP 103)
    x: 0.0                 # forward of the body centre (m)
    y: 0.05                # to the left (m)
    z: 0.25                # above the body centre (m)
    roll_deg: 0.0          # about the boresight (deg)
    pitch_deg: 8.0         # positive tilts the boresight down (deg)
    yaw_deg: 90.0          # boresight heading, counter-clockwise: 90 looks LEFT (deg)
  inverted: false          # true if mounted upside down (negates the DOA)
  mount2:                  # sensor 1, the lower radar (used by two_sensor3d only)
    x: 0.0
    y: 0.05
    z: -0.25               # below the body centre (m)
    roll_deg: 0.0
    pitch_deg: -8.0        # tilted 8 deg up (deg)
    yaw_deg: 90.0
  inverted2: false

sim:
  seed: 1                  # simulator random seed
  level: profile           # profile: complex range profiles; raw: packed echoes
  sweep_period_s: 0.01     # each radar sweeps once per period; sensor 1 half a period after 0

doppler:
  # the thesis's defaults (docs/command-line.md)
  accumulation_distance_m: 0.02  # radar travel binned into one range line (m)
  mean: harmonic                 # how the sweeps of a bin are averaged
  d_mute_m: 0.30                 # mute crosstalk and body echo below this range (m)
  value_search_area_per_m: 500.0 # ValueSearchArea 5 /cm: allowed |ln(I_k / I_k-1)| per metre
  loc_search_area: 2.0           # LocSearchArea 2 v_R: allowed range change per metre travelled
  travel_direction_m: 0.3        # direction of travel over 0.3 m in the radar's frame (a wheeled base: steady there)

geometry:
  mode: two_sensor3d       # intersect the two radars' cone rims
  fov_azimuth_deg: 80.0    # half-angle of the azimuth field of view about the boresight (deg)
  fov_elevation_deg: 15.0  # half-angle in elevation (deg)
  free_space: true         # empty range bins nearer than the first echo clear their shell (miss updates);
                           # map.miss_view_cone_deg keeps the passes at other headings from clearing the panel
  free_space_every_lines: 4  # free space every 4th line (8 cm of travel) with 4 lines' weight: 1/4 of the work
  free_space_solid: true   # every voxel of the free region, by whole OcTree blocks (not shell samples every
                           # 4 voxels): 1.2x the time of mapping without free space instead of 6x
  free_space_weight: 0.005 # per voxel and line; measured on seeds 1-20 (radar_quality): F1 0.695 (0.694
                           # with the shell samples at 0.2, 0.697 without free space), this scene's F1 the same
  pass_alignment: true     # the passes aligned on the reflectors they share (the odometry's drift between
                           # them, README "two_sensor3d aligns its passes"); this scene's odometry is exact,
                           # and the correction stays under 2 mm; off for poses a SLAM already corrected

map:
  resolution_m: 0.025      # voxel edge (m), just above the 2.14 cm range resolution
  slice_z_min_m: 0.8       # z band of the 2D navigation slice, world frame (m): around the
  slice_z_max_m: 1.8       # flight heights (1.2-1.4 m) and the reflectors (1.1-1.4 m)

output:
  prefix: maps/two_sensor  # writes maps/two_sensor.bt, .ot, .pcd, _slice.pgm/.yaml, _report.json
  progress_interval_s: 1.0 # period of the progress line (s)
