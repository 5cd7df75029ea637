// Deck parser: defaults and derivations, one test per error class (the message must name the
// key and the value), --set overrides, and the resolved-deck round trip.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "deck/deck.hpp"
#include "deck/prescan.hpp"
#include "deck/schema.hpp"
#include "deck/suggest.hpp"

namespace sheardem {
namespace {

// Field-by-field equality of two Params; exact, since a round trip must not lose any bit.
void expect_same(const Params& a, const Params& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.system.n_particles, b.system.n_particles);
  EXPECT_EQ(a.system.phi, b.system.phi);
  EXPECT_EQ(a.system.diameter_ratio, b.system.diameter_ratio);
  EXPECT_EQ(a.system.seed, b.system.seed);
  EXPECT_EQ(a.system.relax_steps, b.system.relax_steps);
  EXPECT_EQ(a.system.relax_overlap, b.system.relax_overlap);
  EXPECT_EQ(a.system.d_small, b.system.d_small);
  EXPECT_EQ(a.system.d_large, b.system.d_large);
  EXPECT_EQ(a.system.box_length, b.system.box_length);
  EXPECT_EQ(a.contact.e_n, b.contact.e_n);
  EXPECT_EQ(a.contact.t_m, b.contact.t_m);
  EXPECT_EQ(a.contact.k_n, b.contact.k_n);
  EXPECT_EQ(a.contact.eta_n, b.contact.eta_n);
  EXPECT_EQ(a.contact.kt_over_kn, b.contact.kt_over_kn);
  EXPECT_EQ(a.contact.etat_over_etan, b.contact.etat_over_etan);
  EXPECT_EQ(a.contact.mu, b.contact.mu);
  EXPECT_EQ(a.contact.rotation, b.contact.rotation);
  EXPECT_EQ(a.contact.k_t, b.contact.k_t);
  EXPECT_EQ(a.contact.eta_t, b.contact.eta_t);
  EXPECT_EQ(a.contact.given_stiffness, b.contact.given_stiffness);
  EXPECT_EQ(a.shear.rate, b.shear.rate);
  EXPECT_EQ(a.shear.sllod, b.shear.sllod);
  EXPECT_EQ(a.run.dt, b.run.dt);
  EXPECT_EQ(a.run.strain, b.run.strain);
  EXPECT_EQ(a.run.steps, b.run.steps);
  EXPECT_EQ(a.run.skin, b.run.skin);
  EXPECT_EQ(a.run.reorder_every, b.run.reorder_every);
  EXPECT_EQ(a.run.progress_seconds, b.run.progress_seconds);
  EXPECT_EQ(a.run.backend, b.run.backend);
  EXPECT_EQ(a.run.dt_max, b.run.dt_max);
  EXPECT_EQ(a.run.given_steps, b.run.given_steps);
  EXPECT_EQ(a.output.dir, b.output.dir);
  EXPECT_EQ(a.output.timeseries_every, b.output.timeseries_every);
  EXPECT_EQ(a.output.snapshot_every, b.output.snapshot_every);
  EXPECT_EQ(a.output.snapshot_strains, b.output.snapshot_strains);
  EXPECT_EQ(a.output.checkpoint_every, b.output.checkpoint_every);
  EXPECT_EQ(a.output.energy_budget, b.output.energy_budget);
  EXPECT_EQ(a.spectrum.enabled, b.spectrum.enabled);
  EXPECT_EQ(a.spectrum.grid, b.spectrum.grid);
  EXPECT_EQ(a.spectrum.method, b.spectrum.method);
  EXPECT_EQ(a.spectrum.tolerance, b.spectrum.tolerance);
  EXPECT_EQ(a.spectrum.strain_min, b.spectrum.strain_min);
  EXPECT_EQ(a.spectrum.strain_max, b.spectrum.strain_max);
  EXPECT_EQ(a.spectrum.every, b.spectrum.every);
  EXPECT_EQ(a.spectrum.file, b.spectrum.file);
  const TheoryParams &t = a.theory, &u = b.theory;
  EXPECT_EQ(t.closure, u.closure);
  EXPECT_EQ(t.contact, u.contact);
  EXPECT_EQ(t.mu_c, u.mu_c);
  EXPECT_EQ(t.mu_c_from, u.mu_c_from);
  EXPECT_EQ(t.mu_c_shift_se, u.mu_c_shift_se);
  EXPECT_EQ(t.omega_block, u.omega_block);
  EXPECT_EQ(t.phi0, u.phi0);
  EXPECT_EQ(t.eps, u.eps);
  EXPECT_EQ(t.theta0, u.theta0);
  EXPECT_EQ(t.a0_over_kn, u.a0_over_kn);
  EXPECT_EQ(t.phi_inf, u.phi_inf);
  EXPECT_EQ(t.phi_c, u.phi_c);
  EXPECT_EQ(t.p0, u.p0);
  EXPECT_EQ(t.p_phi, u.p_phi);
  EXPECT_EQ(t.p_theta, u.p_theta);
  EXPECT_EQ(t.eta0, u.eta0);
  EXPECT_EQ(t.eta_phi, u.eta_phi);
  EXPECT_EQ(t.eta_theta, u.eta_theta);
  EXPECT_EQ(t.xi0, u.xi0);
  EXPECT_EQ(t.kappa0, u.kappa0);
  EXPECT_EQ(t.omega_phi, u.omega_phi);
  EXPECT_EQ(t.omega_theta, u.omega_theta);
  EXPECT_EQ(t.box_length, u.box_length);
  EXPECT_EQ(t.n_modes, u.n_modes);
  EXPECT_EQ(t.fd_step, u.fd_step);
  EXPECT_EQ(t.noise, u.noise);
  EXPECT_EQ(t.noise_shear_amplitude, u.noise_shear_amplitude);
  EXPECT_EQ(t.fluctuation_k_step, u.fluctuation_k_step);
  EXPECT_EQ(t.file, u.file);
}

// Parse a deck that must fail; check key() and that the message holds every fragment.
void expect_error(const std::string& text, const std::string& key,
                  const std::vector<std::string>& fragments,
                  const std::vector<std::string>& overrides = {}) {
  try {
    parse_deck(text, "deck.toml", overrides);
    ADD_FAILURE() << "no DeckError for deck:\n" << text;
  } catch (const DeckError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
          << "message lacks '" << f << "': " << e.what();
  }
}

void expect_round_trip(const std::string& text, const std::vector<std::string>& overrides = {}) {
  SCOPED_TRACE(text);
  const Params p = parse_deck(text, "deck.toml", overrides);
  const std::string resolved = resolved_toml(p);
  Params q;
  ASSERT_NO_THROW(q = parse_deck(resolved, "deck.toml")) << resolved;
  expect_same(p, q);
  EXPECT_EQ(resolved, resolved_toml(q));
}

std::string source_path(const std::string& relative) {
  return std::string(SHEARDEM_SOURCE_DIR) + "/" + relative;
}

// ---- defaults and derivations -------------------------------------------------------------

TEST(Deck, EmptyDeckGivesPaperDefaults) {
  const Params p = parse_deck("", "empty.toml");
  EXPECT_EQ(p.source, "empty.toml");
  EXPECT_EQ(p.system.n_particles, 2048);
  EXPECT_DOUBLE_EQ(p.system.phi, 0.84);
  EXPECT_NEAR(p.contact.k_n, 0.025450, 5e-6);
  EXPECT_DOUBLE_EQ(p.contact.eta_n, p.contact.k_n);  // t_m = 1
  EXPECT_DOUBLE_EQ(p.contact.k_t, p.contact.k_n);
  EXPECT_FALSE(p.contact.given_stiffness);
  EXPECT_NEAR(p.run.dt_max, 1.316, 0.001);  // the tangential mode (spring_dashpot.hpp)
  EXPECT_EQ(p.run.steps, 20000000);  // ceil(2 / (2.5e-5 * 4e-3))
  EXPECT_FALSE(p.run.given_steps);
  EXPECT_EQ(p.output.timeseries_every, 10000);
  EXPECT_EQ(p.output.checkpoint_every, 2000000);
  EXPECT_EQ(p.run.backend, "default");
}

TEST(Deck, GeometryHasUnitMeanDiameter) {
  const Params p = parse_deck("[system]\nn_particles = 100\nphi = 0.8\ndiameter_ratio = 1.4\n", "d");
  EXPECT_DOUBLE_EQ(0.5 * (p.system.d_small + p.system.d_large), 1.0);
  EXPECT_DOUBLE_EQ(p.system.d_large / p.system.d_small, 1.4);
  const double area = 50 * M_PI / 4 * (std::pow(p.system.d_small, 2) + std::pow(p.system.d_large, 2));
  EXPECT_NEAR(area / (p.system.box_length * p.system.box_length), 0.8, 1e-14);
}

TEST(Deck, RestitutionAndStiffnessAreInverse) {
  for (double e : {0.01, 0.3, 0.7, 0.95}) {
    for (double t : {0.1, 1.0, 7.0}) {
      const auto [k, eta] = stiffness_from_restitution(e, t);
      EXPECT_NEAR(restitution_from_stiffness(k, eta), e, 1e-12);
      EXPECT_NEAR(eta / k, t, 1e-12 * t);
    }
  }
  EXPECT_EQ(restitution_from_stiffness(1.0, 2.0), 0.0);  // overdamped: no rebound
}

TEST(Deck, StiffnessGivenDerivesRestitution) {
  const Params p = parse_deck("[contact]\nk_n = 2.0\neta_n = 0.5\nkt_over_kn = 0.5\n", "d");
  EXPECT_TRUE(p.contact.given_stiffness);
  EXPECT_DOUBLE_EQ(p.contact.t_m, 0.25);
  EXPECT_DOUBLE_EQ(p.contact.e_n, std::exp(-M_PI / std::sqrt(2 * 2.0 / 0.25 - 1)));
  EXPECT_DOUBLE_EQ(p.contact.k_t, 1.0);
  EXPECT_DOUBLE_EQ(p.contact.eta_t, 0.5);
}

TEST(Deck, StabilityBoundFollowsTheFormula) {
  ContactParams c;
  c.k_n = c.k_t = 2.0;
  c.eta_n = 0.1;
  c.eta_t = 0.1;
  c.mu = 0;  // no tangential spring: the normal mode decides, w^2 = 6 * 2 k_n, c = 6 * 2 eta_n
  const double zeta_n = 6 * 2 * 0.1 / (2 * std::sqrt(6 * 4.0));
  EXPECT_DOUBLE_EQ(stability_dt(c), 2 * (std::sqrt(1 + zeta_n * zeta_n) - zeta_n) / std::sqrt(6 * 4.0));
  c.mu = 0.5;  // with spins the tangential mode, w^2 = 6 * 6 k_t, c = 6 * 6 eta_t, decides
  const double zeta_t = 6 * 6 * 0.1 / (2 * std::sqrt(6 * 12.0));
  EXPECT_NEAR(stability_dt(c), 2 * (std::sqrt(1 + zeta_t * zeta_t) - zeta_t) / std::sqrt(6 * 12.0), 1e-15);
}

TEST(Deck, StepsGivenDerivesStrain) {
  const Params p = parse_deck("[run]\nsteps = 1000\ndt = 0.01\n[shear]\nrate = 0.001\n", "d");
  EXPECT_TRUE(p.run.given_steps);
  EXPECT_EQ(p.run.steps, 1000);
  EXPECT_DOUBLE_EQ(p.run.strain, 0.01);
  EXPECT_EQ(p.output.timeseries_every, 1);
  EXPECT_EQ(p.output.checkpoint_every, 100);
  EXPECT_NO_THROW(parse_deck("[shear]\nrate = 0\n[run]\nsteps = 10\n", "d"));
  EXPECT_NO_THROW(parse_deck("[run]\nsteps = 0\nstrain = 1\n", "d"));  // 0 = derived: no clash
}

TEST(Deck, IntegersAcceptedForFloatKeysAndExplicitOutputKept) {
  const Params p = parse_deck(
      "[run]\nstrain = 1\n[output]\ntimeseries_every = 7\ncheckpoint_every = 9\n"
      "snapshot_strains = [1, 1.5]\n",
      "d");
  EXPECT_EQ(p.run.strain, 1.0);
  EXPECT_EQ(p.output.timeseries_every, 7);
  EXPECT_EQ(p.output.checkpoint_every, 9);
  EXPECT_EQ(p.output.snapshot_strains, (std::vector<double>{1.0, 1.5}));
}

// ---- error classes ------------------------------------------------------------------------

TEST(DeckError, TomlSyntaxNamesFileAndLine) {
  expect_error("[system]\nphi = 0.8\nn_particles = = 3\n", "", {"deck.toml:3", "syntax"});
  expect_error("[system\n", "", {"deck.toml:1", "syntax"});
}

TEST(DeckError, UnknownSectionSuggests) {
  expect_error("[sytem]\nphi = 0.8\n", "sytem", {"deck.toml:1", "unknown section [sytem]", "'system'"});
  expect_error("[banana]\n", "banana", {"unknown section [banana]"});
  expect_error("system = 3\n", "system", {"system = 3", "must be a table"});
}

TEST(DeckError, UnknownKeySuggestsInSectionAndAcrossSections) {
  expect_error("[system]\nphii = 0.8\n", "system.phii", {"deck.toml:2", "'phii'", "did you mean 'phi'?"});
  expect_error("[system]\ndt = 0.001\n", "system.dt", {"'dt'", "did you mean 'run.dt'?"});
  expect_error("dt = 0.001\n", "dt", {"'dt'", "outside any section", "run.dt"});
  expect_error("[run]\nbackned = \"serial\"\n", "run.backned", {"did you mean 'backend'?"});
  expect_error("[system]\nzzzzzzzz = 1\n", "system.zzzzzzzz", {"unknown key 'zzzzzzzz'"});
}

TEST(DeckError, SpectrumAndTheoryRejectUnknownKeys) {
  EXPECT_NO_THROW(parse_deck("[spectrum]\n[theory]\n", "d"));
  expect_error("[spectrum]\nbins = 10\n", "spectrum.bins", {"unknown key 'bins' in [spectrum]"});
  expect_error("[theory]\nmu = 1\n", "theory.mu", {"unknown key", "contact.mu"});
}

TEST(DeckError, WrongType) {
  expect_error("[system]\nn_particles = 2048.5\n", "system.n_particles",
               {"n_particles = 2048.5: expected an integer"});
  expect_error("[system]\nphi = \"dense\"\n", "system.phi", {"phi = \"dense\"", "expected a number"});
  expect_error("[contact]\nrotation = 1\n", "contact.rotation", {"rotation = 1", "expected true or false"});
  expect_error("[run]\nbackend = 3\n", "run.backend", {"backend = 3", "expected a string"});
  expect_error("[output]\nsnapshot_strains = 1.0\n", "output.snapshot_strains",
               {"snapshot_strains = 1", "expected an array of numbers"});
  expect_error("[output]\nsnapshot_strains = [1.0, \"x\"]\n", "output.snapshot_strains",
               {"expected a number"});
  expect_error("[run]\ndt = 1979-05-27\n", "run.dt", {"dt = 1979-05-27", "expected a number"});
  expect_error("[run.backend]\nx = 1\n", "run.backend", {"expected a string"});
}

TEST(DeckError, OutOfRange) {
  expect_error("[system]\nphi = 0.97\n", "system.phi", {"phi = 0.97", "out of range", "0 < phi < 0.95"});
  expect_error("[system]\nn_particles = 2\n", "system.n_particles", {"n_particles = 2", "4 <= n_particles <= 100000000"});
  expect_error("[system]\nseed = -1\n", "system.seed", {"seed = -1", "seed >= 0"});
  expect_error("[contact]\ne_n = 1.0\n", "contact.e_n", {"e_n = 1", "0 < e_n < 1"});
  expect_error("[shear]\nrate = 2\n", "shear.rate", {"rate = 2", "0 <= rate <= 1"});
  expect_error("[run]\nskin = 0.001\n", "run.skin", {"skin = 0.001", "0.01 <= skin <= 2"});
  expect_error("[run]\nbackend = \"hip\"\n", "run.backend", {"backend = \"hip\"", "\"openmp\""});
  expect_error("[output]\ndir = \"\"\n", "output.dir", {"dir = \"\"", "non-empty"});
  expect_error("[output]\nsnapshot_strains = [1.0, -0.5]\n", "output.snapshot_strains",
               {"element -0.5 out of range"});
  expect_error("[system]\nrelax_overlap = 0\n", "system.relax_overlap", {"0 < relax_overlap <= 0.5"});
}

TEST(DeckError, NanAndInfRejected) {
  expect_error("[system]\nphi = nan\n", "system.phi", {"phi = nan", "not a finite number"});
  expect_error("[run]\nstrain = inf\n", "run.strain", {"strain = inf", "not a finite number"});
  expect_error("[output]\nsnapshot_strains = [1.0, -inf]\n", "output.snapshot_strains",
               {"not a finite number"});
}

TEST(DeckError, MissingPartnerKey) {
  expect_error("[contact]\nk_n = 0.02\n", "contact.eta_n", {"missing eta_n: k_n and eta_n go together"});
  expect_error("[contact]\neta_n = 0.02\n", "contact.k_n", {"missing k_n: k_n and eta_n go together"});
}

TEST(DeckError, ContradictoryKeys) {
  expect_error("[contact]\ne_n = 0.7\neta_n = 0.02\nk_n = 0.02\n", "contact.k_n",
               {"k_n = 0.02", "contradicts e_n = 0.7", "deck.toml:2"});
  expect_error("[contact]\nt_m = 2\neta_n = 0.02\n", "contact.eta_n", {"eta_n", "contradicts t_m = 2"});
  expect_error("[run]\nstrain = 1.0\nsteps = 100\n", "run.steps", {"steps = 100", "contradicts strain = 1"});
}

TEST(DeckError, OddParticleCount) {
  expect_error("[system]\nn_particles = 2049\n", "system.n_particles", {"n_particles = 2049", "even"});
}

TEST(DeckError, DtAboveStabilityBoundShowsBound) {
  const double bound = parse_deck("", "d").run.dt_max;
  expect_error("[run]\ndt = 2.0\n", "run.dt", {"dt = 2", fmt::format("dt <= {}", bound), "stability"});
  expect_error("[run]\ndt = 0\n", "run.dt", {"dt = 0", "dt > 0"});
}

TEST(DeckError, OverdampedStiffness) {
  expect_error("[contact]\nk_n = 1.0\neta_n = 2.0\n", "contact.eta_n",
               {"eta_n = 2", "overdamped", "k_n = 1", "sqrt(2 k_n)"});
}

TEST(DeckError, ZeroRateNeedsSteps) {
  expect_error("[shear]\nrate = 0\n", "shear.rate", {"rate = 0", "shear.rate = 0 needs run.steps"});
}

TEST(DeckError, TooManyDerivedSteps) {
  expect_error("[shear]\nrate = 1e-300\n", "run.strain", {"steps"});
}

TEST(DeckError, DerivedTables) {
  expect_error("[system.derived]\nbox_length = 3.0\n", "system.derived.box_length",
               {"derived value system.derived.box_length = 3 does not match"});
  expect_error("[run.derived]\nsteps = 5\n", "run.derived.steps", {"does not match 20000000"});
  expect_error("[contact.derived]\nk_m = 1\n", "contact.derived.k_m", {"did you mean 'k_n'?"});
  expect_error("[shear.derived]\nx = 1\n", "shear.derived", {"unknown key 'derived' in [shear]"});
  expect_error("[system]\nderived = 1\n", "system.derived", {"expected a table"});
  const Params p = parse_deck("", "d");
  EXPECT_NO_THROW(parse_deck(fmt::format("[run.derived]\nsteps = 20000000\ndt_max = {}\n", p.run.dt_max), "d"));
}

// ---- overrides ----------------------------------------------------------------------------

TEST(DeckOverride, ValuesParseAsToml) {
  const Params p = parse_deck("[run]\ndt = 0.004\n", "d",
                              {"run.dt=0.001", "run.backend=serial", "output.dir = out/x y",
                               "output.snapshot_strains=[0.5, 1]", "contact.rotation=false",
                               "system.n_particles=64", "output.dir=\"quoted\""});
  EXPECT_EQ(p.run.dt, 0.001);
  EXPECT_EQ(p.run.backend, "serial");
  EXPECT_EQ(p.output.dir, "quoted");  // the last one wins
  EXPECT_EQ(p.output.snapshot_strains, (std::vector<double>{0.5, 1.0}));
  EXPECT_FALSE(p.contact.rotation);
  EXPECT_EQ(p.system.n_particles, 64);
  EXPECT_EQ(parse_deck("", "d", {"output.dir = out/x y"}).output.dir, "out/x y");
}

TEST(DeckOverride, BadOverrides) {
  expect_error("", "", {"no '=' in override 'foo'"}, {"foo"});
  expect_error("", "run.dtt", {"--set 'run.dtt=1'", "unknown key 'dtt'", "did you mean 'dt'?"}, {"run.dtt=1"});
  expect_error("", "sytem", {"--set 'sytem.phi=1'", "unknown section [sytem]"}, {"sytem.phi=1"});
  expect_error("", "dt", {"no section", "run.dt"}, {"dt=1"});
  expect_error("", "run.", {"empty name"}, {"run.=1"});
  expect_error("[run]\ndt = 0.004\n", "run.dt", {"--set 'run.dt=abc'", "dt = \"abc\"", "expected a number"},
               {"run.dt=abc"});
  expect_error("[system]\nphi = 0.8\n", "system.phi", {"--set 'system.phi=0.99'", "out of range"},
               {"system.phi=0.99"});
  expect_error("[system]\nphi = 0.8\n", "system.phi", {"system.phi is a value"}, {"system.phi.x=1"});
  // A value that is really two TOML lines stays one string, never a second key.
  expect_error("", "run.dt", {"expected a number"}, {"run.dt=1\nskin = 5"});
}

TEST(DeckOverride, FileErrorsKeepTheirLine) {
  expect_error("[system]\n\nphi = 0.99\n", "system.phi", {"deck.toml:3", "phi = 0.99"}, {"run.dt=0.001"});
}

// ---- resolved deck ------------------------------------------------------------------------

TEST(DeckResolved, RoundTripIsExact) {
  // Every value off its default somewhere, so a key the resolved deck drops or rounds shows.
  const std::vector<std::string> decks = {
      "",
      "[system]\nn_particles = 130\nphi = 0.8123456789012345\nseed = 42\n"
      "[contact]\ne_n = 0.123456789\nmu = 0\nrotation = false\n"
      "[shear]\nrate = 3.3e-4\nsllod = true\n[run]\ndt = 0.0123\nstrain = 0.1\n",
      "[contact]\nk_n = 3.0\neta_n = 0.7\netat_over_etan = 0.3\n",
      "[run]\nsteps = 12345\n[output]\nsnapshot_every = 100\nsnapshot_strains = [0.1, 2]\n",
      "[shear]\nrate = 0\n[run]\nsteps = 10\n",
      "[run]\nstrain = 0\n",
      "[output]\ndir = \"a \\\"b\\\" \\\\ c\\t\\u0001 \\u00e9\"\n",
      "[spectrum]\nenabled = true\ngrid = 34\nmethod = \"exact\"\ntolerance = 3.3e-9\n"
      "strain_min = 0.25\nstrain_max = 1.7\nevery = 7\nfile = \"e of k.h5\"\n",
      "[spectrum]\nk_max = 2.345678\n",  // grid derived from k_max: the resolved deck says grid
      "[theory]\nclosure = \"given\"\ncontact = \"frictional\"\nmu_c = 0.123456789\nomega_block = false\n"
      "phi0 = 0.71\neps = 1.25e-4\ntheta0 = 3.5e-7\na0_over_kn = 0.031\nphi_inf = 0.91\nphi_c = 0.79\n"
      "p0 = 1.1\np_phi = 2.2\np_theta = 3.3\neta0 = 4.4\neta_phi = 5.5\neta_theta = 6.6\nxi0 = 7.7\n"
      "kappa0 = 8.8\nomega_phi = -9.9\nomega_theta = -1.01\nbox_length = 123.456\nn_modes = 17\n"
      "fd_step = 2e-6\nnoise = \"fdt+shear_stress\"\nnoise_shear_amplitude = 2.5\n"
      "fluctuation_k_step = 0.125\nfile = \"modes.h5\"\n",
      "[theory]\ncontact = \"frictional\"\nmu_c_from = \"out/run 1\"\nmu_c_shift_se = -1.5\n"
      "noise = \"shear_stress\"\n",
  };
  for (const auto& d : decks) expect_round_trip(d);
  expect_round_trip("", {"run.dt=0.001", "contact.mu=1", "spectrum.grid=16", "theory.n_modes=5"});
  // every section that fills Params is exercised above ([sweep] fills none: src/sweep reads it)
  for (const auto& section : deck::schema()) {
    if (section.name == "sweep") continue;
    std::string header = "[";  // appended: `"[" + name` trips g++ 12's -Wrestrict (C++20)
    header += section.name;
    header += ']';
    EXPECT_TRUE(std::any_of(decks.begin(), decks.end(),
                            [&](const std::string& d) { return d.find(header) != std::string::npos; }))
        << header << " has no round-trip deck";
  }
}

TEST(DeckResolved, WritesInputsOnceAndDerivedTables) {
  const std::string r = resolved_toml(parse_deck("", "d"));
  for (const char* s : {"[system.derived]", "[contact.derived]", "[run.derived]", "box_length =",
                        "k_n =", "dt_max =", "\nsteps =", "strain ="})
    EXPECT_NE(r.find(s), std::string::npos) << s;
  // (e_n, t_m) given: k_n only in the derived table, after [contact.derived].
  EXPECT_GT(r.find("k_n ="), r.find("[contact.derived]"));
  EXPECT_LT(r.find("e_n ="), r.find("[contact.derived]"));
  EXPECT_GT(r.find("\nsteps ="), r.find("[run.derived]"));
  const std::string s = resolved_toml(parse_deck("[contact]\nk_n = 1.0\neta_n = 0.1\n[run]\nsteps = 5\n", "d"));
  EXPECT_LT(s.find("k_n ="), s.find("[contact.derived]"));
  EXPECT_GT(s.find("e_n ="), s.find("[contact.derived]"));
  EXPECT_LT(s.find("\nsteps ="), s.find("[run.derived]"));
  EXPECT_GT(s.find("strain ="), s.find("[run.derived]"));
}

TEST(DeckResolved, ShippedDecksLoadAndRoundTrip) {
  struct Expect {
    const char* path;
    std::int64_t n, steps;
    const char* dir;
  };
  for (const Expect& e : {Expect{"inputs/quick.toml", 2048, 200000, "out/quick"},
                          Expect{"inputs/paper.toml", 131072, 20000000, "out/paper"},
                          Expect{"inputs/smoke.toml", 512, 20000, "out/smoke"}}) {
    SCOPED_TRACE(e.path);
    const Params p = load_deck(source_path(e.path));
    EXPECT_EQ(p.system.n_particles, e.n);
    EXPECT_EQ(p.run.steps, e.steps);
    EXPECT_EQ(p.output.dir, e.dir);
    const Params q = parse_deck(resolved_toml(p), p.source);
    expect_same(p, q);
  }
}

TEST(DeckResolved, MissingFileIsADeckError) {
  EXPECT_THROW(load_deck("/nonexistent/deck.toml"), DeckError);
}

// ---- toml++ 3.3 guard (deck/prescan.hpp) ------------------------------------------------

TEST(DeckPrescan, NonAsciiOutsideStringsIsASyntaxError) {
  expect_error("[output]\ndir = \"x\"\xcd\xa7\n", "", {"deck.toml:2:10", "non-ASCII"});
  expect_error("\xcc\xaa", "", {"deck.toml:1:1", "non-ASCII"});  // marzer/tomlplusplus#295
  expect_error("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", "", {"deck.toml:2:1", "backslash"});  // #190
  // toml++ scans a bare value ahead regardless of quotes (found by scripts/fuzz-deck).
  expect_error("[system]\nphi = 0jjj.'\xc6\xa0'\n", "", {"deck.toml:2", "non-ASCII"});
  expect_error("x = 1[\"\xc6\xa0\"\n", "", {"deck.toml:1"});
  // Non-ASCII inside strings and comments, a BOM, quotes closing multi-line strings: all fine.
  const Params p = parse_deck(
      "\xEF\xBB\xBF# caf\xc3\xa9 \xcd\xa7\n[output] # \xc2\xa7\ndir = \"caf\xc3\xa9/\xcd\xa7\"\n"
      "[run]\nbackend = '''default'''\n",
      "d");
  EXPECT_EQ(p.output.dir, "caf\xc3\xa9/\xcd\xa7");
  EXPECT_EQ(deck::unsafe_non_ascii("a = \"\"\"x\"\"\"\"\"\nb = '''y''''' \xc2\xa7"), 28u);
  EXPECT_EQ(deck::unsafe_non_ascii("a = \"\"\"x\\\n  y\xc2\xa7\"\"\"\nb = 'q\xc2\xa7'"), std::nullopt);
  EXPECT_EQ(deck::unsafe_non_ascii("a = \"\\\"\xc2\xa7\""), std::nullopt);  // escaped quote
  // An override value that is not safe TOML is taken as a string.
  EXPECT_EQ(parse_deck("", "d", {"output.dir=x\xcd\xa7"}).output.dir, "x\xcd\xa7");
}

// ---- suggestions --------------------------------------------------------------------------

TEST(DeckSuggest, EditDistance) {
  EXPECT_EQ(deck::edit_distance("", "abc"), 3u);
  EXPECT_EQ(deck::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(deck::edit_distance("phi", "phi"), 0u);
  EXPECT_EQ(deck::suggest_key("system", "diamter_ratio"), "diameter_ratio");
  EXPECT_EQ(deck::suggest_key("contact", "rate"), "shear.rate");
  EXPECT_EQ(deck::suggest_key("system", "qqqqqq"), "");
  EXPECT_EQ(deck::suggest_section("outptu"), "output");
}

}  // namespace
}  // namespace sheardem
