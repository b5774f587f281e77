#pragma once
// Where a source hands its raw data while it runs, for recording (octo_server --record): the
// radar messages exactly as received and the poses the source used for them.

#include "radar_io/core/occupancy_grid.hpp"
#include "radar_io/core/radar_echo.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // One radar message as received (before decoding; also ones the decoder rejects).
  virtual void on_echo(const RadarEcho& echo) = 0;
  // One odometry pose: base_footprint in the odom frame at stamp_s.
  virtual void on_odometry(double stamp_s, const Iso3& T_odom_base) = 0;
  // One correction of the odometry (SLAM's map -> odom) at stamp_s.
  virtual void on_map_odom(double stamp_s, const Iso3& T_map_odom) = 0;
  // One reference map (a bag's lidar /map) as received; ignored unless the sink keeps maps.
  virtual void on_map(const OccupancyGrid& grid) { (void)grid; }
};

}  // namespace omni
