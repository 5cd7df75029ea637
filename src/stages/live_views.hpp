// The bytes of every sheardem View alive in one memory space, counted from Kokkos' allocation
// callbacks (every View allocation and release passes there), so no list of Views is kept by hand:
// the System's fields, the cells, the list, its springs, the host pair plan, the history
// (`sheardem bench`'s bytes_per_particle). One at a time: it holds Kokkos' allocation callbacks.
#pragma once
#include <cstdint>
#include <cstring>

#include "core/kokkos_compat.hpp"

namespace sheardem {

class LiveViews {
 public:
  explicit LiveViews(const char* space) {
    space_ = space;
    bytes_ = 0;
    Kokkos::Tools::Experimental::set_allocate_data_callback(on_allocate);
    Kokkos::Tools::Experimental::set_deallocate_data_callback(on_deallocate);
  }
  ~LiveViews() {
    Kokkos::Tools::Experimental::set_allocate_data_callback(nullptr);
    Kokkos::Tools::Experimental::set_deallocate_data_callback(nullptr);
  }
  LiveViews(const LiveViews&) = delete;
  LiveViews& operator=(const LiveViews&) = delete;
  // allocated minus released since construction
  double bytes() const { return double(bytes_); }

 private:
  static bool ours(const Kokkos::Tools::SpaceHandle& h, const char* label) {
    return std::strcmp(h.name, space_) == 0 && std::strncmp(label, "sheardem::", 10) == 0;
  }
  static void on_allocate(const Kokkos::Tools::SpaceHandle h, const char* label, const void*, const std::uint64_t size) {
    if (ours(h, label)) bytes_ += std::int64_t(size);
  }
  static void on_deallocate(const Kokkos::Tools::SpaceHandle h, const char* label, const void*,
                            const std::uint64_t size) {
    if (ours(h, label)) bytes_ -= std::int64_t(size);
  }
  static inline const char* space_ = "";
  static inline std::int64_t bytes_ = 0;
};

}  // namespace sheardem
