// The rules between keys of [system], [contact], [shear], [run], [output] and [spectrum], and
// the checks of the derived tables ([theory]: rules_theory.cpp). Each failure names the key to
// blame, its value and what is allowed, like the range checks of the key tables.
#include "deck/rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "core/constants.hpp"
#include "core/spectrum_grid.hpp"
#include "deck/deck.hpp"
#include "physics/hertz_parameters.hpp"
#include "physics/packing.hpp"
#include "physics/spring_dashpot.hpp"

namespace sheardem::deck {

namespace {

// Derived step counts above this are surely a unit mistake, and stay exact in a double.
constexpr double kMaxDerivedSteps = 1e13;

// A derived value that overflowed or vanished means the inputs are far outside physical use.
void require_positive_finite(const Section& s, std::string_view blamed_key, std::string_view name, double value) {
  if (!(std::isfinite(value) && value > 0))
    s.fail(blamed_key, fmt::format("gives derived {} = {}, not a positive finite number", name, value),
           "values that keep the derived quantities finite");
}

}  // namespace

void system_rules(const Section& s, Params& p) {
  SystemParams& y = p.system;
  if (y.n_particles % 2 != 0)
    s.fail("n_particles", "must be even (a 50:50 mixture of small and large disks)",
           "even, 4 <= n_particles <= 100000000");
  // Mean diameter d_m = (d_small + d_large) / 2 = 1 is the length unit.
  const Diameters d = bidisperse_diameters(y.diameter_ratio);
  y.d_small = d.small;
  y.d_large = d.large;
  y.box_length = square_box_length(y.n_particles, d, y.phi);
}

void contact_rules(const Section& s, Params& p) {
  ContactParams& c = p.contact;
  // The normal spring is given either as (e_n, t_m) or as (k_n, eta_n), never mixed.
  const char* pairs = "either e_n and/or t_m, or both k_n and eta_n";
  for (auto stiff : {"k_n", "eta_n"})
    for (auto resti : {"e_n", "t_m"})
      if (s.has(stiff) && s.has(resti)) s.contradiction(stiff, resti, pairs);
  if (s.has("k_n") != s.has("eta_n")) {
    const bool no_eta = !s.has("eta_n");
    s.fail(no_eta ? "eta_n" : "k_n",
           no_eta ? "missing eta_n: k_n and eta_n go together" : "missing k_n: k_n and eta_n go together",
           pairs);
  }

  c.given_stiffness = s.has("k_n");
  if (c.given_stiffness) {
    // Underdamped: the contact must rebound, else e_n = 0 and t_m has no collision meaning.
    const double ratio = damping_ratio(c.k_n, c.eta_n);
    if (!(ratio > 1.0))
      s.fail("eta_n", fmt::format("overdamped contact with k_n = {}: 2 k_n / eta_n^2 = {} must be > 1",
                                  c.k_n, ratio),
             fmt::format("0 < eta_n < sqrt(2 k_n) = {}", std::sqrt(2.0 * c.k_n)));
    c.t_m = c.eta_n / c.k_n;
    c.e_n = restitution_from_stiffness(c.k_n, c.eta_n);
    require_positive_finite(s, "eta_n", "t_m", c.t_m);
  } else {
    std::tie(c.k_n, c.eta_n) = stiffness_from_restitution(c.e_n, c.t_m);
    require_positive_finite(s, s.has("t_m") ? "t_m" : "e_n", "k_n", c.k_n);
    require_positive_finite(s, s.has("t_m") ? "t_m" : "e_n", "eta_n", c.eta_n);
  }
  c.k_t = c.kt_over_kn * c.k_n;
  c.eta_t = c.etat_over_etan * c.eta_n;
  // Hertz-Mindlin (physics/hertz_parameters.hpp): k_n at the reference overlap, Tsuji's alpha of e_n
  if (c.law != "hertz") {
    if (s.has("hertz_overlap"))
      s.fail("hertz_overlap", fmt::format("is used by law = \"hertz\" only (law = \"{}\")", c.law),
             "law = \"hertz\" with hertz_overlap, or no hertz_overlap");
    return;
  }
  c.k_hertz = hertz_constant(c.k_n, c.hertz_overlap);
  c.alpha_tsuji = tsuji_alpha(c.e_n);
  require_positive_finite(s, "hertz_overlap", "k_hertz", c.k_hertz);
}

void run_rules(const Section& s, const Section& shear, Params& p) {
  RunParams& r = p.run;
  const ContactParams& c = p.contact;
  const double rate = p.shear.rate;
  r.dt_max = c.law == "hertz" ? hertz_stability_dt(c.k_hertz, tsuji_damping(c.alpha_tsuji, c.k_hertz), c.kt_over_kn,
                                                   c.etat_over_etan, c.mu, c.rotation, p.system.d_small,
                                                   p.system.d_large)
                               : stability_dt(c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu, c.rotation);
  if (!(std::isfinite(r.dt_max) && r.dt_max > 0))
    throw DeckError(fmt::format("{}: [contact]: the stability bound dt_max = {} is not a positive "
                                "finite number; check k_n, eta_n, kt_over_kn",
                                s.where("dt"), r.dt_max),
                    "contact.k_n");
  if (r.dt > r.dt_max)
    s.fail("dt", fmt::format("above the stability bound dt_max = {} (in t_m) of this contact model", r.dt_max),
           fmt::format("0 < dt <= {}", r.dt_max));
  if (r.steps > 0) {
    if (s.has("strain")) s.contradiction("steps", "strain", "either run.strain or run.steps > 0");
    r.given_steps = true;
    r.strain = rate * r.dt * static_cast<double>(r.steps);  // the strain this run reaches
  } else if (rate == 0) {
    shear.fail("rate", "shear.rate = 0 needs run.steps (no strain to reach)", "run.steps > 0");
  } else if (r.strain > 0) {
    // The relative slack keeps rounding (2 / (2.5e-3 * 4e-3) = 200000.00000000003) from adding a step.
    const double steps = std::ceil(r.strain / (rate * r.dt) * (1 - kDerivedTolerance));
    if (!(steps <= kMaxDerivedSteps))
      s.fail("strain", fmt::format("needs {} steps at rate {} and dt {}, more than {}", steps, rate,
                                   r.dt, kMaxDerivedSteps),
             "strain / (rate * dt) <= 1e13");
    r.steps = static_cast<std::int64_t>(steps);
  }
}

void output_rules(const Section&, Params& p) {
  OutputParams& o = p.output;
  const std::int64_t steps = p.run.steps;
  if (o.timeseries_every == 0) o.timeseries_every = std::max<std::int64_t>(1, steps / 2000);
  if (o.checkpoint_every == 0) o.checkpoint_every = std::max<std::int64_t>(1, steps / 10);
}

// [spectrum]: the E(k) sampling of the spectrum stage (docs/spectrum.md). grid or k_max (not
// both): grid = 2 ceil(k_max L / (2 pi)). every = 0: ~100 samples in the strain window.
void spectrum_rules(const Section& s, Params& p) {
  SpectrumParams& q = p.spectrum;
  if (s.has("grid") && s.has("k_max")) s.contradiction("grid", "k_max", "either grid or k_max");
  if (q.grid % 2 != 0) s.fail("grid", "must be even", fmt::format("an even integer in [4, {}]", spectrum::kMaxGrid));
  if (s.has("k_max")) {
    const double k_max = s.real("k_max", 0, above(0));
    const double n = spectrum::grid_for_k_max(k_max, p.system.box_length);
    if (!(n <= spectrum::kMaxGrid))
      s.fail("k_max", fmt::format("needs a grid of {} > {} points per axis", n, spectrum::kMaxGrid),
             fmt::format("k_max <= {} (2 pi / L)", spectrum::kMaxGrid / 2));
    q.grid = std::max<std::int64_t>(4, static_cast<std::int64_t>(n));
  }
  if (q.band_edges.size() != 2 || !(q.band_edges[0] < q.band_edges[1]))
    s.fail("band_edges", "must be two increasing wave numbers (k d_m)",
           "[e0, e1] with 0 < e0 < e1 (default [0.5, 1.5])");
  if (q.strain_max < q.strain_min)
    s.fail("strain_max", fmt::format("below strain_min = {}", q.strain_min), "strain_max >= strain_min");
  if (q.every == 0) {
    const double per_strain = p.shear.rate > 0 ? 1.0 / (p.shear.rate * p.run.dt) : 0.0;
    const double window = p.shear.rate > 0 ? (q.strain_max - q.strain_min) * per_strain
                                           : static_cast<double>(p.run.steps);
    q.every = std::max<std::int64_t>(1, std::llround(std::min(window / 100.0, 1e12)));
  }
}

void check_derived_tables(const Context& ctx, const toml::table& root, const Params& p) {
  for (const SectionKeys& t : key_tables()) {
    if (t.derived.empty()) continue;
    const Section d = derived_section(ctx, section(ctx, root, t.name));
    for (const DerivedKey& k : t.derived) {
      if (!d.has(k.name)) continue;
      const double given = d.real(k.name, 0, Range{});
      const double computed = k.value(p);
      const double scale = std::max(std::abs(given), std::abs(computed));
      if (std::abs(given - computed) > kDerivedTolerance * scale)
        d.fail(k.name,
               fmt::format("derived value {} = {} does not match {} computed from the inputs",
                           d.path(k.name), given, computed),
               "the computed value (delete the derived table after editing inputs)");
    }
  }
}

}  // namespace sheardem::deck
