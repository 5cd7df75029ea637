// The key tables, one per section: every deck key is declared here once (docs/deck.md is checked
// against these tables by tests/unit/test_deck_docs.cpp). A new key costs its Params member
// (params.hpp), one line here, its row in docs/deck.md, and code in rules.cpp only when it
// takes part in a rule between keys.
#include "deck/keys.hpp"

#include <fmt/format.h>

#include <iterator>
#include <type_traits>
#include <utility>

namespace sheardem::deck {

std::string Range::text(std::string_view key) const {
  if (lo > -kInf && hi < kInf)
    return fmt::format("{} {} {} {} {}", lo, lo_open ? "<" : "<=", key, hi_open ? "<" : "<=", hi);
  if (lo > -kInf) return fmt::format("{} {} {}", key, lo_open ? ">" : ">=", lo);
  if (hi < kInf) return fmt::format("{} {} {}", key, hi_open ? "<" : "<=", hi);
  return fmt::format("any finite {}", key);
}

std::string_view type_name(Type t) {
  switch (t) {
    case Type::integer: return "integer";
    case Type::real: return "float";
    case Type::boolean: return "bool";
    case Type::text: return "string";
    case Type::reals: return "array of floats";
  }
  return "";
}

namespace {

using When = bool (*)(const Params&);

// The table of one section whose values live in Params::*part: each call adds one key.
template <class S>
class Table {
 public:
  Table(S Params::*part, std::string_view name, std::string_view comment) : part_(part) {
    t_.name = name;
    t_.comment = comment;
  }

  Table& integer(std::string_view name, std::int64_t S::*m, Range r, std::string_view comment,
                 When when = nullptr) {
    return add(name, Type::integer, m, r, {}, comment, when);
  }
  // An unsigned member (the seed) read as a non-negative integer.
  Table& integer(std::string_view name, std::uint64_t S::*m, Range r, std::string_view comment) {
    Key k{name, Type::integer, r, {}, comment, {}, {}, nullptr};
    k.get = [part = part_, m](const Params& p) { return Value(static_cast<std::int64_t>((p.*part).*m)); };
    k.set = [part = part_, m](Params& p, Value v) {
      (p.*part).*m = static_cast<std::uint64_t>(std::get<std::int64_t>(v));
    };
    t_.keys.push_back(std::move(k));
    return *this;
  }
  Table& real(std::string_view name, double S::*m, Range r, std::string_view comment, When when = nullptr) {
    return add(name, Type::real, m, r, {}, comment, when);
  }
  Table& boolean(std::string_view name, bool S::*m, std::string_view comment) {
    return add(name, Type::boolean, m, {}, {}, comment, nullptr);
  }
  // `choices` empty: any non-empty string.
  Table& text(std::string_view name, std::string S::*m, std::vector<std::string_view> choices,
              std::string_view comment, When when = nullptr) {
    return add(name, Type::text, m, {}, std::move(choices), comment, when);
  }
  Table& reals(std::string_view name, std::vector<double> S::*m, Range each, std::string_view comment) {
    return add(name, Type::reals, m, each, {}, comment, nullptr);
  }
  // A key no Params member holds: read by the section's rules (rules.cpp) or by src/sweep/.
  Table& unstored(std::string_view name, Type type, Range r, std::string_view comment) {
    t_.keys.push_back(Key{name, type, r, {}, comment, {}, {}, nullptr});
    return *this;
  }

  template <class T>
  Table& derived(std::string_view name, T S::*m, std::string_view comment, When when = nullptr) {
    const Type type = std::is_same_v<T, double> ? Type::real : Type::integer;
    t_.derived.push_back(DerivedKey{
        name, type, comment,
        [part = part_, m](const Params& p) { return static_cast<double>((p.*part).*m); }, when});
    return *this;
  }

  SectionKeys done() { return std::move(t_); }

 private:
  template <class T>
  Table& add(std::string_view name, Type type, T S::*m, Range r, std::vector<std::string_view> choices,
             std::string_view comment, When when) {
    Key k{name, type, r, std::move(choices), comment, {}, {}, when};
    k.get = [part = part_, m](const Params& p) { return Value((p.*part).*m); };
    k.set = [part = part_, m](Params& p, Value v) { (p.*part).*m = std::get<T>(std::move(v)); };
    t_.keys.push_back(std::move(k));
    return *this;
  }

  S Params::*part_;
  SectionKeys t_;
};

// Which of two alternative inputs the resolved deck writes: the one the original deck gave.
bool restitution_given(const Params& p) { return !p.contact.given_stiffness; }
bool stiffness_given(const Params& p) { return p.contact.given_stiffness; }
bool strain_given(const Params& p) { return !p.run.given_steps; }
bool steps_given(const Params& p) { return p.run.given_steps; }
bool mu_c_given(const Params& p) { return p.theory.mu_c_from.empty(); }
bool mu_c_from_given(const Params& p) { return !p.theory.mu_c_from.empty(); }
bool closure_given(const Params& p) { return p.theory.closure == "given"; }
bool hertz_law(const Params& p) { return p.contact.law == "hertz"; }

constexpr std::string_view kRestitution = "normal restitution coefficient, 0 < e_n < 1";
constexpr std::string_view kTimeUnit = "time unit eta_n / k_n (everything else is in units of it)";
constexpr std::string_view kStiffness = "normal spring constant, in m / t_m^2";
constexpr std::string_view kDamping = "normal damping, in m / t_m";

SectionKeys system_keys() {
  using S = SystemParams;
  return Table<S>(&Params::system, "system", "the packing: N bidisperse disks in a periodic square box")
      .integer("n_particles", &S::n_particles, closed(4, 1e8), "N, even: N/2 small + N/2 large disks")
      .real("phi", &S::phi, open(0, 0.95), "area fraction sum(pi d_i^2 / 4) / L^2, 0 < phi < 0.95")
      .real("diameter_ratio", &S::diameter_ratio, closed(1, 3), "d_large / d_small, 1..3")
      .integer("seed", &S::seed, at_least(0), "initial positions (same on every backend)")
      .integer("relax_steps", &S::relax_steps, closed(0, 1e9), "max steepest-descent iterations removing initial overlaps")
      .real("relax_overlap", &S::relax_overlap, left_open(0, 0.5), "stop relaxing below this max overlap, in d_m")
      .derived("d_small", &S::d_small, "small diameter in d_m: 2 / (1 + diameter_ratio)")
      .derived("d_large", &S::d_large, "large diameter in d_m: diameter_ratio * d_small")
      .derived("box_length", &S::box_length, "L in d_m: sqrt(sum(pi d_i^2 / 4) / phi)")
      .done();
}

SectionKeys contact_keys() {
  using C = ContactParams;
  // The normal spring is (e_n, t_m) or (k_n, eta_n): the given pair is an input, the other derived.
  return Table<C>(&Params::contact, "contact", "contact law (linear or Hertz-Mindlin) with Coulomb friction; masses m = 1")
      .real("e_n", &C::e_n, open(0, 1), kRestitution, restitution_given)
      .real("t_m", &C::t_m, above(0), kTimeUnit, restitution_given)
      .real("k_n", &C::k_n, above(0), kStiffness, stiffness_given)
      .real("eta_n", &C::eta_n, above(0), kDamping, stiffness_given)
      .real("kt_over_kn", &C::kt_over_kn, closed(0, 10), "tangential / normal spring constant, 0..10")
      .real("etat_over_etan", &C::etat_over_etan, closed(0, 10), "tangential / normal damping, 0..10")
      .real("mu", &C::mu, closed(0, 10), "Coulomb friction coefficient, 0..10 (0: frictionless)")
      .boolean("rotation", &C::rotation, "integrate the disks' spins")
      .text("law", &C::law, {"hooke", "hertz"}, "\"hooke\" (linear spring-dashpot) or \"hertz\" (Hertz-Mindlin, Tsuji damping)")
      .real("hertz_overlap", &C::hertz_overlap, left_open(0, 0.5),
            "hertz: overlap in d_m at which two mean disks have the secant stiffness k_n", hertz_law)
      .derived("k_n", &C::k_n, kStiffness, restitution_given)
      .derived("eta_n", &C::eta_n, kDamping, restitution_given)
      .derived("e_n", &C::e_n, kRestitution, stiffness_given)
      .derived("t_m", &C::t_m, kTimeUnit, stiffness_given)
      .derived("k_t", &C::k_t, "tangential spring constant kt_over_kn * k_n, in m / t_m^2")
      .derived("eta_t", &C::eta_t, "tangential damping etat_over_etan * eta_n, in m / t_m")
      .derived("k_hertz", &C::k_hertz, "hertz: k_n / sqrt(hertz_overlap / 4), F_n = k_hertz sqrt(R_eff xi) xi", hertz_law)
      .derived("alpha_tsuji", &C::alpha_tsuji, "hertz: Tsuji's damping factor of e_n", hertz_law)
      .done();
}

SectionKeys shear_keys() {
  using S = ShearParams;
  return Table<S>(&Params::shear, "shear", "simple shear with Lees-Edwards boundaries")
      .real("rate", &S::rate, closed(0, 1), "shear rate gammadot in 1 / t_m, 0..1")
      .boolean("sllod", &S::sllod, "SLLOD term -gammadot * c_y in the x equation")
      .done();
}

SectionKeys run_keys() {
  using R = RunParams;
  return Table<R>(&Params::run, "run", "integration")
      .real("dt", &R::dt, above(0), "time step in t_m, 0 < dt <= dt_max")
      .real("strain", &R::strain, at_least(0), "total strain to reach", strain_given)
      .integer("steps", &R::steps, at_least(0), "number of steps", steps_given)
      .real("skin", &R::skin, closed(0.01, 2), "Verlet skin in d_m, 0.01..2")
      .integer("reorder_every", &R::reorder_every, at_least(0), "spatial reordering every this many neighbour rebuilds (0: never)")
      .real("progress_seconds", &R::progress_seconds, at_least(0), "seconds between progress lines on stderr (0: off)")
      .text("backend", &R::backend, {"default", "serial", "openmp", "cuda"}, "\"default\", \"serial\", \"openmp\" or \"cuda\"")
      .derived("dt_max", &R::dt_max, "stability bound on dt in t_m (docs/deck.md)")
      .derived("steps", &R::steps, "number of steps: ceil(strain / (rate * dt))", strain_given)
      .derived("strain", &R::strain, "strain reached: rate * dt * steps", steps_given)
      .done();
}

SectionKeys output_keys() {
  using O = OutputParams;
  return Table<O>(&Params::output, "output", "files written by the run")
      .text("dir", &O::dir, {}, "output folder")
      .integer("timeseries_every", &O::timeseries_every, at_least(0), "steps between time-series rows")
      .integer("snapshot_every", &O::snapshot_every, at_least(0), "steps between snapshots (0: none)")
      .reals("snapshot_strains", &O::snapshot_strains, at_least(0), "extra snapshots at these strains")
      .integer("checkpoint_every", &O::checkpoint_every, at_least(0), "steps between checkpoints")
      .boolean("energy_budget", &O::energy_budget, "accumulate shear work and dissipation every step")
      .done();
}

// [spectrum]: the E(k) sampling of the spectrum stage (docs/spectrum.md)
SectionKeys spectrum_keys() {
  using Q = SpectrumParams;
  return Table<Q>(&Params::spectrum, "spectrum", "E(k) of the nonaffine velocities (docs/spectrum.md)")
      .boolean("enabled", &Q::enabled, "sample E(k) during the run")
      .integer("grid", &Q::grid, closed(4, 4096), "k-grid points per axis (even)")
      .unstored("k_max", Type::real, above(0), "gives grid = 2 ceil(k_max L / (2 pi)); the resolved deck writes grid")
      .text("method", &Q::method, {"fast", "exact"}, "\"fast\" (NUFFT) or \"exact\" (direct sum)")
      .real("tolerance", &Q::tolerance, closed(1e-14, 1e-1), "requested relative error of the fast path")
      .real("strain_min", &Q::strain_min, at_least(0), "first strain sampled")
      .real("strain_max", &Q::strain_max, at_least(0), "last strain sampled")
      .integer("every", &Q::every, at_least(0), "steps between samples")
      .text("file", &Q::file, {}, "output file in output.dir")
      .reals("band_edges", &Q::band_edges, above(0),
             "two k d_m edges e0 < e1 of the anisotropy bands: large < e0 <= meso < e1 <= grain")
      .done();
}

// [theory]: the closure and k-grid of the theory stage (docs/theory.md); phi0, eps and
// box_length default to other sections' values (rules.cpp) and are written as resolved.
SectionKeys theory_keys() {
  using T = TheoryParams;
  Table<T> t(&Params::theory, "theory", "hydrodynamic modes of the continuum model (docs/theory.md)");
  t.text("closure", &T::closure, {"jenkins_richman", "garzo_dufty", "given"}, "\"jenkins_richman\", \"garzo_dufty\" or \"given\"")
      .text("contact", &T::contact, {"none", "frictional"}, "\"none\" (option A) or \"frictional\" (option B)")
      .real("mu_c", &T::mu_c, closed(0, 10), "option B: eta_con = mu_c p_con / eps", mu_c_given)
      .text("mu_c_from", &T::mu_c_from, {}, "option B: mu_c = steady sigma_xy / p of this run", mu_c_from_given)
      .real("mu_c_shift_se", &T::mu_c_shift_se, closed(-5, 5), "mu_c = that mean + shift * its standard error", mu_c_from_given)
      .boolean("omega_block", &T::omega_block, "/exact, /fluctuation: full L (true) or L0 + eps L1 (false)")
      .real("phi0", &T::phi0, open(0, 1), "homogeneous area fraction")
      .real("eps", &T::eps, closed(0, 1), "scaled shear rate gammadot t_m")
      .real("theta0", &T::theta0, at_least(0), "homogeneous temperature (0: from eps^2 eta = chi)")
      .real("a0_over_kn", &T::a0_over_kn, at_least(0), "p_con prefactor a0 / k_n")
      .real("phi_inf", &T::phi_inf, open(0, 1), "closest packing of p_con")
      .real("phi_c", &T::phi_c, open(0, 1), "critical area fraction of p_con");
  // closure = "given": the coefficients of L(k) themselves (B4-B9), any finite value
  const std::pair<std::string_view, double T::*> given[] = {
      {"p0", &T::p0}, {"p_phi", &T::p_phi}, {"p_theta", &T::p_theta}, {"eta0", &T::eta0},
      {"eta_phi", &T::eta_phi}, {"eta_theta", &T::eta_theta}, {"xi0", &T::xi0},
      {"kappa0", &T::kappa0}, {"omega_phi", &T::omega_phi}, {"omega_theta", &T::omega_theta}};
  const std::string_view given_comments[] = {
      "pressure", "dp / dphi", "dp / dtheta", "shear viscosity", "d eta / dphi", "d eta / dtheta",
      "bulk viscosity", "thermal conductivity", "eps^2 eta_phi - chi_phi (B9)", "eps^2 eta_theta - chi_theta (B9)"};
  for (std::size_t i = 0; i < std::size(given); ++i)
    t.real(given[i].first, given[i].second, Range{}, given_comments[i], closure_given);
  return t.real("box_length", &T::box_length, above(0), "L of the k-grid k = 2 pi n / L, in d_m")
      .integer("n_modes", &T::n_modes, closed(1, 2048), "|n_x|, |n_y| <= n_modes")
      .real("fd_step", &T::fd_step, closed(1e-10, 1e-2), "relative step of the k_y derivative in Pi (D7)")
      .text("noise", &T::noise, {"fdt", "shear_stress", "fdt+shear_stress"}, "\"fdt\", \"shear_stress\" or \"fdt+shear_stress\" (/fluctuation)")
      .real("noise_shear_amplitude", &T::noise_shear_amplitude, closed(0, 1e6), "shear_stress noise: <s_xy s_xy> = 2 a theta0 eta0")
      .real("fluctuation_k_step", &T::fluctuation_k_step, left_open(0, 0.5), "k_y step along a sheared wave vector / |k|")
      .text("file", &T::file, {}, "output file in output.dir")
      .done();
}

// [sweep]: "section.key" = [values], seeds, jobs; read and checked by src/sweep/, no Params
SectionKeys sweep_keys() {
  SectionKeys s;
  s.name = "sweep";
  s.comment = "sweeps and seed ensembles (docs/deck.md)";
  s.keys = {Key{"seeds", Type::integer, at_least(1), {}, "values of system.seed, one run each", {}, {}, nullptr},
            Key{"jobs", Type::integer, closed(1, 1024), {}, "runs at the same time", {}, {}, nullptr}};
  s.in_run_deck = false;
  return s;
}

}  // namespace

const std::vector<SectionKeys>& key_tables() {
  static const std::vector<SectionKeys> tables = {
      system_keys(), contact_keys(), shear_keys(), run_keys(), output_keys(),
      spectrum_keys(),  // [spectrum]: table here
      theory_keys(),    // [theory]: table here
      sweep_keys()};
  return tables;
}

const SectionKeys* find_keys(std::string_view section) {
  for (const auto& t : key_tables())
    if (t.name == section) return &t;
  return nullptr;
}

const Key* find_key(const SectionKeys& section, std::string_view key) {
  for (const auto& k : section.keys)
    if (k.name == key) return &k;
  return nullptr;
}

}  // namespace sheardem::deck
