// Wall time per stage of the time step, for `sheardem bench`. A Lap with no StageTimes does nothing
// (no fence, no clock read), so the production step pays nothing for it; with StageTimes it fences
// the execution space before each reading, so device kernels are charged to their own stage.
#pragma once
#include <chrono>

namespace sheardem {

struct StageTimes {
  double integrate = 0;  // kicks, drift, affine shift, Lees-Edwards wrap
  double binning = 0;    // cell lists (and reordering)
  double neighbors = 0;  // Verlet list build, halves
  double history = 0;    // spring save / restore across rebuilds
  double forces = 0;     // contact law over pairs, spring update, gather
  double total() const { return integrate + binning + neighbors + history + forces; }
};

template <class ExecSpace>
class Lap {
 public:
  explicit Lap(StageTimes* t) : t_(t) {
    if (t_) {
      ExecSpace().fence();
      last_ = Clock::now();
    }
  }
  // the time since the last reading was charged elsewhere (a nested Lap)
  void reset() {
    if (!t_) return;
    ExecSpace().fence();
    last_ = Clock::now();
  }
  // charge the time since the last reading to one stage
  void operator()(double StageTimes::*stage) {
    if (!t_) return;
    ExecSpace().fence();
    const auto now = Clock::now();
    t_->*stage += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StageTimes* t_;
  Clock::time_point last_{};
};

}  // namespace sheardem
