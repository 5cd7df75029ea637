// The portable Kokkos subset (../shared/KOKKOS.md): everything version-gated lives here, so the
// rest of sheardem compiles unchanged against Kokkos 3.4.01 and 4.x / 5.x.
#pragma once
#include <Kokkos_Core.hpp>

#include "core/constants.hpp"

namespace sheardem {
namespace kmath {
#if KOKKOS_VERSION >= 30700
using ::Kokkos::sqrt;
using ::Kokkos::floor;
using ::Kokkos::fabs;
using ::Kokkos::exp;
using ::Kokkos::cos;
using ::Kokkos::sin;
using ::Kokkos::isfinite;
#else
using ::Kokkos::Experimental::sqrt;
using ::Kokkos::Experimental::floor;
using ::Kokkos::Experimental::fabs;
using ::Kokkos::Experimental::exp;
using ::Kokkos::Experimental::cos;
using ::Kokkos::Experimental::sin;
using ::Kokkos::Experimental::isfinite;
#endif
}  // namespace kmath

// Kokkos::min/max are 3.7+, std::min is not device-callable.
template <class T>
KOKKOS_INLINE_FUNCTION constexpr T kmin(T a, T b) { return a < b ? a : b; }
template <class T>
KOKKOS_INLINE_FUNCTION constexpr T kmax(T a, T b) { return a < b ? b : a; }

// A fixed-size array of sums for one parallel_reduce (rule 9 of KOKKOS.md: 3.4 needs the
// volatile overloads, 4.x rejects a volatile-only one).
template <int K>
struct Sums {
  double v[K];
  KOKKOS_INLINE_FUNCTION Sums() {
    for (int k = 0; k < K; ++k) v[k] = 0.0;
  }
  KOKKOS_INLINE_FUNCTION Sums& operator+=(const Sums& o) {
    for (int k = 0; k < K; ++k) v[k] = v[k] + o.v[k];
    return *this;
  }
#if KOKKOS_VERSION < 40000
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile Sums& o) volatile {
    for (int k = 0; k < K; ++k) v[k] = v[k] + o.v[k];
  }
#endif
};

}  // namespace sheardem

namespace Kokkos {  // reduction identity for Sums<K>
template <int K>
struct reduction_identity<sheardem::Sums<K>> {
  KOKKOS_FORCEINLINE_FUNCTION static sheardem::Sums<K> sum() { return sheardem::Sums<K>(); }
};
}  // namespace Kokkos
