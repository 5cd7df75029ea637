// The invariants every validated file keeps, checked on what a reader returned. The first broken
// one is the finding, named by the field (and the index) so that its kind is counted apart.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace sheardem::fuzz {

struct Broken {
  std::string kind;    // "<field>: <rule>" (what report mode counts)
  std::string detail;  // with the index and value
};

class Invariants {
 public:
  const std::optional<Broken>& broken() const { return broken_; }

  void finite(const std::string& field, double v) {
    if (!std::isfinite(v)) fail(field + ": not finite", fmt::format("{} = {}", field, v));
  }
  void finite(const std::string& field, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size() && !broken_; ++k)
      if (!std::isfinite(v[k])) fail(field + ": not finite", fmt::format("{}[{}] = {}", field, k, v[k]));
  }
  void positive(const std::string& field, double v) {
    if (!(v > 0 && std::isfinite(v))) fail(field + ": not finite and > 0", fmt::format("{} = {}", field, v));
  }
  void positive(const std::string& field, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size() && !broken_; ++k)
      if (!(v[k] > 0 && std::isfinite(v[k])))
        fail(field + ": not finite and > 0", fmt::format("{}[{}] = {}", field, k, v[k]));
  }
  void at_least(const std::string& field, double v, double lo) {
    if (!(v >= lo)) fail(fmt::format("{}: below {}", field, lo), fmt::format("{} = {}", field, v));
  }
  void length(const std::string& field, std::size_t got, std::size_t want) {
    if (got != want) fail(field + ": wrong length", fmt::format("{} has {} values, expected {}", field, got, want));
  }
  // ids unique and in 0 .. n-1
  void ids(const std::string& field, const std::vector<std::uint64_t>& id) {
    std::set<std::uint64_t> seen;
    for (std::size_t k = 0; k < id.size() && !broken_; ++k) {
      if (id[k] >= id.size())
        fail(field + ": id out of range", fmt::format("{}[{}] = {} (N = {})", field, k, id[k], id.size()));
      else if (!seen.insert(id[k]).second)
        fail(field + ": duplicate id", fmt::format("{}[{}] = {} twice", field, k, id[k]));
    }
  }
  void species(const std::string& field, const std::vector<std::int32_t>& s) {
    for (std::size_t k = 0; k < s.size() && !broken_; ++k)
      if (s[k] != 0 && s[k] != 1) fail(field + ": not 0 or 1", fmt::format("{}[{}] = {}", field, k, s[k]));
  }
  // every contact names two existing ids, not the same one twice
  void contacts(const std::vector<std::uint64_t>& id, const std::vector<std::uint64_t>& ci,
                const std::vector<std::uint64_t>& cj) {
    const std::set<std::uint64_t> ids(id.begin(), id.end());
    for (std::size_t k = 0; k < ci.size() && k < cj.size() && !broken_; ++k) {
      if (!ids.count(ci[k]) || !ids.count(cj[k]))
        fail("contacts: names a missing id", fmt::format("contact {} = ({}, {})", k, ci[k], cj[k]));
      else if (ci[k] == cj[k])
        fail("contacts: a disk in contact with itself", fmt::format("contact {} = ({}, {})", k, ci[k], cj[k]));
    }
  }

 private:
  void fail(std::string kind, std::string detail) {
    if (!broken_) broken_ = Broken{std::move(kind), std::move(detail)};
  }
  std::optional<Broken> broken_;
};

}  // namespace sheardem::fuzz
