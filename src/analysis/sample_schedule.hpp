#pragma once
// When the run loop should hand a snapshot to the coarse grainer: sample k of
// N (k = 0..N-1) is due at lambda_k = a + (k + 1/2)(b - a)/N, the midpoints of
// N equal sub-windows of [a, b], so the samples are evenly spread over the
// window without either end point counting twice. The decision depends only
// on the number already taken, which the coarse grainer's checkpointed state
// carries: a resumed run continues the same schedule.
#include "analysis/analysis_params.hpp"

namespace shz {

inline double sample_lambda(const AnalysisParams& p, long k) {
  const double a = p.lambda_window_begin, b = p.lambda_window_end;
  return a + (static_cast<double>(k) + 0.5) * (b - a) / p.samples;
}

// True when the next sample (index samples_taken) is due at this lambda. Call
// once per step; with steps coarser than the sample spacing, one sample is
// taken per call and the schedule catches up.
inline bool sample_due(const AnalysisParams& p, long samples_taken, double lambda) {
  if (p.samples <= 0 || samples_taken >= p.samples || !(p.lambda_window_end > p.lambda_window_begin)) return false;
  return lambda >= sample_lambda(p, samples_taken);
}

}  // namespace shz
