// HDF5/XDMF output: bit-exact round trips, shape/type checks, XDMF sidecars that point at the
// right datasets, atomic replacement, checkpoint rotation and the .prev fallback.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <stdlib.h>

#include <cstdint>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_write.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"

namespace fs = std::filesystem;
using namespace sheardem::io;

namespace {

// A fresh directory per test, removed afterwards.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "sheardem_io_XXXXXX").string();
    ASSERT_NE(mkdtemp(templ.data()), nullptr);
    dir_ = templ;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Bitwise equality, so -0.0 vs 0.0 and NaN payloads count.
::testing::AssertionResult same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (bits(a[i]) != bits(b[i]))
      return ::testing::AssertionFailure() << "element " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

// Values that a lossy path (text, float32, conversion) would change.
std::vector<double> tricky(std::size_t n, double shift = 0) {
  using L = std::numeric_limits<double>;
  std::vector<double> v = {0.0,       -0.0,          L::denorm_min(), -L::denorm_min(), L::min(),
                           L::max(),  -L::max(),     L::epsilon(),    1.0 / 3.0,        1e300,
                           -2.5e-310, L::infinity(), -L::infinity(),  L::quiet_NaN()};
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = i < v.size() ? v[i] : 0.1 * static_cast<double>(i) + shift;
  return out;
}

// tricky(n, shift) restricted to what a field may hold (the readers check contents): the values in
// [lo, hi) are kept (-0.0, denormals, 1/3, ...), the others replaced by ones in range.
std::vector<double> tricky_in(std::size_t n, double shift, double lo, double hi) {
  std::vector<double> v = tricky(n, shift);
  const double span = std::isfinite(hi - lo) ? hi - lo : 10.0;
  for (std::size_t i = 0; i < n; ++i)
    if (!(v[i] >= lo && v[i] < hi)) v[i] = lo + span * std::fmod(0.137 * static_cast<double>(i) + 0.01 * shift + 0.5, 1.0);
  return v;
}
std::vector<double> tricky_finite(std::size_t n, double shift) {
  return tricky_in(n, shift, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
}
std::vector<double> tricky_positive(std::size_t n, double shift) {
  return tricky_in(n, shift, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max());
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Snapshot make_snapshot(std::size_t n, std::int64_t step) {
  Snapshot s;
  s.step = step;
  s.time = 0.004 * static_cast<double>(step);
  s.strain = 1e-7 * static_cast<double>(step);
  s.le_offset = -0.0;
  s.box_length = 45.25;
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(n - 1 - i);  // ids 0..N-1 in any order
    s.species.push_back(i % 2 ? 0 : 1);
  }
  s.diameter = tricky_positive(n, 1);
  s.x = tricky_in(n, 2, 0, s.box_length);
  s.y = tricky_in(n, 3, 0, s.box_length);
  s.vx = tricky_finite(n, 4);
  s.vy = tricky_finite(n, 5);
  s.omega = tricky_finite(n, 6);
  s.deck = "[system]\nn_particles = 16 # \"quoted\" & <tagged>\n";
  return s;
}

void expect_same(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(bits(a.time), bits(b.time));
  EXPECT_EQ(bits(a.strain), bits(b.strain));
  EXPECT_EQ(bits(a.le_offset), bits(b.le_offset));
  EXPECT_EQ(bits(a.box_length), bits(b.box_length));
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.species, b.species);
  EXPECT_TRUE(same_bits(a.diameter, b.diameter));
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
  EXPECT_TRUE(same_bits(a.vx, b.vx));
  EXPECT_TRUE(same_bits(a.vy, b.vy));
  EXPECT_TRUE(same_bits(a.omega, b.omega));
  EXPECT_EQ(a.deck, b.deck);
}

Checkpoint make_checkpoint(std::size_t n, std::size_t m, std::int64_t step) {
  Checkpoint c;
  c.step = step;
  c.time = 1.0 / 7.0 * static_cast<double>(step);
  c.strain = 2.5e-5 * c.time;
  c.le_offset = 3.0000000000000004;
  c.box_length = 45.25;
  c.rng_state = {0x9E3779B97F4A7C15ull, 0ull, ~0ull, static_cast<std::uint64_t>(step)};
  for (std::size_t i = 0; i < n; ++i) {
    c.id.push_back((i + 7) % n);  // ids 0..N-1 in any order
    c.species.push_back(static_cast<std::int32_t>(i % 2));
  }
  c.diameter = tricky_positive(n, 0.5);
  c.x = tricky_in(n, 1, 0, c.box_length);
  c.y = tricky_in(n, 2, 0, c.box_length);
  c.vx = tricky_finite(n, 3);
  c.vy = tricky_finite(n, 4);
  c.omega = tricky_finite(n, 5);
  c.fx = tricky_finite(n, 6);
  c.fy = tricky_finite(n, 7);
  c.torque = tricky_finite(n, 8);
  c.particle_accumulators["dissipation_normal"] = tricky_finite(n, 9);
  c.particle_accumulators["friction_work"] = tricky_finite(n, 10);
  for (std::size_t k = 0; k < m; ++k) {  // the pairs (i, i + 1), then (i, i + 2), ...: each once
    c.contact_i.push_back(k % n);
    c.contact_j.push_back((k + 1 + k / n) % n);
  }
  c.spring_x = tricky_finite(m, 11);
  c.spring_y = tricky_finite(m, 12);
  for (const char* name : kCheckpointScalars) c.scalars[name] = 0.25;
  c.scalars["shear_work"] = -0.0;
  c.scalars["diss_tangential"] = std::numeric_limits<double>::denorm_min();
  c.scalars["step_marker"] = static_cast<double>(step);
  c.deck = "[run]\ndt = 0.004\n";
  c.spectrum["blocks"] = tricky_finite(3 * n + 1, 13);  // any lengths, empty ones too
  c.spectrum["settings"] = tricky_finite(6, 14);
  c.spectrum["ky_shift_sum"] = {};
  return c;
}

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(bits(a.time), bits(b.time));
  EXPECT_EQ(bits(a.strain), bits(b.strain));
  EXPECT_EQ(bits(a.le_offset), bits(b.le_offset));
  EXPECT_EQ(bits(a.box_length), bits(b.box_length));
  EXPECT_EQ(a.rng_state, b.rng_state);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.species, b.species);
  for (auto m : {&Checkpoint::diameter, &Checkpoint::x, &Checkpoint::y, &Checkpoint::vx,
                 &Checkpoint::vy, &Checkpoint::omega, &Checkpoint::fx, &Checkpoint::fy,
                 &Checkpoint::torque, &Checkpoint::spring_x, &Checkpoint::spring_y})
    EXPECT_TRUE(same_bits(a.*m, b.*m));
  ASSERT_EQ(a.particle_accumulators.size(), b.particle_accumulators.size());
  for (const auto& [name, v] : a.particle_accumulators)
    EXPECT_TRUE(same_bits(v, b.particle_accumulators.at(name))) << name;
  EXPECT_EQ(a.contact_i, b.contact_i);
  EXPECT_EQ(a.contact_j, b.contact_j);
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (const auto& [name, v] : a.scalars) EXPECT_EQ(bits(v), bits(b.scalars.at(name))) << name;
  EXPECT_EQ(a.deck, b.deck);
  ASSERT_EQ(a.spectrum.size(), b.spectrum.size());
  for (const auto& [name, v] : a.spectrum) EXPECT_TRUE(same_bits(v, b.spectrum.at(name))) << name;
  EXPECT_EQ(b.format_version, kCheckpointFormatVersion);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// Minimal XML well-formedness: every tag closes in order, attributes are quoted, one root.
::testing::AssertionResult well_formed_xml(const std::string& xml) {
  std::vector<std::string> open;
  int roots = 0;
  const std::regex attr_re(R"re(\s+[A-Za-z_:][\w:.-]*="[^"<&]*")re");
  for (std::size_t pos = xml.find('<'); pos != std::string::npos; pos = xml.find('<', pos)) {
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos) return ::testing::AssertionFailure() << "unclosed '<'";
    const std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1))
        return ::testing::AssertionFailure() << "</" << tag.substr(1) << "> closes nothing open";
      open.pop_back();
      continue;
    }
    const bool self_closing = tag.back() == '/';
    const std::string body = self_closing ? tag.substr(0, tag.size() - 1) : tag;
    const std::string name = body.substr(0, body.find_first_of(" \t\n"));
    const std::string attrs = body.substr(name.size());
    if (std::regex_replace(attrs, attr_re, "").find_first_not_of(" \t\n") != std::string::npos)
      return ::testing::AssertionFailure() << "bad attributes in <" << tag << ">";
    if (open.empty()) ++roots;
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return ::testing::AssertionFailure() << "<" << open.back() << "> not closed";
  if (roots != 1) return ::testing::AssertionFailure() << roots << " root elements";
  return ::testing::AssertionSuccess();
}

// Every <DataItem Dimensions="..." Format="HDF">file:/dataset</DataItem> in `xml`, checked against
// the HDF5 file next to it: the dataset exists with exactly those dimensions. Returns the
// "file:/dataset" strings.
std::vector<std::string> check_data_items(const std::string& xml, const std::string& dir) {
  const std::regex item_re(
      R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*Format="HDF">([^<:]+):([^<]+)</DataItem>)re");
  std::vector<std::string> refs;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item_re);
       it != std::sregex_iterator(); ++it) {
    const std::string dims = (*it)[1], file = (*it)[2], dataset = (*it)[3];
    refs.push_back(file + ":" + dataset);
    H5File f = H5File::open_read(dir + "/" + file);
    std::string shape;
    // appended piecewise: `const char* + std::string` trips g++ 12's -Wrestrict false positive in C++20
    for (hsize_t d : f.shape(dataset)) {
      if (!shape.empty()) shape += ' ';
      shape += std::to_string(d);
    }
    EXPECT_EQ(shape, dims) << file << ":" << dataset;
  }
  return refs;
}

}  // namespace

// ---- low-level layer --------------------------------------------------------------------------

TEST_F(IoTest, DatasetsRoundTripAllTypesAndCheckShapeAndType) {
  const std::string p = path("raw.h5");
  const std::vector<std::int64_t> i64 = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                         std::numeric_limits<std::int64_t>::max()};
  const std::vector<std::int32_t> i32 = {std::numeric_limits<std::int32_t>::min(), -3, 5};
  const std::vector<std::uint64_t> u64 = {0, 1, std::numeric_limits<std::uint64_t>::max()};
  {
    H5File f = H5File::create(p);
    f.write_1d("/a/b/d", tricky(20));
    f.write_2d("/m", tricky(6), 2, 3);
    f.write_1d("/i64", i64);
    f.write_1d("/i32", i32);
    f.write_1d("/u64", u64);
    f.write_1d("/empty", std::vector<double>{});
    f.write_attr("/a", "x", -0.0);
    f.write_attr("/a", "n", std::int64_t{-42});
    f.write_attr("/a", "u", std::numeric_limits<std::uint64_t>::max());
    f.close();
  }
  H5File f = H5File::open_read(p);
  EXPECT_TRUE(same_bits(f.read_1d<double>("/a/b/d", 20), tricky(20)));
  EXPECT_TRUE(same_bits(f.read_2d<double>("/m", 2, 3), tricky(6)));
  EXPECT_EQ(f.read_1d<std::int64_t>("/i64"), i64);
  EXPECT_EQ(f.read_1d<std::int32_t>("/i32"), i32);
  EXPECT_EQ(f.read_1d<std::uint64_t>("/u64"), u64);
  EXPECT_TRUE(f.read_1d<double>("/empty", 0).empty());
  EXPECT_EQ(f.read_1d<std::int64_t>("/i32"), std::vector<std::int64_t>({i32.begin(), i32.end()}));
  EXPECT_EQ(bits(f.read_attr<double>("/a", "x")), bits(-0.0));
  EXPECT_EQ(f.read_attr<std::int64_t>("/a", "n"), -42);
  EXPECT_EQ(f.read_attr<std::uint64_t>("/a", "u"), std::numeric_limits<std::uint64_t>::max());
  // Wrong shape, wrong type, narrowing, sign, missing: each a message naming file and object.
  EXPECT_NE(error_of([&] { f.read_1d<double>("/a/b/d", 19); }).find("/a/b/d: shape (20,)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { f.read_1d<double>("/m"); }).find("shape (2, 3)"), std::string::npos);
  EXPECT_NE(error_of([&] { f.read_2d<double>("/m", 3, 2); }).find(p), std::string::npos);
  EXPECT_NE(error_of([&] { f.read_1d<double>("/i64"); }).find("expected float64"),
            std::string::npos);
  EXPECT_NE(error_of([&] { f.read_1d<std::int32_t>("/i64"); }).find("expected int32"),
            std::string::npos);
  EXPECT_NE(error_of([&] { f.read_1d<std::int64_t>("/u64"); }).find("expected int64"),
            std::string::npos);
  EXPECT_NE(error_of([&] { f.read_1d<double>("/nope/x"); }).find("/nope/x: missing"),
            std::string::npos);
  EXPECT_THROW(f.read_attr<double>("/a", "n"), std::runtime_error);
  EXPECT_THROW(f.read_attr<double>("/a", "missing"), std::runtime_error);
}

TEST_F(IoTest, StringAttributesFixedAndVariableLength) {
  const std::string p = path("strings.h5");
  const std::string long_text(100000, 'x');  // over the 64 KiB limit of compact attributes
  {
    H5File f = H5File::create(p);
    f.write_attr("/", "vl", std::string("héllo\nworld"));
    f.write_attr("/", "long", long_text);
    f.write_attr("/", "empty", std::string());
    f.close();
  }
  {  // fixed-length strings as other tools write them (h5py np.bytes_, Fortran space padding)
    hid_t file = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t space = H5Screate(H5S_SCALAR);
    auto fixed = [&](const char* name, const char* text, std::size_t size, H5T_str_t pad) {
      hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, size);
      H5Tset_strpad(t, pad);
      hid_t a = H5Acreate2(file, name, t, space, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, t, text);
      H5Aclose(a);
      H5Tclose(t);
    };
    fixed("nullpad", "abc\0\0\0\0", 7, H5T_STR_NULLPAD);
    fixed("nullterm", "abcd", 5, H5T_STR_NULLTERM);
    fixed("spacepad", "ab   ", 5, H5T_STR_SPACEPAD);
    H5Sclose(space);
    H5Fclose(file);
  }
  H5File f = H5File::open_read(p);
  EXPECT_EQ(f.read_string_attr("/", "vl"), "héllo\nworld");
  EXPECT_EQ(f.read_string_attr("/", "long"), long_text);
  EXPECT_EQ(f.read_string_attr("/", "empty"), "");
  EXPECT_EQ(f.read_string_attr("/", "nullpad"), "abc");
  EXPECT_EQ(f.read_string_attr("/", "nullterm"), "abcd");
  EXPECT_EQ(f.read_string_attr("/", "spacepad"), "ab");
  EXPECT_EQ(f.attr_kind("/", "spacepad"), AttrKind::string);
}

// ---- time series ------------------------------------------------------------------------------

TEST_F(IoTest, TimeSeriesRoundTripKeepsColumnOrderAndAttributes) {
  TimeSeries ts({"shear", "time", "pressure", "a_last"});  // not alphabetical on purpose; no clock columns
  const std::vector<double> v = tricky(30);
  for (std::size_t r = 0; r < v.size(); ++r) ts.add_row({v[r], -v[r], 2 * v[r], 1.0 * r});
  ts.string_attrs["units"] = "m = 1, d_m = 1, t_m";
  ts.double_attrs["shear_rate"] = 2.5e-5;
  const std::string p = path("timeseries.h5");
  write_timeseries(p, ts);
  const TimeSeries back = read_timeseries(p);
  EXPECT_EQ(back.names, ts.names);
  ASSERT_EQ(back.rows(), 30u);
  for (std::size_t k = 0; k < ts.names.size(); ++k)
    EXPECT_TRUE(same_bits(back.columns[k], ts.columns[k])) << ts.names[k];
  EXPECT_EQ(back.string_attrs, ts.string_attrs);
  EXPECT_EQ(back.double_attrs, ts.double_attrs);
  EXPECT_TRUE(same_bits(back.column("time"), ts.column("time")));
  EXPECT_FALSE(fs::exists(tmp_path(p)));
  // The layout other tools rely on.
  H5File f = H5File::open_read(p);
  EXPECT_EQ(f.shape("/timeseries/pressure"), std::vector<hsize_t>{30});
  EXPECT_EQ(f.read_string_attr("/", "format"), kTimeSeriesFormat);
  EXPECT_EQ(f.read_string_attr("/", "columns"), "shear,time,pressure,a_last");
}

TEST_F(IoTest, TimeSeriesRejectsInconsistentInput) {
  TimeSeries ts({"a", "b"});
  EXPECT_THROW(ts.add_row({1.0}), std::invalid_argument);
  EXPECT_THROW(ts.column("c"), std::out_of_range);
  const std::string p = path("ts.h5");
  TimeSeries ragged = ts;
  ragged.columns[0].push_back(1.0);
  EXPECT_THROW(write_timeseries(p, ragged), std::invalid_argument);
  EXPECT_THROW(write_timeseries(p, TimeSeries({"a", "a"})), std::invalid_argument);
  EXPECT_THROW(write_timeseries(p, TimeSeries({"a/b"})), std::invalid_argument);
  TimeSeries reserved({"a"});
  reserved.string_attrs["format"] = "x";
  EXPECT_THROW(write_timeseries(p, reserved), std::invalid_argument);
  EXPECT_FALSE(fs::exists(p));
  write_timeseries(p, TimeSeries({"empty"}));  // zero rows is a valid file
  EXPECT_EQ(read_timeseries(p).rows(), 0u);
}

// ---- snapshots --------------------------------------------------------------------------------

TEST_F(IoTest, SnapshotRoundTripBitExact) {
  for (std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{33}}) {
    const Snapshot s = make_snapshot(n, 12);
    const std::string p = path("snapshot_n" + std::to_string(n) + ".h5");
    write_snapshot(p, s);
    expect_same(s, read_snapshot(p));
    // ParaView layout: N x 3 with z = 0.
    H5File f = H5File::open_read(p);
    const std::vector<double> pos = f.read_2d<double>("/particles/position", n, 3);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(bits(pos[3 * i + 2]), bits(0.0));
    EXPECT_EQ(f.read_attr<std::int64_t>("/", "n_particles"), static_cast<std::int64_t>(n));
    EXPECT_EQ(f.read_attr<std::int64_t>("/", "format_version"), 1);
  }
  Snapshot bad = make_snapshot(4, 1);
  bad.omega.pop_back();
  EXPECT_THROW(write_snapshot(path("bad.h5"), bad), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path("bad.h5")));
}

TEST_F(IoTest, SnapshotXdmfSidecarIsWellFormedAndReferencesTheData) {
  const std::size_t n = 17;
  const std::string p = path("snapshot_000010.h5");
  write_snapshot(p, make_snapshot(n, 10));
  EXPECT_EQ(xdmf_sidecar_path(p), path("snapshot_000010.xmf"));
  const std::string xml = slurp(path("snapshot_000010.xmf"));
  EXPECT_TRUE(well_formed_xml(xml)) << xml;
  EXPECT_NE(xml.find("<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"17\""),
            std::string::npos);
  EXPECT_NE(xml.find("<Geometry GeometryType=\"XYZ\">"), std::string::npos);
  EXPECT_NE(xml.find("AttributeType=\"Vector\""), std::string::npos);
  const std::vector<std::string> refs = check_data_items(xml, dir_.string());
  const std::string f = "snapshot_000010.h5:/particles/";
  EXPECT_EQ(refs, (std::vector<std::string>{f + "position", f + "id", f + "species", f + "diameter",
                                            f + "nonaffine_velocity", f + "spin"}));
  EXPECT_EQ(xdmf_sidecar_path("a/b.dat"), "a/b.dat.xmf");
}

TEST_F(IoTest, SnapshotCollectionListsEverySnapshotWithItsTime) {
  std::vector<std::pair<double, std::string>> list;
  for (int k = 0; k < 3; ++k) {
    const std::string name = "snapshot_00000" + std::to_string(k) + ".h5";
    write_snapshot(path(name), make_snapshot(5 + k, k));
    list.emplace_back(0.1 * k, name);
  }
  write_snapshot_collection(path("snapshots.xmf"), list);
  const std::string xml = slurp(path("snapshots.xmf"));
  EXPECT_TRUE(well_formed_xml(xml)) << xml;
  EXPECT_NE(xml.find("GridType=\"Collection\" CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_EQ(check_data_items(xml, dir_.string()).size(), 3u * 6u);
  for (const char* t : {"<Time Value=\"0\"/>", "<Time Value=\"0.10000000000000001\"/>",
                        "<Time Value=\"0.20000000000000001\"/>", "NumberOfElements=\"7\""})
    EXPECT_NE(xml.find(t), std::string::npos) << t;
  list.emplace_back(0.3, "snapshot_missing.h5");
  EXPECT_NE(error_of([&] {
              write_snapshot_collection(path("snapshots.xmf"), list);
            }).find("snapshot_missing.h5: /: no such file"),
            std::string::npos);
  EXPECT_EQ(slurp(path("snapshots.xmf")), xml);  // the failed rewrite left the old one
}

// ---- checkpoints ------------------------------------------------------------------------------

TEST_F(IoTest, CheckpointRoundTripBitExact) {
  const std::string p = path("checkpoint.h5");
  const Checkpoint c = make_checkpoint(25, 40, 777);
  write_checkpoint(p, c);
  expect_same(c, read_checkpoint(p));
  const Checkpoint alone = make_checkpoint(1, 0, 0);  // one particle, no contacts
  write_checkpoint(p, alone);
  expect_same(alone, read_checkpoint(p));
  write_checkpoint(p, make_checkpoint(0, 0, 0));  // no particles: written, but not a state to restart
  EXPECT_NE(error_of([&] { read_checkpoint_file(p); }).find("/@n_particles: 0 particles"), std::string::npos);
}

TEST_F(IoTest, CheckpointWithoutSpectrumHasNoSpectrumGroup) {
  const std::string p = path("checkpoint.h5");
  Checkpoint c = make_checkpoint(4, 2, 5);
  c.spectrum.clear();
  write_checkpoint(p, c);
  EXPECT_FALSE(H5File::open_read(p).exists("/spectrum"));
  EXPECT_TRUE(read_checkpoint(p).spectrum.empty());
  c.spectrum["a/b"] = {1.0};
  EXPECT_NE(error_of([&] { write_checkpoint(p, c); }).find("spectrum state name 'a/b'"), std::string::npos);
}

TEST_F(IoTest, CheckpointKeepsThePreviousOne) {
  const std::string p = path("checkpoint.h5");
  write_checkpoint(p, make_checkpoint(8, 3, 1));
  EXPECT_FALSE(fs::exists(prev_path(p)));
  write_checkpoint(p, make_checkpoint(8, 3, 2));
  write_checkpoint(p, make_checkpoint(8, 3, 3));
  EXPECT_EQ(read_checkpoint_file(p).step, 3);
  EXPECT_EQ(read_checkpoint_file(prev_path(p)).step, 2);
  EXPECT_FALSE(fs::exists(tmp_path(p)));
}

TEST_F(IoTest, AtomicWriteLeavesTheOldFileIntactWhenTheWriterThrows) {
  const std::string p = path("checkpoint.h5");
  write_checkpoint(p, make_checkpoint(8, 3, 1));
  write_checkpoint(p, make_checkpoint(8, 3, 2));
  const std::string before = slurp(p), prev_before = slurp(prev_path(p));
  // A failure in the middle of writing: some datasets are in <path>.tmp, then a bad shape.
  EXPECT_THROW(write_hdf5_atomically(
                   p,
                   [](H5File& f) {
                     f.write_1d("/particles/x", tricky(8));
                     f.flush();
                     f.write_2d("/particles/position", tricky(8), 8, 3);  // 8 values, not 24
                   },
                   KeepPrevious::yes),
               std::runtime_error);
  // A checkpoint with inconsistent arrays is refused before anything is touched.
  Checkpoint bad = make_checkpoint(8, 3, 3);
  bad.torque.pop_back();
  EXPECT_THROW(write_checkpoint(p, bad), std::invalid_argument);
  EXPECT_EQ(slurp(p), before);
  EXPECT_EQ(slurp(prev_path(p)), prev_before);
  EXPECT_FALSE(fs::exists(tmp_path(p)));
  EXPECT_EQ(read_checkpoint_file(p).step, 2);
}

TEST_F(IoTest, CheckpointFallsBackToPrevWhenMainIsTruncatedGarbageOrMissing) {
  const std::string p = path("checkpoint.h5");
  const Checkpoint c1 = make_checkpoint(12, 5, 1);
  write_checkpoint(p, c1);
  write_checkpoint(p, make_checkpoint(12, 5, 2));
  const std::string good = slurp(p);
  auto overwrite = [&](const std::string& bytes) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  };
  for (const std::string& damage : {good.substr(0, good.size() / 2), good.substr(0, 600),
                                    std::string("garbage, not HDF5\n"), std::string()}) {
    overwrite(damage);
    ::testing::internal::CaptureStderr();
    const Checkpoint back = read_checkpoint(p);
    const std::string err = ::testing::internal::GetCapturedStderr();
    expect_same(c1, back);
    EXPECT_NE(err.find("falling back to " + prev_path(p)), std::string::npos) << err;
  }
  fs::remove(p);  // a kill between the two renames
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(read_checkpoint(p).step, 1);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("no such file"), std::string::npos);
}

TEST_F(IoTest, CheckpointErrorWhenNeitherFileIsUsable) {
  const std::string p = path("checkpoint.h5");
  ::testing::internal::CaptureStderr();
  const std::string msg = error_of([&] { read_checkpoint(p); });
  ::testing::internal::GetCapturedStderr();
  EXPECT_NE(msg.find("no usable checkpoint"), std::string::npos) << msg;
  EXPECT_NE(msg.find(p + ": /: no such file"), std::string::npos) << msg;
  EXPECT_NE(msg.find(prev_path(p) + ": /: no such file"), std::string::npos) << msg;
}

// ---- wrong files ------------------------------------------------------------------------------

TEST_F(IoTest, ClearErrorsForMissingGarbageAndWrongFormatFiles) {
  const std::string missing = path("nope.h5");
  EXPECT_EQ(error_of([&] { read_snapshot(missing); }), missing + ": /: no such file");
  const std::string garbage = path("garbage.h5");
  std::ofstream(garbage) << "not hdf5";
  ::testing::internal::CaptureStderr();
  EXPECT_NE(error_of([&] { read_timeseries(garbage); }).find(garbage + ": /: not an HDF5 file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { H5File::create(path("no/such/dir.h5")); }).find("cannot create"),
            std::string::npos);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");  // no HDF5-DIAG error stack dump
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &handler, &data);
  EXPECT_NE(handler, nullptr);  // and the caller's handler is back
  const std::string snap = path("snapshot.h5");
  write_snapshot(snap, make_snapshot(3, 0));
  EXPECT_EQ(error_of([&] { read_checkpoint_file(snap); }),
            snap + ": is a 'sheardem-snapshot' file, expected a 'sheardem-checkpoint' file");
  EXPECT_NE(error_of([&] { read_timeseries(snap); }).find("expected a 'sheardem-timeseries'"),
            std::string::npos);
  const std::string foreign = path("foreign.h5");
  {
    H5File f = H5File::create(foreign);
    f.write_1d("/data", tricky(3));
    f.close();
  }
  EXPECT_NE(error_of([&] { read_snapshot(foreign); }).find("not a sheardem file"),
            std::string::npos);
  {  // a newer format version than this build reads
    write_snapshot(snap, make_snapshot(3, 0));
    hid_t file = H5Fopen(snap.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t a = H5Aopen(file, "format_version", H5P_DEFAULT);
    const std::int64_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fclose(file);
  }
  EXPECT_NE(error_of([&] { read_snapshot(snap); }).find("format_version 99"), std::string::npos);
}
