#pragma once
// Bounded running means on a grid of radar mileage x range bins, for the run figures. Row r
// covers mileage [r, r + 1) * row_m. When a mileage beyond max_rows rows arrives, pairs of rows
// are merged and row_m doubles, so memory stays bounded however long the run is, and the rows
// stay uniform in mileage.

#include <cstdint>
#include <vector>

#include "octo_server/figures/data.hpp"

namespace omni {

class MileageRaster {
 public:
  // n_layers independent value layers share the rows. Throws std::invalid_argument unless
  // n_layers >= 1, n_bins >= 1, row_m > 0, bin_m > 0 and max_rows >= 2.
  MileageRaster(int n_layers, int n_bins, double row_m, double bin_m, int max_rows);

  // Row holding `mileage_m` (negative mileage counts as 0), merging rows as needed. Indices
  // returned earlier become stale once row_m() changes.
  int row_of(double mileage_m);

  // Adds one sample to the running mean of (layer, row, bin); ignored outside the grid or when
  // the value is not finite. A cell stops taking samples after 65535 of them.
  void add(int layer, int row, int bin, float value);

  // The means of one layer (rows() x n_bins(), row-major), NaN where no sample arrived.
  std::vector<float> means(int layer) const;

  // Grid geometry of the rows used so far.
  MileageGrid grid() const { return {rows_, n_bins_, row_m_, bin_m_}; }
  int rows() const { return rows_; }
  int n_bins() const { return n_bins_; }
  double row_m() const { return row_m_; }

 private:
  struct Layer {
    std::vector<float> sum;
    std::vector<std::uint16_t> count;
  };
  void halve();

  int n_bins_;
  double row_m_;
  double bin_m_;
  int max_rows_;
  int rows_ = 0;
  std::vector<Layer> layers_;
};

}  // namespace omni
