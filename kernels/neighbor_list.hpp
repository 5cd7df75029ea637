// Verlet list with a skin. Rows are full (each pair in both rows) and sorted by partner index, so
// the list (and every force sum) is the same on every backend and thread count. Each pair is
// *owned* by its lower index: row i's slots k >= first_owned(i) hold the partners j > i. The force
// kernel evaluates a contact once, in its owner's slot, where its tangential spring lives (the other
// slot's spring stays zero). The gather kernel (kernels/forces.hpp) leaves the partner's share in
// the slot (pair_fx, pair_fy, pair_tj; allocated only when `shares` is set) and the partner
// collects it through reverse(i, k) = the slot of i in row j, for k < first_owned(i).
// Stripes (for the newton kernel): the cell rows of the build cut into an even number of stripes
// of at least two rows each, so a particle's partners lie in its own stripe or a next one;
// stripe_order lists the particles stripe by stripe (by cell, then by index).
// No atomics on any backend.
// Capacity per row is fixed; an overflow is detected by a reduction and the build is retried with
// a larger capacity, so no pair is ever dropped; a capacity far above the longest row shrinks.
#pragma once
#include <limits>
#include <stdexcept>
#include <string>

#include "kernels/binning.hpp"
#include "kernels/pair_tallies.hpp"
#include "system/system.hpp"

namespace sheardem {

template <class ExecSpace>
struct NeighborList {
  using memory_space = typename ExecSpace::memory_space;
  int capacity = 16;
  double skin = 0.3;
  bool shares = true;  // allocate the gather kernel's share slots (and reverse); also kept when
                       // the box has too few cell rows for stripes (the newton kernel then gathers)
  bool slots = false;  // build the stripes' flat owner slots and their scratch (the newton kernel)
  Kokkos::View<int*, memory_space> count;
  Kokkos::View<int*, memory_space> first_owned;  // first slot of row i whose partner j > i
  Kokkos::View<int**, memory_space> neighbors;
  Kokkos::View<int**, memory_space> reverse;     // for k < first_owned(i): slot of i in row nb(i, k)
  Kokkos::View<double**, memory_space> spring_x, spring_y;         // owner slots only
  Kokkos::View<double**, memory_space> pair_fx, pair_fy, pair_tj;  // owner slots: the partner's share
  int stripes = 0;                                 // even, >= 2; 0: too few cell rows (gather only)
  Kokkos::View<int*, memory_space> stripe_order;   // particles, stripe by stripe
  Kokkos::View<int*, memory_space> stripe_offset;  // stripe s: stripe_order[offset(s), offset(s+1))
  // The owner slots flat, in stripe order (particle stripe_order(p) owns slots
  // [owned_begin(p), owned_begin(p + 1))): slot t is row slot_i(t)'s slot k = slot_q(t) - i capacity,
  // partner slot_j(t). The host's vector kernel walks them (kernels/forces_newton.hpp).
  // After a build they are all the owner slots (near_margin infinite). select_near keeps only the
  // *near* ones, in the same order: the pair's gap |r_ij| - reach below near_margin (the law's
  // reach, r_i + r_j for contact laws), or its spring not zero. A slot left out is apart with no
  // spring, where the law gives exact zeros
  // (physics/contact_law.hpp), so leaving it out changes no bit of any sum (a sum that starts at
  // +0 and adds a +-0 is unchanged); the caller selects again before any pair left out can have
  // closed its gap (stages/simulation.hpp: the travel since the selection).
  Kokkos::View<int*, memory_space> owned_begin, slot_i, slot_j, slot_q;
  Kokkos::View<double*, memory_space> slot_ri, slot_rj;  // the pair's radii (read in one stream, not gathered)
  // The flat slots' springs, in slot order (slot_sx(t), slot_sy(t): slot t's), so that the newton
  // kernel reads and writes them as streams rather than gathering and scattering the rows. Which
  // copy is current is `springs_at`: the kernels bring the one they use up to date themselves
  // (newton the stream, gather the rows); code that reads the rows calls rows_current() first,
  // code that writes them calls rows_written() after (ContactHistory, the checkpoint, tests).
  Kokkos::View<double*, memory_space> slot_sx, slot_sy;
  enum class SpringsAt { both, slots, rows };  // (slots / rows: only that copy is current)
  mutable SpringsAt springs_at = SpringsAt::rows;  // (mutable: the kernels take the list as const)
  double near_margin = std::numeric_limits<double>::infinity();
  int flat_held = 0;  // the flat slots in use: owned_begin(n), read back once per flattening
  // What the law leaves for the sums, one block of about slot_block slots at a time: stripe pair h
  // (stripes 2h and 2h + 1, never at once) has rows [h block_slots, (h + 1) block_slots) of
  // slot_out(row, slot::fx) ... (one column per value, contiguous: LayoutLeft), so the scratch
  // in use (~25 kB per block) stays in the L1 cache and does not grow with N. Only for the newton
  // kernel (`slots`).
  static constexpr int slot_block = 256;
  int block_slots = 0;  // slot_block + capacity: room for the owner slots of any block
  Kokkos::View<double**, Kokkos::LayoutLeft, memory_space> slot_out;
  // The newton kernel's cumulative pair tallies of one step, per stripe: stripe_tally(s, k) is the
  // sum of tally k's terms over stripe s's owner slots in slot order (kernels/forces.hpp), which
  // the near selection does not change (it leaves out exact zeros only).
  Kokkos::View<double**, memory_space> stripe_tally;

  void allocate(int n) {
    count = Kokkos::View<int*, memory_space>("sheardem::Neighbor::count", n);
    first_owned = Kokkos::View<int*, memory_space>("sheardem::Neighbor::first_owned", n);
    neighbors = Kokkos::View<int**, memory_space>("sheardem::Neighbor::neighbors", n, capacity);
    spring_x = Kokkos::View<double**, memory_space>("sheardem::Neighbor::spring_x", n, capacity);
    spring_y = Kokkos::View<double**, memory_space>("sheardem::Neighbor::spring_y", n, capacity);
    const int share_cap = with_shares() ? capacity : 0;
    reverse = Kokkos::View<int**, memory_space>("sheardem::Neighbor::reverse", n, share_cap);
    pair_fx = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_fx", n, share_cap);
    pair_fy = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_fy", n, share_cap);
    pair_tj = Kokkos::View<double**, memory_space>("sheardem::Neighbor::pair_tj", n, share_cap);
  }

  // Pairs with |r_ij| < law.reach(r_i, r_j) + skin (physics/contact_law.hpp: beyond its reach a
  // law gives zeros). Springs are left zero (ContactHistory restores them).
  template <class Law>
  void build(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells, const Box& box, const Law& law) {
    const int n = sys.n;
    springs_at = SpringsAt::rows;  // (the old slots' springs belong to the old rows: saved before, or lost)
    stripes = stripe_count(cells.nc);
    if (count.extent(0) != std::size_t(n) || reverse.extent(1) != std::size_t(with_shares() ? capacity : 0))
      allocate(n);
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
    make_stripes(sys, cells);
  }

  // Cut the nc cell rows into an even number of stripes (a multiple of 4 from 8 rows) of >= 2 rows (stripe s: rows
  // [s nc / S, (s+1) nc / S)); the cells are row-major and sorted within, so a stripe is one
  // range of cells.particles. Fewer than 4 rows: no stripes.
  static int stripe_count(int nc) {
    // an even number per colour where the rows allow it: two threads share a colour evenly
    const int S = nc >= 8 ? 4 * (nc / 8) : 2 * (nc / 4);
    return S >= 2 ? S : 0;
  }
  bool with_shares() const { return shares || stripes < 2; }
  // Whether the build makes the newton kernel's flat owner slots (and select_near has them to select).
  bool with_flat_slots() const { return slots && stripes >= 2; }

  // (stripes: counted by build before the rows were filled, for with_shares())
  void make_stripes(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells) {
    const int nc = cells.nc;
    if (!with_flat_slots()) return;
    if (stripe_order.extent(0) != cells.particles.extent(0))
      stripe_order = Kokkos::View<int*, memory_space>("sheardem::Neighbor::stripe_order", cells.particles.extent(0));
    Kokkos::deep_copy(stripe_order, cells.particles);
    stripe_offset = Kokkos::View<int*, memory_space>("sheardem::Neighbor::stripe_offset", stripes + 1);
    if (stripe_tally.extent(0) != std::size_t(stripes))
      stripe_tally = Kokkos::View<double**, memory_space>("sheardem::Neighbor::stripe_tally", stripes, tally::n_cumulative);
    auto off = stripe_offset;
    auto cell_off = cells.offset;
    const int S = stripes;
    Kokkos::parallel_for(
        "sheardem::Neighbor::stripes", Kokkos::RangePolicy<ExecSpace>(0, S + 1),
        KOKKOS_LAMBDA(const int s) { off(s) = cell_off((s * nc / S) * nc); });
    flatten_owned_slots(sys, AllSlots{});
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
    Kokkos::View<double**, memory_space> sx, sy;
    Box box;
    Law law;
    double margin = std::numeric_limits<double>::infinity();
    KOKKOS_INLINE_FUNCTION bool operator()(int i, int k, int j) const {
      if (sx(i, k) != 0.0 || sy(i, k) != 0.0) return true;
      double dx = x(i) - x(j), dy = y(i) - y(j);
      box.minimum_image(dx, dy);
      const double reach = law.reach(0.5 * d(i), 0.5 * d(j)) + margin;
      return dx * dx + dy * dy < reach * reach;
    }
  };

  // Keep, of the owner slots, the near ones (after the springs are in their slots: a slot with a
  // spring is always kept). Only for the newton kernel's flat slots (`slots` and stripes).
  template <class Law>
  void select_near(const System<ExecSpace>& sys, const Box& box, double margin, const Law& law) {
    if (!with_flat_slots()) return;
    if (!(margin < std::numeric_limits<double>::infinity())) return flatten_owned_slots(sys, AllSlots{});
    flatten_owned_slots(sys, NearSlot<Law>{sys.x, sys.y, sys.diameter, spring_x, spring_y, box, law, margin});
  }

  // The springs' rows up to date (the stream's values stored into them where it is the current copy).
  void rows_current() const {
    if (springs_at == SpringsAt::slots) copy_slot_springs(true);
    if (springs_at != SpringsAt::rows) springs_at = SpringsAt::both;
  }
  // The flat slots' stream up to date (loaded from the rows where they are the current copy).
  void slots_current() const {
    if (springs_at != SpringsAt::rows) return;
    if (with_flat_slots()) copy_slot_springs(false);
    springs_at = SpringsAt::both;
  }
  // After a write to the rows (or, by the newton kernel, to the stream): only that copy is current.
  void rows_written() const { springs_at = SpringsAt::rows; }
  void slots_written() const { springs_at = SpringsAt::slots; }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  // to_rows: stream -> rows; else rows -> stream (over the flat slots in use)
  void copy_slot_springs(bool to_rows) const {
    auto si = slot_i;
    auto sq = slot_q;
    auto lx = spring_x;
    auto ly = spring_y;
    auto ssx = slot_sx;
    auto ssy = slot_sy;
    const int cap = capacity;
    Kokkos::parallel_for(
        "sheardem::Neighbor::slot_springs", Kokkos::RangePolicy<ExecSpace>(0, flat_held), KOKKOS_LAMBDA(const int t) {
          const int i = si(t), k = sq(t) - i * cap;
          if (to_rows) {
            lx(i, k) = ssx(t);
            ly(i, k) = ssy(t);
          } else {
            ssx(t) = lx(i, k);
            ssy(t) = ly(i, k);
          }
        });
  }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  template <class Near>
  void flatten_owned_slots(const System<ExecSpace>& sys, const Near& near) {
    rows_current();  // (the near test reads the rows' springs)
    near_margin = near.margin;
    const int n = int(stripe_order.extent(0));
    auto order = stripe_order;
    auto count_ = count;
    auto first = first_owned;
    auto nb = neighbors;
    if (owned_begin.extent(0) != std::size_t(n + 1))
      owned_begin = Kokkos::View<int*, memory_space>("sheardem::Neighbor::owned_begin", n + 1);
    auto begin = owned_begin;
    Kokkos::parallel_scan(
        "sheardem::Neighbor::owned_scan", Kokkos::RangePolicy<ExecSpace>(0, n + 1),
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
      slot_i = make("sheardem::Neighbor::slot_i");
      slot_j = make("sheardem::Neighbor::slot_j");
      slot_q = make("sheardem::Neighbor::slot_q");
      slot_ri = make_real("sheardem::Neighbor::slot_ri");
      slot_rj = make_real("sheardem::Neighbor::slot_rj");
      slot_sx = make_real("sheardem::Neighbor::slot_sx");
      slot_sy = make_real("sheardem::Neighbor::slot_sy");
    }
    block_slots = slot_block + capacity;
    const std::size_t rows = std::size_t(stripes / 2) * std::size_t(block_slots);
    if (slot_out.extent(0) < rows)
      slot_out = Kokkos::View<double**, Kokkos::LayoutLeft, memory_space>("sheardem::Neighbor::slot_out", rows, slot::count);
    auto si = slot_i;
    auto sj = slot_j;
    auto sq = slot_q;
    auto ri = slot_ri;
    auto rj = slot_rj;
    auto d = sys.diameter;
    const int cap = capacity;
    Kokkos::parallel_for(
        "sheardem::Neighbor::owned_fill", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int p) {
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
    copy_slot_springs(false);  // the new slots' springs from the rows (current above)
    springs_at = SpringsAt::both;
  }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  template <class Law>
  int fill(const System<ExecSpace>& sys, const CellList<ExecSpace>& cells, const Box& box, const Law& law) {
    auto count_ = count;
    auto nb = neighbors;
    auto sx = spring_x;
    auto sy = spring_y;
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
                  if (k < cap) {
                    nb(i, k) = j;
                    sx(i, k) = 0.0;
                    sy(i, k) = 0.0;
                  }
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
    const bool link = with_shares();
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
