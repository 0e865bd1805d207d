#pragma once
#include <string>

namespace shz {

enum class KernelType { Gauss, Lucy, Heaviside };

struct AnalysisParams {
  KernelType kernel = KernelType::Gauss;
  double width = 0.0025;          // kernel width w [m] (Gauss: standard deviation; Lucy: support radius; Heaviside: bin size)
  double grid = 0.001;            // (r, z) grid spacing [m]
  double lambda_window_begin = 80; // time-average window in shear displacement [rad]
  double lambda_window_end = 100;
  int samples = 600;              // snapshots averaged over the window
  double z_top = -1;              // headline height [m]; < 0 = 0.8 H
};

}  // namespace shz
