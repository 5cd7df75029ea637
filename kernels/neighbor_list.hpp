// Verlet list with a skin. Rows are full (each pair in both rows) and sorted by partner index, so
// the list (and every force sum) is the same on every backend and thread count. Each pair is
// *owned* by its lower index: row i's slots k >= first_owned(i) hold the partners j > i. The force
// kernel evaluates a contact once, in its owner's slot, where its tangential spring lives
// (`springs`, kernels/pair_springs.hpp; the other slot's stays zero). The gather kernel
// (kernels/forces_gather.hpp) leaves the partner's share in the slot (pair_fx, pair_fy, pair_tj;
// allocated only when `shares` is set) and the partner collects it through reverse(i, k) = the
// slot of i in row j, for k < first_owned(i). This is the portable list, the same on every
// backend; the host's newton kernel walks it through a plan of its own (kernels/host/pair_plan.hpp).
// No atomics on any backend.
// Capacity per row is fixed; an overflow is detected by a reduction and the build is retried with
// a larger capacity, so no pair is ever dropped; a capacity far above the longest row shrinks.
#pragma once
#include <stdexcept>
#include <string>

#include "kernels/binning.hpp"
#include "kernels/pair_springs.hpp"
#include "system/system.hpp"

namespace sheardem {

template <class ExecSpace>
struct NeighborList {
  using memory_space = typename ExecSpace::memory_space;
  int capacity = 16;
  double skin = 0.3;
  bool shares = true;  // allocate the gather kernel's share slots (and reverse)
  Kokkos::View<int*, memory_space> count;
  Kokkos::View<int*, memory_space> first_owned;  // first slot of row i whose partner j > i
  Kokkos::View<int**, memory_space> neighbors;
  Kokkos::View<int**, memory_space> reverse;     // for k < first_owned(i): slot of i in row nb(i, k)
  Kokkos::View<double**, memory_space> pair_fx, pair_fy, pair_tj;  // owner slots: the partner's share
  PairSprings<ExecSpace> springs;                                  // owner slots: the tangential springs

  void allocate(int n) {
    count = Kokkos::View<int*, memory_space>("sheardem::Neighbor::count", n);
    first_owned = Kokkos::View<int*, memory_space>("sheardem::Neighbor::first_owned", n);
    neighbors = Kokkos::View<int**, memory_space>("sheardem::Neighbor::neighbors", n, capacity);
    const int share_cap = shares ? capacity : 0;
    reverse = Kokkos::View<int**, memory_space>("sheardem::Neighbor::reverse", n, share_cap);
    pair_fx = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_fx", n, share_cap);
    pair_fy = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_fy", n, share_cap);
    pair_tj = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_tj", n, share_cap);
  }

  // Pairs with |r_ij| < law.reach(r_i, r_j) + skin (physics/contact_law.hpp: beyond its reach a
  // law gives zeros). Springs are zero (ContactHistory restores them).
  template <class Law>
  void build(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells, const Box& box, const Law& law) {
    const int n = sys.n;
    if (count.extent(0) != std::size_t(n) || reverse.extent(1) != std::size_t(shares ? capacity : 0)) allocate(n);
    for (;;) {
      const int needed = fill(sys, cells, box, law);
      if (needed > capacity) {
        capacity = needed + 4;  // grow and retry
      } else if (capacity > needed + 6) {
        capacity = needed + 2;  // shrink: short rows keep the used slots on few cache lines
      } else {
        break;
      }
      allocate(n);
    }
    sort_rows(n);
    if (link_halves(n) != 0)
      throw std::logic_error("sheardem: the neighbour list is not symmetric (a pair is in one row only)");
    springs.reset(n, capacity);
  }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  template <class Law>
  int fill(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells, const Box& box, const Law& law) {
    auto count_ = count;
    auto nb = neighbors;
    auto x = sys.x;
    auto y = sys.y;
    auto d = sys.diameter;
    auto cell_off = cells.offset;
    auto cell_part = cells.particles;
    const int nc = cells.nc;
    const double cs = cells.cell;
    const int cap = capacity;
    const double skin_ = skin;
    const Box b = box;
    // the widest cutoff sets how far in x a row's search must reach
    int most = 0;
    Kokkos::parallel_reduce(
        "sheardem::Neighbor::fill", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
        KOKKOS_LAMBDA(const int i, int& local_max) {
          const double xi = x(i), yi = y(i), ri = 0.5 * d(i);
          const int cy = kmin(int(yi / cs), nc - 1);
          int k = 0;
          for (int drow = -1; drow <= 1; ++drow) {
            int row = cy + drow;
            double xs = xi;  // where i's neighbours of that row sit in x, LE shift included
            if (row >= nc) {
              row -= nc;
              xs = xi - b.offset;
            } else if (row < 0) {
              row += nc;
              xs = xi + b.offset;
            }
            const int c_lo = int(kmath::floor((xs - cs) / cs));
            const int c_hi = int(kmath::floor((xs + cs) / cs));
            for (int c = c_lo; c <= c_hi; ++c) {
              int col = c % nc;
              if (col < 0) col += nc;
              const int cell = row * nc + col;
              for (int s = cell_off(cell); s < cell_off(cell + 1); ++s) {
                const int j = cell_part(s);
                if (j == i) continue;
                double dx = xi - x(j), dy = yi - y(j);
                b.minimum_image(dx, dy);
                const double rc = law.reach(ri, 0.5 * d(j)) + skin_;
                if (dx * dx + dy * dy < rc * rc) {
                  if (k < cap) nb(i, k) = j;
                  ++k;
                }
              }
            }
          }
          count_(i) = k;
          if (k > local_max) local_max = k;
        },
        Kokkos::Max<int>(most));
    return most;
  }

  void sort_rows(int n) {
    auto count_ = count;
    auto nb = neighbors;
    Kokkos::parallel_for(
        "sheardem::Neighbor::sort", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          const int m = count_(i);
          for (int a = 1; a < m; ++a) {  // insertion sort: rows are short
            const int v = nb(i, a);
            int b = a - 1;
            while (b >= 0 && nb(i, b) > v) {
              nb(i, b + 1) = nb(i, b);
              --b;
            }
            nb(i, b + 1) = v;
          }
        });
  }

  // first_owned(i) and reverse(i, k) (with shares): rows are sorted, so both are searches in short sorted rows.
  // Returns the number of slots whose partner row lacks i (0 unless the list is not symmetric).
  int link_halves(int n) {
    auto count_ = count;
    auto nb = neighbors;
    auto h = first_owned;
    auto rev = reverse;
    const bool link = shares;
    int missing = 0;
    Kokkos::parallel_reduce(
        "sheardem::Neighbor::link_halves", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i, int& bad) {
          const int m = count_(i);
          int k = 0;
          for (; k < m && nb(i, k) < i; ++k) {
            const int j = nb(i, k);
            int lo = 0, hi = count_(j) - 1;  // i is in row j (the list is symmetric)
            while (lo < hi) {
              const int mid = (lo + hi) / 2;
              if (nb(j, mid) < i) lo = mid + 1;
              else hi = mid;
            }
            if (link) rev(i, k) = lo;
            if (lo >= count_(j) || nb(j, lo) != i) ++bad;
          }
          h(i) = k;
        },
        missing);
    return missing;
  }
};

}  // namespace sheardem
