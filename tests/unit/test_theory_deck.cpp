// Theory stage, deck and output: the [theory] keys (defaults from [system]/[shear], errors,
// round trip), the shipped theory_fig3 deck, and the HDF5 file of run_theory_stage.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "deck/deck.hpp"
#include "io/hdf5_file.hpp"
#include "theory/stage.hpp"

namespace sheardem {
namespace {

namespace fs = std::filesystem;

void expect_error(const std::string& text, const std::string& key, const std::string& fragment) {
  try {
    parse_deck(text, "deck.toml");
    ADD_FAILURE() << "no DeckError for deck:\n" << text;
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

void expect_same_theory(const TheoryParams& a, const TheoryParams& b) {
  EXPECT_EQ(a.closure, b.closure);
  EXPECT_EQ(a.contact, b.contact);
  using RealMember = const double TheoryParams::*;  // (an alias: nvcc's rewrite of the plain form warns)
  const RealMember reals[] = {
      &TheoryParams::mu_c, &TheoryParams::phi0, &TheoryParams::eps, &TheoryParams::theta0,
      &TheoryParams::a0_over_kn, &TheoryParams::phi_inf, &TheoryParams::phi_c, &TheoryParams::p0,
      &TheoryParams::p_phi, &TheoryParams::p_theta, &TheoryParams::eta0, &TheoryParams::eta_phi,
      &TheoryParams::eta_theta, &TheoryParams::xi0, &TheoryParams::kappa0,
      &TheoryParams::omega_phi, &TheoryParams::omega_theta, &TheoryParams::box_length,
      &TheoryParams::fd_step, &TheoryParams::noise_shear_amplitude,
      &TheoryParams::fluctuation_k_step};
  for (auto m : reals) EXPECT_EQ(a.*m, b.*m);
  EXPECT_EQ(a.mu_c_from, b.mu_c_from);
  EXPECT_EQ(a.mu_c_shift_se, b.mu_c_shift_se);
  EXPECT_EQ(a.omega_block, b.omega_block);
  EXPECT_EQ(a.n_modes, b.n_modes);
  EXPECT_EQ(a.noise, b.noise);
  EXPECT_EQ(a.file, b.file);
}

void expect_round_trip(const std::string& text) {
  SCOPED_TRACE(text);
  const Params p = parse_deck(text, "deck.toml");
  const std::string resolved = resolved_toml(p);
  Params q;
  ASSERT_NO_THROW(q = parse_deck(resolved, "deck.toml")) << resolved;
  expect_same_theory(p.theory, q.theory);
  EXPECT_EQ(resolved, resolved_toml(q));
}

TEST(TheoryDeck, DefaultsComeFromTheRun) {
  const Params p = parse_deck("[system]\nphi = 0.85\n[shear]\nrate = 1e-4\n", "d");
  EXPECT_EQ(p.theory.closure, "jenkins_richman");
  EXPECT_EQ(p.theory.contact, "none");
  EXPECT_EQ(p.theory.phi0, 0.85);
  EXPECT_EQ(p.theory.eps, 1e-4);
  EXPECT_EQ(p.theory.box_length, p.system.box_length);
  const Params q = parse_deck("[theory]\nphi0 = 0.83\neps = 2.5e-5\nbox_length = 100\n", "d");
  EXPECT_EQ(q.theory.phi0, 0.83);
  EXPECT_EQ(q.theory.eps, 2.5e-5);
  EXPECT_EQ(q.theory.box_length, 100);
}

TEST(TheoryDeck, Errors) {
  expect_error("[theory]\nclosure = \"enskog\"\n", "theory.closure", "jenkins_richman");
  expect_error("[theory]\ncontact = \"glue\"\n", "theory.contact", "frictional");
  expect_error("[theory]\neta0 = 1\n", "theory.eta0", "closure = \"given\"");
  expect_error("[theory]\nclosure = \"given\"\np0 = 1\np_phi = 1\np_theta = 1\n", "theory.eta0",
               "missing eta0");
  expect_error("[theory]\nclosure = \"given\"\np0 = 1\np_phi = -10\np_theta = 1\neta0 = 1\n",
               "theory.p_phi", "J^2");
  expect_error("[theory]\nphi_c = 0.9\nphi_inf = 0.85\n", "theory.phi_inf", "phi_c");
  expect_error("[theory]\nn_modes = 0\n", "theory.n_modes", "out of range");
  expect_error("[theory]\nmodes = 3\n", "theory.modes", "n_modes");
  expect_error("[theory]\nnoise = \"white\"\n", "theory.noise", "fdt+shear_stress");
  expect_error("[theory]\nnoise_shear_amplitude = -1\n", "theory.noise_shear_amplitude", "out of range");
  expect_error("[theory]\nfluctuation_k_step = 0\n", "theory.fluctuation_k_step", "out of range");
  expect_error("[theory]\nfluctuation_k_step = 0.6\n", "theory.fluctuation_k_step", "0.5");
  expect_error("[theory]\nmu_c_shift_se = 2\n", "theory.mu_c_shift_se", "needs mu_c_from");
  expect_error("[theory]\ncontact = \"frictional\"\nmu_c_from = \"r\"\nmu_c_shift_se = 6\n",
               "theory.mu_c_shift_se", "out of range");
  expect_error("[theory]\nmu_c_from = \"run\"\n", "theory.mu_c_from", "contact = \"frictional\" only");
  expect_error("[theory]\ncontact = \"frictional\"\nmu_c_from = \"\"\n", "theory.mu_c_from", "non-empty string");
  expect_error("[theory]\nomega_block = 1\n", "theory.omega_block", "true or false");
}

TEST(TheoryDeck, RoundTrip) {
  expect_round_trip("");
  expect_round_trip("[theory]\nclosure = \"garzo_dufty\"\ncontact = \"frictional\"\nmu_c = 0.27\n"
                    "phi0 = 0.8412345678901234\neps = 3e-5\ntheta0 = 1e-9\nn_modes = 7\n");
  expect_round_trip("[theory]\nclosure = \"given\"\np0 = 1.3\np_phi = 0.9\np_theta = 2.1\n"
                    "eta0 = 0.5\neta_phi = 0.7\neta_theta = 0.35\nxi0 = 0.25\nkappa0 = 0.6\n"
                    "omega_theta = -1e-3\nfile = \"t.h5\"\n");
  expect_round_trip("[theory]\nnoise = \"fdt+shear_stress\"\nnoise_shear_amplitude = 2.5\n"
                    "fluctuation_k_step = 0.02\nomega_block = false\n");
  expect_round_trip("[theory]\ncontact = \"frictional\"\nmu_c_from = \"out/run\"\nmu_c_shift_se = -2\n");
}

TEST(TheoryDeck, ShippedFig3DeckParses) {
  const Params p = load_deck(std::string(SHEARDEM_SOURCE_DIR) + "/inputs/theory_fig3.toml");
  EXPECT_EQ(p.theory.phi0, 0.84);
  EXPECT_EQ(p.theory.eps, 2.5e-5);
}

TEST(TheoryDeck, StageWritesTheFile) {
  std::string templ = (fs::temp_directory_path() / "sheardem_theory_XXXXXX").string();
  ASSERT_NE(mkdtemp(templ.data()), nullptr);
  Params p = parse_deck("[theory]\nn_modes = 4\ncontact = \"frictional\"\n", "d");
  p.output.dir = templ;
  const auto s = theory::run_theory_stage(p);
  EXPECT_TRUE(s.mode1_slowest);  // option B: R ~ 1e-4
  const io::H5File f = io::H5File::open_read(s.path);
  EXPECT_EQ(f.read_string_attr("/closure", "kinetic"), "jenkins_richman");
  // The resolved deck under the name every sheardem file uses (deck/resolved_attr.hpp).
  EXPECT_EQ(f.read_string_attr("/", "deck"), resolved_toml(p));
  EXPECT_NEAR(f.read_attr<double>("/coefficients", "R"), s.coef.R(), 1e-15);
  EXPECT_EQ(f.read_2d<double>("/relaxation/tau", 4, 4).size(), 16u);
  const auto E2 = f.read_2d<double>("/spectra/E2", 9, 9);
  EXPECT_TRUE(std::isnan(E2[4 * 9 + 4]));  // k = 0
  EXPECT_GT(E2[0], 0);
  fs::remove_all(templ);

  Params bad = parse_deck("[system]\nphi = 0.7\n", "d");  // outside phi_c < phi < phi_inf
  bad.output.dir = templ;
  try {
    theory::run_theory_stage(bad);
    ADD_FAILURE() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the model's range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sheardem

// mu_c of option B fitted from a simulation's time series: the mean friction over the second half
// of the run in strain (the run summary's estimator), its SE from 10 block means, the shift by
// k SE of the theory band; the source in /closure; every error names the key and the value.
#include <fstream>

#include "io/timeseries.hpp"
#include "core/steady_state.hpp"
#include "theory/stage.hpp"

namespace {
namespace fs = std::filesystem;

// strain 0..2 in 201 rows; friction 0.9 during the transient (strain < 1), then blocks of 10 rows
// alternating 0.33 / 0.35 (block means differ: SE = 0.01 / sqrt(10) x sqrt(10/9) ...), mean 0.34.
std::string write_run(const std::string& dir, bool with_friction = true) {
  fs::create_directories(dir);
  const std::string path = dir + "/timeseries.h5";
  sheardem::io::TimeSeries ts(with_friction ? std::vector<std::string>{"strain", "friction"}
                                            : std::vector<std::string>{"strain", "pressure"});
  for (int r = 0; r <= 200; ++r) ts.add_row({0.01 * r, r < 100 ? 0.9 : ((r - 100) / 10 % 2 ? 0.35 : 0.33)});
  sheardem::io::write_timeseries(path, ts);
  return path;
}

std::string deck_from(const std::string& from, const std::string& extra = "") {
  return "[theory]\ncontact = \"frictional\"\nmu_c_from = \"" + from + "\"\n" + extra;
}

void expect_stage_error(const std::string& deck, const std::string& fragment) {
  SCOPED_TRACE(deck);
  const sheardem::Params p = sheardem::parse_deck(deck, "<test>");
  try {
    sheardem::theory::closure_spec(p);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("theory.mu_c_from = \""), std::string::npos) << what;  // key and value
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(TheoryDeck, MuCFittedFromARunsTimeSeries) {
  const std::string dir = ::testing::TempDir() + "/sheardem_mu_c_run";
  const std::string path = write_run(dir);
  // the oracle: the run summary's own estimator on the same column
  const auto ts = sheardem::io::read_timeseries(path);
  const auto w = sheardem::steady_window(ts.column("strain"));
  const auto m = sheardem::block_mean(ts.column("friction"), w);
  ASSERT_EQ(w.count, 101u);
  ASSERT_GT(m.error, 0);
  for (const std::string& from : {path, dir}) {  // the file or the run folder
    const sheardem::Params p = sheardem::parse_deck(deck_from(from), "<test>");
    const auto mu = sheardem::theory::mu_c_of(p.theory);
    EXPECT_NEAR(sheardem::theory::closure_spec(p).mu_c, 0.34, 1e-3);
    EXPECT_DOUBLE_EQ(mu.value, m.mean);
    EXPECT_DOUBLE_EQ(mu.se, m.error);
    EXPECT_EQ(mu.source, path);
    EXPECT_EQ(mu.rows, 101);
    EXPECT_DOUBLE_EQ(mu.strain_lo, 1.0);
  }
  // the band: mean + k SE
  const sheardem::Params q = sheardem::parse_deck(deck_from(dir, "mu_c_shift_se = -2\n"), "<test>");
  EXPECT_DOUBLE_EQ(sheardem::theory::closure_spec(q).mu_c, m.mean - 2 * m.error);
  // the resolved deck keeps the source and the shift, not a number
  const std::string resolved = sheardem::resolved_toml(q);
  EXPECT_NE(resolved.find("mu_c_from"), std::string::npos);
  EXPECT_EQ(resolved.find("\nmu_c ="), std::string::npos) << resolved;
  const auto back = sheardem::parse_deck(resolved, "<resolved>").theory;
  EXPECT_EQ(back.mu_c_from, dir);
  EXPECT_EQ(back.mu_c_shift_se, -2);
  // --set theory.mu_c_from on a (resolved) deck with mu_c overrides it
  const auto over = sheardem::parse_deck("[theory]\ncontact = \"frictional\"\nmu_c = 0.3\n", "<test>",
                                         {"theory.mu_c_from=\"" + dir + "\""});
  EXPECT_EQ(over.theory.mu_c_from, dir);
  EXPECT_DOUBLE_EQ(sheardem::theory::closure_spec(over).mu_c, m.mean);
  try {
    sheardem::parse_deck("[theory]\ncontact = \"frictional\"\nmu_c = 0.3\nmu_c_from = \"x.h5\"\n", "<test>");
    FAIL() << "mu_c with mu_c_from accepted";
  } catch (const sheardem::DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("mu_c_from"), std::string::npos) << e.what();
  }
}

TEST(TheoryDeck, MuCFromErrors) {
  const std::string root = ::testing::TempDir() + "/sheardem_mu_c_errors";
  fs::create_directories(root + "/empty_folder");
  expect_stage_error(deck_from(root + "/nothing_here"), "no such file or folder");
  expect_stage_error(deck_from(root + "/empty_folder"), "no timeseries.h5 in this folder");
  write_run(root + "/no_friction", false);
  expect_stage_error(deck_from(root + "/no_friction"), "has no column 'friction'");
  { std::ofstream(root + "/junk.h5") << "not hdf5"; }
  expect_stage_error(deck_from(root + "/junk.h5"), "not a readable sheardem time series");
  // too few rows for 10 blocks: a mean but no SE, so a shift is refused (no shift is fine)
  fs::create_directories(root + "/short");
  sheardem::io::TimeSeries ts({"strain", "friction"});
  for (int r = 0; r <= 10; ++r) ts.add_row({0.1 * r, 0.3});
  sheardem::io::write_timeseries(root + "/short/timeseries.h5", ts);
  EXPECT_NEAR(sheardem::theory::closure_spec(sheardem::parse_deck(deck_from(root + "/short"), "<t>")).mu_c, 0.3, 1e-15);
  expect_stage_error(deck_from(root + "/short", "mu_c_shift_se = 2\n"), "no standard error");
}

// The stage writes where mu_c came from, and omega_block = false swaps L0 + eps L1 in for L in
// /exact and /fluctuation only.
TEST(TheoryDeck, StageWritesMuCSourceAndOmegaBlock) {
  const std::string dir = ::testing::TempDir() + "/sheardem_mu_c_stage";
  const std::string path = write_run(dir + "/run");
  sheardem::Params on = sheardem::parse_deck(deck_from(dir + "/run", "mu_c_shift_se = 2\nn_modes = 3\n"), "<t>");
  on.output.dir = dir + "/on";
  sheardem::Params off = on;
  off.theory.omega_block = false;
  off.output.dir = dir + "/off";
  const auto son = sheardem::theory::run_theory_stage(on);
  const auto soff = sheardem::theory::run_theory_stage(off);
  const auto fon = sheardem::io::H5File::open_read(son.path), foff = sheardem::io::H5File::open_read(soff.path);
  EXPECT_EQ(fon.read_string_attr("/closure", "mu_c_source"), path);
  EXPECT_DOUBLE_EQ(fon.read_attr<double>("/closure", "mu_c"), son.mu_c.mean + 2 * son.mu_c.se);
  EXPECT_DOUBLE_EQ(fon.read_attr<double>("/closure", "mu_c_se"), son.mu_c.se);
  EXPECT_DOUBLE_EQ(fon.read_attr<double>("/closure", "mu_c_shift_se"), 2);
  EXPECT_EQ(fon.read_attr<std::int64_t>("/exact", "omega_block"), 1);
  EXPECT_EQ(foff.read_attr<std::int64_t>("/fluctuation", "omega_block"), 0);
  const auto E_on = fon.read_2d<double>("/exact/E1", 7, 7), E_off = foff.read_2d<double>("/exact/E1", 7, 7);
  const auto L0L1 = fon.read_2d<double>("/exact_L0L1/E1", 7, 7);
  const auto F_on = fon.read_2d<double>("/fluctuation/E", 7, 7), F_off = foff.read_2d<double>("/fluctuation/E", 7, 7);
  const auto P_on = fon.read_2d<double>("/spectra/E1", 7, 7), P_off = foff.read_2d<double>("/spectra/E1", 7, 7);
  double d_exact = 0, d_fluct = 0;
  for (std::size_t i = 0; i < E_on.size(); ++i) {
    if (i == 24) continue;  // k = 0
    EXPECT_EQ(E_off[i], L0L1[i]) << i;
    EXPECT_EQ(P_on[i], P_off[i]) << i;  // the paper construction has no omega block
    d_exact = std::max(d_exact, std::abs(E_on[i] - E_off[i]) / E_on[i]);
    if (std::isfinite(F_off[i])) d_fluct = std::max(d_fluct, std::abs(F_on[i] - F_off[i]) / F_on[i]);
  }
  EXPECT_GT(d_exact, 1e-6);
  EXPECT_GT(d_fluct, 1e-9);
  fs::remove_all(dir);
}
}  // namespace
