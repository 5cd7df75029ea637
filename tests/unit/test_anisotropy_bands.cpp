// The anisotropy by band of wave number (src/spectrum/anisotropy.hpp: standard_bands, band_index,
// anisotropy_half_k) and their place in the spectrum file (/anisotropy/bands, /anisotropy/length).
// The planted field is the paper's picture: a quadrupole A = 0.5 at k d_m < 0.5 and none above,
// on the spectrum grid of an N = 16384, phi0 = 0.84 box (L = 125 d_m, 9 shells below k d_m 0.5,
// 54 above). The grain-weighted j >= 3 index misreads it; the bands must not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/constants.hpp"
#include "io/hdf5_file.hpp"
#include "spectrum/statistics.hpp"

namespace sp = sheardem::spectrum;

namespace {

constexpr int kGrid = 128;
constexpr double kL = 125.0;
const double kDk = 2.0 * sheardem::kPi / kL;

// A planted A(k) per shell (|n| rounded half away, as the estimator's shells); shell 1 may be set
// apart (a noisy box shell).
double g_shell1 = NAN;
double planted_A(int shell, double A_large) {
  if (shell == 1 && std::isfinite(g_shell1)) return g_shell1;
  return shell * kDk < 0.5 ? A_large : 0.0;
}

double E0(double n) { return 1.0 / (1.0 + (n * kDk / 0.3) * (n * kDk / 0.3)); }

// The noise-free model on the spectrum grid (a, b = -K .. K-1).
std::vector<double> model_map(double A_large) {
  const int K = kGrid / 2;
  std::vector<double> E(std::size_t(kGrid) * kGrid, 0.0);
  for (int a = -K; a < K; ++a)
    for (int b = -K; b < K; ++b) {
      const double n = std::hypot(double(a), double(b));
      const int shell = int(std::floor(n + 0.5));
      E[std::size_t(a + K) * kGrid + (b + K)] = n > 0 ? E0(n) * (1.0 + planted_A(shell, A_large) * sp::cos4(a, b)) : 0.0;
    }
  return E;
}

// One sample: the model times a Gamma(2, 1/2) variate per half-plane bin, shared with its partner
// (as energy_map).
std::vector<double> noisy_sample(const std::vector<double>& model, std::mt19937_64& rng) {
  const int K = kGrid / 2;
  std::vector<double> E(model.size(), 0.0);
  std::gamma_distribution<double> gamma(2.0, 0.5);
  for (int a = -K; a < K; ++a)
    for (int b = -K; b < K; ++b) {
      if (a < 0 || (a == 0 && b <= 0)) continue;
      const double g = gamma(rng);
      const std::size_t i = std::size_t(a + K) * kGrid + (b + K);
      E[i] = model[i] * g;
      if (-b >= -K) E[std::size_t(-a + K) * kGrid + (-b + K)] = model[i] * g;
    }
  for (int b = -K; b < K; ++b) E[std::size_t(0) * kGrid + (b + K)] = E[std::size_t(1) * kGrid + (b + K)];  // a = -K row
  for (int a = -K; a < K; ++a) E[std::size_t(a + K) * kGrid] = E[std::size_t(a + K) * kGrid + 1];          // b = -K column
  return E;
}

// The stage's statistics over `samples` independent noisy maps of the model.
sp::SpectrumStatistics accumulate(double A_large, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto model = model_map(A_large);
  sp::SpectrumStatistics st(kGrid, kL, 1.0, 16384);
  const sp::ModeLayout layout = sp::mode_layout(kGrid, 0.0, kL);
  for (int s = 0; s < samples; ++s) st.add(noisy_sample(model, rng), layout, 1.0 + 0.01 * s, 0.0, 1e-7, -1.0);
  return st;
}

const sp::AnisotropySummary::BandResult& band(const sp::AnisotropySummary& an, const std::string& name) {
  const auto* b = an.band(name);
  if (b == nullptr) throw std::runtime_error("no band " + name);
  return *b;
}

}  // namespace

TEST(AnisotropyBands, ShellsOfTheStandardBands) {
  const auto bands = sp::standard_bands(0.5, 1.5, kDk, 63);
  ASSERT_EQ(bands.size(), 4u);
  EXPECT_EQ(bands[0].name, "box");
  EXPECT_EQ(bands[0].first, 1);
  EXPECT_EQ(bands[0].last, 2);
  EXPECT_EQ(bands[1].name, "large");  // k_j = 0.0503 j < 0.5: j <= 9
  EXPECT_EQ(bands[1].first, 1);
  EXPECT_EQ(bands[1].last, 9);
  EXPECT_EQ(bands[2].name, "meso");  // 0.5 <= k_j < 1.5: 10 .. 29
  EXPECT_EQ(bands[2].first, 10);
  EXPECT_EQ(bands[2].last, 29);
  EXPECT_EQ(bands[3].name, "grain");
  EXPECT_EQ(bands[3].first, 30);
  EXPECT_EQ(bands[3].last, 63);
  // a box too small for a band: an empty band, not a wrong one
  const auto small = sp::standard_bands(0.5, 1.5, 0.6, 3);  // k_j = 0.6, 1.2, 1.8
  EXPECT_TRUE(small[1].empty());
  EXPECT_EQ(small[2].first, 1);
  EXPECT_EQ(small[2].last, 2);
  EXPECT_EQ(small[3].first, 3);
  EXPECT_THROW(sp::standard_bands(1.5, 0.5, kDk, 63), std::invalid_argument);
  EXPECT_THROW(sp::standard_bands(0.0, 0.5, kDk, 63), std::invalid_argument);
  EXPECT_THROW(sp::standard_bands(0.5, NAN, kDk, 63), std::invalid_argument);
}

TEST(AnisotropyBands, NoiseFreePlantedQuadrupoleIsRecoveredBandByBand) {
  const auto fit = sp::fit_anisotropy(sp::half_plane_bins(model_map(0.5), kGrid));
  const auto bands = sp::standard_bands(0.5, 1.5, kDk, fit.shells);
  EXPECT_NEAR(sp::band_index(fit, bands[1]).A, 0.5, 2e-3);  // large
  EXPECT_NEAR(sp::band_index(fit, bands[0]).A, 0.5, 1e-2);  // box (shell 1: 4 bins, the spline edge)
  EXPECT_NEAR(sp::band_index(fit, bands[2]).A, 0.0, 2e-3);  // meso
  EXPECT_NEAR(sp::band_index(fit, bands[3]).A, 0.0, 2e-3);  // grain
  // the grain-weighted j >= 3 index reads the same field as a weak quadrupole
  EXPECT_LT(fit.index_j3.A, 0.1);
  // A(k) falls to half between the last planted shell (9) and the first empty one (10), smoothed
  const double k_half = sp::anisotropy_half_k(fit, bands[1], kDk);
  EXPECT_GT(k_half, 0.35);
  EXPECT_LT(k_half, 0.6);
}

TEST(AnisotropyBands, ANegativeBoxShellDoesNotMoveTheLength) {
  // shell 1 at -0.3 (as a noisy box shell can be), the rest as planted: k_half stays at the band's
  // edge, not at k = dk (the first version returned dk here)
  g_shell1 = -0.3;
  const auto fit = sp::fit_anisotropy(sp::half_plane_bins(model_map(0.5), kGrid));
  g_shell1 = NAN;
  const auto bands = sp::standard_bands(0.5, 1.5, kDk, fit.shells);
  EXPECT_NEAR(fit.A[0], -0.3, 0.02);
  const double k_half = sp::anisotropy_half_k(fit, bands[1], kDk);
  EXPECT_GT(k_half, 0.35);
  EXPECT_LT(k_half, 0.6);
}

TEST(AnisotropyBands, NoisyPlantedQuadrupoleWithTheStageErrors) {
  // 200 samples: errors from the block jackknife of the stage itself
  const auto s = accumulate(0.5, 200, 24).summary();
  const auto& an = s.anisotropy;
  const auto& large = band(an, "large");
  std::printf("large %.4f +- %.4f (syst %.4f), meso %.4f +- %.4f, grain %.4f +- %.4f, box %.4f +- %.4f; "
              "j>=3 index %.4f +- %.4f; k_half %.3f +- %.3f\n",
              large.index.A, large.index.se, large.systematic, band(an, "meso").index.A, band(an, "meso").index.se,
              band(an, "grain").index.A, band(an, "grain").index.se, band(an, "box").index.A, band(an, "box").index.se,
              an.index_j3.A, an.index_j3.se, an.k_half.A, an.k_half.se);
  EXPECT_NEAR(large.index.A, 0.5, 4 * large.index.se);
  EXPECT_GT(large.index.A / large.index.se, 10.0);  // resolved
  for (const char* name : {"meso", "grain"}) {
    const auto& b = band(an, name);
    EXPECT_NEAR(b.index.A, 0.0, 4 * b.index.se) << name;
    EXPECT_GT(b.index.se, 0.0) << name;
    EXPECT_GE(b.index.se, b.se_fit) << name;  // quoted: the larger of fit and jackknife
  }
  EXPECT_LT(an.index_j3.A, 0.15);  // the headline of old would have said "weak"
  EXPECT_GT(an.k_half.A, 0.3);
  EXPECT_LT(an.k_half.A, 0.7);
  EXPECT_GT(an.k_half.se, 0.0);
}

TEST(AnisotropyBands, NullFieldGivesZeroInEveryBand) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto s = accumulate(0.0, 100, seed).summary();
    for (const auto& b : s.anisotropy.bands) {
      EXPECT_NEAR(b.index.A, 0.0, 4 * b.index.se) << b.band.name << " seed " << seed;
      EXPECT_LT(b.index.se, 0.2) << b.band.name;
    }
    // no large-scale quadrupole: no length, or one the errors do not resolve
    const auto& an = s.anisotropy;
    if (band(an, "large").index.A <= 0) {
      EXPECT_TRUE(std::isnan(an.k_half.A));
    }
  }
}

TEST(AnisotropyBands, WrittenToTheSpectrumFile) {
  const auto st = accumulate(0.5, 40, 7);
  const std::string path = ::testing::TempDir() + "bands_spectrum.h5";
  st.write(path, sp::SpectrumMeta{});
  const auto f = sheardem::io::H5File::open_read(path);
  for (const char* name : {"box", "large", "meso", "grain"}) {
    const std::string g = std::string("/anisotropy/bands/") + name;
    ASSERT_TRUE(f.exists(g + "/A")) << g;
    EXPECT_TRUE(f.exists(g + "/A_se")) << g;
    EXPECT_TRUE(f.has_attr(g, "k_min")) << g;
    EXPECT_TRUE(f.has_attr(g, "k_max")) << g;
    EXPECT_TRUE(f.has_attr(g, "shells")) << g;
  }
  EXPECT_EQ(f.read_string_attr("/anisotropy/bands/large", "shells"), "1-9");
  EXPECT_DOUBLE_EQ(f.read_attr<double>("/anisotropy/bands/large", "k_max"), 0.5);
  EXPECT_NEAR(f.read_1d<double>("/anisotropy/bands/large/A")[0], 0.5, 0.1);
  EXPECT_TRUE(f.exists("/anisotropy/length/k_half"));
  std::remove(path.c_str());
}

TEST(AnisotropyBands, EdgesMoveTheBands) {
  auto st = accumulate(0.5, 40, 9);
  st.set_band_edges(0.25, 1.0);
  const auto an = st.summary().anisotropy;
  EXPECT_EQ(band(an, "large").band.last, 4);  // 0.0503 j < 0.25
  EXPECT_NEAR(band(an, "large").index.A, 0.5, 4 * band(an, "large").index.se);
  EXPECT_THROW(st.set_band_edges(1.0, 0.25), std::invalid_argument);
}
