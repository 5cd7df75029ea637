// The resolved deck: every input with the value the run used, derived values in check tables,
// comments with units, all walked from the key tables (keys.cpp). Reading it back gives the same
// Params (tested), so a run's output folder holds everything needed to repeat it.
#include <fmt/format.h>

#include <string>

#include "deck/deck.hpp"
#include "deck/format.hpp"
#include "deck/keys.hpp"

namespace sheardem {

namespace {

using deck::Type;
using deck::Value;

void header(std::string& out, std::string_view name, std::string_view comment) {
  out += fmt::format("\n[{}]  # {}\n", name, comment);
}

void entry(std::string& out, std::string_view key, const std::string& value, std::string_view comment) {
  out += fmt::format("{:<36}  # {}\n", fmt::format("{} = {}", key, value), comment);
}

// A value as TOML: floats in shortest round-trip form, so the round trip is exact.
std::string toml_value(Type type, const Value& v) {
  switch (type) {
    case Type::integer: return fmt::format("{}", std::get<std::int64_t>(v));
    case Type::real: return deck::toml_real(std::get<double>(v));
    case Type::boolean: return std::get<bool>(v) ? "true" : "false";
    case Type::text: return deck::toml_string(std::get<std::string>(v));
    case Type::reals: return deck::toml_reals(std::get<std::vector<double>>(v));
  }
  return "";
}

// A comment must stay on its line whatever the deck's file name holds.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// Only the keys the original deck used are inputs (e_n, t_m or k_n, eta_n; strain or steps):
// the other ones of such a pair are derived checks, or they would contradict.
void write_section(std::string& out, const deck::SectionKeys& t, const Params& p) {
  header(out, t.name, t.comment);
  for (const deck::Key& k : t.keys)
    if (k.get && (k.written == nullptr || k.written(p))) entry(out, k.name, toml_value(k.type, k.get(p)), k.comment);
  if (t.derived.empty()) return;
  header(out, fmt::format("{}.derived", t.name), "checks, computed from the inputs above; delete after editing them");
  for (const deck::DerivedKey& d : t.derived) {
    if (d.written != nullptr && !d.written(p)) continue;
    const double x = d.value(p);
    entry(out, d.name, d.type == Type::integer ? fmt::format("{}", static_cast<std::int64_t>(x)) : deck::toml_real(x),
          d.comment);
  }
}

}  // namespace

std::string resolved_toml(const Params& p) {
  std::string out;
  out += "# sheardem resolved deck: every input with the value this run used.\n";
  out += fmt::format("# From: {}\n", one_line(p.source));
  out += "# Units: mass m = 1, mean diameter d_m = 1, time t_m = eta_n / k_n.\n";
  out += "# The [*.derived] tables are checks: reading this deck verifies them (relative 1e-12).\n";
  for (const deck::SectionKeys& t : deck::key_tables())
    if (t.in_run_deck) write_section(out, t, p);  // [spectrum], [theory]: written here by their tables
  return out;
}

}  // namespace sheardem
