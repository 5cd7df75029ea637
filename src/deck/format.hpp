// TOML text for single values, shared by the resolved-deck writer and the error messages.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace sheardem::deck {

// Shortest text that reads back to exactly x, always with a '.' or exponent so TOML sees a float.
std::string toml_real(double x);
// A TOML basic string: quoted, with '"', '\\' and control characters escaped.
std::string toml_string(std::string_view s);
std::string toml_reals(const std::vector<double>& xs);  // "[1.0, 2.0]"

}  // namespace sheardem::deck
