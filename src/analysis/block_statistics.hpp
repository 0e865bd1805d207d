#pragma once
// Error bars that include time correlation and realisation (docs/analysis.md,
// "Error bars"): a run's value over its window gets the standard error of its
// block values (sub-windows long against the correlation time, so nearly
// independent); runs of independent seeds are pooled into an ensemble mean
// whose error is the larger of the pooled block error and the runs' own
// scatter, so a realisation effect the blocks cannot see still shows.
#include <vector>

namespace shz {

struct MeanError {
  double mean;  // NaN with no finite value
  double err;   // s / sqrt(n), s the sample standard deviation; NaN for n < 2
  double sd;    // s; NaN for n < 2
  int n;        // finite values used
};

// Mean, standard error and standard deviation of the finite entries of v.
MeanError mean_error(const std::vector<double>& v);

// Lag-1 autocorrelation of the finite entries of v (in order); NaN for fewer
// than three or zero variance. Near 0 when blocks are independent.
double lag1_autocorrelation(const std::vector<double>& v);

// One run's estimate: its window value and that value's error from its blocks.
struct RunValue {
  double value;
  double err;
};

struct EnsembleMean {
  double mean;         // mean of the runs' values (NaN if none is finite)
  double err;          // max(err_blocks, err_between) over the finite ones
  double err_blocks;   // sqrt(sum err_j^2) / n: the runs' block errors, propagated
  double err_between;  // sd of the values / sqrt(n); NaN for n < 2
  int runs;            // runs with a finite value
};

// Runs with a non-finite value are left out; a run with a non-finite error
// counts in the mean and in err_between but makes err_blocks NaN.
EnsembleMean ensemble_mean(const std::vector<RunValue>& runs);

}  // namespace shz
