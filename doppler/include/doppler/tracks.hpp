#pragma once
// Peak tracks across range lines, and the windowed peak-gradient fit along them.

#include <deque>
#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// One peak of one line, with the pose of that line.
struct TrackPoint {
  double stamp_s = 0.0;
  double mileage_m = 0.0;
  Vec3 p_world_radar = Vec3::Zero();
  Eigen::Quaterniond q_world_radar = Eigen::Quaterniond::Identity();
  Peak peak;
};

struct Track {
  long id = 0;
  std::deque<TrackPoint> window;  // the latest points, at most the window length
  long length = 0;                // points ever added
  int missed_lines = 0;           // consecutive lines without a match
  double last_mileage_m = 0.0;
  int over_speed_fits = 0;     // consecutive fits with |v_D / v_R| significantly > 1
  double ratio_var_sum = 0.0;  // sum of the squared standard errors of the track's smooth fits
  long fits = 0;               // smooth fits (fit_rms_m within max_fit_rms_m) along the track
  bool dynamic = false;        // moving by itself: never mapped while tracked
};

// Number of line points a fit window spans: the odd number closest to
// track_window_m / accumulation_distance_m + 1, at least 3 (so the fit is centred on a point).
int window_points(const DopplerOptions& options);

// The DOA cross terms of a window's peaks, summed (Peak::doa_cross*, Rx2 and Rx3).
struct DoaSums {
  std::complex<double> cross{0.0, 0.0}, cross_el{0.0, 0.0};
  double cross_abs = 0.0, cross_el_abs = 0.0;
};

// Straight-line fit of range over mileage through the window; the detection is reported at the
// window's centre point (its pose and stamp; range from the fit). ratio = -slope. The DOA cross
// terms of the window's peaks are summed into `doa` when given, in the same pass.
Detection fit_window(const std::deque<TrackPoint>& window, DoaSums* doa = nullptr);

// True if a peak of the current line may continue a track whose head is `head`, after
// `travel_m` of radar travel (LocSearchArea and ValueSearchArea, thesis eq. 4.7-4.8).
bool within_search_area(const Peak& head, const Peak& candidate, double travel_m, const DopplerOptions& options);

}  // namespace omni
