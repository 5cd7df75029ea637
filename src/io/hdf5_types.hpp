// The element types H5File reads and writes (io-internal, for hdf5_file.cpp and
// hdf5_attributes.cpp): native memory type, standard little-endian file type and name of each,
// the check that a stored type reads without loss, and the variable-length UTF-8 string type.
#pragma once
#include <hdf5.h>

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "io/hdf5_file.hpp"

namespace sheardem::io::detail {

// Native memory type, standard little-endian file type and class of each supported element type.
template <class T>
struct Type;
template <>
struct Type<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr const char* name = "float64";
};
template <>
struct Type<float> {  // the reduced reproduction files' maps (read as float, never silently as double)
  static hid_t mem() { return H5T_NATIVE_FLOAT; }
  static hid_t file() { return H5T_IEEE_F32LE; }
  static constexpr const char* name = "float32";
};
template <>
struct Type<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr const char* name = "int64";
};
template <>
struct Type<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr const char* name = "int32";
};
template <>
struct Type<std::uint64_t> {
  static hid_t mem() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
  static constexpr const char* name = "uint64";
};

// "" when a stored type `stored` can be read as T without loss, else what is wrong. Doubles must
// be stored as 8-byte floats (bit-exact), integers with the same signedness and no more bytes.
template <class T>
inline std::string type_mismatch(hid_t stored) {
  const H5T_class_t cls = H5Tget_class(stored);
  const std::size_t size = H5Tget_size(stored);
  bool ok = false;
  if constexpr (std::is_floating_point_v<T>) {
    ok = cls == H5T_FLOAT && size == sizeof(T);
  } else {
    const bool stored_signed = H5Tget_sign(stored) == H5T_SGN_2;
    ok = cls == H5T_INTEGER && stored_signed == std::is_signed_v<T> && size <= sizeof(T);
  }
  if (ok) return "";
  const char* kind = cls == H5T_FLOAT     ? "float"
                     : cls == H5T_INTEGER ? (H5Tget_sign(stored) == H5T_SGN_2 ? "int" : "uint")
                     : cls == H5T_STRING  ? "string"
                                          : "non-numeric";
  return fmt::format("stored as {}{} ({} bytes), expected {}", kind,
                     cls == H5T_STRING ? "" : std::to_string(8 * size), size, Type<T>::name);
}

// What a stored type `type` holds.
inline AttrKind kind_of(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_FLOAT: return AttrKind::floating;
    case H5T_INTEGER: return AttrKind::integer;
    case H5T_STRING: return AttrKind::string;
    default: return AttrKind::other;
  }
}

// The callback of H5Literate / H5Aiterate2 (Info: H5L_info_t / H5A_info_t) that lists names:
// appends each to the std::vector<std::string> at `out`.
template <class Info>
herr_t collect_name(hid_t, const char* name, const Info*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

// Variable-length UTF-8 strings (h5py reads them as str).
inline Handle utf8_string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

}  // namespace sheardem::io::detail
