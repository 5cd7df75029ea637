// Errors of time-correlated samples (docs/spectrum.md, "Errors"): per-sample vectors kept as at
// most `capacity` consecutive block sums (full: neighbours merge, the block length doubles), the
// integrated autocorrelation time of a series (Sokal's self-consistent window), and the
// delete-one-group jackknife over contiguous groups of blocks. Host only.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

namespace sheardem::spectrum {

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

// tau_int = 1/2 + sum_{t=1}^{W} rho(t), W the smallest window with W >= c tau_int(W), in units of
// the series' spacing; 1/2 for uncorrelated data; 0.5 for fewer than 4 values.
double integrated_autocorrelation_time(const std::vector<double>& x, double c = 5.0);

// Contiguous groups of blocks, as equal in samples as the blocks allow: group index per block.
std::vector<int> group_blocks(const BlockSums& b, int groups);

// Delete-one-group jackknife of f(mean vector): f evaluated on the mean without each group;
// returns the standard errors sqrt((G - 1) / G sum (f_g - f_.)^2), one per output of f.
std::vector<double> jackknife_se(const BlockSums& b, const std::vector<int>& group_of_block, int groups,
                                 const std::function<std::vector<double>(const std::vector<double>&)>& f);

}  // namespace sheardem::spectrum
