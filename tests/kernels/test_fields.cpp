// The field table (system/fields.hpp) is the one list of per-particle quantities: these tests
// iterate the table itself, so a field added to it is covered without editing them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "kernels/reorder.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;
using Perm = Kokkos::View<int*, Exec::memory_space>;

// Every value of every field distinct: field f, particle i, component k.
template <class T>
T pattern(int f, int i, int k) {
  if constexpr (std::is_floating_point_v<T>) return T(f) * 1e6 + T(i) + 0.1 * T(k) + 1.0 / 3.0;
  else return T(100000 * f + 10 * i + k);
}

// The values of one field on the host, row-major (n x components).
template <class V>
std::vector<typename V::value_type> values(const V& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  const int cols = V::rank == 1 ? 1 : int(h.extent(1));
  std::vector<typename V::value_type> out;
  for (int i = 0; i < int(h.extent(0)); ++i)
    for (int k = 0; k < cols; ++k) {
      if constexpr (V::rank == 1) out.push_back(h(i));
      else out.push_back(h(i, k));
    }
  return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

System<Exec> patterned_system(int n) {
  HostSystem h(n);
  int index = 0;
  for_each_field([&](auto f) {
    using F = decltype(f);
    using T = typename F::element;
    auto v = F::of(h);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < F::components; ++k) {
        if constexpr (F::components == 1) v(i) = pattern<T>(index, i, k);
        else v(i, k) = pattern<T>(index, i, k);
      }
    ++index;
  });
  System<Exec> s(n);
  copy_fields(s, h, [](auto) { return true; });
  return s;
}

Perm device_perm(const std::vector<int>& p) {
  Perm d("perm", p.size());
  auto h = Kokkos::create_mirror_view(d);
  for (std::size_t i = 0; i < p.size(); ++i) h(i) = p[i];
  Kokkos::deep_copy(d, h);
  return d;
}

TEST(Fields, EveryFieldMovesWithItsParticle) {
  for_each_field([](auto f) {  // a per-particle quantity left behind would be scrambled
    using F = decltype(f);
    EXPECT_TRUE(F::reordered) << F::name << " is not reordered";
  });
}

TEST(Fields, ReorderMovesEveryFieldAndItsInverseRestoresIt) {
  const int n = 53;
  System<Exec> s = patterned_system(n);
  const HostSystem before = host_copy(s);
  std::vector<int> perm(n), inverse(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(20240613));
  for (int i = 0; i < n; ++i) inverse[perm[i]] = i;

  permute_fields(s, device_perm(perm));  // new particle i is old particle perm[i]
  int checked = 0;
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::reordered) {
      const auto old = values(F::of(before)), now = values(F::of(s));
      ASSERT_EQ(now.size(), std::size_t(n * F::components)) << F::name;
      auto expected = old;
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < F::components; ++k)
          expected[std::size_t(i * F::components + k)] = old[std::size_t(perm[i] * F::components + k)];
      EXPECT_TRUE(same_bits(now, expected)) << F::name << " did not move with its particle";
      ++checked;
    }
  });
  EXPECT_EQ(checked, field::All::size);

  permute_fields(s, device_perm(inverse));
  for_each_field([&](auto f) {
    using F = decltype(f);
    EXPECT_TRUE(same_bits(values(F::of(s)), values(F::of(before)))) << F::name << " not restored bit for bit";
  });
}

TEST(Fields, HostCopyHoldsEveryField) {
  const int n = 17;
  const System<Exec> s = patterned_system(n);
  const HostSystem h = host_copy(s);
  System<Exec> back(n);
  copy_fields(back, h, [](auto) { return true; });
  EXPECT_EQ(h.n, n);
  for_each_field([&](auto f) {
    using F = decltype(f);
    EXPECT_TRUE(same_bits(values(F::of(h)), values(F::of(s)))) << F::name;
    EXPECT_TRUE(same_bits(values(F::of(back)), values(F::of(s)))) << F::name;
  });
}

}  // namespace
