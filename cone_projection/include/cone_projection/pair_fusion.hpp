#pragma once
// two_sensor3d: the pairs of one track of each radar fused like planar tracks (track_fusion.hpp).
// A static reflector seen by both radars while the body moves is one place in space; the
// ranges of both tracks from both radars' positions trilaterate it, r = |c - x| - a, where one
// radar's ranges alone leave a ring (its path is the ring's axis). A vertical pole echoes from
// its point at each radar's own height, so its ranges are a cylinder's, r = |c_xy - x_xy| - a:
// both models are fitted and the one with the smaller residual kept. Each pair is placed at
// radar a's measured range on the bearing to c (horizontal for a pole) when the fit's
// covariance places it within the gate and c lies in both radars' fields of view (the mirror
// image across the path, which has the same ranges, does not); else the intersection stays.

#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// A pair ready to map: at p_world (fused) or at its own intersection points `own`.
struct FusedPair {
  Detection a, b;
  std::vector<WeightedPoint> own;
  std::optional<Vec3> p_world;
  double cross_range_sigma_m = 0.0;  // of p_world
};

// A track pair's reflector fit as it stands (for PassAlignment): its centre (world, m; z unused
// for a pole) and covariance (m^2), `final` for the fit of all the pair had, when one of its tracks
// ended. `same_from_anywhere`: the centre does not depend on where the radars saw it from (a point,
// or a pole whose radius the fit told); a pole fitted without its radius lies on the surface the
// radars faced, a pole's radius off its centre (fits of one 4 cm pole from three passes: 2-4 cm
// apart).
struct PairFit {
  long track_a = 0, track_b = 0;
  Vec3 centre = Vec3::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  bool vertical = false;
  bool same_from_anywhere = false;
  bool final = false;
};

// The per-pair bookkeeping, keyed by (a's track, b's track); the same release rules as
// TrackFusion (track_fusion_release_sigma_m, track_fusion_max_wait, the end of either track).
// Pure values, no I/O.
class PairFusion {
 public:
  explicit PairFusion(const ProjectionOptions& options) : options_(options) {}
  // One associated pair with its intersection points (not empty); returns the pairs ready.
  std::vector<FusedPair> push(const Detection& a, const Detection& b, std::vector<WeightedPoint> own);
  // A track of radar `sensor` (0: a, 1: b) ended: every pair holding it releases all it waits.
  std::vector<FusedPair> end_track(int sensor, long track_id);
  // Everything waiting (end of run).
  std::vector<FusedPair> flush();
  long fused() const { return fused_; }
  // Keeps the fits for take_fits (off: none are kept, for a caller that never takes them).
  void report_fits(bool on) { report_fits_ = on; }
  // The fits made since the last call, in order (a live pair's after each of its refits, an
  // ending pair's final one); with report_fits on.
  std::vector<PairFit> take_fits() { return std::exchange(fits_, {}); }

 private:
  struct Waiting {
    FusedPair pair;
    std::size_t index = 0;
  };
  struct Track {
    std::vector<Vec3> radar;  // both radars' positions, two per pair
    std::vector<double> range_m;
    Vec3 own_sum = Vec3::Zero();  // sum of the unambiguous intersections (the first fit's start)
    int own_n = 0;
    std::vector<Waiting> waiting;
    std::optional<Vec3> centre;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    std::size_t pushed = 0;  // pairs so far (the sightings keep the newest)
    bool vertical = false;   // the fit is a vertical cylinder (a pole): centre.z unused
    double radius_m = 0.0;   // the fit's radius
  };
  using Key = std::pair<long, long>;
  void refit(Track& track);
  FusedPair place(const Track& track, const FusedPair& pair) const;
  std::vector<FusedPair> release(Track& track, bool all);

  void report_fit(const Key& key, const Track& track, bool final);

  ProjectionOptions options_;
  std::map<Key, Track> tracks_;
  bool report_fits_ = false;
  std::vector<PairFit> fits_;
  long fused_ = 0;
};

}  // namespace omni
