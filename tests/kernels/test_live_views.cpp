// LiveViews (src/stages/live_views.hpp), where `sheardem bench` gets its bytes per particle: every
// sheardem View allocated in the space counts with its size while it lives, nothing else counts.
#include <gtest/gtest.h>

#include "stages/live_views.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;
using Mem = Exec::memory_space;

TEST(LiveViews, CountsTheSheardemViewsAliveInTheSpace) {
  const LiveViews live(Mem::name());
  EXPECT_EQ(live.bytes(), 0.0);
  {
    Kokkos::View<double*, Mem> a("sheardem::Test::a", 1000);
    Kokkos::View<int**, Mem> b("sheardem::Test::b", 30, 7);
    Kokkos::View<double*, Mem> other("not_ours", 5000);  // another label: not the run's
    EXPECT_EQ(live.bytes(), 1000.0 * sizeof(double) + 30.0 * 7 * sizeof(int));
    {
      auto copy = a;  // a handle, no allocation
      EXPECT_EQ(live.bytes(), 1000.0 * sizeof(double) + 30.0 * 7 * sizeof(int));
    }
    b = Kokkos::View<int**, Mem>();  // released
    EXPECT_EQ(live.bytes(), 1000.0 * sizeof(double));
  }
  EXPECT_EQ(live.bytes(), 0.0);
}

}  // namespace
