// Small RAII layer over the HDF5 C API, private to the I/O code (checkpoint.cpp).
// Every function either succeeds or throws h5::Error naming what failed; the
// callers turn that into a one-line UserError "<path>: ...".
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gouge::h5 {

/// An HDF5 call failed. what() names the object and, when HDF5 said why, the reason.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Turns off HDF5's automatic printing of its error stack (we report one line).
void silence_errors();

/// The innermost description on the current HDF5 error stack, or "" when empty.
std::string last_error();

/// Owns one hid_t and closes it with the matching H5?close.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns false when HDF5 reports a failure (e.g. the final flush).
  bool close();

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Throws Error(what + reason) unless id >= 0; wraps it with the closer.
Handle check(hid_t id, Handle::Closer closer, const std::string& what);
/// Throws Error(what + reason) when status < 0.
void check(herr_t status, const std::string& what);

/// File type of a variable-length UTF-8 string (also used as memory type).
Handle string_type();

// ---- writing ---------------------------------------------------------------

Handle create_group(hid_t loc, const std::string& name);
void write_attribute(hid_t loc, const std::string& name, const std::string& value);
void write_attribute(hid_t loc, const std::string& name, double value);
void write_attribute(hid_t loc, const std::string& name, std::int64_t value);
void write_attribute(hid_t loc, const std::string& name, std::int32_t value);

/// Writes a float64 / int64 / int32 dataset of the given shape (any dimension may be 0),
/// with a string attribute "unit" when `unit` is not empty. Returns the open dataset
/// so that the caller can add attributes.
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const double* data, const std::string& unit = "");
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::int64_t* data, const std::string& unit = "");
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::int32_t* data, const std::string& unit = "");

// ---- reading ---------------------------------------------------------------

/// Names of the links in a group, in name order.
std::vector<std::string> link_names(hid_t group);
/// Names of the attributes of an object, in name order.
std::vector<std::string> attribute_names(hid_t loc);
/// True when `name` (relative to loc, may contain '/') exists, checking every level.
bool exists(hid_t loc, const std::string& name);
/// H5I_GROUP, H5I_DATASET, ... of loc/name (which must exist).
H5I_type_t object_type(hid_t loc, const std::string& name);

/// The HDF5 class (H5T_INTEGER, H5T_FLOAT, H5T_STRING, ...) of an attribute, and
/// whether its dataspace is scalar or a single element.
H5T_class_t attribute_class(hid_t loc, const std::string& name, bool* single_element);
std::string read_string_attribute(hid_t loc, const std::string& name);
double read_double_attribute(hid_t loc, const std::string& name);
std::int64_t read_int_attribute(hid_t loc, const std::string& name);

/// Shape and type class of a dataset.
struct DatasetInfo {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t elements() const;
};
DatasetInfo dataset_info(hid_t loc, const std::string& name);
/// Reads a whole dataset converted to double / int64 / int32; `out` is resized.
void read_dataset(hid_t loc, const std::string& name, std::vector<double>* out);
void read_dataset(hid_t loc, const std::string& name, std::vector<std::int64_t>* out);
void read_dataset(hid_t loc, const std::string& name, std::vector<std::int32_t>* out);

} // namespace gouge::h5
