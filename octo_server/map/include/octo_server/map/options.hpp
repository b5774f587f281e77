#pragma once
// Options of the occupancy map and its 2D slice (configuration section `map`).
// Sensor-model defaults are OctoMap's own.

namespace omni {

struct MapOptions {
  double resolution_m = 0.025;
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
  // Evidence arrives in fractions of a hit (bilinear splitting over 4 cells, split sides, arcs):
  // at OctoMap's 0.5 a sliver of one hit would mark a voxel occupied. 0.6 needs about half a
  // full hit (log-odds 0.41 of 0.85).
  double occupancy_thresh = 0.6;
  // A miss lowers a voxel that was hit only when it looks at the voxel from within this angle of
  // a direction a hit came from (180: every miss counts). A flat surface (wall, glass, panel)
  // echoes only near normal incidence: seen from the side it returns nothing, and without this
  // the free space of a later, oblique pass would erase it. How near: a flat patch one voxel
  // (2.5 cm) wide backscatters only within asin(lambda / 2 w) = 5.7 deg of its normal at 60 GHz,
  // and a glass panel passed at an angle is seen face-on over a short stretch only; 8 deg leaves
  // room for the hit direction's own error (a 60 deg cone let a panel 28 deg off the path be
  // cleared by the misses of the rest of the pass: docs/quality.md, session 12). A point or a
  // pole echoes from every side and is hit from many directions, so a miss near one of them
  // still clears a ghost. Misses a voxel took before its first hit have no direction to be judged
  // by: that hit starts it from the prior.
  double miss_view_cone_deg = 8.0;
  // z band of the 2D navigation slice, in the world frame. Occupied if any occupied voxel in the
  // band, free if observed free, unknown otherwise.
  double slice_z_min_m = 0.0;
  double slice_z_max_m = 0.5;
  // nav2 map_server thresholds written to the slice YAML.
  double slice_occupied_thresh = 0.65;
  double slice_free_thresh = 0.196;
};

}  // namespace omni
