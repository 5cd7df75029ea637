#include "deck/format.hpp"

#include <fmt/format.h>

namespace sheardem::deck {

std::string toml_real(double x) {
  std::string s = fmt::format("{}", x);  // fmt's default is the shortest round-trip form
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "1" would read as an integer
  return s;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if ((c < 0x20 && c != '\t') || c == 0x7f) {
      out += fmt::format("\\u{:04X}", c);  // TOML forbids raw control characters
    } else {
      out += ch;  // bytes >= 0x80: UTF-8 that toml++ already validated
    }
  }
  return out + "\"";
}

std::string toml_reals(const std::vector<double>& xs) {
  std::string out = "[";
  for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + toml_real(xs[i]);
  return out + "]";
}

}  // namespace sheardem::deck
