// The standard errors of sheardem, in one place (host only, no Kokkos; docs/spectrum.md, "Errors"):
//   - RunningStats: mean and standard error of independent samples (var with n - 1);
//   - block_mean: a time series' mean and its error from consecutive block means (run summary,
//     theory's mu_c);
//   - BlockSums, integrated_autocorrelation_time, group_blocks, jackknife_se: time-correlated
//     samples kept as block sums, their tau_int and the delete-one-group block jackknife (spectrum);
//   - seed_ensemble_se: the error of a mean over independent runs (seeds), the sweep's rule.
// tools/sheardem_stats.py is the Python twin of block_mean's and seed_ensemble_se's rules.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace sheardem {

// Running mean and standard error of a vector of quantities over independent samples.
struct RunningStats {
  std::vector<double> sum, sum2;
  std::int64_t n = 0;
  void add(const std::vector<double>& x);
  std::vector<double> mean() const;
  std::vector<double> standard_error() const;  // sqrt(var / n), var with n - 1; 0 for n < 2
};

struct MeanError {
  double mean = 0, error = 0;
};

// Mean of v[first, first + count) and its standard error from `blocks` consecutive block means of
// count / blocks rows each (rows in a block are correlated, blocks much less so): sqrt(sum (m_b -
// mean)^2 / ((blocks - 1) blocks)), about the mean of all rows. error = 0 when a block would be empty.
MeanError block_mean(const std::vector<double>& v, std::size_t first, std::size_t count, int blocks = 10);

// Per-sample vectors kept as at most `capacity` consecutive block sums (full: neighbours merge, the
// block length doubles).
class BlockSums {
 public:
  explicit BlockSums(std::size_t size = 0, int capacity = 64);
  void add(const std::vector<double>& x);
  int blocks() const { return int(counts_.size()); }
  std::size_t size() const { return size_; }
  std::int64_t block_length() const { return length_; }  // samples in every block but maybe the last
  std::int64_t count(int b) const { return counts_[b]; }
  const std::vector<double>& sum(int b) const { return sums_[b]; }
  std::int64_t samples() const;
  // One flat vector and back (checkpoints): [size, capacity, length, blocks, counts..., sums...].
  std::vector<double> state() const;
  void restore(const std::vector<double>& s);

 private:
  std::size_t size_ = 0;
  int capacity_ = 64;
  std::int64_t length_ = 1;
  std::vector<std::vector<double>> sums_;
  std::vector<std::int64_t> counts_;
};

// tau_int = 1/2 + sum_{t=1}^{W} rho(t), W the smallest window with W >= c tau_int(W) (Sokal's
// self-consistent window), in units of the series' spacing; 1/2 for uncorrelated data and for
// fewer than 4 values.
double integrated_autocorrelation_time(const std::vector<double>& x, double c = 5.0);

// Contiguous groups of blocks, as equal in samples as the blocks allow: group index per block.
std::vector<int> group_blocks(const BlockSums& b, int groups);

// Delete-one-group jackknife of f(mean vector): f evaluated on the mean without each group;
// returns the standard errors sqrt((G - 1) / G sum (f_g - f_.)^2), one per output of f.
std::vector<double> jackknife_se(const BlockSums& b, const std::vector<int>& group_of_block, int groups,
                                 const std::function<std::vector<double>(const std::vector<double>&)>& f);

// The standard error of a mean over n independent runs: the larger of the scatter over runs
// (sample std / sqrt(n), scatter_se) and the runs' own errors propagated to their mean,
// sqrt(sum se_i^2) / n (sum_se2 = sum se_i^2, added in run order). A few runs (two: one degree of
// freedom) can agree by chance far better than either run's time-correlated error allows.
double seed_ensemble_se(double scatter_se, double sum_se2, std::size_t n);

}  // namespace sheardem
