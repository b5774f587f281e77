#include "octo_server/figures/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace omni {

namespace {
constexpr std::uint32_t kMaxCount = std::numeric_limits<std::uint16_t>::max();
}

MileageRaster::MileageRaster(int n_layers, int n_bins, double row_m, double bin_m, int max_rows)
    : n_bins_(n_bins), row_m_(row_m), bin_m_(bin_m), max_rows_(max_rows) {
  if (n_layers < 1 || n_bins < 1 || !(row_m > 0.0) || !(bin_m > 0.0) || max_rows < 2)
    throw std::invalid_argument("MileageRaster: needs n_layers >= 1, n_bins >= 1, row_m > 0, bin_m > 0, max_rows >= 2");
  layers_.resize(static_cast<std::size_t>(n_layers));
}

int MileageRaster::row_of(double mileage_m) {
  const double m = std::isfinite(mileage_m) ? std::max(mileage_m, 0.0) : 0.0;
  double r = std::floor(m / row_m_);
  while (r >= max_rows_) {
    halve();
    r = std::floor(m / row_m_);
  }
  const int row = static_cast<int>(r);
  if (row >= rows_) {
    rows_ = row + 1;
    const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(n_bins_);
    for (Layer& l : layers_) {
      l.sum.resize(n, 0.0f);
      l.count.resize(n, 0);
    }
  }
  return row;
}

void MileageRaster::add(int layer, int row, int bin, float value) {
  if (layer < 0 || layer >= static_cast<int>(layers_.size()) || row < 0 || row >= rows_ || bin < 0 || bin >= n_bins_ ||
      !std::isfinite(value))
    return;
  Layer& l = layers_[static_cast<std::size_t>(layer)];
  const std::size_t i =
      static_cast<std::size_t>(row) * static_cast<std::size_t>(n_bins_) + static_cast<std::size_t>(bin);
  if (l.count[i] >= kMaxCount) return;
  l.sum[i] += value;
  ++l.count[i];
}

std::vector<float> MileageRaster::means(int layer) const {
  const Layer& l = layers_.at(static_cast<std::size_t>(layer));
  std::vector<float> out(l.sum.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (l.count[i] > 0) out[i] = l.sum[i] / static_cast<float>(l.count[i]);
  return out;
}

void MileageRaster::halve() {
  const int new_rows = (rows_ + 1) / 2;
  const std::size_t nb = static_cast<std::size_t>(n_bins_);
  for (Layer& l : layers_) {
    for (int r = 0; r < new_rows; ++r) {
      for (std::size_t k = 0; k < nb; ++k) {
        const std::size_t dst = static_cast<std::size_t>(r) * nb + k;
        const std::size_t a = static_cast<std::size_t>(2 * r) * nb + k;
        const std::size_t b = a + nb;
        float sum = l.sum[a];
        std::uint32_t count = l.count[a];
        if (2 * r + 1 < rows_) {
          sum += l.sum[b];
          count += l.count[b];
        }
        if (count > kMaxCount) {  // keep the mean, cap the weight
          sum *= static_cast<float>(kMaxCount) / static_cast<float>(count);
          count = kMaxCount;
        }
        l.sum[dst] = sum;
        l.count[dst] = static_cast<std::uint16_t>(count);
      }
    }
    l.sum.resize(static_cast<std::size_t>(new_rows) * nb);
    l.count.resize(static_cast<std::size_t>(new_rows) * nb);
  }
  rows_ = new_rows;
  row_m_ *= 2.0;
}

}  // namespace omni
