# The thesis hardware: an Omniradar RIC60A on a Kobuki base, for recordings and live runs.
# The source is given at run time:
#   octo_server --config config/ric60a_kobuki.yaml --source bag:scan.bag
# Keys not given here keep their built-in defaults; `octo_server --help` lists every key.

radar:
  # Omniradar RIC60A constants (docs/frames-and-signs.md#sensor-constants)
  sample_rate_hz: 25.0e6   # ADC sample rate per channel (Hz)
  bandwidth_hz: 7.0e9      # bandwidth of one half sweep (Hz): range resolution 2.14 cm
  carrier_hz: 60.0e9       # carrier (Hz): wavelength 5.0 mm
  rx_spacing_m: 1.16e-3    # Rx2 sits this far along the sensor's +y (m)
  t_sweep_s: 0.005         # sweep length of the thesis scans (5 ms, the driver default)
  max_range_m: 4.0         # range bins kept up to here (m), indoor rooms
  # Mount: an ESTIMATE. The thesis gives no coordinates: the radar sat on a 3D-printed mount on
  # the Kobuki base (radius 0.175 m), facing the left side, not over the rotation centre, about
  # 0.2 m above the floor. Its scans also show a squint of 5-10 deg off 90. Measure your robot
  # and correct these with --set radar.mount.KEY=VALUE.
  mount:
    x: 0.0                 # forward of the base centre (m)
    y: 0.15                # to the left, near the rim of the base (m)
    z: 0.20                # above the floor (m)
    roll_deg: 0.0          # about the boresight (deg)
    pitch_deg: 0.0         # level (deg)
    yaw_deg: 90.0          # looks LEFT (deg, counter-clockwise from the base's +x)
  inverted: false          # horizontal fan, right side up ("H" scans); true for "Horizontal Inverted"

doppler:
  # the thesis's defaults (docs/command-line.md)
  accumulation_distance_m: 0.02  # radar travel binned into one range line (m)
  mean: harmonic                 # harmonic mean: lowest troughs of the compared means
  d_mute_m: 0.30                 # mute crosstalk and body echo below this range (m)
  value_search_area_per_m: 500.0 # ValueSearchArea 5 /cm: allowed |ln(I_k / I_k-1)| per metre
  loc_search_area: 2.0           # LocSearchArea 2 v_R: allowed range change per metre travelled
  travel_direction_m: 0.3        # direction of travel over 0.3 m in the radar's frame (a wheeled base: steady there)

geometry:
  mode: side2d             # side-facing planar reprojection
  fov_azimuth_deg: 80.0    # half-angle of the azimuth field of view about the boresight (deg)
  free_space: true         # empty range bins nearer than the first echo clear their arc (miss updates)

map:
  resolution_m: 0.025      # voxel edge (m), just above the 2.14 cm range resolution
  slice_z_min_m: 0.0       # z band of the 2D navigation slice, world frame (m)
  slice_z_max_m: 0.5

bag:
  # Topics and frames of the thesis recordings (`rosbag record /omniradar_node/radar_raw /odom
  # /tf /map`, docs/data-formats.md#bag-layout); --record writes the same layout.
  radar_topic: /omniradar_node/radar_raw  # omniradar/RadarEcho, MD5 f452cab5a434d664e23178fbbb3e03ad
  odom_topic: /odom          # nav_msgs/Odometry from the Kobuki driver (odom -> base_footprint)
  tf_topic: /tf              # tf2_msgs/TFMessage: Cartographer's map -> odom correction
  map_topic: /map            # nav_msgs/OccupancyGrid: the lidar map, compared with the radar map
  map_frame: map
  odom_frame: odom
  odom_duplicate_window_s: 0.005  # the Kobuki driver repeats a pose within ~1 ms: dropped

output:
  prefix: maps/kobuki      # relative to the current directory; --out replaces it

http:                      # the live server's HTTP API (--http), docs/command-line.md#http-api-access-and-limits
  # Bound beyond loopback (--http 0.0.0.0:8080) POST /save, /reset, /clear_bbox need a token:
  # token: "..."           # unset: one is generated at start and printed once to stderr
  read_requires_token: false  # true: the GET routes need the token too
  cors_origin: ""          # e.g. "http://laptop.local:8080": the one other origin allowed
  read_timeout_s: 10.0     # a request's line, headers and body within this (s)
  max_connections: 64      # more at once get 503
