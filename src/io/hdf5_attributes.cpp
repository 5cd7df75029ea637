// H5File's attributes (hdf5_file.hpp): scalar numbers and strings on a group or a dataset.
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"
#include "io/hdf5_types.hpp"

namespace sheardem::io {

using namespace detail;  // the type table (hdf5_types.hpp)

void H5File::write_scalar_attr(const std::string& object, const std::string& name,
                               hid_t mem_type, hid_t file_type, const void* value) {
  const std::string where = object + "@" + name;
  Handle obj = open_object(object);
  if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  if (!a.valid()) fail(where, "cannot create the attribute");
  if (H5Awrite(a.get(), mem_type, value) < 0) fail(where, "writing the attribute failed");
}

void H5File::write_attr(const std::string& object, const std::string& name, double value) {
  write_scalar_attr(object, name, Type<double>::mem(), Type<double>::file(), &value);
}
void H5File::write_attr(const std::string& object, const std::string& name, std::int64_t value) {
  write_scalar_attr(object, name, Type<std::int64_t>::mem(), Type<std::int64_t>::file(), &value);
}
void H5File::write_attr(const std::string& object, const std::string& name,
                        std::uint64_t value) {
  write_scalar_attr(object, name, Type<std::uint64_t>::mem(), Type<std::uint64_t>::file(),
                    &value);
}
void H5File::write_attr(const std::string& object, const std::string& name,
                        const std::string& value) {
  const Handle type = utf8_string_type();
  const char* text = value.c_str();
  write_scalar_attr(object, name, type.get(), type.get(), &text);
}

Handle H5File::open_attr(const std::string& object, const std::string& name) const {
  Handle obj = open_object(object);
  if (H5Aexists(obj.get(), name.c_str()) <= 0) fail(object, "missing attribute '" + name + "'");
  Handle a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(object, "cannot open attribute '" + name + "'");
  return a;
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  Handle obj = open_object(object);
  return H5Aexists(obj.get(), name.c_str()) > 0;
}

std::vector<std::string> H5File::attr_names(const std::string& object) const {
  Handle obj = open_object(object);
  std::vector<std::string> names;
  if (H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name<H5A_info_t>, &names) < 0)
    fail(object, "cannot list the attributes");
  return names;
}

AttrKind H5File::attr_kind(const std::string& object, const std::string& name) const {
  Handle a = open_attr(object, name);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  return kind_of(type.get());
}

template <class T>
T H5File::read_attr(const std::string& object, const std::string& name) const {
  Handle a = open_attr(object, name);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  Handle space(H5Aget_space(a.get()), H5Sclose);
  const std::string where = object + "@" + name;
  if (const std::string bad = type_mismatch<T>(type.get()); !bad.empty()) fail(where, bad);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail(where, "not a scalar");
  T value{};
  if (H5Aread(a.get(), Type<T>::mem(), &value) < 0) fail(where, "reading the attribute failed");
  return value;
}
template double H5File::read_attr<double>(const std::string&, const std::string&) const;
template std::int64_t H5File::read_attr<std::int64_t>(const std::string&,
                                                      const std::string&) const;
template std::uint64_t H5File::read_attr<std::uint64_t>(const std::string&,
                                                        const std::string&) const;

std::string H5File::read_string_attr(const std::string& object, const std::string& name) const {
  Handle a = open_attr(object, name);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  Handle space(H5Aget_space(a.get()), H5Sclose);
  const std::string where = object + "@" + name;
  if (H5Tget_class(type.get()) != H5T_STRING) fail(where, "not a string attribute");
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail(where, "not a single string");
  // Read in the stored character set; the memory type only differs in being variable or fixed.
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* text = nullptr;
    if (H5Aread(a.get(), mem.get(), &text) < 0) fail(where, "reading the attribute failed");
    std::unique_ptr<char, herr_t (*)(void*)> owned(text, H5free_memory);
    return text ? std::string(text) : std::string();
  }
  const std::size_t size = H5Tget_size(type.get());
  H5Tset_size(mem.get(), size);
  H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);  // HDF5 converts space padding to NULs
  std::string text(size, '\0');
  if (size > 0 && H5Aread(a.get(), mem.get(), text.data()) < 0)
    fail(where, "reading the attribute failed");
  text.resize(std::min(text.find('\0'), text.size()));
  return text;
}

}  // namespace sheardem::io
