#include "io/format_check.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "io/file_check.hpp"
#include "sheardem/config.hpp"

namespace sheardem::io {

void write_format_attrs(H5File& f, const std::string& format, std::int64_t version) {
  f.write_attr("/", "format", format);
  f.write_attr("/", "format_version", version);
  f.write_attr("/", "writer", std::string("sheardem ") + SHEARDEM_VERSION);
}

std::int64_t check_format(const H5File& f, const std::string& format, std::int64_t max_version) {
  if (!f.has_attr("/", "format") || f.attr_kind("/", "format") != AttrKind::string)
    throw FileError(fmt::format(
        "{}: not a sheardem file (no 'format' attribute on /), expected a '{}' file", f.path(),
        format));
  const std::string found = f.read_string_attr("/", "format");
  if (found != format)
    throw FileError(
        fmt::format("{}: is a '{}' file, expected a '{}' file", f.path(), found, format));
  const auto version = f.read_attr<std::int64_t>("/", "format_version");
  if (version < 1 || version > max_version)
    throw FileError(fmt::format(
        "{}: {} format_version {} is not one this sheardem reads (1 to {})", f.path(), format,
        version, max_version));
  return version;
}

}  // namespace sheardem::io
