#pragma once
// Options of the reprojection geometry.

namespace omni {

enum class GeometryMode { Side2d, Forward2d, Ring3d, TwoSensor3d };

struct ProjectionOptions {
  GeometryMode mode = GeometryMode::Side2d;
  double fov_azimuth_deg = 80.0;    // half-angle of the azimuth field of view about the boresight
  double fov_elevation_deg = 15.0;  // half-angle in elevation (fan beam: narrow)
};

}  // namespace omni
