#pragma once
// The peak-gradient Doppler estimator (thesis 4.5): peaks of consecutive range lines are matched
// into tracks (ValueSearchArea / LocSearchArea, eq. 4.7-4.8) and v_D / v_R is read off as the
// range change per metre the radar travelled, fitted over a short window along each track.

#include <optional>
#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"
#include "doppler/tracks.hpp"
#include "doppler/travel_direction.hpp"

namespace omni {

struct PeakGradientStats {
  long lines = 0;
  long peaks = 0;
  long matched = 0;             // peaks that continued a track
  long tracks = 0;              // tracks started
  long rejected_ratio = 0;      // |v_D / v_R| > 1 beyond the fit's noise: impossible in a static scene
  long edge_ratio = 0;          // |v_D / v_R| > 1 within the fit's noise: clamped to +-1 (alpha = 0) and kept
  long rejected_fit = 0;        // range fit along the track too rough (doppler.max_fit_rms_m)
  long dynamic_tracks = 0;      // tracks marked as moving by themselves
  long suppressed_dynamic = 0;  // fits of dynamic tracks kept out of the map
  long doa_known = 0;           // detections with a DOA estimate
  long skipped_still = 0;       // lines with too little travel since the previous one
};

// True when a fit's |v_D / v_R| exceeds 1 by more than its noise allows for a static reflector
// (DopplerOptions::dynamic_sigma standard errors and dynamic_ratio_margin): evidence of motion.
// The standard error is the fit's together with the odometry's over the fit's `window_travel_m`
// (DopplerOptions::odometry_noise_per_sqrt_m); 0 leaves the odometry's out.
bool ratio_beyond_static(const Detection& detection, const DopplerOptions& options, double window_travel_m = 0.0);

class PeakGradientEstimator {
 public:
  // `radar` gives the wavelength and receiver spacing for the DOA.
  PeakGradientEstimator(const DopplerOptions& options, const RadarParams& radar);

  // Consumes the next range line; returns the detections it completes (each a track point at
  // the centre of a full fit window, so they trail the newest line by half a window).
  std::vector<Detection> push(const RangeLine& line);

  const PeakGradientStats& stats() const { return stats_; }
  std::size_t active_tracks() const { return tracks_.size(); }
  // The peaks of the last line pushed (with their DOA sums); empty when that line was skipped.
  const std::vector<Peak>& last_peaks() const { return last_peaks_; }
  // False when the last line was skipped because the radar had not moved since the previous one.
  bool last_line_moved() const { return last_line_moved_; }
  // Ids of the tracks that ended (missed more than max_track_gap_lines) in the last push, in
  // the order they were started: they report no more detections.
  const std::vector<long>& ended_tracks() const { return ended_tracks_; }

 private:
  void extend(Track& track, const TrackPoint& point, std::vector<Detection>& out);

  DopplerOptions options_;
  RadarParams radar_;
  int window_points_;
  TravelDirection travel_;  // fed only with doppler.travel_direction_m > 0 (else the window's chord)
  std::optional<double> last_mileage_m_;
  std::vector<Track> tracks_;
  std::vector<Peak> last_peaks_;
  std::vector<long> ended_tracks_;
  bool last_line_moved_ = false;
  long next_track_id_ = 0;
  PeakGradientStats stats_;
};

}  // namespace omni
