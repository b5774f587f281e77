// Figures of the raw signal chain on default RIC60A sweeps (5 ms, 25 MHz, bins to 4 m), and on
// the RDK's fastest, 0.5 ms (the *_short_* figures): a rendered scene of five echoes plus
// crosstalk, body echo and noise, as packed words.
#include <cstring>
#include <random>
#include <vector>

#include "bench_figures.hpp"
#include "radar_io/signal/echo_decoder.hpp"
#include "radar_io/signal/range_fft_fast.hpp"
#include "radar_io/signal/range_fft_full.hpp"
#include "radar_io/signal/range_processor.hpp"
#include "sim/raw_sim.hpp"

namespace omni::bench {
namespace {

struct Sweeps {
  RadarParams params;
  std::vector<RadarEcho> echoes;  // a few, so that caches see more than one message
  EchoLayout layout;
};

constexpr double kDefaultSweepS = 0.005, kShortSweepS = 0.0005;

Sweeps render_sweeps(double t_sweep_s) {
  Sweeps out;
  out.params.t_sweep_s = t_sweep_s;
  RawEchoRenderer renderer(out.params, SimOptions{});
  std::mt19937_64 rng(1);
  std::vector<Echo> scene;
  for (double r : {0.6, 1.1, 1.7, 2.3, 3.4}) {
    Echo e;
    e.range_m = r;
    e.amplitude_v = 0.1 / r;
    e.azimuth_rad = 0.3 * r - 0.5;
    e.closing_speed_mps = 0.05;
    scene.push_back(e);
  }
  for (int i = 0; i < 4; ++i) {
    RadarEcho echo;
    renderer.render(scene, 0.01 * i, rng, echo);
    out.echoes.push_back(std::move(echo));
  }
  out.layout = *check_echo(out.echoes.front(), out.params.sample_rate_hz).layout;
  return out;
}

const Sweeps& sweeps(double t_sweep_s = kDefaultSweepS) {
  static const Sweeps normal = render_sweeps(kDefaultSweepS), fast = render_sweeps(kShortSweepS);
  return t_sweep_s == kShortSweepS ? fast : normal;
}

int n_bins(const Sweeps& s) {
  return s.params.n_range_bins();
}

double measure_fast(double t_sweep_s) {
  const Sweeps& s = sweeps(t_sweep_s);
  FastRangeFft fast(s.layout.samples_per_half, n_bins(s));
  RangeProfile out;
  std::size_t i = 0;
  return seconds_per_call([&] {
    const RadarEcho& e = s.echoes[i++ % s.echoes.size()];
    fast.transform(e.packed_echo, s.layout.total_samples(), 0, out);
  });
}

double fast_seconds() {
  static const double t = measure_fast(kDefaultSweepS);
  return t;
}

double measure_full(double t_sweep_s) {
  const Sweeps& s = sweeps(t_sweep_s);
  FullRangeFft full(s.layout.samples_per_half, n_bins(s));
  SweepSamples samples;
  RangeProfile out;
  std::size_t i = 0;
  return seconds_per_call(
      [&] {
        const RadarEcho& e = s.echoes[i++ % s.echoes.size()];
        decode_sweep(e, s.layout, 0, samples);
        full.transform(samples, out);
      },
      1);
}

double full_seconds() {
  static const double t = measure_full(kDefaultSweepS);
  return t;
}

}  // namespace

// Sweeps unpacked to complex volts per second (both receivers, both halves).
double raw_decode_sweeps_per_s() {
  const Sweeps& s = sweeps();
  SweepSamples samples;
  std::size_t i = 0;
  return 1.0 / seconds_per_call([&] { decode_sweep(s.echoes[i++ % s.echoes.size()], s.layout, 0, samples); });
}

// Sweeps per second through the fast transform, from the packed words to four spectra.
double range_fast_sweeps_per_s() {
  return 1.0 / fast_seconds();
}

// Sweeps per second through the reference path: unpack, four full 62,500-point FFTs.
double range_full_sweeps_per_s() {
  return 1.0 / full_seconds();
}

// The same two at 0.5 ms sweeps (6,250 samples per half).
double range_fast_short_sweeps_per_s() {
  return 1.0 / measure_fast(kShortSweepS);
}
double range_full_short_sweeps_per_s() {
  return 1.0 / measure_full(kShortSweepS);
}

double fast_vs_full_ratio() {
  return full_seconds() / fast_seconds();
}

// Seconds of 1 x 5 ms sweeps a single core turns into range profiles per second: RadarEcho
// in (layout check, docs/data-formats.md), profile out, through RangeProcessor's default (fast) path.
double realtime_factor() {
  const Sweeps& s = sweeps();
  RangeProcessor processor(s.params, RangeFftOptions{});
  std::vector<SweepProfile> out;
  out.reserve(1);
  std::size_t i = 0;
  const double per_sweep = seconds_per_call([&] {
    out.clear();
    processor.process(s.echoes[i++ % s.echoes.size()], out);
  });
  return s.params.t_sweep_s / per_sweep;
}

// Fast-path time per sweep over the time to copy its packed bytes: the physical floor is 1.
double memcpy_ratio() {
  const Sweeps& s = sweeps();
  const std::size_t bytes = s.echoes.front().packed_echo.size() * sizeof(std::uint32_t);
  std::vector<unsigned char> dst(bytes);
  std::size_t i = 0;
  const double copy = seconds_per_call([&] {
    std::memcpy(dst.data(), s.echoes[i++ % s.echoes.size()].packed_echo.data(), bytes);
    asm volatile("" : : "r"(dst.data()) : "memory");  // keep the copy
  });
  return fast_seconds() / copy;
}

}  // namespace omni::bench
