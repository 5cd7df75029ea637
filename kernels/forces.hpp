// Contact forces: each pair is evaluated once, by its owner (the lower index, kernels/
// neighbor_list.hpp), under a contact law given as a template parameter (physics/contact_law.hpp:
// its contract), without atomics on any backend, in one of two shapes:
//   gather (GPU; any backend; forces_gather.hpp): the owner's slots, then a gather of the
//     partners' shares;
//   newton (host backends; host/forces_newton.hpp): Newton's third law over the host pair plan's
//     stripes of cell rows in two colours (host/pair_plan.hpp), the law over a block of slots in
//     one SIMD loop.
// Both give every force in a fixed order, so a run is bitwise the same on every thread count;
// the two shapes add the same terms in different orders (equal to rounding: test_golden). What a
// pair gives besides its forces (the tallies, newton's scratch columns) follows from the pair
// output table (physics/pair_outputs.hpp, kernels/pair_tallies.hpp).
#pragma once
#include <stdexcept>
#include <type_traits>

#include "kernels/forces_gather.hpp"
#include "kernels/host/forces_newton.hpp"
#include "physics/contact_model.hpp"

namespace sheardem {

template <class ExecSpace, class Law, bool Cumulative, bool Instant, class Tail>
void compute_forces_as(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list,
                       const HostPairPlan<ExecSpace>& plan, const Box& box, const Law& law, const ForceOptions& opt,
                       ForceKernel kernel, const Tail& tail) {
  // newton is a host shape (a work item per stripe, a host SIMD loop); elsewhere gather
  constexpr bool host = std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value;
  if constexpr (host) {
    if (kernel == ForceKernel::newton) {
      if (!plan.wanted) throw std::logic_error("sheardem: the newton kernel needs the host pair plan of its list");
      if (plan.active()) {  // (else too few cell rows for stripes: the list has shares, gather)
        newton_forces<ExecSpace, Law, Cumulative, Instant>(sys, plan, list.springs.stream(), box, law, opt, tail);
        return;
      }
    }
  }
  compute_pair_forces<ExecSpace, Law, Cumulative, Instant>(sys, list, box, law, opt);
  gather_pair_forces<ExecSpace, Models<Law>::torques>(sys, list);
  tail.launch();
}

// F, torques and the asked tallies of the current state under the law `law` (any type with the
// contract of physics/contact_law.hpp); the springs advance by opt.dt. Then the tail (NoTail,
// force_options.hpp), if one is given.
// The list's springs are the ones that advance; the newton kernel walks the list through `plan`
// (built for it: HostPairPlan::wanted), the gather kernel reads the list alone.
template <class ExecSpace, class Law, class Tail = NoTail>
void compute_forces(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list, const HostPairPlan<ExecSpace>& plan,
                    const Box& box, const Law& law, const ForceOptions& opt, ForceKernel kernel,
                    const Tail& tail = Tail{}) {
  if (opt.cumulative) {
    if (opt.instant) compute_forces_as<ExecSpace, Law, true, true>(sys, list, plan, box, law, opt, kernel, tail);
    else compute_forces_as<ExecSpace, Law, true, false>(sys, list, plan, box, law, opt, kernel, tail);
  } else {
    if (opt.instant) compute_forces_as<ExecSpace, Law, false, true>(sys, list, plan, box, law, opt, kernel, tail);
    else compute_forces_as<ExecSpace, Law, false, false>(sys, list, plan, box, law, opt, kernel, tail);
  }
}

// The same under the run's law, whichever the deck chose (physics/contact_model.hpp).
template <class ExecSpace, class Tail = NoTail>
void compute_forces(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list, const HostPairPlan<ExecSpace>& plan,
                    const Box& box, const ContactModel& model, const ForceOptions& opt, ForceKernel kernel,
                    const Tail& tail = Tail{}) {
  model.visit([&](const auto& law) { compute_forces(sys, list, plan, box, law, opt, kernel, tail); });
}

}  // namespace sheardem
