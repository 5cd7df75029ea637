// Spatial reordering for locality: particles sorted by cell (ties by current index, so the
// order is the same on every backend). Every per-particle View of the System moves together:
// permute_fields iterates the field table (system/fields.hpp).
#pragma once
#include <Kokkos_Sort.hpp>

#include "kernels/binning.hpp"
#include "system/system.hpp"

namespace sheardem {

template <class View, class Perm>
void permute_rows(View& v, const Perm& perm) {
  using exec = typename Perm::execution_space;
  View out(v.label(), v.extent(0), v.extent(1));
  const int ncol = int(v.extent(1));
  Kokkos::parallel_for(
      "sheardem::Reorder::permute2d", Kokkos::RangePolicy<exec>(0, int(v.extent(0))), KOKKOS_LAMBDA(const int i) {
        for (int c = 0; c < ncol; ++c) out(i, c) = v(perm(i), c);
      });
  v = out;
}

template <class View, class Perm>
void permute_1d(View& v, const Perm& perm) {
  using exec = typename Perm::execution_space;
  View out(v.label(), v.extent(0));
  Kokkos::parallel_for(
      "sheardem::Reorder::permute", Kokkos::RangePolicy<exec>(0, int(v.extent(0))),
      KOKKOS_LAMBDA(const int i) { out(i) = v(perm(i)); });
  v = out;
}

// New particle i is old particle perm(i), for every field the table marks reordered (all of
// them: a per-particle quantity that stays behind is scrambled).
template <class ExecSpace, class Perm>
void permute_fields(System<ExecSpace>& sys, const Perm& perm) {
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::reordered) {
      if constexpr (F::components == 1)
        permute_1d(F::of(sys), perm);
      else
        permute_rows(F::of(sys), perm);
    }
  });
}

// Sort the particles of sys by the cells of `cells` (already built). Returns the permutation:
// new particle i is old particle perm(i).
template <class ExecSpace>
Kokkos::View<int*, typename ExecSpace::memory_space> reorder_by_cell(System<ExecSpace>& sys,
                                                                     const CellList<ExecSpace>& cells) {
  using mem = typename ExecSpace::memory_space;
  const int n = sys.n;
  Kokkos::View<std::int64_t*, mem> key("sheardem::Reorder::key", n);
  auto cell_of = cells.cell_of;
  Kokkos::parallel_for(
      "sheardem::Reorder::key", Kokkos::RangePolicy<ExecSpace>(0, n),
      KOKKOS_LAMBDA(const int i) { key(i) = std::int64_t(cell_of(i)) * n + i; });
  Kokkos::sort(key);
  Kokkos::View<int*, mem> perm("sheardem::Reorder::perm", n);
  Kokkos::parallel_for(
      "sheardem::Reorder::perm", Kokkos::RangePolicy<ExecSpace>(0, n),
      KOKKOS_LAMBDA(const int i) { perm(i) = int(key(i) % n); });
  permute_fields(sys, perm);
  return perm;
}

}  // namespace sheardem
