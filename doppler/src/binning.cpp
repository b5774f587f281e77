#include "doppler/binning.hpp"

#include <algorithm>
#include <cmath>

namespace omni {
namespace {

constexpr float kTinyMagnitude = 1e-12f;

// Per-sweep magnitude of a bin: the mean of both receivers and both halves. The halves carry
// the Doppler shift with opposite signs, so their sum is centred on the true range.
// |z| as sqrt(re^2 + im^2): range-profile values are volts, far from overflow, and this is
// several times cheaper than std::abs's hypot.
inline float magnitude(const cfloat& z) {
  return std::sqrt(z.real() * z.real() + z.imag() * z.imag());
}

float sweep_magnitude(const RangeProfile& p, int k) {
  return 0.25f *
         (magnitude(p.rx1_up[k]) + magnitude(p.rx2_up[k]) + magnitude(p.rx1_down[k]) + magnitude(p.rx2_down[k]));
}

}  // namespace

double mean_of(MeanKind kind, const std::vector<float>& values, std::vector<float>& scratch) {
  const auto n = values.size();
  if (n == 0) return 0.0;
  switch (kind) {
    case MeanKind::Harmonic: {
      double inv = 0.0;
      for (float v : values) inv += 1.0 / std::max(v, kTinyMagnitude);
      return static_cast<double>(n) / inv;
    }
    case MeanKind::Geometric: {
      double log_sum = 0.0;
      for (float v : values) log_sum += std::log(std::max(v, kTinyMagnitude));
      return std::exp(log_sum / static_cast<double>(n));
    }
    case MeanKind::Arithmetic: {
      double sum = 0.0;
      for (float v : values) sum += v;
      return sum / static_cast<double>(n);
    }
    case MeanKind::Trimmed50: {
      scratch.assign(values.begin(), values.end());
      std::sort(scratch.begin(), scratch.end());
      const std::size_t lo = n / 4, hi = n - n / 4;
      double sum = 0.0;
      for (std::size_t i = lo; i < hi; ++i) sum += scratch[i];
      return sum / static_cast<double>(hi - lo);
    }
    case MeanKind::Median: {
      scratch.assign(values.begin(), values.end());
      const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(n / 2);
      std::nth_element(scratch.begin(), mid, scratch.end());
      if (n % 2 == 1) return *mid;
      const float upper = *mid;
      const float lower = *std::max_element(scratch.begin(), mid);
      return 0.5 * (static_cast<double>(lower) + upper);
    }
  }
  return 0.0;
}

SweepBinner::SweepBinner(const DopplerOptions& options) : options_(options), mileage_(options.mileage_chord_m) {}

std::optional<RangeLine> SweepBinner::push(double stamp_s, const Iso3& T_world_radar, const RangeProfile& profile) {
  const Vec3 p = T_world_radar.translation();
  mileage_.add(T_world_radar);
  const double mileage_m = mileage_.mileage_m();

  // Bins are fixed stretches of mileage [i d, (i+1) d): the first sweep of a new stretch (or a
  // profile of another length, or a full bin) closes the open bin.
  constexpr double kTravelEpsilon_m = 1e-9;  // float round-off of summed steps
  const auto bin_index =
      static_cast<long>(std::floor((mileage_m + kTravelEpsilon_m) / options_.accumulation_distance_m));
  const int n_bins = profile.size();
  std::optional<RangeLine> finished;
  if (n_ > 0 && (bin_index != bin_index_ || static_cast<int>(cross_sum_.size()) != n_bins || n_ >= kMaxSweepsPerBin)) {
    finished = finish_bin();
  }
  if (n_ == 0) {
    bin_index_ = bin_index;
    bin_m_ = profile.bin_m;
    cross_sum_.assign(static_cast<std::size_t>(n_bins), cfloat{});
    cross_el_sum_.assign(
        profile.rx3_up.size() == static_cast<std::size_t>(n_bins) ? static_cast<std::size_t>(n_bins) : 0u, cfloat{});
    magnitudes_.clear();
  }
  // A bin mixing sweeps with and without Rx3 keeps no elevation.
  if (profile.rx3_up.size() != cross_el_sum_.size() || profile.rx3_down.size() != cross_el_sum_.size())
    cross_el_sum_.clear();
  for (std::size_t k = 0; k < cross_el_sum_.size(); ++k)
    cross_el_sum_[k] += 0.5f * (profile.rx1_up[k] * std::conj(profile.rx3_up[k]) +
                                profile.rx1_down[k] * std::conj(profile.rx3_down[k]));

  for (int k = 0; k < n_bins; ++k) {
    magnitudes_.push_back(sweep_magnitude(profile, k));
    cross_sum_[k] += 0.5f * (profile.rx1_up[k] * std::conj(profile.rx2_up[k]) +
                             profile.rx1_down[k] * std::conj(profile.rx2_down[k]));
  }
  stamp_sum_ += stamp_s;
  mileage_sum_ += mileage_m;
  p_sum_ += p;
  Eigen::Quaterniond q(T_world_radar.rotation());
  if (!q_ref_) q_ref_ = q;
  if (q_ref_->dot(q) < 0.0) q.coeffs() = -q.coeffs();  // same hemisphere before summing
  q_sum_ += q.coeffs();
  ++n_;
  return finished;
}

std::optional<RangeLine> SweepBinner::flush() {
  if (n_ == 0) return std::nullopt;
  return finish_bin();
}

RangeLine SweepBinner::finish_bin() {
  RangeLine line;
  const double n = static_cast<double>(n_);
  const std::size_t n_bins = cross_sum_.size();
  line.stamp_s = stamp_sum_ / n;
  line.mileage_m = mileage_sum_ / n;
  line.p_world_radar = p_sum_ / n;
  line.q_world_radar = Eigen::Quaterniond(Eigen::Vector4d(q_sum_ / n)).normalized();
  line.bin_m = bin_m_;
  line.n_sweeps = n_;
  line.magnitude.resize(n_bins);
  line.cross.resize(n_bins);
  line.cross_el.resize(cross_el_sum_.size());
  for (std::size_t k = 0; k < cross_el_sum_.size(); ++k) line.cross_el[k] = cross_el_sum_[k] / static_cast<float>(n_);
  for (std::size_t k = 0; k < n_bins; ++k) {
    column_.resize(static_cast<std::size_t>(n_));
    for (int s = 0; s < n_; ++s) column_[static_cast<std::size_t>(s)] = magnitudes_[s * n_bins + k];
    line.magnitude[k] = static_cast<float>(mean_of(options_.mean, column_, scratch_));
    line.cross[k] = cross_sum_[k] / static_cast<float>(n_);
  }
  n_ = 0;
  stamp_sum_ = mileage_sum_ = 0.0;
  p_sum_.setZero();
  q_sum_.setZero();
  q_ref_.reset();
  return line;
}

}  // namespace omni
