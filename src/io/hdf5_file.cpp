// H5File (hdf5_file.hpp): the file, its objects and its datasets; the attributes are in
// hdf5_attributes.cpp, the type table both use in hdf5_types.hpp.
#include "io/hdf5_file.hpp"

#include "io/file_check.hpp"
#include "io/hdf5_types.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <utility>

namespace sheardem::io {

using namespace detail;  // the type table (hdf5_types.hpp)

namespace {

// Innermost (first recorded) message of the current HDF5 error stack, "" if none.
std::string hdf5_detail() {
  std::string detail;
  auto walk = [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
    if (n == 0 && err->desc) *static_cast<std::string*>(out) = err->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

std::string parent_of(const std::string& object) {
  const auto slash = object.rfind('/');
  return slash == 0 || slash == std::string::npos ? "/" : object.substr(0, slash);
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t k = 0; k < dims.size(); ++k) s += (k ? ", " : "") + std::to_string(dims[k]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

}  // namespace

void hdf5_fail(const std::string& file, const std::string& object, const std::string& what) {
  const std::string detail = hdf5_detail();
  throw FileError(fmt::format("{}: {}: {}{}", file, object.empty() ? "/" : object, what,
                                       detail.empty() ? "" : " (HDF5: " + detail + ")"));
}

namespace {
int quiet_depth = 0;
H5E_auto2_t saved_func = nullptr;
void* saved_data = nullptr;
}  // namespace

QuietHdf5::QuietHdf5() {
  if (quiet_depth++ > 0) return;
  H5Eget_auto2(H5E_DEFAULT, &saved_func, &saved_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
QuietHdf5::~QuietHdf5() {
  if (--quiet_depth == 0) H5Eset_auto2(H5E_DEFAULT, saved_func, saved_data);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

herr_t Handle::close() {
  herr_t status = 0;
  if (id_ >= 0 && closer_) status = closer_(id_);
  id_ = H5I_INVALID_HID;
  return status;
}

// ---- files ------------------------------------------------------------------------------------

H5File::H5File(std::string path, hid_t id) : path_(std::move(path)), file_(id, H5Fclose) {}

H5File H5File::create(const std::string& path) {
  QuietHdf5 quiet;
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) hdf5_fail(path, "/", "cannot create the file");
  return H5File(path, id);
}

H5File H5File::open_read(const std::string& path) {
  QuietHdf5 quiet;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) hdf5_fail(path, "/", "no such file");
  if (!S_ISREG(st.st_mode))  // a FIFO would block the open, a directory is no file
    hdf5_fail(path, "/", S_ISDIR(st.st_mode) ? "a directory, not an HDF5 file" : "not a regular file (a FIFO or device?)");
  if (H5Fis_hdf5(path.c_str()) <= 0) hdf5_fail(path, "/", "not an HDF5 file (or truncated)");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) hdf5_fail(path, "/", "cannot open the file (corrupt or truncated?)");
  return H5File(path, id);
}

void H5File::flush() {
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) fail("/", "H5Fflush failed");
}

void H5File::close() {
  if (file_.valid() && file_.close() < 0) fail("/", "closing the file failed");
}

// ---- objects ----------------------------------------------------------------------------------

bool H5File::exists(const std::string& object) const {
  if (object == "/") return true;
  // H5Lexists needs every parent to exist, so test the components one by one.
  for (std::size_t pos = object.find('/', 1);; pos = object.find('/', pos + 1)) {
    const std::string prefix = object.substr(0, pos);
    if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

void H5File::create_group(const std::string& group) {
  if (exists(group)) return;
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(file_.get(), group.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(group, "cannot create the group");
}

void H5File::ensure_parent(const std::string& dataset) { create_group(parent_of(dataset)); }

Handle H5File::open_object(const std::string& object) const {
  if (!exists(object)) fail(object, "missing");
  Handle h(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!h.valid()) fail(object, "cannot open");
  return h;
}

Handle H5File::open_dataset(const std::string& dataset) const {
  if (!exists(dataset)) fail(dataset, "missing dataset");
  Handle d(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail(dataset, "cannot open the dataset");
  return d;
}

std::vector<std::string> H5File::children(const std::string& group) const {
  Handle g = open_object(group);
  std::vector<std::string> names;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name<H5L_info_t>, &names) < 0)
    fail(group, "cannot list the group");
  return names;
}

std::vector<hsize_t> H5File::shape(const std::string& dataset) const {
  Handle d = open_dataset(dataset);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) fail(dataset, "cannot read the shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

bool H5File::is_dataset(const std::string& object) const {
  if (!exists(object)) return false;
  Handle h = open_object(object);
  return H5Iget_type(h.get()) == H5I_DATASET;
}

AttrKind H5File::dataset_kind(const std::string& dataset) const {
  Handle d = open_dataset(dataset);
  Handle type(H5Dget_type(d.get()), H5Tclose);
  return kind_of(type.get());
}

std::size_t H5File::element_size(const std::string& dataset) const {
  Handle d = open_dataset(dataset);
  Handle type(H5Dget_type(d.get()), H5Tclose);
  return H5Tget_size(type.get());
}

// ---- datasets ---------------------------------------------------------------------------------

void H5File::write_dataset(const std::string& dataset, hid_t mem_type, hid_t file_type, int rank,
                           const hsize_t* dims, const void* data) {
  ensure_parent(dataset);
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  if (!space.valid()) fail(dataset, "cannot create the dataspace");
  Handle d(H5Dcreate2(file_.get(), dataset.c_str(), file_type, space.get(), H5P_DEFAULT,
                      H5P_DEFAULT, H5P_DEFAULT),
           H5Dclose);
  if (!d.valid()) fail(dataset, "cannot create the dataset");
  hsize_t count = 1;
  for (int k = 0; k < rank; ++k) count *= dims[k];
  // An empty vector may have data() == nullptr, which H5Dwrite rejects; nothing to write anyway.
  if (count > 0 && H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(dataset, "writing the dataset failed");
  if (d.close() < 0) fail(dataset, "closing the dataset failed");
}

template <class T>
void H5File::write_1d(const std::string& dataset, const std::vector<T>& values) {
  const hsize_t dims[1] = {values.size()};
  write_dataset(dataset, Type<T>::mem(), Type<T>::file(), 1, dims, values.data());
}

void H5File::write_strings(const std::string& dataset, const std::vector<std::string>& values) {
  const Handle type = utf8_string_type();
  std::vector<const char*> text;
  for (const auto& v : values) text.push_back(v.c_str());
  const hsize_t dims[1] = {values.size()};
  write_dataset(dataset, type.get(), type.get(), 1, dims, text.data());
}

std::vector<std::string> H5File::read_strings(const std::string& dataset) const {
  Handle d = open_dataset(dataset);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1) fail(dataset, "expected a rank-1 dataset");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  Handle stored(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(stored.get()) != H5T_STRING || H5Tis_variable_str(stored.get()) <= 0)
    fail(dataset, "expected variable-length strings");
  const Handle mem = utf8_string_type();
  std::vector<char*> text(n, nullptr);
  if (n > 0 && H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0)
    fail(dataset, "reading the dataset failed");
  std::vector<std::string> out;
  for (char* t : text) {
    out.emplace_back(t ? t : "");
    H5free_memory(t);
  }
  return out;
}

template <class T>
void H5File::write_2d(const std::string& dataset, const std::vector<T>& values, std::size_t rows,
                      std::size_t cols) {
  if (values.size() != rows * cols)
    fail(dataset, fmt::format("{} values for a {} x {} dataset", values.size(), rows, cols));
  const hsize_t dims[2] = {rows, cols};
  write_dataset(dataset, Type<T>::mem(), Type<T>::file(), 2, dims, values.data());
}

template <class T>
std::vector<T> H5File::read_1d(const std::string& dataset,
                               std::optional<std::size_t> expected) const {
  const std::vector<hsize_t> dims = shape(dataset);
  if (dims.size() != 1 || (expected && dims[0] != *expected))
    fail(dataset, fmt::format("shape {}, expected ({},)", shape_text(dims),
                              expected ? std::to_string(*expected) : "n"));
  Handle d = open_dataset(dataset);
  Handle type(H5Dget_type(d.get()), H5Tclose);
  if (const std::string bad = type_mismatch<T>(type.get()); !bad.empty()) fail(dataset, bad);
  std::vector<T> values(dims[0]);
  if (!values.empty() &&
      H5Dread(d.get(), Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail(dataset, "reading the dataset failed");
  return values;
}

template <class T>
std::vector<T> H5File::read_2d(const std::string& dataset, std::size_t rows,
                               std::size_t cols) const {
  const std::vector<hsize_t> dims = shape(dataset);
  if (dims.size() != 2 || dims[0] != rows || dims[1] != cols)
    fail(dataset, fmt::format("shape {}, expected ({}, {})", shape_text(dims), rows, cols));
  Handle d = open_dataset(dataset);
  Handle type(H5Dget_type(d.get()), H5Tclose);
  if (const std::string bad = type_mismatch<T>(type.get()); !bad.empty()) fail(dataset, bad);
  std::vector<T> values(rows * cols);
  if (!values.empty() &&
      H5Dread(d.get(), Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail(dataset, "reading the dataset failed");
  return values;
}

#define SHEARDEM_IO_INSTANTIATE(T)                                                          \
  template void H5File::write_1d<T>(const std::string&, const std::vector<T>&);             \
  template void H5File::write_2d<T>(const std::string&, const std::vector<T>&, std::size_t, \
                                    std::size_t);                                           \
  template std::vector<T> H5File::read_1d<T>(const std::string&, std::optional<std::size_t>) \
      const;                                                                                \
  template std::vector<T> H5File::read_2d<T>(const std::string&, std::size_t, std::size_t) const;
SHEARDEM_IO_INSTANTIATE(double)
SHEARDEM_IO_INSTANTIATE(float)
SHEARDEM_IO_INSTANTIATE(std::int64_t)
SHEARDEM_IO_INSTANTIATE(std::int32_t)
SHEARDEM_IO_INSTANTIATE(std::uint64_t)
#undef SHEARDEM_IO_INSTANTIATE

}  // namespace sheardem::io
