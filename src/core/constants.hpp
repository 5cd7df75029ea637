// Mathematical constants, host and device alike, without Kokkos (the deck parser includes it too).
#pragma once

namespace sheardem {

constexpr double kPi = 3.14159265358979323846;

}  // namespace sheardem
