// What a call of the force kernels asks for (kernels/forces.hpp): the step's options, the shape,
// and what runs right after the forces.
#pragma once
#include <string>
#include <type_traits>

#include "core/kokkos_compat.hpp"

namespace sheardem {

struct ForceOptions {
  double dt = 0.0;
  double dgamma = 0.0;       // strain increment of the coming affine shift (shear work)
  bool cumulative = true;    // add this step's shear work and dissipation
  bool instant = false;      // write virial, elastic energy and contact counts

  // A time step: springs advance by dt; the budget tallies if asked; instant tallies at output.
  static ForceOptions step(double dt, double dgamma, bool budget, bool instant) {
    return ForceOptions{dt, dgamma, budget, instant};
  }
  // The forces and instant tallies of a state, springs not advanced (dt = 0), no budget.
  static ForceOptions state() { return ForceOptions{0.0, 0.0, false, true}; }
  // Forces only (relaxation).
  static ForceOptions forces_only() { return ForceOptions{0.0, 0.0, false, false}; }
};

enum class ForceKernel { gather, newton };

// The shapes by the names `run` and `bench --force-kernel` take; false for "" (the backend's).
inline constexpr const char* kForceKernelNames[] = {"gather", "newton"};
inline bool force_kernel_named(const std::string& name, ForceKernel& k) {
  if (name == kForceKernelNames[0]) k = ForceKernel::gather;
  else if (name == kForceKernelNames[1]) k = ForceKernel::newton;
  else return false;
  return true;
}

// What runs right after the forces (compute_forces' tail): on the host's newton shape in the
// forces' own parallel region after a team barrier, a chunk at a time (chunks(), chunk(c));
// elsewhere as its own kernel (launch()). The second half kick is one (kernels/integrate.hpp).
struct NoTail {
  int chunks() const { return 0; }
  void chunk(int) const {}
  void launch() const {}
};

// The shape a backend uses by default: newton where the memory is the host's, gather elsewhere.
template <class ExecSpace>
constexpr ForceKernel default_force_kernel() {
  return std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value ? ForceKernel::newton
                                                                                    : ForceKernel::gather;
}

}  // namespace sheardem
