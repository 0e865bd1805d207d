#pragma once
// Engine state -> the plain sample the analysis and the VTU writer read.
#include "analysis/sample_view.hpp"
#include "engine/engine.hpp"

namespace shz::run {

// Particles in id order (stable across re-sorting, so ParaView can follow them).
ParticleSample particle_sample(const Engine& e, std::vector<std::int64_t>* ids = nullptr);
// Particles and the contacts of the last step, indices consistent with each other.
Snapshot make_snapshot(const Engine& e, double lambda);

}  // namespace shz::run
