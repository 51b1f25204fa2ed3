#include "io/compare_hdf5.hpp"

#include "core/errors.hpp"
#include "io/hdf5_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>

namespace gouge {

namespace {

using h5::Handle;

/// The values of one dataset or attribute, in the class that compares them.
struct Values {
  enum Kind { Float, Integer, String, Other } kind = Other;
  std::vector<hsize_t> dims;
  std::vector<double> real;
  std::vector<std::int64_t> integer;
  std::vector<std::string> text;
  std::vector<unsigned char> raw; ///< Other: native bytes
  std::string type_name;
};

std::string shape_text(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "scalar";
  std::string s;
  for (std::size_t k = 0; k < dims.size(); ++k)
    s += (k ? "x" : "") + std::to_string(dims[k]);
  return s;
}

/// Reads a dataset (is_attribute false) or attribute through `read(mem_type, buffer)`.
template <class Read>
Values read_values(hid_t space, hid_t file_type, const Read& read, const std::string& what) {
  Values v;
  const int rank = H5Sget_simple_extent_ndims(space);
  h5::check(rank, what + ": dataspace");
  v.dims.resize(std::size_t(rank));
  if (rank > 0) h5::check(H5Sget_simple_extent_dims(space, v.dims.data(), nullptr), what);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  h5::check(herr_t(n < 0 ? -1 : 0), what + ": dataspace");
  const std::size_t count = std::size_t(n);
  switch (H5Tget_class(file_type)) {
  case H5T_FLOAT:
    v.kind = Values::Float;
    v.type_name = "float";
    v.real.resize(count);
    if (count) h5::check(read(H5T_NATIVE_DOUBLE, v.real.data()), what + ": cannot read");
    break;
  case H5T_INTEGER:
    v.kind = Values::Integer;
    v.type_name = "integer";
    v.integer.resize(count);
    if (count) h5::check(read(H5T_NATIVE_INT64, v.integer.data()), what + ": cannot read");
    break;
  case H5T_STRING: {
    v.kind = Values::String;
    v.type_name = "string";
    const htri_t variable = H5Tis_variable_str(file_type);
    h5::check(herr_t(variable < 0 ? -1 : 0), what + ": type");
    if (variable > 0) {
      Handle mem = h5::string_type();
      h5::check(H5Tset_cset(mem.get(), H5Tget_cset(file_type)), what + ": type");
      std::vector<char*> ptrs(count, nullptr);
      if (count) h5::check(read(mem.get(), ptrs.data()), what + ": cannot read");
      for (char* p : ptrs) {
        v.text.emplace_back(p ? p : "");
        if (p) H5free_memory(p);
      }
    } else {
      const std::size_t size = H5Tget_size(file_type);
      std::vector<char> buf(size * count);
      Handle mem = h5::check(H5Tcopy(file_type), H5Tclose, what + ": type");
      if (count) h5::check(read(mem.get(), buf.data()), what + ": cannot read");
      for (std::size_t k = 0; k < count; ++k) {
        std::string s(buf.data() + k * size, size);
        s.resize(std::min(s.find('\0'), s.size()));
        v.text.push_back(s);
      }
    }
    break;
  }
  default: {
    v.kind = Values::Other;
    v.type_name = "class " + std::to_string(int(H5Tget_class(file_type)));
    Handle mem =
        h5::check(H5Tget_native_type(file_type, H5T_DIR_ASCEND), H5Tclose, what + ": type");
    v.raw.resize(H5Tget_size(mem.get()) * count);
    if (count) h5::check(read(mem.get(), v.raw.data()), what + ": cannot read");
  }
  }
  return v;
}

Values read_dataset_values(hid_t file, const std::string& path) {
  const std::string what = "dataset " + path;
  Handle d = h5::check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, what);
  Handle space = h5::check(H5Dget_space(d.get()), H5Sclose, what + ": dataspace");
  Handle type = h5::check(H5Dget_type(d.get()), H5Tclose, what + ": type");
  return read_values(
      space.get(), type.get(),
      [&](hid_t mem, void* buf) {
        return H5Dread(d.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      },
      what);
}

Values read_attribute_values(hid_t object, const std::string& name, const std::string& what) {
  Handle a = h5::check(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, what);
  Handle space = h5::check(H5Aget_space(a.get()), H5Sclose, what + ": dataspace");
  Handle type = h5::check(H5Aget_type(a.get()), H5Tclose, what + ": type");
  return read_values(
      space.get(), type.get(), [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); },
      what);
}

void compare_numbers(double a, double b, const CompareTolerance& t, ObjectComparison* c) {
  double abs_diff = 0, rel = 0;
  bool ok = true;
  if (std::isnan(a) || std::isnan(b)) {
    ok = std::isnan(a) && std::isnan(b);
    abs_diff = rel = ok ? 0 : std::numeric_limits<double>::infinity();
  } else if (a != b) {
    abs_diff = std::abs(a - b);
    rel = b != 0 ? abs_diff / std::abs(b) : std::numeric_limits<double>::infinity();
    ok = abs_diff <= t.atol + t.rtol * std::abs(b); // inf − inf is NaN: fails, as it should
  }
  c->max_abs = std::max(c->max_abs, abs_diff);
  c->max_rel = std::max(c->max_rel, rel);
  if (!ok) c->agree = false;
}

ObjectComparison compare_values(const std::string& name, const Values& a, const Values& b,
                                const CompareTolerance& t) {
  ObjectComparison c;
  c.name = name;
  if (a.kind != b.kind) {
    c.agree = false;
    c.problem = "type " + a.type_name + " vs " + b.type_name;
    return c;
  }
  if (a.dims != b.dims) {
    c.agree = false;
    c.problem = "shape " + shape_text(a.dims) + " vs " + shape_text(b.dims);
    return c;
  }
  switch (a.kind) {
  case Values::Float:
    c.numeric = true;
    c.elements = a.real.size();
    for (std::size_t k = 0; k < a.real.size(); ++k)
      compare_numbers(a.real[k], b.real[k], t, &c);
    break;
  case Values::Integer:
    c.numeric = true;
    c.elements = a.integer.size();
    for (std::size_t k = 0; k < a.integer.size(); ++k) {
      if (a.integer[k] == b.integer[k]) continue;
      // long double holds any int64 exactly: the difference is exact.
      const long double d = (long double)a.integer[k] - (long double)b.integer[k];
      const double ad = double(d < 0 ? -d : d);
      const double bb = std::abs(double(b.integer[k]));
      c.max_abs = std::max(c.max_abs, ad);
      c.max_rel = std::max(c.max_rel, bb > 0 ? ad / bb : std::numeric_limits<double>::infinity());
      if (!(ad <= t.atol + t.rtol * bb)) c.agree = false;
    }
    break;
  case Values::String:
    c.elements = a.text.size();
    if (a.text != b.text) {
      c.agree = false;
      c.problem = "text differs";
    }
    break;
  case Values::Other:
    c.elements = a.raw.size();
    if (a.raw != b.raw) {
      c.agree = false;
      c.problem = "bytes differ";
    }
    break;
  }
  return c;
}

/// Every object below the root: full path → H5I_GROUP or H5I_DATASET.
void walk(hid_t file, const std::string& group, std::map<std::string, H5I_type_t>* out) {
  Handle g = h5::check(H5Gopen2(file, group.c_str(), H5P_DEFAULT), H5Gclose, "group " + group);
  for (const std::string& link : h5::link_names(g.get())) {
    const std::string path = (group == "/" ? "/" : group + "/") + link;
    const H5I_type_t type = h5::object_type(file, path);
    (*out)[path] = type;
    if (type == H5I_GROUP) walk(file, path, out);
  }
}

std::string attribute_name(const std::string& object, const std::string& attr) {
  return object + "@" + attr;
}

void compare_attributes(hid_t fa, hid_t fb, const std::string& object, const CompareTolerance& t,
                        const std::vector<std::string>& ignore,
                        std::vector<ObjectComparison>* out) {
  Handle oa = h5::check(H5Oopen(fa, object.c_str(), H5P_DEFAULT), H5Oclose, object);
  Handle ob = h5::check(H5Oopen(fb, object.c_str(), H5P_DEFAULT), H5Oclose, object);
  const auto na = h5::attribute_names(oa.get());
  const auto nb = h5::attribute_names(ob.get());
  std::set<std::string> all(na.begin(), na.end());
  all.insert(nb.begin(), nb.end());
  for (const std::string& attr : all) {
    const std::string name = attribute_name(object, attr);
    if (is_ignored(name, ignore)) continue;
    const bool in_a = std::find(na.begin(), na.end(), attr) != na.end();
    const bool in_b = std::find(nb.begin(), nb.end(), attr) != nb.end();
    ObjectComparison c;
    if (in_a && in_b) {
      c = compare_values(name, read_attribute_values(oa.get(), attr, "attribute " + name),
                         read_attribute_values(ob.get(), attr, "attribute " + name), t);
    } else {
      c.name = name;
      c.agree = false;
      c.problem = in_a ? "missing in the second file" : "missing in the first file";
    }
    c.is_attribute = true;
    out->push_back(c);
  }
}

Handle open_file(const std::string& path) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw UserError(path + ": cannot open as HDF5");
  return Handle(f, H5Fclose);
}

} // namespace

bool is_ignored(const std::string& name, const std::vector<std::string>& ignore) {
  // The object's path ("/a/b") and, for an attribute, its name after '@'.
  const auto at = name.find('@');
  const std::string object = name.substr(0, at);
  const std::string attr = at != std::string::npos ? name.substr(at + 1) : "";
  std::vector<std::string> components;
  for (std::size_t start = 1; start <= object.size();) {
    const std::size_t end = std::min(object.find('/', start), object.size());
    if (end > start) components.push_back(object.substr(start, end - start));
    start = end + 1;
  }
  return std::any_of(ignore.begin(), ignore.end(), [&](const std::string& i) {
    if (i == name || (!attr.empty() && i == attr)) return true;
    // A group ignores everything in it: by full name (a prefix of the path) or by one of
    // the path's components.
    if (object.size() > i.size() && object.compare(0, i.size(), i) == 0 && object[i.size()] == '/')
      return true;
    if (i == object && !object.empty() && object != "/") return true;
    return std::find(components.begin(), components.end(), i) != components.end();
  });
}

std::vector<ObjectComparison> compare_hdf5_files(const std::string& a, const std::string& b,
                                                 const CompareTolerance& t,
                                                 const std::vector<std::string>& ignore) {
  h5::silence_errors();
  Handle fa = open_file(a), fb = open_file(b);
  std::map<std::string, H5I_type_t> oa, ob;
  try {
    walk(fa.get(), "/", &oa);
  } catch (const h5::Error& e) {
    throw UserError(a + ": " + e.what());
  }
  try {
    walk(fb.get(), "/", &ob);
  } catch (const h5::Error& e) {
    throw UserError(b + ": " + e.what());
  }
  std::vector<ObjectComparison> out;
  try {
    compare_attributes(fa.get(), fb.get(), "/", t, ignore, &out);
    std::set<std::string> names;
    for (const auto& [n, type] : oa)
      names.insert(n);
    for (const auto& [n, type] : ob)
      names.insert(n);
    for (const std::string& name : names) {
      if (is_ignored(name, ignore)) continue;
      const auto ia = oa.find(name), ib = ob.find(name);
      if (ia == oa.end() || ib == ob.end()) {
        ObjectComparison c;
        c.name = name;
        c.agree = false;
        c.problem = ia == oa.end() ? "missing in the first file" : "missing in the second file";
        out.push_back(c);
        continue;
      }
      if (ia->second != ib->second) {
        ObjectComparison c;
        c.name = name;
        c.agree = false;
        c.problem = "a group in one file, a dataset in the other";
        out.push_back(c);
        continue;
      }
      if (ia->second == H5I_DATASET)
        out.push_back(compare_values(name, read_dataset_values(fa.get(), name),
                                     read_dataset_values(fb.get(), name), t));
      compare_attributes(fa.get(), fb.get(), name, t, ignore, &out);
    }
  } catch (const h5::Error& e) {
    throw UserError(a + " vs " + b + ": " + e.what());
  }
  return out;
}

} // namespace gouge
