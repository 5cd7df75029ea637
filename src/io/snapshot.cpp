#include "io/snapshot.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "deck/resolved_attr.hpp"
#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
#include "io/frame_check.hpp"
#include "io/hdf5_file.hpp"

namespace sheardem::io {
namespace {

constexpr const char* kParticles = "/particles";

template <class T>
void check_length(const std::vector<T>& v, const char* name, std::size_t n) {
  if (v.size() != n)
    throw std::invalid_argument(
        fmt::format("snapshot: '{}' has {} values, 'id' has {}", name, v.size(), n));
}

// The fields the table (system/fields.hpp) marks snapshot, in table order.
template <class Fn>
void for_each_snapshot_field(Fn&& fn) {
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::snapshot) {
      static_assert(F::components == 1, "a snapshot field has one component");
      static_assert(F::snapshot_column < 3, "an (n, 3) snapshot dataset has columns 0, 1, 2");
      static_assert(F::snapshot_column < 0 || std::is_same_v<typename F::element, double>,
                    "a column of an (n, 3) snapshot dataset is a double");
      fn(f);
    }
  });
}

// One dataset of /particles: a 1-D field, or an (n, 3) array gathering the column fields of one
// dataset name (adjacent in the table; z = 0, ParaView wants 3D). "position" is the XDMF
// geometry, every other dataset an XDMF attribute.
struct SnapshotDataset {
  std::string name;
  bool vector = false;
  const char* number = "Float";  // XDMF NumberType and Precision
  int precision = 8;
};

template <class T>
SnapshotDataset scalar_dataset(const char* name) {
  if constexpr (std::is_same_v<T, std::uint64_t>) return {name, false, "UInt", 8};
  else if constexpr (std::is_same_v<T, std::int32_t>) return {name, false, "Int", 4};
  else {
    static_assert(std::is_same_v<T, double>, "snapshot fields are uint64, int32 or double");
    return {name, false, "Float", 8};
  }
}

// The datasets in the order they are written (a column dataset where its first column is).
std::vector<SnapshotDataset> snapshot_datasets() {
  std::vector<SnapshotDataset> out;
  for_each_snapshot_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::snapshot_column < 0) {
      out.push_back(scalar_dataset<typename F::element>(F::snapshot_dataset));
    } else if (out.empty() || out.back().name != F::snapshot_dataset) {
      for (const auto& d : out)
        if (d.name == F::snapshot_dataset)
          throw std::logic_error(fmt::format("snapshot: the columns of '{}' are not adjacent in the field table", d.name));
      out.push_back({F::snapshot_dataset, true, "Float", 8});
    }
  });
  return out;
}

std::string file_name_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string directory_prefix(const std::string& path) {  // "dir/" or ""
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// One <Grid> for the snapshot file `h5_name` with n particles at `time`: N vertex cells (implicit
// connectivity), Geometry XYZ from /particles/position, node-centred attributes.
std::string xdmf_grid(const std::string& h5_name, std::size_t n, double time,
                      const std::string& indent) {
  const std::string file = xml_escape(h5_name);
  auto item = [&](const char* dataset, const char* dims, const char* number, int precision) {
    return fmt::format(
        "{0}    <DataItem Dimensions=\"{1}\" NumberType=\"{2}\" Precision=\"{3}\" "
        "Format=\"HDF\">{4}:{5}/{6}</DataItem>\n",
        indent, dims, number, precision, file, kParticles, dataset);
  };
  const std::string n1 = std::to_string(n), n3 = n1 + " 3";
  auto attribute = [&](const char* name, const char* type, const std::string& dims,
                       const char* number, int precision) {
    return fmt::format("{0}  <Attribute Name=\"{1}\" AttributeType=\"{2}\" Center=\"Node\">\n",
                       indent, name, type) +
           item(name, dims.c_str(), number, precision) + indent + "  </Attribute>\n";
  };
  std::string g = fmt::format("{}<Grid Name=\"particles\" GridType=\"Uniform\">\n", indent);
  g += fmt::format("{}  <Time Value=\"{:.17g}\"/>\n", indent, time);
  g += fmt::format(
      "{}  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
      "NodesPerElement=\"1\"/>\n",
      indent, n);
  g += indent + "  <Geometry GeometryType=\"XYZ\">\n" + item("position", n3.c_str(), "Float", 8) +
       indent + "  </Geometry>\n";
  for (const SnapshotDataset& d : snapshot_datasets())
    if (d.name != "position")
      g += attribute(d.name.c_str(), d.vector ? "Vector" : "Scalar", d.vector ? n3 : n1, d.number,
                     d.precision);
  return g + indent + "</Grid>\n";
}

std::string xdmf_document(const std::string& body) {
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
         "  <Domain>\n" +
         body + "  </Domain>\n</Xdmf>\n";
}

}  // namespace

std::string xdmf_sidecar_path(const std::string& h5_path) {
  const std::string ext = ".h5";
  if (h5_path.size() > ext.size() &&
      h5_path.compare(h5_path.size() - ext.size(), ext.size(), ext) == 0)
    return h5_path.substr(0, h5_path.size() - ext.size()) + ".xmf";
  return h5_path + ".xmf";
}

void write_snapshot(const std::string& path, const Snapshot& s) {
  const std::size_t n = s.size();
  for_each_snapshot_field([&](auto f) {
    using F = decltype(f);
    check_length(F::of(s), F::name, n);
  });
  write_hdf5_atomically(path, [&](H5File& f) {
    write_format_attrs(f, kSnapshotFormat, kSnapshotFormatVersion);
    write_frame(f, s, n);
    f.write_attr("/", deck::kResolvedDeckAttr, s.deck);
    // column fields fill `xyz`, written when the next field names another dataset
    const std::string p = std::string(kParticles) + "/";
    std::string pending;
    std::vector<double> xyz;
    auto flush = [&] {
      if (!pending.empty()) f.write_2d(p + pending, xyz, n, 3);
      pending.clear();
    };
    for_each_snapshot_field([&](auto fd) {
      using F = decltype(fd);
      if (pending != F::snapshot_dataset) flush();
      if constexpr (F::snapshot_column < 0) {
        f.write_1d(p + F::snapshot_dataset, F::of(s));
      } else {
        if (pending.empty()) {
          pending = F::snapshot_dataset;
          xyz.assign(3 * n, 0.0);
        }
        for (std::size_t i = 0; i < n; ++i) xyz[3 * i + F::snapshot_column] = F::of(s)[i];
      }
    });
    flush();
  });
  write_text_atomically(xdmf_sidecar_path(path),
                        xdmf_document(xdmf_grid(file_name_of(path), n, s.time, "    ")));
}

namespace {
// A field as the file stores it: "/particles/diameter", "/particles/position[:, 0]" (x).
std::string snapshot_field_name(const char* member) {
  std::string out = member;
  for_each_snapshot_field([&](auto fd) {
    using F = decltype(fd);
    if (std::string(F::name) != member) return;
    out = std::string(kParticles) + "/" + F::snapshot_dataset;
    if (F::snapshot_column >= 0) out += fmt::format("[:, {}]", int(F::snapshot_column));
  });
  return out;
}
}  // namespace

Snapshot read_snapshot(const std::string& path) {
  H5File f = H5File::open_read(path);
  check_format(f, kSnapshotFormat, kSnapshotFormatVersion);
  Snapshot s;
  const std::size_t n = read_frame(f, s);
  s.deck = f.read_string_attr("/", deck::kResolvedDeckAttr);
  const std::string p = std::string(kParticles) + "/";
  std::map<std::string, std::vector<double>> columns;  // (n, 3) datasets, read once
  for_each_snapshot_field([&](auto fd) {
    using F = decltype(fd);
    if constexpr (F::snapshot_column < 0) {
      F::of(s) = f.read_1d<typename F::element>(p + F::snapshot_dataset, n);
    } else {
      auto it = columns.find(F::snapshot_dataset);
      if (it == columns.end())
        it = columns.emplace(F::snapshot_dataset, f.read_2d<double>(p + F::snapshot_dataset, n, 3)).first;
      F::of(s).resize(n);
      for (std::size_t i = 0; i < n; ++i) F::of(s)[i] = it->second[3 * i + F::snapshot_column];
    }
  });
  check_frame(FileCheck(path), s, snapshot_field_name);
  return s;
}

void write_snapshot_collection(const std::string& xmf_path,
                               const std::vector<std::pair<double, std::string>>& snapshots) {
  std::string grids;
  for (const auto& [time, h5_name] : snapshots) {
    // N comes from the file itself, so the collection cannot disagree with the data it names.
    H5File f = H5File::open_read(directory_prefix(xmf_path) + h5_name);
    check_format(f, kSnapshotFormat, kSnapshotFormatVersion);
    const auto n = f.read_attr<std::int64_t>("/", "n_particles");
    grids += xdmf_grid(h5_name, static_cast<std::size_t>(n), time, "      ");
  }
  write_text_atomically(xmf_path,
                        xdmf_document("    <Grid Name=\"snapshots\" GridType=\"Collection\" "
                                      "CollectionType=\"Temporal\">\n" +
                                      grids + "    </Grid>\n"));
}

}  // namespace sheardem::io
