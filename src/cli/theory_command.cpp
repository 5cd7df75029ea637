// `sheardem theory DECK [--set k=v] [--out DIR]`: the hydrodynamic modes of the continuum model
// for the deck's [theory] section (docs/theory.md), written to <out>/<theory.file>.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "deck/deck.hpp"
#include "theory/stage.hpp"

namespace sheardem::cli {

namespace {
struct TheoryOptions {
  std::string deck, out;
  std::vector<std::string> overrides;
};
}  // namespace

Command add_theory_command(CLI::App& parent) {
  auto opt = std::make_shared<TheoryOptions>();
  Command c;
  c.app = parent.add_subcommand("theory", "hydrodynamic modes of the continuum model (Sec. III)");
  c.app->add_option("deck", opt->deck, "input deck (TOML) with a [theory] section, or a run's resolved deck")
      ->required();
  c.app->add_option("--set", opt->overrides, "override a deck value: section.key=value (repeatable)");
  c.app->add_option("--out", opt->out, "output directory (default: output.dir of the deck)");
  c.run = [opt] {
    Params p = load_deck(opt->deck, opt->overrides);  // DeckError -> exit 2 in main
    if (!opt->out.empty()) p.output.dir = opt->out;
    theory::StageSummary s;
    try {
      s = theory::run_theory_stage(p);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "sheardem theory: %s\n", e.what());
      return 2;
    } catch (const std::runtime_error& e) {  // no homogeneous state for these inputs
      std::fprintf(stderr, "sheardem theory: %s\n", e.what());
      return 2;
    }
    const auto& k = s.coef;
    std::printf("closure %s + contact %s at phi0 = %.6g, eps = %.6g\n", p.theory.closure.c_str(),
                p.theory.contact.c_str(), k.phi0, k.eps);
    if (p.theory.contact == "frictional") {
      if (s.mu_c.source == "deck")
        std::printf("mu_c = %.6g (deck)\n", s.mu_c.value);
      else
        std::printf("mu_c = %.6g = %.6g %+g x %.2g (steady sigma_xy / p +- SE over %.3g <= strain <= %.3g, %lld rows of %s)\n",
                    s.mu_c.value, s.mu_c.mean, s.mu_c.shift_se, s.mu_c.se, s.mu_c.strain_lo, s.mu_c.strain_hi,
                    static_cast<long long>(s.mu_c.rows), s.mu_c.source.c_str());
    }
    std::printf("theta0 = %.6g  p0 = %.6g  p_phi = %.6g  p_theta = %.6g  J = %.6g\n", k.theta0,
                k.p0, k.p_phi, k.p_theta, k.J());
    std::printf("eta0 = %.6g  xi0 = %.6g  kappa0 = %.6g  eta_phi = %.6g  eta_theta = %.6g\n",
                k.eta0, k.xi0, k.kappa0, k.eta_phi, k.eta_theta);
    std::printf("R = phi0^2 kappa0 p_phi / (eta0 J^2) = %.6g: mode 1 %s the slowest\n", k.R(),
                s.mode1_slowest ? "is" : "is NOT");
    std::printf("k_exceptional = %.6g (closed form), %.6g (L0 numerically)\n", s.k_exceptional,
                s.k_exceptional_numerical);
    if (s.fluctuation_unconverged > 0)
      std::printf("fluctuation: %lld k points without a steady covariance (NaN)\n",
                  static_cast<long long>(s.fluctuation_unconverged));
    std::printf("wrote %s\n", s.path.c_str());
    return 0;
  };
  return c;
}

}  // namespace sheardem::cli
