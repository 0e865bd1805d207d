#pragma once
#include <string>

namespace shz {

enum class KernelType { Gauss, Lucy, Heaviside };

struct AnalysisParams {
  KernelType kernel = KernelType::Gauss;
  double width = 0.00125;         // kernel width w [m] (Gauss: standard deviation, cutoff 3w; Lucy: support 3w; Heaviside: unused, bins = grid)
  double grid = 0.001;            // (r, z) grid spacing [m]
  double lambda_window_begin = 80; // time-average window in shear displacement [rad]
  double lambda_window_end = 100;
  int samples = 600;              // snapshots averaged over the window
  double z_top = -1;              // headline height [m]; < 0 = 0.8 H
};

}  // namespace shz
