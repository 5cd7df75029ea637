// The identification every sheardem HDF5 file carries on its root group, and the check a reader
// makes first, so that a wrong or foreign file gives one clear message instead of a missing
// dataset somewhere.
#pragma once
#include <cstdint>
#include <string>

#include "io/hdf5_file.hpp"

namespace sheardem::io {

// Root attributes format (string), format_version (int64), writer ("sheardem <version>").
void write_format_attrs(H5File& f, const std::string& format, std::int64_t version);

// Throws std::runtime_error "<file>: is a '<found>' file, expected '<format>'" (or "not a
// sheardem file" without a format attribute, or "format_version N is newer than this sheardem
// reads (max M)"). Returns the file's format_version.
std::int64_t check_format(const H5File& f, const std::string& format, std::int64_t max_version);

}  // namespace sheardem::io
