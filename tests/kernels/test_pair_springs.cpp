// PairSprings (kernels/pair_springs.hpp), the one owner of the tangential springs: whichever copy
// a kernel wrote (the rows or the host plan's stream), the other handed out next holds the same
// values; a copy handed out with nothing changed moves nothing.
#include <gtest/gtest.h>

#include "kernels/pair_springs.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;
using Springs = PairSprings<Exec>;

// rows of 3 x 4 slots; the stream maps (row, slot) (0, 1), (2, 3), (1, 0), in that order
struct Fixture {
  Springs s;
  Kokkos::View<int*, Exec::memory_space> si{"si", 3}, sq{"sq", 3};
  Fixture() {
    s.reset(3, 4);
    auto hi = Kokkos::create_mirror_view(si);
    auto hq = Kokkos::create_mirror_view(sq);
    const int rows[3] = {0, 2, 1}, slots[3] = {1, 3, 0};
    for (int t = 0; t < 3; ++t) {
      hi(t) = rows[t];
      hq(t) = rows[t] * 4 + slots[t];
    }
    Kokkos::deep_copy(si, hi);
    Kokkos::deep_copy(sq, hq);
  }
};

template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

TEST(PairSprings, StreamWritesReachTheRows) {
  Fixture f;
  f.s.map_stream(f.si, f.sq, 3);
  const auto st = f.s.stream();
  auto hx = host(st.x);
  auto hy = host(st.y);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(hx(t), 0.0);  // loaded from the zero rows
    hx(t) = 1.0 + t;
    hy(t) = -1.0 - t;
  }
  Kokkos::deep_copy(st.x, hx);
  Kokkos::deep_copy(st.y, hy);
  const auto r = f.s.rows();
  auto rx = host(r.x);
  auto ry = host(r.y);
  EXPECT_EQ(rx(0, 1), 1.0);
  EXPECT_EQ(rx(2, 3), 2.0);
  EXPECT_EQ(rx(1, 0), 3.0);
  EXPECT_EQ(ry(1, 0), -3.0);
  double others = 0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) others += std::abs(rx(i, k)) + std::abs(ry(i, k));
  EXPECT_EQ(others, 2 * (1.0 + 2.0 + 3.0));  // nothing else written
}

TEST(PairSprings, RowWritesReachTheStream) {
  Fixture f;
  f.s.map_stream(f.si, f.sq, 3);
  (void)f.s.stream();  // the stream current...
  const auto r = f.s.rows();  // ...then the rows taken and written
  auto rx = host(r.x);
  rx(2, 3) = 7.0;
  rx(1, 0) = 5.0;
  Kokkos::deep_copy(r.x, rx);
  const auto st = f.s.stream();
  auto hx = host(st.x);
  EXPECT_EQ(hx(0), 0.0);
  EXPECT_EQ(hx(1), 7.0);
  EXPECT_EQ(hx(2), 5.0);
}

TEST(PairSprings, ResetZeroesAndUnmaps) {
  Fixture f;
  f.s.map_stream(f.si, f.sq, 3);
  const auto st = f.s.stream();
  Kokkos::deep_copy(st.x, 4.0);
  f.s.reset(3, 4);  // a rebuild: the old springs are gone, the stream unmapped
  EXPECT_EQ(f.s.held(), 0);
  auto rx = host(f.s.rows().x);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(rx(i, k), 0.0);
}

TEST(PairSprings, AShortMapIsRefused) {
  Fixture f;
  EXPECT_THROW(f.s.map_stream(f.si, f.sq, 4), std::logic_error);
}

}  // namespace
