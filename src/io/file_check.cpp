#include "io/file_check.hpp"

#include <fmt/format.h>

namespace sheardem::io {

void FileCheck::fail(const std::string& field, const std::string& what) const {
  throw FileError(fmt::format("{}: {}: {}", file_, field, what));
}

void FileCheck::fail_value(const std::string& field, std::size_t index, double value,
                           const std::string& allowed) const {
  throw FileError(fmt::format("{}: {}[{}] = {}: not allowed (allowed: {})", file_, field, index, value, allowed));
}

void FileCheck::fail_value(const std::string& field, double value, const std::string& allowed) const {
  throw FileError(fmt::format("{}: {} = {}: not allowed (allowed: {})", file_, field, value, allowed));
}

std::string FileCheck::range(double lo, double hi) { return fmt::format("{} to {}", lo, hi); }

}  // namespace sheardem::io
