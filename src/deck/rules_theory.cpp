// [theory]: the rules between keys of the theory stage's section (docs/theory.md). phi0, eps and
// box_length default to system.phi, shear.rate and system.box_length; the given-coefficient keys
// belong to closure = "given" only (and p0, p_phi, p_theta, eta0 are then required).
#include <fmt/format.h>

#include <string_view>
#include <utility>

#include "deck/rules.hpp"

namespace sheardem::deck {

namespace {

// Option B's mu_c is a number or a run to take it from, never both.
void mu_c_rules(const Section& s, TheoryParams& t) {
  // Both in one place is a contradiction; `--set theory.mu_c_from=...` on a deck with mu_c (every
  // resolved run deck has one) overrides it, as --set overrides a value.
  if (s.has("mu_c") && s.has("mu_c_from") && s.overridden("mu_c") == s.overridden("mu_c_from"))
    s.fail("mu_c_from", "contradicts mu_c (give one)", "mu_c = number or mu_c_from = \"<run folder or its timeseries.h5>\"");
  if (s.overridden("mu_c") && s.has("mu_c_from") && !s.overridden("mu_c_from")) t.mu_c_from.clear();
  if (s.has("mu_c_shift_se") && t.mu_c_from.empty())
    s.fail("mu_c_shift_se", "needs mu_c_from (the SE is that of the run's friction)", "mu_c_from = \"<run folder>\"");
  if (!t.mu_c_from.empty() && t.contact != "frictional")
    s.fail("mu_c_from", fmt::format("mu_c is used by contact = \"frictional\" only (contact = \"{}\")", t.contact),
           "contact = \"frictional\" with mu_c_from, or no mu_c_from");
}

// closure = "given": the coefficients of L(k) are inputs, the first four required.
void given_closure_rules(const Section& s, const TheoryParams& t) {
  const bool given = t.closure == "given";
  for (std::string_view key : {"p0", "p_phi", "p_theta", "eta0", "eta_phi", "eta_theta", "xi0", "kappa0",
                               "omega_phi", "omega_theta"})
    if (!given && s.has(key)) s.fail(key, "a given coefficient needs closure = \"given\"", "closure = \"given\"");
  if (!given) return;
  for (std::string_view key : {"p0", "p_phi", "p_theta", "eta0"})
    if (!s.has(key)) s.fail(key, fmt::format("missing {}: closure = \"given\" needs p0, p_phi, p_theta and eta0", key));
  if (!(t.p0 * t.p_theta + t.phi0 * t.phi0 * t.p_phi > 0))
    s.fail("p_phi", "J^2 = p0 p_theta + phi0^2 p_phi must be > 0 (C9)", "p0 p_theta + phi0^2 p_phi > 0");
  if (!(t.eta0 > 0)) s.fail("eta0", "out of range", "eta0 > 0");
}

}  // namespace

void theory_rules(const Section& s, Params& p) {
  TheoryParams& t = p.theory;
  mu_c_rules(s, t);
  // A simulation's resolved deck gives the theory of that run.
  if (!s.has("phi0")) t.phi0 = p.system.phi;
  if (!s.has("eps")) t.eps = p.shear.rate;
  if (!s.has("box_length")) t.box_length = p.system.box_length;
  if (!(t.phi_inf > t.phi_c)) s.fail("phi_inf", fmt::format("not above phi_c = {}", t.phi_c), "phi_c < phi_inf < 1");
  given_closure_rules(s, t);
}

}  // namespace sheardem::deck
