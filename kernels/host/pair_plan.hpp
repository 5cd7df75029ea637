// The host's pair plan: how the newton kernel (kernels/host/forces_newton.hpp) walks the portable
// list (kernels/neighbor_list.hpp) on a host backend. Everything here is host speed machinery; the
// list, the law and the gather kernel do not know it (as LAMMPS keeps its OPENMP/INTEL styles
// apart from KOKKOS). It owns:
//  - stripes: the cell rows of the build cut into an even number of stripes of >= 2 rows each, so
//    a particle's partners lie in its own stripe or a next one; stripe_order lists the particles
//    stripe by stripe (by cell, then by index). Stripes of one colour (s even / s odd) never
//    write the same particle, so a colour's stripes run in parallel.
//  - flat owner slots, in stripe order: particle stripe_order(p) owns slots [owned_begin(p),
//    owned_begin(p + 1)); slot t is row slot_i(t)'s slot slot_q(t) - i capacity, partner slot_j(t),
//    radii slot_ri(t), slot_rj(t). The springs' stream is mapped onto them (pair_springs.hpp).
//  - the near selection and its travel bound: after a build the flat slots are every owner slot;
//    select_near then keeps only the near ones, in the same order: the pair's gap |r_ij| - reach
//    below the margin (the law's reach, physics/contact_law.hpp), or its spring not zero. A slot
//    left out is apart with no spring, where the law gives exact zeros, so leaving it out changes
//    no bit of any sum (a sum that starts at +0 and adds a +-0 is unchanged). It selects again
//    before any pair left out can have closed its gap.
//  - the scratch the law leaves its values in, a block of about slot_block slots at a time.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "kernels/binning.hpp"
#include "kernels/neighbor_list.hpp"
#include "kernels/pair_tallies.hpp"

namespace sheardem {

template <class ExecSpace>
struct HostPairPlan {
  using memory_space = typename ExecSpace::memory_space;
  bool wanted = false;  // build the plan at each list build (the newton kernel's runs)
  int stripes = 0;      // even, >= 2; 0: too few cell rows (the newton kernel then gathers)
  Kokkos::View<int*, memory_space> stripe_order;   // particles, stripe by stripe
  Kokkos::View<int*, memory_space> stripe_offset;  // stripe s: stripe_order[offset(s), offset(s+1))
  Kokkos::View<int*, memory_space> owned_begin, slot_i, slot_j, slot_q;
  Kokkos::View<double*, memory_space> slot_ri, slot_rj;  // the pair's radii (read in one stream, not gathered)
  int flat_held = 0;  // the flat slots in use: owned_begin(n), read back once per flattening
  double near_margin = std::numeric_limits<double>::infinity();
  // What the law leaves for the sums, one block of about slot_block slots at a time: stripe pair h
  // (stripes 2h and 2h + 1, never at once) has rows [h block_slots, (h + 1) block_slots) of
  // slot_out(row, slot::fx) ... (one column per value, contiguous: LayoutLeft), so the scratch
  // in use (~25 kB per block) stays in the L1 cache and does not grow with N.
  static constexpr int slot_block = 256;
  int block_slots = 0;  // slot_block + capacity: room for the owner slots of any block
  Kokkos::View<double**, Kokkos::LayoutLeft, memory_space> slot_out;

  // Cut the nc cell rows into an even number of stripes (a multiple of 4 from 8 rows) of >= 2 rows
  // (stripe s: rows [s nc / S, (s+1) nc / S)); the cells are row-major and sorted within, so a
  // stripe is one range of cells.particles. Fewer than 4 rows: no stripes.
  static int stripe_count(int nc) {
    // an even number per colour where the rows allow it: two threads share a colour evenly
    const int S = nc >= 8 ? 4 * (nc / 8) : 2 * (nc / 4);
    return S >= 2 ? S : 0;
  }
  // Whether a box of nc cell rows has stripes (else the newton kernel gathers: the list needs shares).
  static bool stripes_in(int nc) { return stripe_count(nc) >= 2; }
  bool active() const { return wanted && stripes >= 2; }

  // After the list's build and its springs' restore: the stripes and every owner slot flat.
  void build(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells, NeighborList<ExecSpace>& list) {
    stripes = wanted ? stripe_count(cells.nc) : 0;
    travel_ = kNever;  // the build holds every owner slot: select at the next step
    if (!active()) return;
    const int nc = cells.nc;
    if (stripe_order.extent(0) != cells.particles.extent(0))
      stripe_order = Kokkos::View<int*, memory_space>("sheardem::Plan::stripe_order", cells.particles.extent(0));
    Kokkos::deep_copy(stripe_order, cells.particles);
    stripe_offset = Kokkos::View<int*, memory_space>("sheardem::Plan::stripe_offset", stripes + 1);
    auto off = stripe_offset;
    auto cell_off = cells.offset;
    const int S = stripes;
    Kokkos::parallel_for(
        "sheardem::Plan::stripes", Kokkos::RangePolicy<ExecSpace>(0, S + 1),
        KOKKOS_LAMBDA(const int s) { off(s) = cell_off((s * nc / S) * nc); });
    flatten_owned_slots(sys, list, AllSlots{});
  }

  // The near slots' margin: by default set at each selection to kNearSteps times that step's
  // travel bound (so a selection every ~kNearSteps steps, whatever the rate); a test may fix it.
  // Any margin gives the same bits (a test: 0 selects every step, infinity never).
  void fix_near_margin(double m) {
    if (!(m >= 0.0)) throw std::invalid_argument("sheardem: near margin must be >= 0 (got " + std::to_string(m) + ")");
    fixed_ = m;
    travel_ = kNever;
  }
  std::int64_t selections() const { return selections_; }

  // A step's moves (after its drift, before its forces): a pair left out had a gap >= margin at
  // the selection; since then its gap shrank by at most twice the sum of the steps' largest moves
  // |dr|max plus the shear's dgamma |dy| <= dgamma cutoff per step. Adds this step's bound and
  // returns whether it reached the margin: then select_near must run before the forces, so that no
  // pair left out can touch.
  bool travelled(double step_move2, double dgamma, double cutoff) {
    if (!active()) return false;
    step_travel_ = 2.0 * std::sqrt(step_move2) + dgamma * cutoff;
    travel_ += step_travel_;
    return !(travel_ < near_margin);
  }

  // The near slots selected again (after travelled() said so), with a margin of kNearSteps times
  // the last step's bound unless a margin is fixed.
  template <class Law>
  void select_near(const System<ExecSpace>& sys, const Box& box, NeighborList<ExecSpace>& list, const Law& law,
                   double skin) {
    // (between a floor, so that a still system does not select at every step, and the skin)
    const double ahead = kNearSteps * step_travel_, floor = 1e-3 * skin;
    const double adaptive = ahead < floor ? floor : ahead < skin ? ahead : skin;
    const double margin = fixed_ >= 0.0 ? fixed_ : adaptive;
    if (!(margin < kNever)) flatten_owned_slots(sys, list, AllSlots{});
    else flatten_owned_slots(sys, list, NearSlot<Law>{sys.x, sys.y, sys.diameter, list.springs.rows(), box, law, margin});
    travel_ = 0.0;
    ++selections_;
  }

  // Which owner slots the flat slots hold: all (after a build), or the near ones: the pair's gap
  // to the law's reach below the margin, or a spring.
  struct AllSlots {
    double margin = std::numeric_limits<double>::infinity();
    KOKKOS_INLINE_FUNCTION bool operator()(int, int, int) const { return true; }
  };
  template <class Law>
  struct NearSlot {
    typename System<ExecSpace>::template view<double*> x, y, d;
    typename PairSprings<ExecSpace>::Rows s;
    Box box;
    Law law;
    double margin = std::numeric_limits<double>::infinity();
    KOKKOS_INLINE_FUNCTION bool operator()(int i, int k, int j) const {
      if (s.x(i, k) != 0.0 || s.y(i, k) != 0.0) return true;
      double dx = x(i) - x(j), dy = y(i) - y(j);
      box.minimum_image(dx, dy);
      const double reach = law.reach(0.5 * d(i), 0.5 * d(j)) + margin;
      return dx * dx + dy * dy < reach * reach;
    }
  };

  // (public: CUDA's extended lambdas may not sit in private member functions)
  template <class Near>
  void flatten_owned_slots(const System<ExecSpace>& sys, NeighborList<ExecSpace>& list, const Near& near) {
    near_margin = near.margin;
    const int n = int(stripe_order.extent(0));
    auto order = stripe_order;
    auto count_ = list.count;
    auto first = list.first_owned;
    auto nb = list.neighbors;
    if (owned_begin.extent(0) != std::size_t(n + 1))
      owned_begin = Kokkos::View<int*, memory_space>("sheardem::Plan::owned_begin", n + 1);
    auto begin = owned_begin;
    Kokkos::parallel_scan(
        "sheardem::Plan::owned_scan", Kokkos::RangePolicy<ExecSpace>(0, n + 1),
        KOKKOS_LAMBDA(const int p, int& sum, const bool final) {
          if (final) begin(p) = sum;
          if (p == n) return;
          const int i = order(p);
          for (int k = first(i); k < count_(i); ++k) sum += near(i, k, nb(i, k)) ? 1 : 0;
        });
    int total = 0;
    Kokkos::deep_copy(total, Kokkos::subview(begin, n));
    flat_held = total;
    if (slot_i.extent(0) < std::size_t(total)) {
      const int m = total + total / 8;  // room to grow a little before the next reallocation
      auto make = [m](const char* label) { return Kokkos::View<int*, memory_space>(std::string(label), m); };
      auto make_real = [m](const char* label) { return Kokkos::View<double*, memory_space>(std::string(label), m); };
      slot_i = make("sheardem::Plan::slot_i");
      slot_j = make("sheardem::Plan::slot_j");
      slot_q = make("sheardem::Plan::slot_q");
      slot_ri = make_real("sheardem::Plan::slot_ri");
      slot_rj = make_real("sheardem::Plan::slot_rj");
    }
    block_slots = slot_block + list.capacity;
    const std::size_t rows = std::size_t(stripes / 2) * std::size_t(block_slots);
    if (slot_out.extent(0) < rows)
      slot_out = Kokkos::View<double**, Kokkos::LayoutLeft, memory_space>("sheardem::Plan::slot_out", rows, slot::count);
    auto si = slot_i;
    auto sj = slot_j;
    auto sq = slot_q;
    auto ri = slot_ri;
    auto rj = slot_rj;
    auto d = sys.diameter;
    const int cap = list.capacity;
    Kokkos::parallel_for(
        "sheardem::Plan::owned_fill", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int p) {
          const int i = order(p);
          int t = begin(p);
          for (int k = first(i); k < count_(i); ++k) {
            if (!near(i, k, nb(i, k))) continue;
            si(t) = i;
            sj(t) = nb(i, k);
            sq(t) = i * cap + k;
            ri(t) = 0.5 * d(i);
            rj(t) = 0.5 * d(nb(i, k));
            ++t;
          }
        });
    list.springs.map_stream(slot_i, slot_q, flat_held);  // (every slot left out has no spring)
  }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  static constexpr double kNearSteps = 100.0;  // (measured: docs/performance.md)
  double fixed_ = -1.0;                        // a fixed margin (tests); < 0: kNearSteps steps' travel
  double travel_ = kNever;                     // the near slots' bound since their selection
  double step_travel_ = 0.0;                   // the last step's bound (travelled)
  std::int64_t selections_ = 0;
};

}  // namespace sheardem
