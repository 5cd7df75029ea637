// The tangential springs of the listed pairs: their one owner. A pair's spring lives in its
// owner's slot of the list (kernels/neighbor_list.hpp: row i, slot k >= first_owned(i); the other
// slot's stays zero). Kept as the list's rows, (n, capacity), and, where the host's pair plan
// (kernels/host/pair_plan.hpp) walks the owner slots flat, also as a stream in its slot order, so
// that its kernel reads and writes them as streams. Which copy is current is private: rows() and
// stream() hand out their copy brought up to date, and after either only the copy handed out is
// current (its taker may write it), so no caller keeps the two in step by hand. Both are cheap
// when nothing changed (a flag); a copy between them is one kernel over the mapped slots.
#pragma once
#include <stdexcept>

#include "core/kokkos_compat.hpp"

namespace sheardem {

template <class ExecSpace>
class PairSprings {
 public:
  using memory_space = typename ExecSpace::memory_space;
  using rows_view = Kokkos::View<double**, memory_space>;
  using stream_view = Kokkos::View<double*, memory_space>;
  using index_view = Kokkos::View<int*, memory_space>;
  struct Rows {
    rows_view x, y;  // (n, capacity): slot k of row i
  };
  struct Stream {
    stream_view x, y;  // slot t of the map (map_stream), t < held()
  };

  // Zero springs in rows of (n, capacity) (a build: the old springs belong to the old rows, saved
  // before or lost); no stream is mapped.
  void reset(int n, int capacity) {
    if (x_.extent(0) != std::size_t(n) || x_.extent(1) != std::size_t(capacity)) {
      x_ = rows_view("sheardem::Springs::x", n, capacity);
      y_ = rows_view("sheardem::Springs::y", n, capacity);
    } else {
      Kokkos::deep_copy(x_, 0.0);
      Kokkos::deep_copy(y_, 0.0);
    }
    held_ = 0;
    at_ = Current::rows;
  }

  // The rows, up to date; afterwards only they are current.
  Rows rows() {
    if (at_ == Current::stream) copy(true);
    at_ = Current::rows;
    return Rows{x_, y_};
  }

  // The stream over the mapped slots, up to date; afterwards only it is current.
  Stream stream() {
    if (at_ == Current::rows && held_ > 0) copy(false);
    at_ = Current::stream;
    return Stream{sx_, sy_};
  }

  // Map the stream onto the rows: its slot t is row slot_i(t)'s slot slot_q(t) - slot_i(t) capacity,
  // for t < held; every slot left out must hold a zero spring (the plan keeps every slot with a
  // spring). The rows are brought up to date first; the stream is loaded from them when asked for.
  void map_stream(const index_view& slot_i, const index_view& slot_q, int held) {
    rows();
    if (slot_i.extent(0) < std::size_t(held) || slot_q.extent(0) < std::size_t(held))
      throw std::logic_error("sheardem: the springs' stream map is shorter than its slots");
    si_ = slot_i;
    sq_ = slot_q;
    held_ = held;
    if (sx_.extent(0) < std::size_t(held)) {
      sx_ = stream_view("sheardem::Springs::stream_x", slot_i.extent(0));
      sy_ = stream_view("sheardem::Springs::stream_y", slot_i.extent(0));
    }
  }
  int held() const { return held_; }
  int capacity() const { return int(x_.extent(1)); }

  // (public: CUDA's extended lambdas may not sit in private member functions)
  // to_rows: stream -> rows; else rows -> stream (over the mapped slots)
  void copy(bool to_rows) const {
    auto si = si_;
    auto sq = sq_;
    auto lx = x_;
    auto ly = y_;
    auto ssx = sx_;
    auto ssy = sy_;
    const int cap = capacity();
    Kokkos::parallel_for(
        "sheardem::Springs::copy", Kokkos::RangePolicy<ExecSpace>(0, held_), KOKKOS_LAMBDA(const int t) {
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

 private:
  enum class Current { rows, stream };
  rows_view x_, y_;
  stream_view sx_, sy_;
  index_view si_, sq_;
  int held_ = 0;
  Current at_ = Current::rows;
};

}  // namespace sheardem
