#include "io/snapshot.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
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

// Interleave two components with z = 0 into an N x 3 row-major array (ParaView wants 3D).
std::vector<double> xyz(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(3 * a.size(), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    out[3 * i] = a[i];
    out[3 * i + 1] = b[i];
  }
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
  g += attribute("id", "Scalar", n1, "UInt", 8);
  g += attribute("species", "Scalar", n1, "Int", 4);
  g += attribute("diameter", "Scalar", n1, "Float", 8);
  g += attribute("nonaffine_velocity", "Vector", n3, "Float", 8);
  g += attribute("spin", "Scalar", n1, "Float", 8);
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
  check_length(s.species, "species", n);
  check_length(s.diameter, "diameter", n);
  check_length(s.x, "x", n);
  check_length(s.y, "y", n);
  check_length(s.vx, "vx", n);
  check_length(s.vy, "vy", n);
  check_length(s.omega, "omega", n);
  write_hdf5_atomically(path, [&](H5File& f) {
    write_format_attrs(f, kSnapshotFormat, kSnapshotFormatVersion);
    f.write_attr("/", "step", s.step);
    f.write_attr("/", "time", s.time);
    f.write_attr("/", "strain", s.strain);
    f.write_attr("/", "lees_edwards_offset", s.le_offset);
    f.write_attr("/", "box_length", s.box_length);
    f.write_attr("/", "n_particles", static_cast<std::int64_t>(n));
    f.write_attr("/", "deck", s.deck);
    const std::string p = kParticles;
    f.write_1d(p + "/id", s.id);
    f.write_1d(p + "/species", s.species);
    f.write_1d(p + "/diameter", s.diameter);
    f.write_2d(p + "/position", xyz(s.x, s.y), n, 3);
    f.write_2d(p + "/nonaffine_velocity", xyz(s.vx, s.vy), n, 3);
    f.write_1d(p + "/spin", s.omega);
  });
  write_text_atomically(xdmf_sidecar_path(path),
                        xdmf_document(xdmf_grid(file_name_of(path), n, s.time, "    ")));
}

Snapshot read_snapshot(const std::string& path) {
  H5File f = H5File::open_read(path);
  check_format(f, kSnapshotFormat, kSnapshotFormatVersion);
  Snapshot s;
  s.step = f.read_attr<std::int64_t>("/", "step");
  s.time = f.read_attr<double>("/", "time");
  s.strain = f.read_attr<double>("/", "strain");
  s.le_offset = f.read_attr<double>("/", "lees_edwards_offset");
  s.box_length = f.read_attr<double>("/", "box_length");
  s.deck = f.read_string_attr("/", "deck");
  const auto n_attr = f.read_attr<std::int64_t>("/", "n_particles");
  if (n_attr < 0) hdf5_fail(path, "/@n_particles", fmt::format("negative ({})", n_attr));
  const auto n = static_cast<std::size_t>(n_attr);
  const std::string p = kParticles;
  s.id = f.read_1d<std::uint64_t>(p + "/id", n);
  s.species = f.read_1d<std::int32_t>(p + "/species", n);
  s.diameter = f.read_1d<double>(p + "/diameter", n);
  s.omega = f.read_1d<double>(p + "/spin", n);
  const std::vector<double> pos = f.read_2d<double>(p + "/position", n, 3);
  const std::vector<double> vel = f.read_2d<double>(p + "/nonaffine_velocity", n, 3);
  s.x.resize(n), s.y.resize(n), s.vx.resize(n), s.vy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = pos[3 * i], s.y[i] = pos[3 * i + 1];
    s.vx[i] = vel[3 * i], s.vy[i] = vel[3 * i + 1];
  }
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
