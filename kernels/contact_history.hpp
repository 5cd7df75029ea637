// Tangential spring history across neighbour rebuilds. Before a rebuild every nonzero spring is
// saved in its owner's row keyed by the partner's global id; rows move with their particle
// when particles are reordered; after the rebuild each new slot looks its partner up. A spring
// that is exactly zero carries no information, so only nonzero ones are kept. The row capacity
// grows (with a retry) when a particle has more springs than fit: none is ever dropped.
#pragma once
#include "kernels/neighbor_list.hpp"

namespace sheardem {

template <class ExecSpace>
struct ContactHistory {
  using memory_space = typename ExecSpace::memory_space;
  int capacity = 8;
  Kokkos::View<int*, memory_space> count;
  Kokkos::View<std::uint64_t**, memory_space> partner;
  Kokkos::View<double**, memory_space> sx, sy;

  void allocate(int n) {
    count = Kokkos::View<int*, memory_space>("sheardem::History::count", n);
    partner = Kokkos::View<std::uint64_t**, memory_space>("sheardem::History::partner", n, capacity);
    sx = Kokkos::View<double**, memory_space>("sheardem::History::sx", n, capacity);
    sy = Kokkos::View<double**, memory_space>("sheardem::History::sy", n, capacity);
  }

  // list -> history rows
  void save(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list) {
    if (count.extent(0) != std::size_t(sys.n)) allocate(sys.n);
    for (;;) {
      const int needed = save_pass(sys, list);
      if (needed <= capacity) return;
      capacity = needed + 4;
      allocate(sys.n);
    }
  }

  // history rows -> list. A pair's spring lives in its owner's slot (the lower index); after a
  // reordering the owner may be the other particle, whose row saved -s for the same pair
  // (s_ji = -s_ij), so the owner looks in its own row first and then in its partner's. Slots whose
  // pair has no saved spring start from zero; non-owner slots are zero.
  void restore(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list) const {
    const auto springs = list.springs.rows();
    auto cnt = count;
    auto pid = partner;
    auto hx = sx;
    auto hy = sy;
    auto ncount = list.count;
    auto first_owned = list.first_owned;
    auto nb = list.neighbors;
    auto lx = springs.x;
    auto ly = springs.y;
    auto id = sys.id;
    Kokkos::parallel_for(
        "sheardem::History::restore", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
          const int m = cnt(i);
          const std::uint64_t gi = id(i);
          for (int k = 0; k < first_owned(i); ++k) {
            lx(i, k) = 0.0;
            ly(i, k) = 0.0;
          }
          for (int k = first_owned(i); k < ncount(i); ++k) {
            const int j = nb(i, k);
            const std::uint64_t gj = id(j);
            double vx = 0.0, vy = 0.0;
            bool found = false;
            for (int h = 0; h < m; ++h) {
              if (pid(i, h) == gj) {
                vx = hx(i, h);
                vy = hy(i, h);
                found = true;
                break;
              }
            }
            if (!found) {
              for (int h = 0; h < cnt(j); ++h) {
                if (pid(j, h) == gi) {
                  vx = -hx(j, h);
                  vy = -hy(j, h);
                  break;
                }
              }
            }
            lx(i, k) = vx;
            ly(i, k) = vy;
          }
        });
  }

  // Move rows with their particles: row i of the result is row perm(i) of the input.
  void permute(const Kokkos::View<int*, memory_space>& perm) {
    const int n = int(count.extent(0));
    if (n == 0) return;
    ContactHistory old = *this;
    allocate(n);
    auto cnt = count;
    auto pid = partner;
    auto hx = sx;
    auto hy = sy;
    const int cap = capacity;
    Kokkos::parallel_for(
        "sheardem::History::permute", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          const int p = perm(i);
          cnt(i) = old.count(p);
          for (int h = 0; h < cap; ++h) {
            pid(i, h) = old.partner(p, h);
            hx(i, h) = old.sx(p, h);
            hy(i, h) = old.sy(p, h);
          }
        });
  }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  int save_pass(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list) {
    const auto springs = list.springs.rows();
    auto cnt = count;
    auto pid = partner;
    auto hx = sx;
    auto hy = sy;
    auto ncount = list.count;
    auto nb = list.neighbors;
    auto lx = springs.x;
    auto ly = springs.y;
    auto id = sys.id;
    const int cap = capacity;
    int most = 0;
    Kokkos::parallel_reduce(
        "sheardem::History::save", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
        KOKKOS_LAMBDA(const int i, int& local_max) {
          int m = 0;
          for (int k = 0; k < ncount(i); ++k) {
            if (lx(i, k) != 0.0 || ly(i, k) != 0.0) {
              if (m < cap) {
                pid(i, m) = id(nb(i, k));
                hx(i, m) = lx(i, k);
                hy(i, m) = ly(i, k);
              }
              ++m;
            }
          }
          cnt(i) = m;
          if (m > local_max) local_max = m;
        },
        Kokkos::Max<int>(most));
    return most;
  }
};

}  // namespace sheardem
