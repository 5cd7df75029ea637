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
  const double TheoryParams::*reals[] = {
      &TheoryParams::mu_c, &TheoryParams::phi0, &TheoryParams::eps, &TheoryParams::theta0,
      &TheoryParams::a0_over_kn, &TheoryParams::phi_inf, &TheoryParams::phi_c, &TheoryParams::p0,
      &TheoryParams::p_phi, &TheoryParams::p_theta, &TheoryParams::eta0, &TheoryParams::eta_phi,
      &TheoryParams::eta_theta, &TheoryParams::xi0, &TheoryParams::kappa0,
      &TheoryParams::omega_phi, &TheoryParams::omega_theta, &TheoryParams::box_length,
      &TheoryParams::fd_step, &TheoryParams::noise_shear_amplitude,
      &TheoryParams::fluctuation_k_step};
  for (auto m : reals) EXPECT_EQ(a.*m, b.*m);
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
}

TEST(TheoryDeck, RoundTrip) {
  expect_round_trip("");
  expect_round_trip("[theory]\nclosure = \"garzo_dufty\"\ncontact = \"frictional\"\nmu_c = 0.27\n"
                    "phi0 = 0.8412345678901234\neps = 3e-5\ntheta0 = 1e-9\nn_modes = 7\n");
  expect_round_trip("[theory]\nclosure = \"given\"\np0 = 1.3\np_phi = 0.9\np_theta = 2.1\n"
                    "eta0 = 0.5\neta_phi = 0.7\neta_theta = 0.35\nxi0 = 0.25\nkappa0 = 0.6\n"
                    "omega_theta = -1e-3\nfile = \"t.h5\"\n");
  expect_round_trip("[theory]\nnoise = \"fdt+shear_stress\"\nnoise_shear_amplitude = 2.5\n"
                    "fluctuation_k_step = 0.02\n");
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
// of the run in strain; mu_c and mu_c_from together are a contradiction.
#include "io/timeseries.hpp"
#include "theory/stage.hpp"

namespace {
TEST(TheoryDeck, MuCFittedFromARunsTimeSeries) {
  const std::string path = ::testing::TempDir() + "/sheardem_mu_c_timeseries.h5";
  sheardem::io::TimeSeries ts({"strain", "friction"});
  for (int r = 0; r <= 200; ++r) ts.add_row({0.01 * r, r < 100 ? 0.9 : 0.34 + (r % 2 ? 0.01 : -0.01)});
  sheardem::io::write_timeseries(path, ts);
  const sheardem::Params p = sheardem::parse_deck(
      "[theory]\ncontact = \"frictional\"\nmu_c_from = \"" + path + "\"\n", "<test>");
  EXPECT_NEAR(sheardem::theory::closure_spec(p).mu_c, 0.34, 1e-3);
  // the resolved deck keeps the source, not a number
  const std::string resolved = sheardem::resolved_toml(p);
  EXPECT_NE(resolved.find("mu_c_from"), std::string::npos);
  EXPECT_EQ(sheardem::parse_deck(resolved, "<resolved>").theory.mu_c_from, path);
  try {
    sheardem::parse_deck("[theory]\nmu_c = 0.3\nmu_c_from = \"x.h5\"\n", "<test>");
    FAIL() << "mu_c with mu_c_from accepted";
  } catch (const sheardem::DeckError& e) {
    EXPECT_NE(std::string(e.what()).find("mu_c_from"), std::string::npos) << e.what();
  }
}
}  // namespace
