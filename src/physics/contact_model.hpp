// The run's contact law, chosen by the deck: one of the laws (physics/contact_law.hpp states their
// contract). The force kernels are templates on the law; visit(f) calls f with the run's law, so
// each law's kernels are compiled once and a step runs them with no branch on the law. A new law:
// its struct, one alternative in Laws, its name in from() (and in the deck's contact.law).
#pragma once
#include <utility>
#include <variant>

#include "deck/params.hpp"
#include "physics/contact_law.hpp"
#include "physics/hertz_law.hpp"
#include "physics/hertz_parameters.hpp"

namespace sheardem {

struct ContactModel {
  using Laws = std::variant<HookeLaw, HertzLaw>;
  Laws law;

  static ContactModel from(const ContactParams& c) {
    if (c.law == "hertz")
      return {HertzLaw{c.k_hertz, tsuji_damping(c.alpha_tsuji, c.k_hertz), c.kt_over_kn, c.etat_over_etan, c.mu}};
    return {HookeLaw{c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu}};
  }

  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), law);
  }
  bool frictional() const {
    return visit([](const auto& l) { return l.frictional(); });
  }
};

}  // namespace sheardem
