// The stability bound dt_max (physics/spring_dashpot.hpp) checked on one contact: two disks held
// together by a constant preload, stepped as Simulation::step does (half kick, drift, the law at
// the half-step velocities, half kick), just below and just above the one-contact bound of each
// mode; and the watchdog's law (stages/watchdog.hpp) on readings past each bound.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deck/deck.hpp"
#include "kernels/integrate.hpp"
#include "physics/contact_law.hpp"
#include "stages/watchdog.hpp"

namespace {
using namespace sheardem;

// Two unit-mass disks of diameter d on the x axis, overlapping by xi0, pressed together by
// +-k_n xi0 (the contact's rest state). A perturbation: the overlap by 1e-6 (normal) or the
// second disk's y velocity by 1e-8 (tangential). Returns the perturbation's size after
// 20 + window steps over its size at step 20 (after the first kicks' transient), or, once it
// passed 1e3 times that (the contact still closed, the slip far below the Coulomb cap), then.
enum class Mode { normal, tangential };
double growth(const HookeLaw& law, double dt, Mode mode, int window = 600) {
  const double d = 2.0 / 2.4, r = 0.5 * d, xi0 = 0.05, preload = law.k_n * xi0;
  IntegratorOptions opt;
  opt.dt = dt;
  const HalfKick kick(1.0, opt);
  double x[2] = {0.0, d - xi0}, y[2] = {0.0, 0.0}, vx[2] = {0.0, 0.0}, vy[2] = {0.0, 0.0}, w[2] = {0.0, 0.0};
  double fx[2] = {0.0, 0.0}, fy[2] = {0.0, 0.0}, tq[2] = {0.0, 0.0}, sx = 0.0, sy = 0.0;
  if (mode == Mode::normal) x[1] -= 1e-6;
  else vy[1] = 1e-8;
  auto size = [&] {
    if (mode == Mode::normal) return std::fabs((d - (x[1] - x[0])) - xi0);
    const double nx = (x[0] - x[1]) / std::fabs(x[0] - x[1]);   // -1: n from disk 1 to disk 0
    return std::fabs((vy[0] - vy[1]) - r * (w[0] + w[1]) * nx);  // the contact points' slip (contact_law.hpp)
  };
  auto half_kick = [&] {
    for (int i = 0; i < 2; ++i) {
      double work;
      kick(vx[i], vy[i], fx[i], fy[i], work);
      w[i] = kick.spin(w[i], tq[i], d);
    }
  };
  auto forces = [&] {
    ContactInput in{x[0] - x[1], y[0] - y[1], r, r, vx[0] - vx[1], vy[0] - vy[1], w[0], w[1], sx, sy};
    const ContactOutput out = law.evaluate(in, dt);
    EXPECT_TRUE(out.touching);
    EXPECT_FALSE(out.sliding);
    sx = out.sx;
    sy = out.sy;
    fx[0] = out.fx + preload;
    fy[0] = out.fy;
    fx[1] = -out.fx - preload;
    fy[1] = -out.fy;
    tq[0] = out.ti;
    tq[1] = out.tj;
  };
  forces();
  double first = 0.0, now = 0.0;
  for (int s = 1; s <= 20 + window && !(now > 1e3 * first); ++s) {
    half_kick();                                      // c(t + dt/2)
    for (int i = 0; i < 2; ++i) x[i] += vx[i] * dt;   // r(t + dt)
    forces();                                         // F(t + dt) from c(t + dt/2)
    half_kick();                                      // c(t + dt)
    if (s == 20) first = size();
    if (s > 20) now = size();
  }
  return now / first;
}

HookeLaw law_of(const Params& p) {
  const ContactParams& c = p.contact;
  return HookeLaw{c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu};
}

// The one-contact bound of each mode (contacts = 1), and the mode alone in the law.
struct ModeCase {
  const char* name;
  const char* toml;
  Mode mode;
};

class OneContact : public ::testing::TestWithParam<ModeCase> {};

TEST_P(OneContact, StableJustBelowTheBoundUnstableJustAbove) {
  const ModeCase m = GetParam();
  const Params p = parse_deck(m.toml, "<test deck>");
  const ContactParams& c = p.contact;
  HookeLaw law = law_of(p);
  double bound;
  if (m.mode == Mode::normal) {
    law.mu = 0.0;  // the normal mode alone
    bound = stability_dt(c.k_n, c.eta_n, 0.0, 0.0, 0.0, c.rotation, 1.0);
  } else {
    // the tangential mode alone: its one-contact bound (the normal one is larger here)
    bound = damped_mode_dt(6.0 * c.k_t, 6.0 * c.eta_t);
    ASSERT_EQ(bound, stability_dt(c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu, c.rotation, 1.0));
  }
  EXPECT_LT(growth(law, 0.98 * bound, m.mode), 1e-3) << m.name << ": bound " << bound;
  EXPECT_GT(growth(law, 1.02 * bound, m.mode), 1e3) << m.name << ": bound " << bound;
  // the deck's bound is the packing's: 6 contacts per disk
  EXPECT_DOUBLE_EQ(p.run.dt_max, stability_dt(c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu, c.rotation, 6.0));
}

INSTANTIATE_TEST_SUITE_P(
    Modes, OneContact,
    ::testing::Values(ModeCase{"normal", "", Mode::normal},
                      ModeCase{"tangential", "[contact]\nmu = 10\n", Mode::tangential},
                      ModeCase{"tangential_dashpot_only",  // issue 26's deck
                               "[contact]\netat_over_etan = 10\nkt_over_kn = 0\nmu = 10\n[run]\ndt = 0.1\n",
                               Mode::tangential},
                      ModeCase{"stiff_tangential", "[contact]\nkt_over_kn = 4\netat_over_etan = 0.5\nmu = 10\n",
                               Mode::tangential}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(StabilityBound, IsTheSmallerModeWithTheGershgorinFactor) {
  const double k = 0.3, eta = 0.1;
  // normal: w^2 = 6 * 2 k, c = 6 * 2 eta; tangential with spins: w^2 = 6 * 6 k_t, c = 6 * 6 eta_t
  const double normal = 4.0 / (12 * eta + std::sqrt(144 * eta * eta + 4 * 12 * k));
  const double tangential = 4.0 / (36 * eta + std::sqrt(1296 * eta * eta + 4 * 36 * k));
  EXPECT_DOUBLE_EQ(stability_dt(k, eta, k, eta, 0.5, true), std::min(normal, tangential));
  EXPECT_DOUBLE_EQ(stability_dt(k, eta, k, eta, 0.0, true), normal);  // frictionless: no tangential mode
  EXPECT_DOUBLE_EQ(stability_dt(k, eta, 0.0, 0.0, 0.5, true), normal);
  // the form 2 (sqrt(1 + zeta^2) - zeta) / w
  const double w = std::sqrt(12 * k), zeta = 12 * eta / (2 * w);
  EXPECT_NEAR(normal, 2 * (std::sqrt(1 + zeta * zeta) - zeta) / w, 1e-14);
  // without spins the tangential inverse mass is 2, as the normal one
  EXPECT_DOUBLE_EQ(stability_dt(k, eta, k, eta, 0.5, false), normal);
  // a pure dashpot: dt < 2 / c
  EXPECT_DOUBLE_EQ(stability_dt(k, eta, 0.0, 1.0, 0.5, true), 2.0 / 36.0);
}

TEST(StabilityBound, TheDecksOfIssue26) {
  EXPECT_NEAR(parse_deck("", "d").run.dt_max, 1.3164, 1e-4);  // the tangential mode (was 1.867)
  const Params p = parse_deck("[contact]\netat_over_etan = 10\nkt_over_kn = 0\nmu = 10\n[run]\ndt = 0.1\n", "d");
  EXPECT_NEAR(p.run.dt_max, 2.0 / (36 * p.contact.eta_t), 1e-12);  // ~0.218: dt = 1.86 is refused
  EXPECT_THROW(parse_deck("[contact]\netat_over_etan = 10\nkt_over_kn = 0\nmu = 10\n[run]\ndt = 1.86\n", "d"),
               DeckError);
}

// The watchdog's law on readings: each bound stops with a message naming the quantity, its value,
// the bound, the step and the strain, and the dt bound; readings inside every bound pass.
Health healthy(const Params& p) {
  Health h;
  h.step = 1234;
  h.strain = 0.5;
  h.budget = 1.0;
  h.residual = 0.01;
  h.overlap = 0.05;
  h.temperature = 1e-5;
  h.pressure = 0.03 * p.contact.k_n;
  return h;
}

std::string stop_message(const Health& h, const Params& p) {
  try {
    check_health(h, p);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

TEST(Watchdog, EachBoundStopsNamingTheQuantity) {
  const Params p = parse_deck("", "d");
  const double kn = p.contact.k_n, ds = p.system.d_small;
  EXPECT_EQ(stop_message(healthy(p), p), "");
  struct Bad {
    const char* quantity;
    void (*spoil)(Health&, double kn, double ds);
  };
  const Bad bad[] = {
      {"temperature T = ", [](Health& h, double k, double d) { h.temperature = 11 * k * d * d; }},
      {"pressure p / k_n = ", [](Health& h, double k, double) { h.pressure = 1.5 * k; }},
      {"energy residual = ", [](Health& h, double, double) { h.residual = -0.3; }},
      {"largest overlap = ", [](Health& h, double, double d) { h.overlap = 1.01 * d; }},
      {"temperature T = ", [](Health& h, double, double) { h.temperature = std::nan(""); }},
  };
  for (const Bad& b : bad) {
    Health h = healthy(p);
    b.spoil(h, kn, ds);
    const std::string m = stop_message(h, p);
    EXPECT_NE(m.find(b.quantity), std::string::npos) << m;
    EXPECT_NE(m.find("bound"), std::string::npos) << m;
    EXPECT_NE(m.find("at step 1234 (strain 0.5)"), std::string::npos) << m;
    EXPECT_NE(m.find("run.dt"), std::string::npos) << m;
    EXPECT_NE(m.find(fmt::format("dt_max = {:.6g}", p.run.dt_max)), std::string::npos) << m;
  }
  // without the energy budget the residual is not checked; a start beyond the overlap bound
  // raises it to the start's overlap
  Health h = healthy(p);
  h.residual = 5.0;
  h.budget_kept = false;
  EXPECT_EQ(stop_message(h, p), "");
  h = healthy(p);
  h.overlap0 = 1.05 * ds;
  h.overlap = 1.04 * ds;
  EXPECT_EQ(stop_message(h, p), "");
  h.overlap = 1.06 * ds;
  EXPECT_NE(stop_message(h, p).find("raised to the start's largest overlap"), std::string::npos);
}
}  // namespace
