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
  double z_top = 0.016;           // headline height [m] (SPEC §7: 16 mm for every X); < 0 = 0.8 H
  int blocks = -1;                // equal sub-windows of the window for the error bars; < 0 = auto (resolved_blocks)
  double evolution_interval = 2.5; // width of the lambda-resolved windows from the start of shearing [rad]; 0 = none
  int evolution_samples = 10;     // samples per lambda-resolved window
};

// Blocks of the window: the configured count, or when auto the largest of 5, 4,
// 3, 2 that divides the samples into blocks of at least two, else 1.
inline int resolved_blocks(const AnalysisParams& p) {
  if (p.blocks > 0) return p.blocks;
  for (int b = 5; b >= 2; --b)
    if (p.samples % b == 0 && p.samples / b >= 2) return b;
  return 1;
}

}  // namespace shz
