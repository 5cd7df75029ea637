#include "core/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sheardem {

void RunningStats::add(const std::vector<double>& x) {
  if (sum.empty()) {
    sum.assign(x.size(), 0.0);
    sum2.assign(x.size(), 0.0);
  }
  if (x.size() != sum.size()) throw std::invalid_argument("spectrum: sample of the wrong size");
  for (std::size_t i = 0; i < x.size(); ++i) {
    sum[i] += x[i];
    sum2[i] += x[i] * x[i];
  }
  ++n;
}

std::vector<double> RunningStats::mean() const {
  std::vector<double> m(sum.size(), 0.0);
  if (n > 0)
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = sum[i] / double(n);
  return m;
}

std::vector<double> RunningStats::standard_error() const {
  std::vector<double> e(sum.size(), 0.0);
  if (n < 2) return e;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double m = sum[i] / double(n);
    const double var = std::max(0.0, (sum2[i] - double(n) * m * m) / double(n - 1));
    e[i] = std::sqrt(var / double(n));
  }
  return e;
}

MeanError block_mean(const std::vector<double>& v, std::size_t first, std::size_t count, int blocks) {
  MeanError r;
  if (count == 0) return r;
  double sum = 0;
  for (std::size_t i = first; i < first + count; ++i) sum += v[i];
  r.mean = sum / double(count);
  const std::size_t per = count / std::size_t(blocks);
  if (per == 0) return r;
  double s2 = 0;
  for (int b = 0; b < blocks; ++b) {
    double m = 0;
    for (std::size_t i = 0; i < per; ++i) m += v[first + std::size_t(b) * per + i];
    m /= double(per);
    s2 += (m - r.mean) * (m - r.mean);
  }
  r.error = std::sqrt(s2 / double(blocks - 1) / double(blocks));
  return r;
}

double seed_ensemble_se(double scatter_se, double sum_se2, std::size_t n) {
  return std::max(scatter_se, std::sqrt(sum_se2) / double(n));
}

BlockSums::BlockSums(std::size_t size, int capacity) : size_(size), capacity_(capacity) {
  if (capacity < 2 || capacity % 2) throw std::invalid_argument("BlockSums: capacity must be even and >= 2");
}

void BlockSums::add(const std::vector<double>& x) {
  if (size_ == 0 && sums_.empty()) size_ = x.size();
  if (x.size() != size_)
    throw std::invalid_argument(fmt::format("BlockSums: sample of {} values, blocks of {}", x.size(), size_));
  if (counts_.empty() || counts_.back() >= length_) {
    if (int(counts_.size()) == capacity_) {  // merge neighbours: half the blocks, twice as long
      for (int b = 0; b < capacity_ / 2; ++b) {
        std::vector<double> s = sums_[2 * b];
        for (std::size_t i = 0; i < size_; ++i) s[i] += sums_[2 * b + 1][i];
        sums_[b] = std::move(s);
        counts_[b] = counts_[2 * b] + counts_[2 * b + 1];
      }
      sums_.resize(capacity_ / 2);
      counts_.resize(capacity_ / 2);
      length_ *= 2;
    }
    if (counts_.empty() || counts_.back() >= length_) {
      sums_.emplace_back(size_, 0.0);
      counts_.push_back(0);
    }
  }
  auto& s = sums_.back();
  for (std::size_t i = 0; i < size_; ++i) s[i] += x[i];
  ++counts_.back();
}

std::int64_t BlockSums::samples() const {
  std::int64_t n = 0;
  for (auto c : counts_) n += c;
  return n;
}

std::vector<double> BlockSums::state() const {
  std::vector<double> s = {double(size_), double(capacity_), double(length_), double(counts_.size())};
  for (auto c : counts_) s.push_back(double(c));
  for (const auto& b : sums_) s.insert(s.end(), b.begin(), b.end());
  return s;
}

void BlockSums::restore(const std::vector<double>& s) {
  if (s.size() < 4) throw std::invalid_argument("BlockSums: truncated state");
  const auto size = std::size_t(s[0]);
  const int capacity = int(s[1]), blocks = int(s[3]);
  if (capacity < 2 || blocks < 0 || blocks > capacity || s.size() != 4 + std::size_t(blocks) * (1 + size))
    throw std::invalid_argument(fmt::format("BlockSums: state of {} values does not match {} blocks of {}", s.size(),
                                            blocks, size));
  size_ = size;
  capacity_ = capacity;
  length_ = std::int64_t(s[2]);
  counts_.assign(blocks, 0);
  sums_.assign(blocks, std::vector<double>(size_));
  for (int b = 0; b < blocks; ++b) counts_[b] = std::int64_t(s[4 + b]);
  std::size_t k = 4 + std::size_t(blocks);
  for (int b = 0; b < blocks; ++b)
    for (std::size_t i = 0; i < size_; ++i) sums_[b][i] = s[k++];
}

double integrated_autocorrelation_time(const std::vector<double>& x, double c) {
  const std::size_t n = x.size();
  if (n < 4) return 0.5;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= double(n);
  double c0 = 0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  c0 /= double(n);
  if (!(c0 > 0)) return 0.5;
  double tau = 0.5;
  for (std::size_t t = 1; t < n / 2; ++t) {
    double ct = 0;
    for (std::size_t i = 0; i + t < n; ++i) ct += (x[i] - mean) * (x[i + t] - mean);
    tau += ct / double(n) / c0;
    if (double(t) >= c * tau) break;
  }
  return std::max(0.5, tau);
}

std::vector<int> group_blocks(const BlockSums& b, int groups) {
  const int nb = b.blocks();
  groups = std::max(1, std::min(groups, nb));
  const double total = double(b.samples());
  std::vector<int> g(nb, 0);
  double seen = 0;
  for (int i = 0; i < nb; ++i) {
    // the group of a block is set by the middle of its samples
    const double mid = seen + 0.5 * double(b.count(i));
    g[i] = std::min(groups - 1, int(mid / total * groups));
    seen += double(b.count(i));
  }
  return g;
}

std::vector<double> jackknife_se(const BlockSums& b, const std::vector<int>& group_of_block, int groups,
                                 const std::function<std::vector<double>(const std::vector<double>&)>& f) {
  const std::size_t n = b.size();
  std::vector<double> total(n, 0.0);
  std::vector<std::vector<double>> gsum(groups, std::vector<double>(n, 0.0));
  std::vector<double> gcount(groups, 0.0);
  double count = 0;
  for (int i = 0; i < b.blocks(); ++i) {
    const int g = group_of_block[i];
    for (std::size_t k = 0; k < n; ++k) gsum[g][k] += b.sum(i)[k];
    gcount[g] += double(b.count(i));
    count += double(b.count(i));
  }
  for (int g = 0; g < groups; ++g)
    for (std::size_t k = 0; k < n; ++k) total[k] += gsum[g][k];
  std::vector<std::vector<double>> values;
  for (int g = 0; g < groups; ++g) {
    if (gcount[g] == 0 || count - gcount[g] <= 0) continue;
    std::vector<double> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = (total[k] - gsum[g][k]) / (count - gcount[g]);
    values.push_back(f(m));
  }
  const std::size_t G = values.size();
  if (G < 2) return std::vector<double>(values.empty() ? 0 : values[0].size(), 0.0);
  const std::size_t nout = values[0].size();
  std::vector<double> se(nout, 0.0);
  for (std::size_t o = 0; o < nout; ++o) {
    double mean = 0;
    for (const auto& v : values) mean += v[o];
    mean /= double(G);
    double s = 0;
    for (const auto& v : values) s += (v[o] - mean) * (v[o] - mean);
    se[o] = std::sqrt(double(G - 1) / double(G) * s);
  }
  return se;
}

}  // namespace sheardem
