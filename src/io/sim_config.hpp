#pragma once
// The whole resolved configuration of a run: plain SI data, no TOML.
// io/config_loader builds it from TOML + --set overrides; every other layer
// takes only the part it needs.
#include <string>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "contact/contact_params.hpp"
#include "contact/material.hpp"
#include "engine/run_params.hpp"
#include "geometry/cell_params.hpp"
#include "io/output_params.hpp"
#include "setup/sample_params.hpp"

namespace shz {

struct SimConfig {
  CellParams cell;
  WallMaterialParams walls;
  SampleParams sample;
  PrepareParams prepare;
  std::vector<Species> species;  // exactly two, named "A" (soft, substituted) and "B"
  ContactParams contact;
  RunParams run;
  OutputParams output;
  CheckpointParams checkpoint;
  AnalysisParams analysis;
  std::string source;            // where it came from (file path or "<quick preset>")
};

}  // namespace shz
