// The run's contact law, chosen by the deck: one of the laws (physics/contact_law.hpp states their
// contract). The force kernels are templates on the law; visit(f) calls f with the run's law as
// the scene models it (Modelled: without friction no springs, tangential part or torques; without
// rotation no torques), so each law's kernels are compiled once per such scene and a step runs
// them with no branch on the law. A new law: its struct, one alternative in Laws, its name in
// from() (and in the deck's contact.law).
#pragma once
#include <type_traits>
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
  bool rotation = true;  // contact.rotation: the spins move (torques are summed)
  bool cut = true;       // leave out what the scene does not model; false: the whole law (tests compare)

  static ContactModel from(const ContactParams& c) {
    if (c.law == "hertz")
      return {HertzLaw{c.k_hertz, tsuji_damping(c.alpha_tsuji, c.k_hertz), c.kt_over_kn, c.etat_over_etan, c.mu},
              c.rotation};
    return {HookeLaw{c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu}, c.rotation};
  }

  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(
        [&](const auto& l) -> decltype(auto) {
          using L = std::decay_t<decltype(l)>;
          if (cut && !l.frictional()) return f(Modelled<L, false, false>{l});
          if (cut && !rotation) return f(Modelled<L, true, false>{l});
          return f(Modelled<L, true, true>{l});
        },
        law);
  }
  bool frictional() const {
    return visit([](const auto& l) { return l.frictional(); });
  }
};

}  // namespace sheardem
