// Linked-cell binning: count -> exclusive scan -> fill (Cabana's pattern), on an nc x nc grid of
// square cells no smaller than the list cutoff. The Lees-Edwards shift is handled by the
// neighbour search (it shifts the columns it visits across the y boundary), so the cells are the
// plain grid of the square box. Each cell lists its particles by index (on every backend).
#pragma once
#include <stdexcept>
#include <string>

#include "system/box.hpp"

namespace sheardem {

template <class ExecSpace>
struct CellList {
  using memory_space = typename ExecSpace::memory_space;
  int nc = 0;            // cells per side
  double cell = 0.0;     // cell side
  Kokkos::View<int*, memory_space> count, offset, particles, cell_of;

  KOKKOS_INLINE_FUNCTION static int cell_index(double x, double y, double cs, int nc_) {
    int cx = int(x / cs), cy = int(y / cs);
    cx = cx < 0 ? 0 : (cx >= nc_ ? nc_ - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= nc_ ? nc_ - 1 : cy);
    return cy * nc_ + cx;
  }

  // Choose the grid for a box and a cutoff; the search needs at least 3 cells per side.
  void setup(double L, double cutoff) {
    nc = int(L / cutoff);
    if (nc < 3) {
      throw std::runtime_error("the box (L = " + std::to_string(L) + ") is smaller than 3 list cutoffs (" +
                               std::to_string(cutoff) + "): use more particles or a smaller run.skin");
    }
    cell = L / nc;
    if (count.extent(0) != std::size_t(nc * nc)) {
      count = Kokkos::View<int*, memory_space>("sheardem::Binning::count", nc * nc);
      offset = Kokkos::View<int*, memory_space>("sheardem::Binning::offset", nc * nc + 1);
    }
  }

  template <class PosView>
  void build(const PosView& x, const PosView& y) {
    const int n = int(x.extent(0));
    if (particles.extent(0) != std::size_t(n)) {
      particles = Kokkos::View<int*, memory_space>("sheardem::Binning::particles", n);
      cell_of = Kokkos::View<int*, memory_space>("sheardem::Binning::cell_of", n);
    }
    auto count_ = count;
    auto offset_ = offset;
    auto particles_ = particles;
    auto cell_of_ = cell_of;
    const double cs = cell;
    const int nc_ = nc;
    const int ncell = nc * nc;
    Kokkos::deep_copy(count_, 0);
    Kokkos::parallel_for(
        "sheardem::Binning::count", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          const int c = cell_index(x(i), y(i), cs, nc_);
          cell_of_(i) = c;
          Kokkos::atomic_add(&count_(c), 1);
        });
    Kokkos::parallel_scan(
        "sheardem::Binning::scan", Kokkos::RangePolicy<ExecSpace>(0, ncell + 1),
        KOKKOS_LAMBDA(const int c, int& sum, const bool final) {
          if (final) offset_(c) = sum;
          if (c < ncell) sum += count_(c);
        });
    Kokkos::deep_copy(count_, 0);
    Kokkos::parallel_for(
        "sheardem::Binning::fill", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          const int c = cell_of_(i);
          const int slot = Kokkos::atomic_fetch_add(&count_(c), 1);
          particles_(offset_(c) + slot) = i;
        });
    // the fill's order within a cell depends on the threads: sort each cell by index
    Kokkos::parallel_for(
        "sheardem::Binning::sort", Kokkos::RangePolicy<ExecSpace>(0, ncell), KOKKOS_LAMBDA(const int c) {
          for (int a = offset_(c) + 1; a < offset_(c + 1); ++a) {  // insertion sort: cells are small
            const int v = particles_(a);
            int b = a - 1;
            while (b >= offset_(c) && particles_(b) > v) {
              particles_(b + 1) = particles_(b);
              --b;
            }
            particles_(b + 1) = v;
          }
        });
  }
};

}  // namespace sheardem
