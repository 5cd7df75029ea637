// The System: one owner of all particle state, structure-of-arrays Views in the memory space of
// the execution space. Kernels get the Views they need as arguments; nobody caches them.
#pragma once
#include <cstdint>
#include <string>

#include "core/kokkos_compat.hpp"

namespace sheardem {

// Per-particle accumulators written by the force kernel (each pair adds its whole value to its
// owner, the lower index, so sums over particles are sums over pairs).
namespace tally {
// cumulative since the last flush (every step)
enum Cumulative : int { shear_work = 0, diss_normal, diss_tangential, diss_sliding, n_cumulative };
// instantaneous, written on tally steps only
enum Instant : int {
  pxx = 0, pxy, pyx, pyy,     // contact virial sum r_a F_b (divide by L^2 for stress)
  elastic_normal, elastic_tangential,
  contacts, sliding,          // counts (as doubles; a pair counts 1 at its owner)
  n_instant
};
}  // namespace tally

template <class ExecSpace>
struct System {
  using exec_space = ExecSpace;
  using memory_space = typename ExecSpace::memory_space;
  template <class T>
  using view = Kokkos::View<T, memory_space>;

  int n = 0;
  double mass = 1.0;  // equal masses (paper); inertia of disk i is mass d_i^2 / 8

  view<std::uint64_t*> id;   // global id, survives reordering
  view<int*> species;        // 0 small, 1 large
  view<double*> diameter;
  view<double*> x, y;        // positions in [0, L)
  view<double*> vx, vy;      // nonaffine (peculiar) velocity c_i = u_i - rate * y_i e_x
  view<double*> omega;       // spin (absolute; the mean flow's is -rate/2)
  view<double*> fx, fy, torque;
  view<double*> drx, dry;    // nonaffine displacement since the last neighbour rebuild
  view<double**> cumulative; // (n, tally::n_cumulative)
  view<double**> instant;    // (n, tally::n_instant)

  System() = default;
  explicit System(int n_particles) { allocate(n_particles); }

  void allocate(int n_particles) {
    n = n_particles;
    id = view<std::uint64_t*>("sheardem::System::id", n);
    species = view<int*>("sheardem::System::species", n);
    diameter = view<double*>("sheardem::System::diameter", n);
    x = view<double*>("sheardem::System::x", n);
    y = view<double*>("sheardem::System::y", n);
    vx = view<double*>("sheardem::System::vx", n);
    vy = view<double*>("sheardem::System::vy", n);
    omega = view<double*>("sheardem::System::omega", n);
    fx = view<double*>("sheardem::System::fx", n);
    fy = view<double*>("sheardem::System::fy", n);
    torque = view<double*>("sheardem::System::torque", n);
    drx = view<double*>("sheardem::System::drx", n);
    dry = view<double*>("sheardem::System::dry", n);
    cumulative = view<double**>("sheardem::System::cumulative", n, int(tally::n_cumulative));
    instant = view<double**>("sheardem::System::instant", n, int(tally::n_instant));
  }
};

}  // namespace sheardem
