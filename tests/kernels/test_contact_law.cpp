// The contact law alone, on two disks: the contract of every law (physics/contact_law.hpp: +0 for a
// separated pair without a spring, i-j symmetry bit for bit, nothing beyond the reach), then the
// paper's law: restitution and duration of a head-on collision, the Coulomb cap, and action =
// reaction for the tangential force and the torques.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <string>
#include <vector>

#include "physics/contact_law.hpp"
#include "physics/hertz_law.hpp"
#include "physics/hertz_parameters.hpp"

namespace {
using sheardem::ContactInput;
using sheardem::ContactOutput;
using sheardem::HertzLaw;
using sheardem::HookeLaw;

// k_n = eta_n = 0.02545..., the paper's values for e_n = 0.7, t_m = 1 (m = 1, m_eff = 1/2)
double paper_kn() {
  const double a = std::pow(M_PI / std::log(0.7), 2) + 1.0;
  return 2.0 / a;
}

// ---- the contract, for every law ----

// The laws under test, each in the variants a deck can give (frictional, frictionless, no
// tangential spring, no dashpots).
template <class Law>
std::vector<Law> variants();
template <>
std::vector<HookeLaw> variants<HookeLaw>() {
  const double k = paper_kn();
  return {HookeLaw{k, k, k, k, 0.5}, HookeLaw{k, k, k, k, 0.0}, HookeLaw{k, k, 0.0, k, 0.5},
          HookeLaw{k, 0.0, 2 * k, 0.0, 1.0}};
}
template <>
std::vector<HertzLaw> variants<HertzLaw>() {
  const double kh = sheardem::hertz_constant(paper_kn(), 0.01), c = sheardem::tsuji_damping(sheardem::tsuji_alpha(0.7), kh);
  return {HertzLaw{kh, c, 1.0, 1.0, 0.5}, HertzLaw{kh, c, 1.0, 1.0, 0.0}, HertzLaw{kh, c, 0.0, 1.0, 0.5},
          HertzLaw{kh, 0.0, 2.0, 0.0, 1.0}};
}

// A random pair: radii of the bidisperse range, velocities and spins of a fast sheared packing, a
// spring in the tangent plane (or none), and the distance between the centres r.
ContactInput random_pair(std::mt19937_64& g, double r, bool spring) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), rad(0.4, 0.6), angle(0.0, 2 * M_PI);
  ContactInput in{};
  const double a = angle(g);
  in.dx = r * std::cos(a);
  in.dy = r * std::sin(a);
  in.ri = rad(g);
  in.rj = rad(g);
  in.dvx = 0.1 * u(g);
  in.dvy = 0.1 * u(g);
  in.wi = 0.2 * u(g);
  in.wj = 0.2 * u(g);
  if (spring) {  // along the tangent: s = c (-n_y, n_x)
    const double c = 1e-3 * u(g);
    in.sx = -c * std::sin(a);
    in.sy = c * std::cos(a);
  }
  return in;
}

// The pair moved along its direction to the distance r; with at_least, then nudged out until
// dx^2 + dy^2 >= r^2 as the laws compute it (r itself may round to just inside).
void place(ContactInput& in, double r, bool at_least = false) {
  const double len = std::hypot(in.dx, in.dy);
  in.dx *= r / len;
  in.dy *= r / len;
  while (at_least && in.dx * in.dx + in.dy * in.dy < r * r) {
    in.dx = std::nextafter(in.dx, in.dx > 0 ? 2 * r : -2 * r);
    in.dy = std::nextafter(in.dy, in.dy > 0 ? 2 * r : -2 * r);
  }
}

std::string what(const ContactInput& in) {
  return "pair dx " + std::to_string(in.dx) + " dy " + std::to_string(in.dy) + " ri " + std::to_string(in.ri) +
         " rj " + std::to_string(in.rj);
}

template <class Law>
class LawContract : public ::testing::Test {};
using Laws = ::testing::Types<HookeLaw, HertzLaw>;
TYPED_TEST_SUITE(LawContract, Laws);

// (b) Separated (at the reach or beyond) with no spring: +0.0 in every output of the table, every
// bool false, whatever the velocities, spins and dt.
TYPED_TEST(LawContract, SeparatedWithoutSpringGivesPositiveZeroEverywhere) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> beyond(0.0, 0.5), dt(0.0, 0.05);
  for (const auto& law : variants<TypeParam>()) {
    for (int n = 0; n < 2000; ++n) {
      ContactInput in = random_pair(g, 1.0, false);
      const double gap = n % 4 == 0 ? 0.0 : beyond(g);
      place(in, law.reach(in.ri, in.rj) * (1 + gap), true);  // (gap 0: at the reach, the first distance apart)
      if (n % 2 == 1) in.sx = in.sy = -0.0;  // a cleared spring may be -0: still no spring
      const ContactOutput out = law.evaluate(in, dt(g));
#define SHEARDEM_EXPECT_ZERO(member, type, role, slot)                                                  \
  if constexpr (std::is_same<type, bool>::value) {                                                     \
    EXPECT_FALSE(out.member) << #member << ", " << what(in);                                           \
  } else {                                                                                             \
    EXPECT_TRUE(out.member == 0.0 && !std::signbit(out.member)) << #member << " = " << out.member << ", " \
                                                                << what(in);                           \
  }
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_EXPECT_ZERO)
#undef SHEARDEM_EXPECT_ZERO
    }
  }
}

// (d) i and j swapped, the spring negated: forces and springs negate, the torques swap, every
// other output is the same, bit for bit (touching or not, sticking or sliding, with and without a
// spring).
TYPED_TEST(LawContract, SwappingTheDisksIsNewtonsThirdLawBitForBit) {
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> depth(-0.05, 0.2);
  int touching = 0, sliding = 0;
  for (const auto& law : variants<TypeParam>()) {
    for (int n = 0; n < 2000; ++n) {
      ContactInput ij = random_pair(g, 1.0, n % 3 != 0);
      place(ij, law.reach(ij.ri, ij.rj) * (1 - depth(g)));
      const ContactInput ji{-ij.dx, -ij.dy, ij.rj, ij.ri, -ij.dvx, -ij.dvy, ij.wj, ij.wi, -ij.sx, -ij.sy};
      const ContactOutput a = law.evaluate(ij, 4e-3), b = law.evaluate(ji, 4e-3);
      touching += a.touching;
      sliding += a.sliding;
      EXPECT_EQ(a.ti, b.tj) << what(ij);
      EXPECT_EQ(a.tj, b.ti) << what(ij);
#define SHEARDEM_EXPECT_SYMMETRIC(member, type, role, slot) SHEARDEM_SYMMETRIC_##role(member)
#define SHEARDEM_SYMMETRIC_force(m) EXPECT_EQ(a.m, -b.m) << #m << ", " << what(ij);
#define SHEARDEM_SYMMETRIC_spring(m) EXPECT_EQ(a.m, -b.m) << #m << ", " << what(ij);
#define SHEARDEM_SYMMETRIC_torque(m)
#define SHEARDEM_SYMMETRIC_state(m) EXPECT_EQ(a.m, b.m) << #m << ", " << what(ij);
#define SHEARDEM_SYMMETRIC_budget(m) EXPECT_EQ(a.m, b.m) << #m << ", " << what(ij);
#define SHEARDEM_SYMMETRIC_instant(m) EXPECT_EQ(a.m, b.m) << #m << ", " << what(ij);
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_EXPECT_SYMMETRIC)
#undef SHEARDEM_EXPECT_SYMMETRIC
    }
  }
  EXPECT_GT(touching, 1000);  // both cases seen
  EXPECT_GT(sliding, 100);
}

// Modelled<Law, false, ...> (a scene without friction) calls evaluate<false>, the law without its
// tangential part: for a law that has no frictional part it must give the same bits in every
// output, touching or not (the pair has no spring then), and +0 when separated.
TYPED_TEST(LawContract, WithoutTheTangentialPartAFrictionlessLawIsTheSameBitForBit) {
  std::mt19937_64 g(14);
  std::uniform_real_distribution<double> depth(-0.3, 0.2);
  int frictionless = 0;
  for (const auto& law : variants<TypeParam>()) {
    if (law.frictional()) continue;
    ++frictionless;
    for (int n = 0; n < 2000; ++n) {
      ContactInput in = random_pair(g, 1.0, false);
      place(in, law.reach(in.ri, in.rj) * (1 - depth(g)));
      const ContactOutput whole = law.evaluate(in, 4e-3), cut = law.template evaluate<false>(in, 4e-3);
#define SHEARDEM_EXPECT_SAME(member, type, role, slot)                                                      \
  if constexpr (std::is_same<type, bool>::value) {                                                         \
    EXPECT_EQ(whole.member, cut.member) << #member << ", " << what(in);                                    \
  } else {                                                                                                 \
    EXPECT_EQ(std::signbit(whole.member), std::signbit(cut.member)) << #member << ", " << what(in);         \
    EXPECT_EQ(whole.member, cut.member) << #member << ", " << what(in);                                    \
  }
      SHEARDEM_PAIR_OUTPUTS(SHEARDEM_EXPECT_SAME)
#undef SHEARDEM_EXPECT_SAME
    }
  }
  EXPECT_GT(frictionless, 0);
}

// (c) Nothing acts beyond the reach: on a ray of distances through it (no spring), a pair is
// touching exactly below it, and every output is zero at and beyond it.
TYPED_TEST(LawContract, ActsUpToItsReachAndNotBeyond) {
  std::mt19937_64 g(13);
  for (const auto& law : variants<TypeParam>()) {
    for (int n = 0; n < 200; ++n) {
      const ContactInput unit = random_pair(g, 1.0, false);  // (the direction)
      const double reach = law.reach(unit.ri, unit.rj);
      for (double f : {0.5, 0.9, 0.999, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 1.01, 2.0}) {
        ContactInput in = unit;
        place(in, reach * f);
        const bool inside = in.dx * in.dx + in.dy * in.dy < reach * reach;
        const ContactOutput out = law.evaluate(in, 4e-3);
        EXPECT_EQ(out.touching, inside) << "r / reach " << std::hypot(in.dx, in.dy) / reach << ", " << what(in);
        if (inside && f < 1.0) {
          EXPECT_GT(std::fabs(out.fn), 0.0) << what(in);
        }
        if (!inside) {
          EXPECT_EQ(std::fabs(out.fx) + std::fabs(out.fy) + std::fabs(out.ti), 0.0) << what(in);
        }
      }
    }
  }
}

// ---- the paper's law ----

// Integrate two equal disks (m = 1) along x through a head-on collision with velocity Verlet
// (forces from half-step velocities, as the simulator does); returns (restitution, duration).
std::pair<double, double> head_on(const HookeLaw& law, double dt) {
  double x1 = -0.5005, x2 = 0.5005, v1 = 0.01, v2 = -0.01;  // d = 1, starts just apart
  double f1 = 0, f2 = 0, t_in = -1, t_out = -1, t = 0;
  for (int step = 0; step < 10000000; ++step) {
    v1 += 0.5 * dt * f1;
    v2 += 0.5 * dt * f2;
    x1 += v1 * dt;
    x2 += v2 * dt;
    t += dt;
    ContactInput in{x1 - x2, 0.0, 0.5, 0.5, v1 - v2, 0.0, 0.0, 0.0, 0.0, 0.0};
    const auto out = law.evaluate(in, dt);
    f1 = out.touching ? out.fx : 0.0;
    f2 = -f1;
    if (out.touching && t_in < 0) t_in = t;
    if (!out.touching && t_in >= 0) {
      t_out = t;
      break;
    }
    v1 += 0.5 * dt * f1;
    v2 += 0.5 * dt * f2;
  }
  return {(v2 - v1) / 0.02, t_out - t_in};
}

TEST(HookeLaw, HeadOnRestitutionAndDuration) {
  const double k = paper_kn();
  const HookeLaw law{k, k, k, k, 0.5};
  const auto [e, tc] = head_on(law, 4e-3);
  EXPECT_NEAR(e, 0.7, 1e-3);
  // duration pi / sqrt(2k/m - (eta/m)^2) of the damped oscillator with m_eff = 1/2
  const double omega = std::sqrt(2.0 * k - k * k);
  EXPECT_NEAR(tc, M_PI / omega, 2 * 4e-3);
}

TEST(HookeLaw, CoulombCapAndSliding) {
  const double k = paper_kn();
  const HookeLaw law{k, k, k, k, 0.5};
  // overlapping pair (xi = 0.01), large tangential velocity: must slide at |f_t| = mu |f_n|
  ContactInput in{0.99, 0.0, 0.5, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  const auto out = law.evaluate(in, 4e-3);
  ASSERT_TRUE(out.touching);
  EXPECT_TRUE(out.sliding);
  const double ft = std::abs(out.fy);
  EXPECT_NEAR(ft, 0.5 * std::abs(out.fn), 1e-15);
  EXPECT_LT(out.fy, 0.0);  // opposes the relative sliding velocity of i (+y)
  // spring reset: -k s - eta v_t reproduces the capped force
  EXPECT_NEAR(-k * out.sy - k * 1.0, out.fy, 1e-15);
  // small tangential velocity: sticks, f_t = -k s - eta v_t
  ContactInput stick = in;
  stick.dvy = 1e-4;
  const auto o2 = law.evaluate(stick, 4e-3);
  EXPECT_FALSE(o2.sliding);
  EXPECT_NEAR(o2.fy, -k * (1e-4 * 4e-3) - k * 1e-4, 1e-18);
}

TEST(HookeLaw, ActionReactionAndTorques) {
  const double k = paper_kn();
  const HookeLaw law{k, k, k, k, 0.5};
  ContactInput ij{0.6, 0.7, 0.45, 0.55, 0.003, -0.002, 0.01, -0.02, 1e-4, -2e-4};
  // project the spring onto the tangent so both sides start from the same contact state
  const double r = std::hypot(ij.dx, ij.dy), nx = ij.dx / r, ny = ij.dy / r;
  const double sn = ij.sx * nx + ij.sy * ny;
  ij.sx -= sn * nx;
  ij.sy -= sn * ny;
  ContactInput ji{-ij.dx, -ij.dy, ij.rj, ij.ri, -ij.dvx, -ij.dvy, ij.wj, ij.wi, -ij.sx, -ij.sy};
  const auto a = law.evaluate(ij, 4e-3), b = law.evaluate(ji, 4e-3);
  ASSERT_TRUE(a.touching);
  EXPECT_EQ(a.fx, -b.fx);  // bitwise: after a reordering the other disk may own the pair
  EXPECT_EQ(a.fy, -b.fy);
  EXPECT_EQ(a.sx, -b.sx);
  EXPECT_EQ(a.sy, -b.sy);
  // torques r_i (n x f_t) on both disks: same sign, in the ratio of the radii
  EXPECT_NEAR(a.ti / ij.ri, b.ti / ij.rj, 1e-15);
  EXPECT_NE(a.ti, 0.0);
}

// Oblique collision of two free disks (translation and rotation integrated): the kinetic energy
// lost equals the dissipation the law reports; a grazing impact slides, a steep one sticks.
struct Oblique {
  double energy_lost, dissipated, slid_fraction, spin1, spin2;
};

Oblique oblique(double vt, double dt) {
  const double k = paper_kn();
  const HookeLaw law{k, k, k, k, 0.5};
  const double r = 0.5, inertia = 1.0 / 8.0;  // m = 1, d = 1
  double x1 = -0.5001, y1 = 0, x2 = 0.5001, y2 = 0;
  double u1 = 0.01, v1 = vt, u2 = -0.01, v2 = -vt, w1 = 0, w2 = 0;
  double f1x = 0, f1y = 0, t1 = 0, t2 = 0, sx = 0, sy = 0, diss = 0;
  const double e0 = 0.5 * (u1 * u1 + v1 * v1 + u2 * u2 + v2 * v2) + 0.5 * inertia * (w1 * w1 + w2 * w2);
  bool started = false;
  int steps = 0, slid = 0;
  for (int s = 0; s < 10000000; ++s) {
    u1 += 0.5 * dt * f1x; v1 += 0.5 * dt * f1y; u2 -= 0.5 * dt * f1x; v2 -= 0.5 * dt * f1y;
    w1 += 0.5 * dt * t1 / inertia; w2 += 0.5 * dt * t2 / inertia;
    x1 += u1 * dt; y1 += v1 * dt; x2 += u2 * dt; y2 += v2 * dt;
    ContactInput in{x1 - x2, y1 - y2, r, r, u1 - u2, v1 - v2, w1, w2, sx, sy};
    const auto o = law.evaluate(in, dt);
    sx = o.sx; sy = o.sy;
    diss += o.diss_normal + o.diss_tangential;
    f1x = o.fx; f1y = o.fy; t1 = o.ti; t2 = o.ti;  // equal radii: equal torques
    if (o.touching) { started = true; ++steps; slid += o.sliding ? 1 : 0; }
    u1 += 0.5 * dt * f1x; v1 += 0.5 * dt * f1y; u2 -= 0.5 * dt * f1x; v2 -= 0.5 * dt * f1y;
    w1 += 0.5 * dt * t1 / inertia; w2 += 0.5 * dt * t2 / inertia;
    if (started && !o.touching) break;
  }
  const double e1 = 0.5 * (u1 * u1 + v1 * v1 + u2 * u2 + v2 * v2) + 0.5 * inertia * (w1 * w1 + w2 * w2);
  return {e0 - e1, diss, double(slid) / steps, w1, w2};
}

TEST(HookeLaw, ObliqueCollisionsStickOrSlideAndConserveEnergy) {
  const Oblique grazing = oblique(0.05, 4e-3), steep = oblique(1e-4, 4e-3);
  EXPECT_GT(grazing.slid_fraction, 0.5);
  EXPECT_LT(steep.slid_fraction, 0.2);
  for (const auto& c : {grazing, steep}) {
    EXPECT_GT(c.energy_lost, 0.0);
    EXPECT_NEAR(c.dissipated, c.energy_lost, 1e-3 * c.energy_lost);
    EXPECT_NE(c.spin1, 0.0);
    EXPECT_EQ(c.spin1, c.spin2);  // equal and same-signed: both disks roll the same way
  }
}

TEST(HookeLaw, FrictionlessHasNoTangentialForce) {
  const double k = paper_kn();
  const HookeLaw law{k, k, k, k, 0.0};
  ContactInput in{0.99, 0.0, 0.5, 0.5, 0.0, 1.0, 0.3, 0.3, 0.0, 0.0};
  const auto out = law.evaluate(in, 4e-3);
  EXPECT_EQ(out.fy, 0.0);
  EXPECT_EQ(out.ti, 0.0);
}
}  // namespace

// ---- the Hertz-Mindlin law (physics/hertz_law.hpp) ----
namespace {
// Two disks (radii 0.4 and 0.6, m = 1) through a head-on collision without damping, velocity
// Verlet as the simulator: the contact time of the closed form (tests/physics/test_hertz_collision
// has the derivation), restitution 1, and kinetic + the law's elastic energy (2/5) k a xi^2
// conserved at every step to the integrator's O(dt^2).
TEST(HertzLaw, UndampedCollisionConservesTheLawsEnergyAndTakesTheHertzTime) {
  const HertzLaw law{0.5, 0.0, 1.0, 0.0, 0.5};
  const double ri = 0.4, rj = 0.6, R = ri * rj / (ri + rj), v = 0.01, dt = 2e-3;
  double x1 = -0.5005, x2 = 0.5005, v1 = 0.5 * v, v2 = -0.5 * v, f1 = 0, t = 0, t_in = -1, worst = 0;
  const double e0 = 0.25 * v * v;
  for (int step = 0; step < 10000000; ++step) {
    v1 += 0.5 * dt * f1;
    v2 -= 0.5 * dt * f1;
    x1 += v1 * dt;
    x2 += v2 * dt;
    t += dt;
    const auto out = law.evaluate(ContactInput{x1 - x2, 0.0, ri, rj, v1 - v2, 0.0, 0.0, 0.0, 0.0, 0.0}, dt);
    f1 = out.fx;
    v1 += 0.5 * dt * f1;
    v2 -= 0.5 * dt * f1;
    if (out.touching && t_in < 0) t_in = t;
    const double e = 0.5 * (v1 * v1 + v2 * v2) + out.elastic_normal;
    worst = std::max(worst, std::fabs(e - e0) / e0);
    if (!out.touching && t_in >= 0) break;
  }
  const double K = law.k_hertz * std::sqrt(R), xi_max = std::pow(5.0 * 0.5 * v * v / (4.0 * K), 0.4);
  const double I = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  EXPECT_NEAR(t - t_in, 2.0 * I * xi_max / v, 2 * dt);
  EXPECT_NEAR(v2 - v1, v, 1e-6 * v);
  EXPECT_LT(worst, 1e-4);
}
}  // namespace
