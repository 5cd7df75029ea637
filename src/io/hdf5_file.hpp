// A small RAII layer over the HDF5 C API: one class per open file, with the few operations the
// output files need (1D/2D datasets of double, int64, int32, uint64; scalar and string
// attributes). Every failure is an io::FileError (file_check.hpp) "<file>: <object>: <problem> (HDF5: ...)",
// and HDF5's own error-stack printing is switched off while a QuietHdf5 lives, so the user sees
// one clear message instead of a page of HDF5 internals.
#pragma once
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sheardem::io {

// Throws FileError("<file>: <object>: <what>"), with the innermost HDF5 error message
// appended when HDF5 recorded one.
[[noreturn]] void hdf5_fail(const std::string& file, const std::string& object,
                            const std::string& what);

// Switches off HDF5's automatic error printing while any QuietHdf5 lives; the last one to go
// restores the caller's handler (counted, so lifetimes need not nest). Not thread-safe, like the
// serial HDF5 library itself.
class QuietHdf5 {
 public:
  QuietHdf5();
  ~QuietHdf5();
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;
};

// Owns one hid_t and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { close(); }
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  herr_t close();  // < 0 when HDF5 failed to close (for files: data may not be on disk)

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

enum class AttrKind { floating, integer, string, other };

// One open HDF5 file. Object names are absolute paths ("/particles/position"); parent groups of
// a dataset are created on demand. Neither copyable nor movable: open it in the scope that uses it.
class H5File {
 public:
  static H5File create(const std::string& path);     // truncates an existing file
  static H5File open_read(const std::string& path);  // clear errors: missing, not HDF5, corrupt

  const std::string& path() const { return path_; }
  void flush();  // H5Fflush: everything written so far reaches the OS
  void close();  // explicit close that reports failure (the destructor cannot)

  bool exists(const std::string& object) const;  // every component of the path exists
  void create_group(const std::string& group);   // with intermediate groups
  std::vector<std::string> children(const std::string& group) const;  // names, sorted
  std::vector<hsize_t> shape(const std::string& dataset) const;
  bool is_dataset(const std::string& object) const;        // false for a group (or missing)
  AttrKind dataset_kind(const std::string& dataset) const;  // the stored type's class
  std::size_t element_size(const std::string& dataset) const;  // the stored type's size in bytes

  // Datasets; T is double, std::int64_t, std::int32_t or std::uint64_t. Stored little-endian
  // IEEE / two's complement, so doubles round-trip bit for bit.
  template <class T>
  void write_1d(const std::string& dataset, const std::vector<T>& values);
  template <class T>  // row-major rows x cols
  void write_2d(const std::string& dataset, const std::vector<T>& values, std::size_t rows,
                std::size_t cols);
  // Variable-length UTF-8 strings, rank 1 (h5py reads them as bytes objects: .asstr()).
  void write_strings(const std::string& dataset, const std::vector<std::string>& values);
  std::vector<std::string> read_strings(const std::string& dataset) const;
  // Reads check the stored type (same class and sign, no narrowing) and the shape: rank 1 with
  // `expected` elements when given; rank 2 with exactly rows x cols.
  template <class T>
  std::vector<T> read_1d(const std::string& dataset,
                         std::optional<std::size_t> expected = std::nullopt) const;
  template <class T>
  std::vector<T> read_2d(const std::string& dataset, std::size_t rows, std::size_t cols) const;

  // Scalar attributes on an object (a group or dataset; "/" is the root group).
  void write_attr(const std::string& object, const std::string& name, double value);
  void write_attr(const std::string& object, const std::string& name, std::int64_t value);
  void write_attr(const std::string& object, const std::string& name, std::uint64_t value);
  // Variable-length UTF-8 (h5py reads it as str; no 64 KiB attribute limit for long decks).
  void write_attr(const std::string& object, const std::string& name, const std::string& value);
  void write_attr(const std::string& object, const std::string& name, const char* value) {
    write_attr(object, name, std::string(value));
  }
  bool has_attr(const std::string& object, const std::string& name) const;
  std::vector<std::string> attr_names(const std::string& object) const;
  AttrKind attr_kind(const std::string& object, const std::string& name) const;
  template <class T>  // double, std::int64_t, std::uint64_t; same type checks as datasets
  T read_attr(const std::string& object, const std::string& name) const;
  // Fixed- or variable-length, scalar or one-element; fixed-length padding is stripped.
  std::string read_string_attr(const std::string& object, const std::string& name) const;

 private:
  H5File(std::string path, hid_t id);
  Handle open_object(const std::string& object) const;
  Handle open_dataset(const std::string& dataset) const;
  Handle open_attr(const std::string& object, const std::string& name) const;
  void ensure_parent(const std::string& dataset);
  void write_dataset(const std::string& dataset, hid_t mem_type, hid_t file_type, int rank,
                     const hsize_t* dims, const void* data);
  void write_scalar_attr(const std::string& object, const std::string& name, hid_t mem_type,
                         hid_t file_type, const void* value);
  [[noreturn]] void fail(const std::string& object, const std::string& what) const {
    hdf5_fail(path_, object, what);
  }

  QuietHdf5 quiet_;  // first member: silent for the whole life of the file
  std::string path_;
  Handle file_;
};

}  // namespace sheardem::io
