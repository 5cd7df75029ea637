#include "deck/compare.hpp"

#include <fmt/format.h>

#include <sstream>

#include "deck/toml_input.hpp"

namespace sheardem::deck {
namespace {

std::string as_toml(const toml::node& n) {
  if (const auto* d = n.as_floating_point()) return fmt::format("{}", d->get());  // shortest exact
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

// Every leaf under `t` as "prefix.key": the keys first, then the sub-tables ([x.derived]), so
// that the first change names the input key.
void walk(const toml::table& before, const toml::table& now, const std::string& prefix,
          std::vector<KeyChange>& out, std::vector<std::string>* absent) {
  std::vector<KeyChange> tables;  // the sub-tables' changes, after this table's own keys
  for (const auto& [k, v] : now) {
    if (!v.is_table()) continue;
    const std::string key = prefix + std::string(k.str());
    const toml::node* b = before.get(k.str());
    if (b && b->is_table()) walk(*b->as_table(), *v.as_table(), key + ".", tables, absent);
    else if (absent) absent->push_back(key);
  }
  for (const auto& [k, v] : now) {
    if (v.is_table()) continue;
    const std::string key = prefix + std::string(k.str());
    const toml::node* b = before.get(k.str());
    if (!b) {
      if (absent) absent->push_back(key);
      continue;
    }
    if (as_toml(*b) != as_toml(v)) out.push_back({key, as_toml(*b), as_toml(v)});
  }
  for (const auto& [k, v] : before)  // a key the restart deck no longer has
    if (!now.get(k.str()))
      out.push_back({prefix + std::string(k.str()), as_toml(v), "(absent)"});
  out.insert(out.end(), tables.begin(), tables.end());
}

}  // namespace

std::vector<KeyChange> trajectory_changes(const std::string& checkpoint_deck, const std::string& restart_deck,
                                          std::vector<std::string>* absent) {
  const toml::table b = parse_toml(checkpoint_deck, "the checkpoint's resolved deck");
  const toml::table n = parse_toml(restart_deck, "the restart's resolved deck");
  std::vector<KeyChange> out;
  for (const char* section : {"system", "contact", "shear"}) {
    const toml::table* bs = b[section].as_table();
    const toml::table* ns = n[section].as_table();
    if (ns && bs) walk(*bs, *ns, std::string(section) + ".", out, absent);
    else if (ns && absent) absent->push_back(section);
  }
  const toml::node* bdt = b["run"]["dt"].node();
  const toml::node* ndt = n["run"]["dt"].node();
  if (bdt && ndt && as_toml(*bdt) != as_toml(*ndt)) out.push_back({"run.dt", as_toml(*bdt), as_toml(*ndt)});
  return out;
}

std::string without_derived_tables(const std::string& text, const std::string& source) {
  toml::table t = parse_toml(text, source);
  for (auto&& [name, section] : t)
    if (auto* s = section.as_table()) s->erase("derived");
  std::ostringstream os;
  os << t;
  return os.str();
}

}  // namespace sheardem::deck
