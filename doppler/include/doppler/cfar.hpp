#pragma once
// Constant false-alarm rate thresholds (thesis future work 7.1.4): cell-averaging (CA) and
// ordered-statistic (OS) CFAR on the power |m|^2 of a range line, with guard and training cells
// on both sides; the threshold factor follows from the false-alarm probability for
// exponentially distributed noise power (square-law detector), not from hand tuning.

#include <vector>

namespace omni {

enum class CfarKind { CellAveraging, OrderedStatistic };

struct CfarOptions {
  CfarKind kind = CfarKind::CellAveraging;
  int guard_cells = 2;      // per side, excluded around the cell under test
  int training_cells = 12;  // per side
  double pfa = 1e-4;        // false-alarm probability per cell
  double os_rank = 0.75;    // OS-CFAR: rank k = os_rank * N of the sorted training powers
};

// CA-CFAR factor for N training cells: alpha = N (Pfa^(-1/N) - 1).
double ca_cfar_factor(int n_training, double pfa);

// OS-CFAR factor for N training cells and rank k (1-based): the alpha solving
// Pfa = prod_{i=0}^{k-1} (N - i) / (N - i + alpha) (Rohling 1983), by bisection.
double os_cfar_factor(int n_training, int k, double pfa);

// Per-bin magnitude thresholds for `magnitude` (bins whose training window would leave the
// line use the cells that exist on the other side, keeping N constant where possible).
// Bins below first_bin are neither tested nor used for training.
std::vector<float> cfar_thresholds(const std::vector<float>& magnitude, int first_bin, const CfarOptions& options);

}  // namespace omni
