#include "io/hdf5_file.hpp"

#include <cstring>

namespace gouge::h5 {

void silence_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {

herr_t innermost_entry(unsigned n, const H5E_error2_t* err, void* client) {
  if (n == 0 && err && err->desc) *static_cast<std::string*>(client) = err->desc;
  return 0;
}

std::string with_reason(const std::string& what) {
  const std::string reason = last_error();
  return reason.empty() ? what : what + " (" + reason + ")";
}

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* client) {
  static_cast<std::vector<std::string>*>(client)->emplace_back(name);
  return 0;
}

void write_scalar_attribute(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value) {
  const std::string what = "attribute " + name;
  Handle space = check(H5Screate(H5S_SCALAR), H5Sclose, what);
  Handle attr =
      check(H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, what + ": cannot create");
  check(H5Awrite(attr.get(), mem_type, value), what + ": cannot write");
  if (!attr.close()) throw Error(with_reason(what + ": cannot close"));
}

Handle write_any_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                         hid_t file_type, hid_t mem_type, const void* data,
                         const std::string& unit) {
  if (dims.empty()) throw Error(name + ": dataset needs at least one dimension");
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                       H5Sclose, name + ": cannot create dataspace");
  Handle ds = check(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, name + ": cannot create");
  std::size_t count = 1;
  for (hsize_t d : dims)
    count *= static_cast<std::size_t>(d);
  // A zero-length dataset has nothing to write (and HDF5 wants no buffer for it).
  if (count > 0)
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          name + ": cannot write");
  if (!unit.empty()) write_attribute(ds.get(), "unit", unit);
  return ds;
}

void read_any_dataset(hid_t loc, const std::string& name, hid_t mem_type, void* data,
                      std::size_t count) {
  Handle ds = check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, name + ": cannot open");
  if (count > 0)
    check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name + ": cannot read");
}

Handle open_attribute(hid_t loc, const std::string& name) {
  return check(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose,
               "attribute " + name + ": cannot open");
}

} // namespace

std::string last_error() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_entry, &desc);
  return desc;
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

bool Handle::close() {
  if (id_ < 0) return true;
  const herr_t status = closer_ ? closer_(id_) : 0;
  id_ = H5I_INVALID_HID;
  return status >= 0;
}

Handle check(hid_t id, Handle::Closer closer, const std::string& what) {
  if (id < 0) throw Error(with_reason(what));
  return Handle(id, closer);
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error(with_reason(what));
}

Handle string_type() {
  Handle t = check(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(t.get(), H5T_VARIABLE), "string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "string type");
  return t;
}

Handle create_group(hid_t loc, const std::string& name) {
  return check(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               name + ": cannot create group");
}

void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
  // A variable-length string ends at the first NUL: refuse rather than truncate.
  if (value.find('\0') != std::string::npos)
    throw Error("attribute " + name + ": contains a NUL byte");
  Handle type = string_type();
  const char* ptr = value.c_str();
  write_scalar_attribute(loc, name, type.get(), type.get(), &ptr);
}

void write_attribute(hid_t loc, const std::string& name, double value) {
  write_scalar_attribute(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void write_attribute(hid_t loc, const std::string& name, std::int64_t value) {
  write_scalar_attribute(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void write_attribute(hid_t loc, const std::string& name, std::int32_t value) {
  write_scalar_attribute(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT32, &value);
}

Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const double* data, const std::string& unit) {
  return write_any_dataset(loc, name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, unit);
}

Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::int64_t* data, const std::string& unit) {
  return write_any_dataset(loc, name, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, data, unit);
}

Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::int32_t* data, const std::string& unit) {
  return write_any_dataset(loc, name, dims, H5T_STD_I32LE, H5T_NATIVE_INT32, data, unit);
}

std::vector<std::string> link_names(hid_t group) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), "cannot list group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) throw Error(with_reason("cannot list group"));
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                           H5P_DEFAULT) < 0)
      throw Error(with_reason("cannot list group"));
    name.resize(static_cast<std::size_t>(len));
    names.push_back(std::move(name));
  }
  return names;
}

std::vector<std::string> attribute_names(hid_t loc) {
  std::vector<std::string> names;
  check(H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attribute_name, &names),
        "cannot list attributes");
  return names;
}

bool exists(hid_t loc, const std::string& name) {
  std::size_t pos = 0;
  if (!name.empty() && name[0] == '/') pos = 1;
  while (pos <= name.size()) {
    std::size_t slash = name.find('/', pos);
    if (slash == std::string::npos) slash = name.size();
    const std::string prefix = name.substr(0, slash);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    // Every level but the last must be a group for the next lookup to make sense.
    if (slash < name.size() && object_type(loc, prefix) != H5I_GROUP) return false;
    pos = slash + 1;
  }
  return true;
}

H5I_type_t object_type(hid_t loc, const std::string& name) {
  Handle obj = check(H5Oopen(loc, name.c_str(), H5P_DEFAULT), H5Oclose, name + ": cannot open");
  return H5Iget_type(obj.get());
}

H5T_class_t attribute_class(hid_t loc, const std::string& name, bool* single_element) {
  Handle attr = open_attribute(loc, name);
  Handle type = check(H5Aget_type(attr.get()), H5Tclose, "attribute " + name + ": type");
  Handle space = check(H5Aget_space(attr.get()), H5Sclose, "attribute " + name + ": space");
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (single_element) *single_element = n == 1;
  return H5Tget_class(type.get());
}

std::string read_string_attribute(hid_t loc, const std::string& name) {
  const std::string what = "attribute " + name;
  Handle attr = open_attribute(loc, name);
  Handle file_type = check(H5Aget_type(attr.get()), H5Tclose, what + ": type");
  if (H5Tget_class(file_type.get()) != H5T_STRING) throw Error(what + ": not a string");
  const htri_t variable = H5Tis_variable_str(file_type.get());
  check(variable, what + ": type");
  if (variable > 0) {
    Handle mem = string_type();
    check(H5Tset_cset(mem.get(), H5Tget_cset(file_type.get())), what + ": type");
    char* ptr = nullptr;
    check(H5Aread(attr.get(), mem.get(), &ptr), what + ": cannot read");
    std::string value = ptr ? ptr : "";
    if (ptr) H5free_memory(ptr);
    return value;
  }
  // Fixed-length string (written by other tools): read the bytes, stop at a NUL.
  const std::size_t size = H5Tget_size(file_type.get());
  if (size == 0) throw Error(what + ": type");
  std::string buffer(size, '\0');
  Handle mem = check(H5Tcopy(file_type.get()), H5Tclose, what + ": type");
  check(H5Aread(attr.get(), mem.get(), buffer.data()), what + ": cannot read");
  const std::size_t end = buffer.find('\0');
  if (end != std::string::npos) buffer.resize(end);
  if (H5Tget_strpad(file_type.get()) == H5T_STR_SPACEPAD) {
    const std::size_t last = buffer.find_last_not_of(' ');
    buffer.resize(last == std::string::npos ? 0 : last + 1);
  }
  return buffer;
}

double read_double_attribute(hid_t loc, const std::string& name) {
  Handle attr = open_attribute(loc, name);
  double value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value), "attribute " + name + ": cannot read");
  return value;
}

std::int64_t read_int_attribute(hid_t loc, const std::string& name) {
  Handle attr = open_attribute(loc, name);
  std::int64_t value = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_INT64, &value), "attribute " + name + ": cannot read");
  return value;
}

std::size_t DatasetInfo::elements() const {
  std::size_t n = 1;
  for (hsize_t d : dims)
    n *= static_cast<std::size_t>(d);
  return n;
}

DatasetInfo dataset_info(hid_t loc, const std::string& name) {
  Handle ds = check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose, name + ": cannot open");
  Handle type = check(H5Dget_type(ds.get()), H5Tclose, name + ": cannot read type");
  Handle space = check(H5Dget_space(ds.get()), H5Sclose, name + ": cannot read shape");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw Error(with_reason(name + ": cannot read shape"));
  DatasetInfo info;
  info.dims.resize(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), info.dims.data(), nullptr) < 0)
    throw Error(with_reason(name + ": cannot read shape"));
  info.type_class = H5Tget_class(type.get());
  return info;
}

void read_dataset(hid_t loc, const std::string& name, std::vector<double>* out) {
  out->resize(dataset_info(loc, name).elements());
  read_any_dataset(loc, name, H5T_NATIVE_DOUBLE, out->data(), out->size());
}

void read_dataset(hid_t loc, const std::string& name, std::vector<std::int64_t>* out) {
  out->resize(dataset_info(loc, name).elements());
  read_any_dataset(loc, name, H5T_NATIVE_INT64, out->data(), out->size());
}

void read_dataset(hid_t loc, const std::string& name, std::vector<std::int32_t>* out) {
  out->resize(dataset_info(loc, name).elements());
  read_any_dataset(loc, name, H5T_NATIVE_INT32, out->data(), out->size());
}

} // namespace gouge::h5
