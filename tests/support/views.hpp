// Host vectors to device Views for kernel tests.
#pragma once
#include <Kokkos_Core.hpp>

#include <vector>

namespace sheardem::test {

template <class E>
Kokkos::View<double*, typename E::memory_space> to_view(const std::vector<double>& v) {
  Kokkos::View<double*, typename E::memory_space> d("test", v.size());
  auto h = Kokkos::create_mirror_view(d);
  for (std::size_t i = 0; i < v.size(); ++i) h(i) = v[i];
  Kokkos::deep_copy(d, h);
  return d;
}

}  // namespace sheardem::test
