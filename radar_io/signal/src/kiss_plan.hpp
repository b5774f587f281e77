#pragma once
// A kissfft forward plan (Debian libkissfft-dev, BSD-3-Clause) as an RAII value. Private header.

#include <kiss_fft.h>

#include <complex>
#include <memory>
#include <stdexcept>
#include <string>

namespace omni {

class KissPlan {
 public:
  // Forward complex FFT of n points: X[k] = sum_n x[n] exp(-j 2 pi k n / N).
  explicit KissPlan(int n) : n_(n), cfg_(kiss_fft_alloc(n, 0, nullptr, nullptr)) {
    if (!cfg_) throw std::runtime_error("kissfft: cannot plan an FFT of " + std::to_string(n) + " points");
  }
  int size() const { return n_; }
  // `in` and `out` hold size() values and must not overlap (kissfft allocates for in-place use).
  void forward(const std::complex<float>* in, std::complex<float>* out) const {
    // std::complex<float> is layout-compatible with kiss_fft_cpx {float r, i}.
    kiss_fft(cfg_.get(), reinterpret_cast<const kiss_fft_cpx*>(in), reinterpret_cast<kiss_fft_cpx*>(out));
  }

 private:
  struct Free {
    void operator()(kiss_fft_state* p) const { kiss_fft_free(p); }
  };
  int n_;
  std::unique_ptr<kiss_fft_state, Free> cfg_;
};

}  // namespace omni
