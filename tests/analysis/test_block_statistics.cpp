// The error bars of docs/analysis.md ("Error bars") on synthetic correlated
// data whose variance is known exactly: an AR(1) process
// x_t = phi x_{t-1} + e_t with unit stationary variance, for which the
// variance of the mean of N consecutive values is
//   Var = (1/N) [(1 + phi)/(1 - phi) - 2 phi (1 - phi^N) / (N (1 - phi)^2)].
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/block_statistics.hpp"

namespace shz {
namespace {

double ar1_mean_variance(double phi, int n) {
  return ((1 + phi) / (1 - phi) - 2 * phi * (1 - std::pow(phi, n)) / (n * (1 - phi) * (1 - phi))) / n;
}

// N values of a stationary AR(1) series (first value drawn from the stationary law).
std::vector<double> ar1(std::mt19937_64& g, double phi, int n) {
  std::normal_distribution<double> e(0.0, std::sqrt(1 - phi * phi));
  std::normal_distribution<double> x0(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n));
  x[0] = x0(g);
  for (int t = 1; t < n; ++t) x[static_cast<std::size_t>(t)] = phi * x[static_cast<std::size_t>(t - 1)] + e(g);
  return x;
}

std::vector<double> block_means(const std::vector<double>& x, int blocks) {
  std::vector<double> m(static_cast<std::size_t>(blocks), 0.0);
  const std::size_t len = x.size() / static_cast<std::size_t>(blocks);
  for (std::size_t i = 0; i < len * static_cast<std::size_t>(blocks); ++i) m[i / len] += x[i] / static_cast<double>(len);
  return m;
}

TEST(MeanError, MatchesTheTextbookFormulas) {
  const MeanError m = mean_error({1.0, 2.0, 4.0, NAN});  // NaN left out
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(m.mean, 7.0 / 3.0);
  const double sd = std::sqrt(((1 - 7.0 / 3) * (1 - 7.0 / 3) + (2 - 7.0 / 3) * (2 - 7.0 / 3) + (4 - 7.0 / 3) * (4 - 7.0 / 3)) / 2);
  EXPECT_DOUBLE_EQ(m.sd, sd);
  EXPECT_DOUBLE_EQ(m.err, sd / std::sqrt(3.0));
  EXPECT_TRUE(std::isnan(mean_error({5.0}).err));
  EXPECT_EQ(mean_error({}).n, 0);
}

// 5 blocks of 120 samples, correlation time (1 + phi)/(2 (1 - phi)) = 9.5
// samples: the blocks are long against it, so the block error's square
// averages to the true variance of the mean (within the Monte Carlo error of
// 2000 replicas, ~3 %, plus the blocks' residual correlation, which makes it
// ~7 % low here: the adjacent-block covariance is phi/(1-phi)^2/L^2 per pair).
// The naive s/sqrt(N) of the 600 raw samples is sqrt(2 tau) ~ 4.4x too small.
TEST(BlockError, RecoversTheVarianceOfACorrelatedMean) {
  std::mt19937_64 g(12345);
  const double phi = 0.9;
  const int n = 600, blocks = 5, replicas = 2000;
  const double var_true = ar1_mean_variance(phi, n);
  double sum_err2 = 0, sum_naive2 = 0, sum_mean2 = 0;
  int covered = 0;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<double> x = ar1(g, phi, n);
    const MeanError b = mean_error(block_means(x, blocks));
    const MeanError naive = mean_error(x);
    sum_err2 += b.err * b.err;
    sum_naive2 += naive.err * naive.err;
    sum_mean2 += b.mean * b.mean;
    covered += std::abs(b.mean) < b.err;
  }
  const double mean_err2 = sum_err2 / replicas;
  EXPECT_NEAR(sum_mean2 / replicas / var_true, 1.0, 0.1);  // the generator is right
  EXPECT_NEAR(mean_err2 / var_true, 1.0, 0.15);
  EXPECT_LT(sum_naive2 / replicas / var_true, 0.1);
  // With 4 degrees of freedom, |t| < 1 holds with probability 0.626.
  EXPECT_NEAR(static_cast<double>(covered) / replicas, 0.626, 0.04);
}

// Blocks shorter than the correlation time understate the error: the lag-1
// autocorrelation of the block values flags it.
TEST(BlockError, Lag1AutocorrelationFlagsBlocksThatAreTooShort) {
  std::mt19937_64 g(7);
  double long_blocks = 0, short_blocks = 0;
  const int replicas = 400;
  for (int r = 0; r < replicas; ++r) {
    const std::vector<double> x = ar1(g, 0.99, 3000);  // tau ~ 100 samples
    long_blocks += lag1_autocorrelation(block_means(x, 5)) / replicas;    // blocks of 600
    short_blocks += lag1_autocorrelation(block_means(x, 150)) / replicas; // blocks of 20
  }
  EXPECT_GT(short_blocks, 0.6);
  EXPECT_LT(long_blocks, 0.2);
}

// Runs of independent seeds with a realisation offset each (variance sb2)
// that no block inside a run can see. The propagated block error misses it;
// the runs' own scatter does not, so the ensemble error (their max) covers it.
TEST(EnsembleMean, TheRunsScatterCatchesARealisationEffect) {
  std::mt19937_64 g(99);
  const double phi = 0.9, sb2 = 0.1;
  const int n = 600, blocks = 5, runs = 3, replicas = 3000;
  const double var_run = ar1_mean_variance(phi, n);
  const double var_true = (var_run + sb2) / runs;
  std::normal_distribution<double> offset(0.0, std::sqrt(sb2));
  double blocks2 = 0, between2 = 0;
  int covered = 0;
  for (int r = 0; r < replicas; ++r) {
    std::vector<RunValue> v;
    for (int k = 0; k < runs; ++k) {
      const std::vector<double> x = ar1(g, phi, n);
      const MeanError b = mean_error(block_means(x, blocks));
      v.push_back({b.mean + offset(g), b.err});
    }
    const EnsembleMean e = ensemble_mean(v);
    ASSERT_EQ(e.runs, runs);
    blocks2 += e.err_blocks * e.err_blocks / replicas;
    between2 += e.err_between * e.err_between / replicas;
    covered += std::abs(e.mean) < e.err;
  }
  // The blocks see only the time noise, var_run = 0.031 of the 0.131 per run.
  EXPECT_NEAR(blocks2 / (var_run / runs), 1.0, 0.15);
  EXPECT_LT(blocks2 / var_true, 0.3);
  EXPECT_NEAR(between2 / var_true, 1.0, 0.1);      // unbiased for any realisation effect
  // With the max of the two, coverage is at least the t-interval's with 2
  // degrees of freedom (P(|t_2| < 1) = 0.577).
  EXPECT_GT(static_cast<double>(covered) / replicas, 0.55);
}

TEST(EnsembleMean, OneRunCarriesItsBlockErrorAndNaNsAreLeftOut) {
  const EnsembleMean one = ensemble_mean({{2.0, 0.1}, {NAN, 0.5}});
  EXPECT_EQ(one.runs, 1);
  EXPECT_DOUBLE_EQ(one.mean, 2.0);
  EXPECT_DOUBLE_EQ(one.err, 0.1);
  EXPECT_TRUE(std::isnan(one.err_between));
  const EnsembleMean two = ensemble_mean({{1.0, 0.3}, {2.0, 0.4}});
  EXPECT_DOUBLE_EQ(two.err_blocks, 0.25);  // sqrt(0.09 + 0.16) / 2
  EXPECT_DOUBLE_EQ(two.err_between, 0.5);  // sd 0.7071 / sqrt 2
  EXPECT_DOUBLE_EQ(two.err, 0.5);
}

}  // namespace
}  // namespace shz
