#include "deck/show.hpp"

#include <fmt/format.h>

#include <sstream>

#include "deck/format.hpp"

namespace sheardem::deck {

std::string show_node(const toml::node& n) {
  if (const auto* v = n.as_floating_point()) return fmt::format("{}", v->get());
  if (const auto* v = n.as_string()) return toml_string(v->get());
  if (n.is_table()) return "{...} (a table)";
  if (const auto* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + show_node(*a->get(i));
    s += "]";
    return s.size() > 80 ? s.substr(0, 76) + "...]" : s;
  }
  std::ostringstream os;
  n.visit([&os](const auto& v) { os << v; });
  std::string s = os.str();
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s.size() > 80 ? s.substr(0, 77) + "..." : s;
}

}  // namespace sheardem::deck
