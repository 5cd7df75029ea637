// The spectrum statistics through a checkpoint file: state() -> Checkpoint::spectrum -> HDF5 ->
// restore() continues bit for bit (more samples added to both give the same spectrum.h5, block
// merges included), and restore() refuses a state of another grid or N.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "spectrum/statistics.hpp"
#include "support/h5_compare.hpp"

namespace {
namespace fs = std::filesystem;
using namespace sheardem;
using spectrum::SpectrumStatistics;

constexpr int kGrid = 12;
constexpr double kL = 20.5;

// A deterministic, varied sample: a decaying map with an angular part and noise, and an LE offset.
void add_sample(SpectrumStatistics& s, int i) {
  const double offset = std::fmod(0.37 * i, kL);
  const spectrum::ModeLayout l = spectrum::mode_layout(kGrid, offset, kL);
  std::vector<double> E(std::size_t(kGrid) * kGrid);
  for (int a = 0; a < kGrid; ++a)
    for (int b = 0; b < kGrid; ++b) {
      const double kx = a - kGrid / 2, ky = b - kGrid / 2, k2 = kx * kx + ky * ky;
      const double noise = 1.0 + 0.3 * std::sin(12.9898 * (a + 1) * (i + 1) + 78.233 * (b + 1));
      E[std::size_t(a) * kGrid + b] = noise / (1.0 + k2) * (1.0 + 0.2 * std::cos(4 * std::atan2(ky, kx)));
    }
  // error estimates largest early (and some not measured): a resumed maximum must come from the state
  s.add(E, l, 1e-3 * i, offset, 0.01 + 1e-4 * std::sin(i), i % 3 ? 1e-5 / (1.0 + i) : -1.0);
}

TEST(CheckpointSpectrum, StateThroughACheckpointFileContinuesBitForBit) {
  const fs::path dir = fs::temp_directory_path() / ("sheardem_ckpt_spectrum_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const int before : {0, 1, 37, 64, 150}) {  // empty, one sample, within, at and past kBlocks (merges)
    SpectrumStatistics whole(kGrid, kL, 1.0, 300);
    for (int i = 0; i < before; ++i) add_sample(whole, i);

    io::Checkpoint c;  // one resting particle: the reader checks the state too
    c.box_length = kL;
    c.id = {0};
    c.species = {0};
    c.diameter = {1.0};
    c.x = c.y = {0.5 * kL};
    c.vx = c.vy = c.omega = c.fx = c.fy = c.torque = {0.0};
    c.rng_state = {1, 2, 3, 4};
    for (const char* name : io::kCheckpointScalars) c.scalars[name] = 0.0;
    c.spectrum = whole.state();
    const std::string cp = (dir / "checkpoint.h5").string();
    io::write_checkpoint(cp, c);
    const io::Checkpoint back = io::read_checkpoint(cp);
    ASSERT_EQ(back.spectrum.size(), c.spectrum.size());
    for (const auto& [name, v] : c.spectrum) {
      ASSERT_EQ(back.spectrum.at(name).size(), v.size()) << name;
      for (std::size_t k = 0; k < v.size(); ++k)
        ASSERT_EQ(std::memcmp(&v[k], &back.spectrum.at(name)[k], sizeof(double)), 0) << name << "[" << k << "]";
    }

    SpectrumStatistics resumed(kGrid, kL, 1.0, 300);
    resumed.restore(back.spectrum);
    EXPECT_EQ(resumed.samples(), before);
    for (int i = before; i < 200; ++i) {
      add_sample(whole, i);
      add_sample(resumed, i);
    }
    spectrum::SpectrumMeta m;
    m.source = "test";
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
    whole.write(a, m);
    resumed.write(b, m);
    const test::H5Comparison cmp = test::compare_h5(a, b);
    EXPECT_TRUE(cmp.equal()) << "restored after " << before << " samples:\n" << cmp.report();
    EXPECT_GT(cmp.datasets, 30);
  }
  fs::remove_all(dir);
}

TEST(CheckpointSpectrum, RestoreRefusesAnotherGridOrN) {
  SpectrumStatistics s(kGrid, kL, 1.0, 300);
  for (int i = 0; i < 5; ++i) add_sample(s, i);
  SpectrumStatistics other_grid(kGrid + 2, kL, 1.0, 300), other_n(kGrid, kL, 1.0, 301);
  EXPECT_THROW(other_grid.restore(s.state()), std::invalid_argument);
  EXPECT_THROW(other_n.restore(s.state()), std::invalid_argument);
  auto missing = s.state();
  missing.erase("blocks");
  SpectrumStatistics t(kGrid, kL, 1.0, 300);
  EXPECT_THROW(t.restore(missing), std::invalid_argument);
}

}  // namespace
