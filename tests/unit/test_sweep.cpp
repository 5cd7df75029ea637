// [sweep]: the grid and its point names, every validation error, and the seed-ensemble arithmetic
// (mean and standard error over seeds) on small synthetic spectrum files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "deck/deck.hpp"
#include "io/hdf5_file.hpp"
#include "spectrum/statistics.hpp"
#include "sweep/ensemble.hpp"
#include "sweep/sweep.hpp"

namespace fs = std::filesystem;
using namespace sheardem;

namespace {

const std::string kBase = "[system]\nn_particles = 64\nphi = 0.8\n[shear]\nrate = 2.5e-3\n[run]\nsteps = 100\n"
                          "[output]\ndir = \"out/s\"\n";

sweep::Plan plan(const std::string& sweep_section, const std::vector<std::string>& overrides = {}) {
  return sweep::make_plan_from_text(kBase + sweep_section, "sweep.toml", overrides, "");
}

// The DeckError of a bad sweep, checked to name `key` and to contain every piece of `words`.
void expect_error(const std::string& sweep_section, const std::string& key, const std::vector<std::string>& words,
                  const std::vector<std::string>& overrides = {}) {
  try {
    plan(sweep_section, overrides);
    ADD_FAILURE() << "no error for:\n" << sweep_section;
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << "'" << w << "' not in: " << e.what();
  }
}

}  // namespace

TEST(SweepGrid, ExpandsInDeckOrderWithShortestValueNames) {
  const auto p = plan("[sweep]\n\"system.phi\" = [0.84, 0.80, 0.70]\n\"shear.rate\" = [2.5e-5, 2.5e-4, 2.5e-3]\n"
                      "seeds = [1, 2, 3]\njobs = 2\n");
  ASSERT_EQ(p.spec.parameters.size(), 2u);
  EXPECT_EQ(p.spec.parameters[0].key, "system.phi");
  EXPECT_EQ(p.spec.parameters[1].key, "shear.rate");
  EXPECT_EQ(p.spec.jobs, 2);
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  ASSERT_EQ(p.points.size(), 9u);
  EXPECT_EQ(p.points[0].name, "phi=0.84_rate=2.5e-05");
  EXPECT_EQ(p.points[1].name, "phi=0.84_rate=0.00025");
  EXPECT_EQ(p.points[2].name, "phi=0.84_rate=0.0025");
  EXPECT_EQ(p.points[3].name, "phi=0.8_rate=2.5e-05");
  EXPECT_EQ(p.points[8].name, "phi=0.7_rate=0.0025");
  EXPECT_EQ(p.out, "out/s");
  ASSERT_EQ(p.runs.size(), 27u);
  const auto& r = p.runs[3 * 5 + 2];  // point 5 = phi 0.8, rate 2.5e-3; seed 3
  EXPECT_EQ(r.dir, "out/s/phi=0.8_rate=0.0025/seed3");
  EXPECT_EQ(r.params.system.phi, 0.8);
  EXPECT_EQ(r.params.shear.rate, 2.5e-3);
  EXPECT_EQ(r.params.system.seed, 3u);
  EXPECT_EQ(r.params.system.n_particles, 64);
  EXPECT_EQ(r.params.output.dir, r.dir);
  EXPECT_EQ(r.resolved.find("[sweep]"), std::string::npos);
  EXPECT_EQ(resolved_toml(parse_deck(r.resolved, "sweep.toml")), r.resolved);  // an ordinary deck
}

TEST(SweepGrid, DeckOrderNotAlphabetical) {
  const auto p = plan("[sweep]\n\"shear.rate\" = [1e-3, 2e-3]\n\"system.phi\" = [0.8]\n");
  ASSERT_EQ(p.spec.parameters.size(), 2u);
  EXPECT_EQ(p.spec.parameters[0].key, "shear.rate");
  EXPECT_EQ(p.points[1].name, "rate=0.002_phi=0.8");
  EXPECT_EQ(p.points[1].overrides, (std::vector<std::string>{"shear.rate=0.002", "system.phi=0.8"}));
}

TEST(SweepGrid, SeedsOnlyGiveOnePointAndDefaultSeedIsTheDecks) {
  auto p = plan("[sweep]\nseeds = [4, 2]\n");
  ASSERT_EQ(p.points.size(), 1u);
  EXPECT_EQ(p.points[0].name, "point");
  ASSERT_EQ(p.runs.size(), 2u);
  EXPECT_EQ(p.runs[0].dir, "out/s/point/seed4");
  EXPECT_EQ(p.runs[1].params.system.seed, 2u);
  p = plan("[sweep]\n\"system.phi\" = [0.8, 0.82]\n", {"system.seed=7", "output.dir=elsewhere/"});
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(p.runs[1].dir, "elsewhere/phi=0.82/seed7");
  EXPECT_EQ(sweep::make_plan_from_text(kBase + "[sweep]\nseeds = [1]\n", "d", {}, "given").out, "given");
}

TEST(SweepGrid, IntegerStringBoolAndDottedKeys) {
  const auto p = plan("[sweep]\nsystem.n_particles = [64, 128]\n\"run.backend\" = [\"serial\", \"default\"]\n"
                      "\"contact.rotation\" = [true, false]\n");
  ASSERT_EQ(p.spec.parameters.size(), 3u);
  EXPECT_EQ(p.spec.parameters[0].key, "system.n_particles");
  EXPECT_EQ(p.points[0].name, "n_particles=64_backend=serial_rotation=true");
  EXPECT_EQ(p.points[0].overrides[1], "run.backend=\"serial\"");
  EXPECT_EQ(p.runs.back().params.system.n_particles, 128);
  EXPECT_EQ(p.runs.back().params.run.backend, "default");
  EXPECT_FALSE(p.runs.back().params.contact.rotation);
  EXPECT_TRUE(std::isnan(p.spec.parameters[1].values[0].number));
  EXPECT_EQ(p.spec.parameters[0].values[1].number, 128.0);
}

TEST(SweepGrid, SharedShortNamesUseTheFullKey) {
  const auto p = plan("[sweep]\n\"spectrum.file\" = [\"a.h5\"]\n\"theory.file\" = [\"t.h5\"]\n");
  EXPECT_EQ(p.points[0].name, "spectrum.file=a.h5_theory.file=t.h5");
}

TEST(SweepDeck, OrdinaryParserAcceptsSweepWithoutChangingParams) {
  const std::string sweep = "[sweep]\n\"system.phi\" = [0.7, 0.75]\nseeds = [1, 2]\njobs = 3\n";
  const Params with = parse_deck(kBase + sweep, "d"), without = parse_deck(kBase, "d");
  EXPECT_EQ(resolved_toml(with), resolved_toml(without));
  EXPECT_TRUE(sweep::has_sweep(kBase + sweep, "d"));
  EXPECT_FALSE(sweep::has_sweep(kBase, "d"));
  EXPECT_TRUE(sweep::has_sweep(kBase, "d", {"sweep.jobs=2"}));
  EXPECT_FALSE(sweep::parse_spec(kBase, "d").present);
  EXPECT_TRUE(sweep::parse_spec(kBase + "[sweep]\n", "d").present);
}

TEST(SweepErrors, KeysAndLists) {
  expect_error("[sweep]\n\"system.phii\" = [0.8]\n", "sweep.system.phii", {"sweep.toml:", "\"system.phii\"", "not a deck key", "did you mean 'system.phi'"});
  expect_error("[sweep]\nwhatever = [1]\n", "sweep.whatever", {"not a deck key"});
  expect_error("[sweep]\n\"system.derived.box_length\" = [3.0]\n", "sweep.system.derived.box_length", {"not a deck key"});
  expect_error("[sweep]\n\"sweep.jobs\" = [3]\n", "sweep.sweep.jobs", {"not a deck key"});
  expect_error("[sweep]\n\"system.seed\" = [1, 2]\n", "sweep.system.seed", {"seeds = [...]"});
  expect_error("[sweep]\n\"output.dir\" = [\"a\", \"b\"]\n", "sweep.output.dir", {"cannot be swept"});
  expect_error("[sweep]\n\"system.phi\" = []\n", "sweep.system.phi", {"empty list"});
  expect_error("[sweep]\n\"system.phi\" = 0.8\n", "sweep.system.phi", {"= 0.8", "expected a list"});
  expect_error("[sweep]\n\"system.phi\" = [0.8, 0.7, 0.8]\n", "sweep.system.phi", {"sweep.toml:11: [sweep] \"system.phi\" = [0.8, 0.7, 0.8]: duplicate value 0.8"});
  expect_error("[sweep]\n\"system.phi\" = [1, 1.0]\n", "sweep.system.phi", {"duplicate value 1"});
  expect_error("[sweep]\n\"system.phi\" = [[0.8]]\n", "sweep.system.phi", {"not a number, string or boolean"});
  expect_error("[sweep]\n\"system.phi\" = [nan]\n", "sweep.system.phi", {"not a finite number"});
  try {
    sweep::make_plan_from_text("sweep = 3\n" + kBase, "d", {}, "");
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), "sweep");
    EXPECT_NE(std::string(e.what()).find("d:1: sweep = 3: [sweep] must be a table"), std::string::npos) << e.what();
  }
}

TEST(SweepErrors, SeedsAndJobs) {
  expect_error("[sweep]\nseeds = [0, 1]\n", "sweep.seeds", {"seed 0 is not positive", "integers >= 1"});
  expect_error("[sweep]\nseeds = [-3]\n", "sweep.seeds", {"seed -3 is not positive"});
  expect_error("[sweep]\nseeds = [1.5]\n", "sweep.seeds", {"seed 1.5 is not an integer"});
  expect_error("[sweep]\nseeds = [1, 2, 1]\n", "sweep.seeds", {"duplicate seed 1"});
  expect_error("[sweep]\nseeds = []\n", "sweep.seeds", {"empty list"});
  expect_error("[sweep]\nseeds = 3\n", "sweep.seeds", {"expected a list"});
  expect_error("[sweep]\njobs = 0\n", "sweep.jobs", {"jobs = 0", "out of range", "1 <= jobs"});
  expect_error("[sweep]\njobs = -2\n", "sweep.jobs", {"out of range"});
  expect_error("[sweep]\njobs = \"2\"\n", "sweep.jobs", {"expected an integer"});
}

TEST(SweepErrors, EveryPointIsValidatedLikeRunSet) {
  // The second value is out of range: the usual deck message, key, value and allowed range.
  expect_error("[sweep]\n\"system.phi\" = [0.8, 0.97]\n", "system.phi",
               {"--set 'system.phi=0.97'", "phi = 0.97", "out of range", "0 < phi < 0.95", "sweep point phi=0.97"});
  expect_error("[sweep]\n\"system.n_particles\" = [64, 65]\n", "system.n_particles", {"65", "must be even"});
  expect_error("[sweep]\n\"run.backend\" = [\"serial\", \"gpu\"]\n", "run.backend", {"\"gpu\"", "one of"});
  // A value only some points make invalid: shear.rate = 0 without steps.
  try {
    sweep::make_plan_from_text("[shear]\nrate = 1e-3\n[sweep]\n\"shear.rate\" = [1e-3, 0]\n", "d", {}, "");
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), "shear.rate") << e.what();
  }
}

TEST(SweepErrors, OverridesThatClash) {
  expect_error("[sweep]\n\"system.phi\" = [0.8]\n", "system.phi", {"--set 'system.phi=0.7'", "swept"}, {"system.phi=0.7"});
  expect_error("[sweep]\nseeds = [1]\n", "system.seed", {"seeds"}, {"system.seed=3"});
  expect_error("[sweep]\nseeds = [1]\n", "sweep.jobs", {"cannot be overridden"}, {"sweep.jobs=3"});
  expect_error("[sweep]\nseeds = [1]\n", "run.dtt", {"unknown key 'dtt'"}, {"run.dtt=1"});
}

TEST(SweepErrors, SyntaxErrorIsTheDeckParsers) {
  try {
    sweep::make_plan_from_text("[sweep\n", "bad.toml", {}, "");
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TOML syntax error"), std::string::npos) << e.what();
  }
}

// ---- the seed ensemble ------------------------------------------------------------------------

namespace {

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("sheardem_test_sweep_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

// A spectrum file by hand: the datasets of each kind (mean with _se, coordinate, int64, samples).
void synthetic(const std::string& path, double scale, double se, std::int64_t samples, double err, double shift) {
  io::H5File f = io::H5File::create(path);
  f.write_attr("/", "format", "sheardem-spectrum");
  f.write_attr("/", "format_version", std::int64_t(2));
  f.write_attr("/", "n_particles", std::int64_t(64));
  f.write_attr("/", "box_length", 8.5);
  f.write_attr("/", "mass", 1.0);
  f.write_attr("/", "grid", std::int64_t(2));
  f.write_attr("/", "method", "fast");
  f.write_attr("/", "strain_min", 1.0);
  f.write_attr("/", "strain_max", 2.0);
  f.write_attr("/", "n_samples", samples);
  f.write_attr("/", "error_estimate", err);
  f.write_attr("/", "source", "[system]\nseed = 1\n");
  f.write_2d("/map/E", std::vector<double>{1 * scale, 2 * scale, 3 * scale, 4 * scale}, 2, 2);
  f.write_2d("/map/E_se", std::vector<double>{se, se, se, se}, 2, 2);
  f.write_1d("/shells/E", std::vector<double>{10 * scale});
  f.write_1d("/shells/E_se", std::vector<double>{se});
  f.write_1d("/anisotropy_index", std::vector<double>{0.1 * scale});
  f.write_1d("/anisotropy_index_se", std::vector<double>{se});
  f.write_1d("/anisotropy/bands/large/A", std::vector<double>{0.3 + 0.1 * scale});  // a group two levels down
  f.write_1d("/anisotropy/bands/large/A_se", std::vector<double>{se});
  f.write_attr("/anisotropy/bands/large", "shells", "1-9");
  f.write_1d("/grid/kx", std::vector<double>{-0.7, 0.0});
  f.write_1d("/grid/index", std::vector<std::int64_t>{-1, 0});
  f.write_1d("/grid/ky_shift_mean", std::vector<double>{shift, 0.0});
  f.write_1d("/samples/strain", std::vector<double>(std::size_t(samples), 1.5));
  f.close();
}

}  // namespace

TEST(SweepEnsemble, MeanAndStandardErrorOverSeedsByHand) {
  TempDir t;
  // seeds 1, 2, 3 with map/E scaled by 1, 2, 4: mean 7/3, sample variance 7/3, SE sqrt(7/3 / 3) = sqrt(7) / 3
  synthetic(t.file("a.h5"), 1, 0.5, 2, 1e-7, 0.1);
  synthetic(t.file("b.h5"), 2, 0.5, 3, 3e-7, 0.2);
  synthetic(t.file("c.h5"), 4, 0.5, 1, 2e-7, 0.6);
  sweep::write_seed_ensemble({t.file("a.h5"), t.file("b.h5"), t.file("c.h5")}, {1, 2, 3}, t.file("e.h5"));
  const io::H5File f = io::H5File::open_read(t.file("e.h5"));
  EXPECT_EQ(f.read_string_attr("/", "format"), "sheardem-spectrum");
  EXPECT_EQ(f.read_attr<std::int64_t>("/", "n_seeds"), 3);
  EXPECT_EQ(f.read_string_attr("/", "seeds"), "1,2,3");
  EXPECT_EQ(f.read_string_attr("/", "ensemble"), "seeds");
  EXPECT_EQ(f.read_attr<std::int64_t>("/", "n_samples"), 6);
  EXPECT_EQ(f.read_attr<double>("/", "error_estimate"), 3e-7);
  EXPECT_EQ(f.read_attr<std::int64_t>("/", "grid"), 2);
  EXPECT_NE(f.read_string_attr("/", "source").find("seed = 1"), std::string::npos);
  const double m = 7.0 / 3.0, se = std::sqrt(7.0) / 3.0;
  const auto E = f.read_2d<double>("/map/E", 2, 2), Ese = f.read_2d<double>("/map/E_se", 2, 2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(E[i], m * (i + 1), 1e-12);
    EXPECT_NEAR(Ese[i], se * (i + 1), 1e-12);
  }
  EXPECT_NEAR(f.read_1d<double>("/shells/E")[0], 10 * m, 1e-12);
  EXPECT_NEAR(f.read_1d<double>("/shells/E_se")[0], 10 * se, 1e-12);
  EXPECT_NEAR(f.read_1d<double>("/anisotropy_index")[0], 0.1 * m, 1e-12);
  // here the seeds agree closer (0.1 * se = 0.088) than their own errors allow: the SE is those
  // errors propagated to the mean, sqrt(3 * 0.5^2) / 3
  EXPECT_NEAR(f.read_1d<double>("/anisotropy_index_se")[0], std::sqrt(3 * 0.25) / 3, 1e-12);
  // the bands (issue 24) are averaged like every other value, at any depth, with their attributes
  EXPECT_NEAR(f.read_1d<double>("/anisotropy/bands/large/A")[0], 0.3 + 0.1 * m, 1e-12);
  EXPECT_NEAR(f.read_1d<double>("/anisotropy/bands/large/A_se")[0], std::sqrt(3 * 0.25) / 3, 1e-12);
  EXPECT_EQ(f.read_string_attr("/anisotropy/bands/large", "shells"), "1-9");
  EXPECT_EQ(f.read_1d<double>("/grid/kx"), (std::vector<double>{-0.7, 0.0}));  // equal: copied
  EXPECT_EQ(f.read_1d<std::int64_t>("/grid/index"), (std::vector<std::int64_t>{-1, 0}));
  EXPECT_NEAR(f.read_1d<double>("/grid/ky_shift_mean")[0], 0.3, 1e-12);  // differs: mean
  EXPECT_EQ(f.read_1d<double>("/samples/strain").size(), 6u);
  EXPECT_EQ(f.read_1d<std::int64_t>("/samples/seed"), (std::vector<std::int64_t>{1, 1, 2, 2, 2, 3}));
}

TEST(SweepEnsemble, TwoSeedsAndOneSeed) {
  TempDir t;
  synthetic(t.file("a.h5"), 1, 0.25, 2, 1e-7, 0.0);
  synthetic(t.file("b.h5"), 3, 0.75, 2, 1e-7, 0.0);
  sweep::write_seed_ensemble({t.file("a.h5"), t.file("b.h5")}, {5, 9}, t.file("e.h5"));
  {
    const io::H5File f = io::H5File::open_read(t.file("e.h5"));
    // values 1 and 3: mean 2, SE = |3 - 1| / 2 = 1 (larger than the seeds' own 0.25, 0.75 propagated: 0.40)
    EXPECT_NEAR(f.read_2d<double>("/map/E", 2, 2)[0], 2.0, 1e-12);
    EXPECT_NEAR(f.read_2d<double>("/map/E_se", 2, 2)[0], 1.0, 1e-12);
    EXPECT_NEAR(f.read_2d<double>("/map/E_se", 2, 2)[3], 4.0, 1e-12);
    EXPECT_EQ(f.read_string_attr("/", "seeds"), "5,9");
  }
  // One seed: its values and its SEs over samples, unchanged.
  sweep::write_seed_ensemble({t.file("b.h5")}, {9}, t.file("one.h5"));
  const io::H5File f = io::H5File::open_read(t.file("one.h5"));
  EXPECT_EQ(f.read_2d<double>("/map/E", 2, 2), (std::vector<double>{3, 6, 9, 12}));
  EXPECT_EQ(f.read_2d<double>("/map/E_se", 2, 2), (std::vector<double>{0.75, 0.75, 0.75, 0.75}));
  EXPECT_EQ(f.read_1d<double>("/shells/E_se"), (std::vector<double>{0.75}));
  EXPECT_EQ(f.read_attr<std::int64_t>("/", "n_seeds"), 1);
}

TEST(SweepEnsemble, RefusesSeedsOfDifferentGridsAndNonSpectra) {
  TempDir t;
  synthetic(t.file("a.h5"), 1, 0.5, 2, 1e-7, 0.0);
  {
    io::H5File f = io::H5File::create(t.file("other.h5"));
    f.write_attr("/", "format", "sheardem-timeseries");
    f.write_attr("/", "format_version", std::int64_t(1));
    f.close();
  }
  EXPECT_THROW(sweep::write_seed_ensemble({t.file("a.h5"), t.file("other.h5")}, {1, 2}, t.file("e.h5")),
               std::runtime_error);
  spectrum::SpectrumStatistics s(4, 8.5, 1.0, 64);
  s.add(std::vector<double>(16, 1.0), spectrum::mode_layout(4, 0.0, 8.5), 1.0, 0.0, 0.1, -1);
  s.write(t.file("g4.h5"), {});
  try {
    sweep::write_seed_ensemble({t.file("a.h5"), t.file("g4.h5")}, {1, 2}, t.file("e.h5"));
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(t.file("e.h5")));
}

TEST(SweepEnsemble, RealSpectrumFilesKeepTheirLayout) {
  TempDir t;
  const double L = 8.5;
  std::vector<std::string> files;
  std::vector<std::vector<double>> maps;
  for (int seed = 0; seed < 2; ++seed) {
    spectrum::SpectrumStatistics s(8, L, 1.0, 64);
    for (int k = 0; k < 3; ++k) {
      std::vector<double> E(64);
      for (std::size_t i = 0; i < E.size(); ++i) E[i] = 1.0 + 0.01 * double(i) + 0.3 * k + 0.7 * seed;
      s.add(E, spectrum::mode_layout(8, 0.37 * k, L), 1.0 + k, 0.37 * k, 0.1, 1e-9);
    }
    files.push_back(t.file("s" + std::to_string(seed) + ".h5"));
    s.write(files.back(), {});
    maps.push_back(s.mean_map());
  }
  sweep::write_seed_ensemble(files, {1, 2}, t.file("e.h5"));
  const io::H5File e = io::H5File::open_read(t.file("e.h5")), s0 = io::H5File::open_read(files[0]);
  for (const auto& group : {"grid", "map", "shells", "axes"}) EXPECT_EQ(e.children(std::string("/") + group), s0.children(std::string("/") + group)) << group;
  const auto E = e.read_2d<double>("/map/E", 8, 8);
  for (std::size_t i = 0; i < E.size(); ++i) EXPECT_NEAR(E[i], 0.5 * (maps[0][i] + maps[1][i]), 1e-12);
  EXPECT_NEAR(e.read_2d<double>("/map/E_se", 8, 8)[5], 0.35, 1e-12);  // |0.7| / 2
  EXPECT_EQ(e.read_attr<std::int64_t>("/", "n_samples"), 6);
  EXPECT_EQ(e.read_1d<double>("/samples/strain").size(), 6u);
  EXPECT_EQ(e.read_1d<double>("/shells/k"), s0.read_1d<double>("/shells/k"));
}
