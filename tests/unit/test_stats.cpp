// core/stats.hpp, the one owner of sheardem's standard errors: the block mean of the run summary and
// theory's mu_c, the seed-ensemble rule of sweeps, RunningStats (tools/test_sheardem_stats.py checks
// the Python twin on the same rules).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/stats.hpp"

namespace sheardem {
namespace {

TEST(Stats, BlockMeanOfKnownBlocks) {
  // 20 rows, 10 blocks of 2: block means 0, 1, ..., 9 around the mean 4.5
  std::vector<double> v = {7, 7};  // two rows before the window
  for (int b = 0; b < 10; ++b) v.insert(v.end(), {b - 0.25, b + 0.25});
  const MeanError m = block_mean(v, 2, 20);
  EXPECT_DOUBLE_EQ(m.mean, 4.5);
  double s2 = 0;
  for (int b = 0; b < 10; ++b) s2 += (b - 4.5) * (b - 4.5);
  EXPECT_DOUBLE_EQ(m.error, std::sqrt(s2 / 9.0 / 10.0));
  EXPECT_EQ(block_mean(v, 2, 9).error, 0.0);  // fewer rows than blocks: no error
  EXPECT_EQ(block_mean(v, 0, 0).mean, 0.0);
}

TEST(Stats, SeedEnsembleQuotesTheLargerError) {
  // two seeds agreeing by chance (scatter 1e-6) with their own errors 0.1: sqrt(0.02) / 2
  EXPECT_DOUBLE_EQ(seed_ensemble_se(1e-6, 0.02, 2), std::sqrt(0.02) / 2);
  EXPECT_DOUBLE_EQ(seed_ensemble_se(1.0, 0.02, 2), 1.0);  // seeds far apart: their scatter
  EXPECT_EQ(seed_ensemble_se(0.3, std::nan(""), 2), 0.3);  // as the Python quoted_se
}

TEST(Stats, RunningStatsIsTheSampleStandardError) {
  RunningStats r;
  for (double x : {1.0, 2.0, 3.0, 4.0}) r.add({x, 2 * x});
  EXPECT_DOUBLE_EQ(r.mean()[0], 2.5);
  EXPECT_DOUBLE_EQ(r.standard_error()[0], std::sqrt(5.0 / 3.0) / 2.0);
  EXPECT_DOUBLE_EQ(r.standard_error()[1], std::sqrt(5.0 / 3.0));
  RunningStats one;
  one.add({1.0});
  EXPECT_EQ(one.standard_error()[0], 0.0);
}

}  // namespace
}  // namespace sheardem
