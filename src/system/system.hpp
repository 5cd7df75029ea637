// The System: one owner of all particle state, structure-of-arrays Views in the memory space of
// the execution space. Kernels get the Views they need as arguments; nobody caches them. The
// Views are those of the field table (fields.hpp): one View per field, allocated, copied and
// reordered by iterating the table.
#pragma once
#include <cstdint>
#include <string>

#include "core/kokkos_compat.hpp"
#include "system/fields.hpp"

namespace sheardem {

template <class ExecSpace>
struct System {
  using exec_space = ExecSpace;
  using memory_space = typename ExecSpace::memory_space;
  template <class T>
  using view = Kokkos::View<T, memory_space>;

  int n = 0;
  double mass = 1.0;  // equal masses (paper); inertia of disk i is mass d_i^2 / 8

  // one View per field of the table: id, species, diameter, x, y, vx, vy, omega, fx, fy,
  // torque, drx, dry, cumulative (n, tally::n_cumulative), instant (n, tally::n_instant)
#define SHEARDEM_SYSTEM_MEMBER(member, ...) view<field_data_t<field::member>> member;
  SHEARDEM_PARTICLE_FIELDS(SHEARDEM_SYSTEM_MEMBER)
#undef SHEARDEM_SYSTEM_MEMBER

  System() = default;
  explicit System(int n_particles) { allocate(n_particles); }

  // Fresh, zeroed Views of n_particles rows for every field.
  void allocate(int n_particles) {
    n = n_particles;
    for_each_field([&](auto f) {
      using F = decltype(f);
      const std::string label = std::string("sheardem::System::") + F::name;
      if constexpr (F::components == 1)
        F::of(*this) = view<field_data_t<F>>(label, n);
      else
        F::of(*this) = view<field_data_t<F>>(label, n, F::components);
    });
  }
};

// The host System: the same table in host memory (test fixtures, initial configurations,
// restart). Its Views index with [] like the std::vectors it replaces.
using HostSystem = System<Kokkos::DefaultHostExecutionSpace>;

// Copy one field's View between memory spaces (and layouts): through a host-accessible mirror.
template <class Dst, class Src>
void copy_field(const Dst& dst, const Src& src) {
  auto mirror = Kokkos::create_mirror_view(dst);
  Kokkos::deep_copy(mirror, Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), src));
  Kokkos::deep_copy(dst, mirror);
}

// Copy the fields that `select` accepts (a predicate on the descriptor type, called as
// select(descriptor)) from src into dst, which must already hold src.n rows.
template <class DstExec, class SrcExec, class Select>
void copy_fields(System<DstExec>& dst, const System<SrcExec>& src, Select select) {
  for_each_field([&](auto f) {
    using F = decltype(f);
    if (select(f)) copy_field(F::of(dst), F::of(src));
  });
}

// A host copy of every field of s.
template <class ExecSpace>
HostSystem host_copy(const System<ExecSpace>& s) {
  HostSystem h(s.n);
  h.mass = s.mass;
  copy_fields(h, s, [](auto) { return true; });
  return h;
}

}  // namespace sheardem
