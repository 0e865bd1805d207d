#pragma once
// End-of-run analysis (SPEC §6–7): averaged fields, shear-band and friction
// fits, segregation; written to the run directory. Shared by `run` (on the
// fly accumulation) and `analyze` (recomputed from stored samples).
#include <nlohmann/json.hpp>

#include <vector>

#include "analysis/coarse_grainer.hpp"
#include "analysis/sample_view.hpp"
#include "analysis/window_summary.hpp"
#include "io/run_directory.hpp"

namespace shz::run {

struct AnalysisContext {
  double omega = 0, filling_height = 0, split_radius = 0, outer_radius = 0, inner_radius = 0;
};

CgGrid analysis_grid(const AnalysisParams& a, const AnalysisContext& c, double wedge_angle_rad);
BandGeometry band_geometry(const AnalysisContext& c);

// Writes fields.csv, fields.h5, profile.csv, segregation.csv and, with
// blocks, blocks.csv and block_profiles.csv; returns the results.json patch
// (shear_band, friction, segregation, blocks, analysis settings), where each
// block error is the standard error of the blocks' values (docs/analysis.md,
// "Error bars").
nlohmann::json write_analysis_outputs(const io::RunDirectory& dir, const CoarseGrainer& cg, const AnalysisContext& c,
                                      const ParticleSample& final_particles,
                                      const std::vector<WindowSummary>& blocks = {});

}  // namespace shz::run
