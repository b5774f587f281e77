# A simulated FORWARD-looking radar: obstacles on both sides of the path, side from the DOA.
#   octo_server --config config/default.yaml
# Keys not given here keep their built-in defaults; `octo_server --help` lists every key.
# Override any key with --set KEY=VALUE, e.g. --set radar.mount.yaw_deg=-90.

source:
  uri: sim:scenes/forward_obstacles.yaml  # built-in simulator; relative to this file

radar:
  # Omniradar RIC60A constants (docs/frames-and-signs.md#sensor-constants)
  sample_rate_hz: 25.0e6   # ADC sample rate per channel (Hz)
  bandwidth_hz: 7.0e9      # bandwidth of one half sweep (Hz): range resolution c / 2B = 2.14 cm
  carrier_hz: 60.0e9       # carrier (Hz): wavelength 5.0 mm
  rx_spacing_m: 1.16e-3    # Rx2 sits this far along the sensor's +y (m)
  t_sweep_s: 0.005         # whole triangular sweep, rising + falling half (s)
  max_range_m: 4.0         # range bins kept up to here (m)
  mount:                   # base_footprint -> radar (REP 103: x forward, y left, z up)
    x: 0.15                # forward of the base centre (m)
    y: 0.0                 # to the left (m)
    z: 0.20                # above the floor (m)
    roll_deg: 0.0          # about the boresight (deg)
    pitch_deg: 0.0         # positive tilts the boresight down (deg)
    yaw_deg: 0.0           # boresight heading, counter-clockwise: 0 looks ahead (deg)
  inverted: false          # true if mounted upside down (negates the DOA)

sim:
  seed: 1                  # simulator random seed
  level: profile           # profile: complex range profiles; raw: packed echoes

doppler:
  # the thesis's defaults (docs/command-line.md)
  accumulation_distance_m: 0.02  # radar travel binned into one range line (m)
  mean: harmonic                 # how the sweeps of a bin are averaged
  d_mute_m: 0.30                 # mute crosstalk and body echo below this range (m)
  value_search_area_per_m: 500.0 # ValueSearchArea 5 /cm: allowed |ln(I_k / I_k-1)| per metre
  loc_search_area: 2.0           # LocSearchArea 2 v_R: allowed range change per metre travelled
  travel_direction_m: 0.3        # direction of travel over 0.3 m in the radar's frame (a wheeled base: steady there)

geometry:
  mode: forward2d          # planar reprojection on both sides; the side comes from the DOA
  fov_azimuth_deg: 80.0    # half-angle of the azimuth field of view about the boresight (deg)
  free_space: true         # empty range bins nearer than the first echo clear their arc (miss updates)
  free_space_every_lines: 4  # free space every 4th line (8 cm of travel) with 4 lines' weight: 1/4 of the work
  spread_max_arc_m: 0.6    # a reflector near the line of travel placed too roughly is spread over its
                           # cross-range uncertainty (arcs up to 0.6 m), not dropped

map:
  resolution_m: 0.025      # voxel edge (m), just above the 2.14 cm range resolution
  slice_z_min_m: 0.0       # z band of the 2D navigation slice, world frame (m)
  slice_z_max_m: 0.5

output:
  prefix: maps/forward     # relative to the current directory
  progress_interval_s: 1.0 # period of the progress line (s)
