// HDF5 checkpoints: the layout of docs/design.md §4.2 (see checkpoint.hpp).
#include "io/checkpoint.hpp"

#include "core/errors.hpp"
#include "io/hdf5_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <set>
#include <sstream>
#include <unistd.h>
#include <unordered_map>

namespace gouge {

namespace {

static_assert(sizeof(int) == sizeof(std::int32_t), "Particles::group is stored as int32");

// Root attributes with a fixed meaning; every other double / string root attribute
// is a result / label. "dt" is the clock's time step: it is written from
// scene.clock.dt and read back into clock.dt (and, as the header promises, into
// info->results["dt"] too).
const std::set<std::string> kFixedAttributes = {"schema_version", "stage",       "step",
                                                "time",           "config_toml", "config_sha256",
                                                "code_version",   "dt"};
const std::set<std::string> kFixedGroups = {"particles", "cell", "plates", "contacts"};

/// Pair code of the plates in /contacts/pairs (column 1).
constexpr std::int64_t kBottomPlateCode = -1;
constexpr std::int64_t kTopPlateCode = -2;

using h5::Handle;

std::string shape_string(const std::vector<hsize_t>& dims) {
  std::ostringstream s;
  s << '(';
  for (std::size_t k = 0; k < dims.size(); ++k)
    s << (k ? ", " : "") << dims[k];
  if (dims.size() == 1) s << ',';
  s << ')';
  return s.str();
}

// ---- writing ---------------------------------------------------------------

/// A reason why the scene cannot be written as it is (a bug in the caller, not I/O).
struct InvalidScene : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void validate_name(const std::string& kind, const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    throw InvalidScene(kind + " name '" + name + "' is not a valid HDF5 name");
}

void validate(const Scene& scene, const CheckpointInfo& info) {
  if (info.stage.empty()) throw InvalidScene("the stage is empty");
  for (const auto& [name, value] : info.results) {
    validate_name("result", name);
    if (name != "dt" && kFixedAttributes.count(name))
      throw InvalidScene("result '" + name + "' collides with a fixed root attribute");
    if (info.labels.count(name)) throw InvalidScene("'" + name + "' is both a result and a label");
  }
  for (const auto& [name, value] : info.labels) {
    validate_name("label", name);
    if (kFixedAttributes.count(name))
      throw InvalidScene("label '" + name + "' collides with a fixed root attribute");
  }

  const Particles& p = scene.particles;
  const std::size_t n = p.size();
  const std::size_t sizes[] = {p.id.size(),          p.mass.size(),     p.inertia.size(),
                               p.position.size(),    p.velocity.size(), p.angular_velocity.size(),
                               p.orientation.size(), p.rotation.size(), p.group.size()};
  for (std::size_t s : sizes)
    if (s != n) throw InvalidScene("the particle arrays have different lengths");
  if (n > static_cast<std::size_t>(INT32_MAX)) throw InvalidScene("too many particles");
  std::set<std::int64_t> ids;
  for (std::int64_t id : p.id) {
    // Negative ids would be confused with the plate codes of /contacts/pairs.
    if (id < 0) throw InvalidScene("particle id " + std::to_string(id) + " is negative");
    if (!ids.insert(id).second)
      throw InvalidScene("particle id " + std::to_string(id) + " is used twice");
  }
  for (const Contact& c : scene.contacts) {
    if (!c.touching()) continue;
    const bool i_ok = c.i >= 0 && static_cast<std::size_t>(c.i) < n;
    const bool j_ok = c.j == kBottomPlateIndex || c.j == kTopPlateIndex ||
                      (c.j >= 0 && static_cast<std::size_t>(c.j) < n);
    if (!i_ok || !j_ok)
      throw InvalidScene("contact (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                         ") names a particle that does not exist");
  }
  for (const auto& [group, arrays] : scene.state) {
    validate_name("state group", group);
    if (kFixedGroups.count(group))
      throw InvalidScene("state group '" + group + "' collides with /" + group);
    for (const auto& [name, a] : arrays) {
      validate_name("state array", name);
      const std::string what = "state array /" + group + "/" + name;
      if (!a.real.empty() && !a.integer.empty())
        throw InvalidScene(what + " has both real and integer values");
      if (a.columns == 0) throw InvalidScene(what + " has 0 columns");
      const std::size_t size = a.integer.empty() ? a.real.size() : a.integer.size();
      if (size % a.columns != 0)
        throw InvalidScene(what + " has " + std::to_string(size) + " values, not a multiple of " +
                           std::to_string(a.columns) + " columns");
    }
  }
}

void write_contents(hid_t file, const Scene& scene, const CheckpointInfo& info) {
  h5::write_attribute(file, "schema_version", static_cast<std::int32_t>(kSchemaVersion));
  h5::write_attribute(file, "stage", info.stage);
  h5::write_attribute(file, "step", static_cast<std::int64_t>(scene.clock.step));
  h5::write_attribute(file, "time", scene.clock.time);
  h5::write_attribute(file, "dt", scene.clock.dt);
  h5::write_attribute(file, "config_toml", info.config_toml);
  h5::write_attribute(file, "config_sha256", info.config_sha256);
  h5::write_attribute(file, "code_version", info.code_version);
  for (const auto& [name, value] : info.results)
    if (name != "dt") h5::write_attribute(file, name, value); // dt comes from the clock
  for (const auto& [name, value] : info.labels)
    h5::write_attribute(file, name, value);

  const Particles& p = scene.particles;
  const hsize_t n = p.size();
  {
    Handle g = h5::create_group(file, "particles");
    h5::write_dataset(g.get(), "id", {n}, p.id.data());
    h5::write_dataset(g.get(), "radius", {n}, p.radius.data(), "m");
    h5::write_dataset(g.get(), "mass", {n}, p.mass.data(), "kg");
    h5::write_dataset(g.get(), "inertia", {n}, p.inertia.data(), "kg m2");
    h5::write_dataset(g.get(), "position", {n, 3}, flatten(p.position).data(), "m");
    h5::write_dataset(g.get(), "velocity", {n, 3}, flatten(p.velocity).data(), "m/s");
    h5::write_dataset(g.get(), "angular_velocity", {n, 3}, flatten(p.angular_velocity).data(),
                      "rad/s");
    std::vector<double> q(4 * n);
    for (std::size_t k = 0; k < n; ++k) {
      q[4 * k + 0] = p.orientation[k].w();
      q[4 * k + 1] = p.orientation[k].x();
      q[4 * k + 2] = p.orientation[k].y();
      q[4 * k + 3] = p.orientation[k].z();
    }
    Handle ds = h5::write_dataset(g.get(), "orientation", {n, 4}, q.data(), "1");
    h5::write_attribute(ds.get(), "components", std::string("w x y z"));
    h5::write_dataset(g.get(), "rotation", {n, 3}, flatten(p.rotation).data(), "rad");
    std::vector<std::int32_t> group(p.group.begin(), p.group.end());
    Handle gs = h5::write_dataset(g.get(), "group", {n}, group.data());
    h5::write_attribute(gs.get(), "meaning", std::string("0 free, 1 bottom plate, 2 top plate"));
  }
  {
    Handle g = h5::create_group(file, "cell");
    h5::write_dataset(g.get(), "size", {3}, scene.cell.size.data(), "m");
  }
  {
    Handle g = h5::create_group(file, "plates");
    std::vector<double> pos, vel, force;
    for (int k : {kBottom, kTop}) {
      const Plate& pl = scene.plates[k];
      pos.insert(pos.end(), pl.position.data(), pl.position.data() + 3);
      vel.insert(vel.end(), pl.velocity.data(), pl.velocity.data() + 3);
      force.insert(force.end(), pl.force.data(), pl.force.data() + 3);
    }
    h5::write_dataset(g.get(), "position", {2, 3}, pos.data(), "m");
    h5::write_dataset(g.get(), "velocity", {2, 3}, vel.data(), "m/s");
    h5::write_dataset(g.get(), "force", {2, 3}, force.data(), "N");
  }
  {
    std::vector<std::int64_t> pairs;
    std::vector<double> normal_force, shear_force, normal;
    for (const Contact& c : scene.contacts) {
      if (!c.touching()) continue;
      pairs.push_back(p.id[static_cast<std::size_t>(c.i)]);
      pairs.push_back(c.j == kBottomPlateIndex ? kBottomPlateCode
                      : c.j == kTopPlateIndex  ? kTopPlateCode
                                               : p.id[static_cast<std::size_t>(c.j)]);
      normal_force.push_back(c.normal_force);
      shear_force.insert(shear_force.end(), c.shear_force.data(), c.shear_force.data() + 3);
      normal.insert(normal.end(), c.normal.data(), c.normal.data() + 3);
    }
    const hsize_t m = normal_force.size();
    Handle g = h5::create_group(file, "contacts");
    Handle ds = h5::write_dataset(g.get(), "pairs", {m, 2}, pairs.data());
    h5::write_attribute(ds.get(), "meaning",
                        std::string("particle ids; column 1 is -1 for the bottom plate, -2 for "
                                    "the top plate"));
    h5::write_dataset(g.get(), "normal_force", {m}, normal_force.data(), "N");
    h5::write_dataset(g.get(), "shear_force", {m, 3}, shear_force.data(), "N");
    h5::write_dataset(g.get(), "normal", {m, 3}, normal.data(), "1");
  }
  for (const auto& [group, arrays] : scene.state) {
    Handle g = h5::create_group(file, group);
    for (const auto& [name, a] : arrays) {
      const bool integer = !a.integer.empty();
      const hsize_t size = integer ? a.integer.size() : a.real.size();
      const hsize_t columns = a.columns;
      std::vector<hsize_t> dims =
          columns > 1 ? std::vector<hsize_t>{size / columns, columns} : std::vector<hsize_t>{size};
      Handle ds = integer ? h5::write_dataset(g.get(), name, dims, a.integer.data())
                          : h5::write_dataset(g.get(), name, dims, a.real.data());
      h5::write_attribute(ds.get(), "columns", static_cast<std::int64_t>(a.columns));
    }
  }
}

std::string errno_text() {
  return std::strerror(errno);
}

/// Flushes a closed file's data to the disk, so that the rename publishes complete bytes.
bool sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

void sync_parent_folder(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  const int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return; // best effort: the rename itself has happened
  ::fsync(fd);
  ::close(fd);
}

// ---- reading ---------------------------------------------------------------

class Reader {
public:
  Reader(std::string path, hid_t file) : path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw UserError(path_ + ": " + what); }

  /// Checks that a root attribute exists with the class wanted and one element.
  void require_attribute(const std::string& name, H5T_class_t wanted) const {
    const htri_t present = H5Aexists(file_, name.c_str());
    if (present < 0) fail("attribute " + name + ": cannot read");
    if (present == 0) fail("attribute " + name + ": missing");
    bool single = false;
    const H5T_class_t cls = h5::attribute_class(file_, name, &single);
    const char* expected = wanted == H5T_INTEGER ? "an integer"
                           : wanted == H5T_FLOAT ? "a float64"
                                                 : "a string";
    if (cls != wanted || !single)
      fail("attribute " + name + ": wrong type (expected " + std::string(expected) + ")");
  }
  std::int64_t int_attribute(const std::string& name) const {
    require_attribute(name, H5T_INTEGER);
    return h5::read_int_attribute(file_, name);
  }
  double double_attribute(const std::string& name) const {
    require_attribute(name, H5T_FLOAT);
    return h5::read_double_attribute(file_, name);
  }
  std::string string_attribute(const std::string& name) const {
    require_attribute(name, H5T_STRING);
    return h5::read_string_attribute(file_, name);
  }

  /// Checks presence, type class and shape of a dataset; returns its shape.
  std::vector<hsize_t> require_dataset(const std::string& name, H5T_class_t wanted,
                                       const std::vector<hsize_t>* shape) const {
    if (!h5::exists(file_, name) || h5::object_type(file_, name) != H5I_DATASET)
      fail(name + ": missing");
    const h5::DatasetInfo info = h5::dataset_info(file_, name);
    if (info.type_class != wanted)
      fail(name + ": wrong type (expected " + (wanted == H5T_INTEGER ? "integer" : "float64") +
           ")");
    if (shape && info.dims != *shape)
      fail(name + ": shape is " + shape_string(info.dims) + ", expected " + shape_string(*shape));
    return info.dims;
  }
  std::vector<double> reals(const std::string& name, const std::vector<hsize_t>& shape) const {
    require_dataset(name, H5T_FLOAT, &shape);
    std::vector<double> v;
    h5::read_dataset(file_, name, &v);
    return v;
  }
  template <typename Int>
  std::vector<Int> integers(const std::string& name, const std::vector<hsize_t>& shape) const {
    require_dataset(name, H5T_INTEGER, &shape);
    std::vector<Int> v;
    h5::read_dataset(file_, name, &v);
    return v;
  }
  std::vector<Vec3> vectors(const std::string& name, hsize_t rows) const {
    const std::vector<double> flat = reals(name, {rows, 3});
    std::vector<Vec3> out(rows);
    for (std::size_t r = 0; r < rows; ++r)
      out[r] = Vec3(flat[3 * r], flat[3 * r + 1], flat[3 * r + 2]);
    return out;
  }

  const std::string& path() const { return path_; }
  hid_t file() const { return file_; }

private:
  std::string path_;
  hid_t file_;
};

StateArray read_state_array(const Reader& r, const std::string& name) {
  const h5::DatasetInfo info = h5::dataset_info(r.file(), name);
  if (info.type_class != H5T_FLOAT && info.type_class != H5T_INTEGER)
    r.fail(name + ": wrong type (expected float64 or int64)");
  if (info.dims.size() != 1 && info.dims.size() != 2)
    r.fail(name + ": shape is " + shape_string(info.dims) + ", expected 1 or 2 dimensions");
  StateArray a;
  a.columns = info.dims.size() == 2 ? static_cast<std::size_t>(info.dims[1]) : 1;
  if (a.columns == 0) r.fail(name + ": shape is " + shape_string(info.dims) + ", has 0 columns");
  Handle ds =
      h5::check(H5Dopen2(r.file(), name.c_str(), H5P_DEFAULT), H5Dclose, name + ": cannot open");
  const htri_t has_columns = H5Aexists(ds.get(), "columns");
  if (has_columns < 0) r.fail(name + ": cannot read its attributes");
  if (has_columns > 0) {
    bool single = false;
    if (h5::attribute_class(ds.get(), "columns", &single) != H5T_INTEGER || !single)
      r.fail(name + ": attribute columns: wrong type (expected an integer)");
    const std::int64_t columns = h5::read_int_attribute(ds.get(), "columns");
    if (columns != static_cast<std::int64_t>(a.columns))
      r.fail(name + ": attribute columns is " + std::to_string(columns) + " but the shape is " +
             shape_string(info.dims));
  }
  if (info.type_class == H5T_FLOAT)
    h5::read_dataset(r.file(), name, &a.real);
  else
    h5::read_dataset(r.file(), name, &a.integer);
  return a;
}

/// The shortest form of a value for a message: 0, -1e-09, nan, inf.
std::string value_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Unit quaternions and contact normals may differ from norm 1 by rounding only; the
/// integrator renormalises every step, so 1e-6 leaves ten orders of magnitude to spare.
constexpr double kUnitTolerance = 1e-6;

/// The ranges every state must satisfy before it reaches a stage (a damaged or
/// hand-edited file otherwise runs on: a NaN position hangs CGAL's triangulation, a zero
/// mass freezes time). Fails naming the dataset and the row.
void validate_values(const Reader& r, const Scene& scene, const CheckpointInfo& info) {
  auto row = [&](const std::string& name, std::size_t k, const std::string& what) {
    r.fail(name + "[" + std::to_string(k) + "] " + what);
  };
  auto positive = [&](const std::string& name, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!(v[k] > 0) || !std::isfinite(v[k]))
        row(name, k, "is " + value_text(v[k]) + ", must be finite and > 0");
  };
  auto finite = [&](const std::string& name, const std::vector<Vec3>& v) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!v[k].allFinite()) row(name, k, "is not finite");
  };
  const Particles& p = scene.particles;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.id[k] < 0) // /contacts/pairs codes the plates as -1 and -2
      row("/particles/id", k, "is " + std::to_string(p.id[k]) + ", must be >= 0");
  positive("/particles/radius", p.radius);
  positive("/particles/mass", p.mass);
  positive("/particles/inertia", p.inertia);
  finite("/particles/position", p.position);
  finite("/particles/velocity", p.velocity);
  finite("/particles/angular_velocity", p.angular_velocity);
  finite("/particles/rotation", p.rotation);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double norm = p.orientation[k].norm();
    if (!(std::abs(norm - 1) <= kUnitTolerance))
      row("/particles/orientation", k,
          "has norm " + value_text(norm) + ", must be a unit quaternion (within 1e-6)");
    if (p.group[k] < 0 || p.group[k] > 2)
      row("/particles/group", k,
          "is " + std::to_string(p.group[k]) + ", must be 0 (free), 1 or 2 (glued)");
  }
  for (int k = 0; k < 3; ++k)
    if (!(scene.cell.size[k] > 0) || !std::isfinite(scene.cell.size[k]))
      row("/cell/size", std::size_t(k),
          "is " + value_text(scene.cell.size[k]) + ", must be finite and > 0");
  for (int k : {kBottom, kTop}) {
    const Plate& pl = scene.plates[k];
    if (!pl.position.allFinite()) row("/plates/position", std::size_t(k), "is not finite");
    if (!pl.velocity.allFinite()) row("/plates/velocity", std::size_t(k), "is not finite");
    if (!pl.force.allFinite()) row("/plates/force", std::size_t(k), "is not finite");
  }
  const double y_bottom = scene.plates[kBottom].position.y();
  const double y_top = scene.plates[kTop].position.y();
  if (!(y_top > y_bottom))
    row("/plates/position", 1,
        "has y = " + value_text(y_top) + ", must be above the bottom plate's " +
            value_text(y_bottom));
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!(p.position[k].y() > y_bottom && p.position[k].y() < y_top))
      row("/particles/position", k,
          "has y = " + value_text(p.position[k].y()) + ", outside the gap between the plates (" +
              value_text(y_bottom) + " .. " + value_text(y_top) + ")");
  for (std::size_t c = 0; c < scene.contacts.size(); ++c) {
    const Contact& ct = scene.contacts[c];
    if (!std::isfinite(ct.normal_force))
      row("/contacts/normal_force", c, "is " + value_text(ct.normal_force) + ", must be finite");
    if (!ct.shear_force.allFinite()) row("/contacts/shear_force", c, "is not finite");
    const double norm = ct.normal.norm();
    if (!(std::abs(norm - 1) <= kUnitTolerance))
      row("/contacts/normal", c,
          "has norm " + value_text(norm) + ", must be a unit vector (within 1e-6)");
  }
  if (info.step < 0) r.fail("attribute step is " + std::to_string(info.step) + ", must be >= 0");
  if (!(info.time >= 0) || !std::isfinite(info.time))
    r.fail("attribute time is " + value_text(info.time) + ", must be finite and >= 0");
  if (!(scene.clock.dt >= 0) || !std::isfinite(scene.clock.dt))
    r.fail("attribute dt is " + value_text(scene.clock.dt) + ", must be finite and >= 0");
  // Results (tau_ss, porosity_ss, ...) may be NaN where a run had nothing to measure, but
  // never infinite; a stage that uses one checks its range (inject: tau_ss > 0).
  for (const auto& [name, value] : info.results)
    if (std::isinf(value))
      r.fail("attribute " + name + " is " + value_text(value) + ", must not be infinite");
  // Effect state (the fluid's pressures, the stage's progress) must be finite too; the
  // time series is a record, not state a step reads. The fluid's carried elimination
  // orders (the mesh's and a pending background remesh's) mark the cells they have no
  // place for with NaN.
  const auto may_hold_nan = [](const std::string& group, const std::string& name) {
    return group == "fluid" && (name == "ordering" || name == "pending_remesh_ordering");
  };
  for (const auto& [group, arrays] : scene.state) {
    if (group == "time_series") continue;
    for (const auto& [name, a] : arrays)
      for (std::size_t k = 0; k < a.real.size(); ++k)
        if (!std::isfinite(a.real[k]) && !(std::isnan(a.real[k]) && may_hold_nan(group, name)))
          r.fail("/" + group + "/" + name + ": element " + std::to_string(k) + " is " +
                 value_text(a.real[k]) + ", must be finite");
  }
}

Scene read_contents(const Reader& r, CheckpointInfo* out,
                    const std::vector<std::string>& accepted_stages) {
  CheckpointInfo info;
  Scene scene;

  // The version first: an older file should say so rather than miss a dataset.
  const std::int64_t version = r.int_attribute("schema_version");
  if (version == 1)
    r.fail("schema_version is 1 (restart state in positional arrays), this gouge reads " +
           std::to_string(kSchemaVersion) + ": " + kRefusedSchemaHelp);
  if (version != kSchemaVersion)
    r.fail("schema_version is " + std::to_string(version) + ", expected " +
           std::to_string(kSchemaVersion));
  info.schema_version = static_cast<int>(version);
  info.stage = r.string_attribute("stage");
  if (!accepted_stages.empty()) {
    bool ok = false;
    std::string list;
    for (const std::string& s : accepted_stages) {
      ok = ok || s == info.stage;
      list += (list.empty() ? "" : ", ") + s;
    }
    if (!ok) r.fail("stage is '" + info.stage + "', expected one of: " + list);
  }
  info.step = r.int_attribute("step");
  info.time = r.double_attribute("time");
  scene.clock.step = info.step;
  scene.clock.time = info.time;
  scene.clock.dt = r.double_attribute("dt");
  info.config_toml = r.string_attribute("config_toml");
  info.config_sha256 = r.string_attribute("config_sha256");
  info.code_version = r.string_attribute("code_version");
  info.results["dt"] = scene.clock.dt;
  for (const std::string& name : h5::attribute_names(r.file())) {
    if (kFixedAttributes.count(name)) continue;
    bool single = false;
    const H5T_class_t cls = h5::attribute_class(r.file(), name, &single);
    if (!single) continue;
    if (cls == H5T_FLOAT)
      info.results[name] = h5::read_double_attribute(r.file(), name);
    else if (cls == H5T_STRING)
      info.labels[name] = h5::read_string_attribute(r.file(), name);
  }

  // Particles: N from the radius, every other array must agree.
  Particles& p = scene.particles;
  const std::vector<hsize_t> radius_shape =
      r.require_dataset("/particles/radius", H5T_FLOAT, nullptr);
  if (radius_shape.size() != 1)
    r.fail("/particles/radius: shape is " + shape_string(radius_shape) + ", expected (N,)");
  const hsize_t n = radius_shape[0];
  if (n > static_cast<hsize_t>(INT32_MAX)) r.fail("/particles/radius: too many particles");
  p.resize(static_cast<std::size_t>(n)); // force and torque: zero
  p.id = r.integers<std::int64_t>("/particles/id", {n});
  p.radius = r.reals("/particles/radius", {n});
  p.mass = r.reals("/particles/mass", {n});
  p.inertia = r.reals("/particles/inertia", {n});
  p.position = r.vectors("/particles/position", n);
  p.velocity = r.vectors("/particles/velocity", n);
  p.angular_velocity = r.vectors("/particles/angular_velocity", n);
  const std::vector<double> q = r.reals("/particles/orientation", {n, 4});
  for (std::size_t k = 0; k < n; ++k)
    p.orientation[k] = Quat(q[4 * k + 0], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]); // w x y z
  p.rotation = r.vectors("/particles/rotation", n);
  const std::vector<std::int32_t> group = r.integers<std::int32_t>("/particles/group", {n});
  p.group.assign(group.begin(), group.end());

  std::unordered_map<std::int64_t, std::int32_t> index_of;
  index_of.reserve(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < n; ++k)
    if (!index_of.emplace(p.id[k], static_cast<std::int32_t>(k)).second)
      r.fail("/particles/id: id " + std::to_string(p.id[k]) + " is used twice");

  const std::vector<double> cell = r.reals("/cell/size", {3});
  scene.cell.size = Vec3(cell[0], cell[1], cell[2]);

  const std::vector<Vec3> plate_pos = r.vectors("/plates/position", 2);
  const std::vector<Vec3> plate_vel = r.vectors("/plates/velocity", 2);
  const std::vector<Vec3> plate_force = r.vectors("/plates/force", 2);
  for (int k : {kBottom, kTop}) {
    scene.plates[k].position = plate_pos[k];
    scene.plates[k].velocity = plate_vel[k];
    scene.plates[k].force = plate_force[k];
  }

  const std::vector<hsize_t> pairs_shape =
      r.require_dataset("/contacts/pairs", H5T_INTEGER, nullptr);
  if (pairs_shape.size() != 2 || pairs_shape[1] != 2)
    r.fail("/contacts/pairs: shape is " + shape_string(pairs_shape) + ", expected (M, 2)");
  const hsize_t m = pairs_shape[0];
  const std::vector<std::int64_t> pairs = r.integers<std::int64_t>("/contacts/pairs", {m, 2});
  const std::vector<double> normal_force = r.reals("/contacts/normal_force", {m});
  const std::vector<Vec3> shear_force = r.vectors("/contacts/shear_force", m);
  const std::vector<Vec3> normal = r.vectors("/contacts/normal", m);
  scene.contacts.resize(static_cast<std::size_t>(m));
  for (std::size_t c = 0; c < m; ++c) {
    auto particle = [&](std::int64_t id) {
      const auto it = index_of.find(id);
      if (it == index_of.end())
        r.fail("/contacts/pairs: row " + std::to_string(c) + " names unknown particle id " +
               std::to_string(id));
      return it->second;
    };
    Contact& ct = scene.contacts[c];
    ct.i = particle(pairs[2 * c]);
    const std::int64_t j = pairs[2 * c + 1];
    ct.j = j == kBottomPlateCode ? kBottomPlateIndex
           : j == kTopPlateCode  ? kTopPlateIndex
                                 : particle(j);
    // Only touching contacts are written, and a contact touches while its normal force
    // is positive: anything else is a damaged file, not a state to continue from.
    if (!(normal_force[c] > 0)) {
      std::ostringstream value; // shortest form: 0, -1e-09, nan (to_string would print 0.000000)
      value << normal_force[c];
      r.fail("/contacts/normal_force: row " + std::to_string(c) + " is " + value.str() +
             ", a stored contact must have a force > 0");
    }
    ct.normal_force = normal_force[c];
    ct.shear_force = shear_force[c];
    ct.normal = normal[c];
  }

  // Every other top-level group is effect state.
  for (const std::string& group_name : h5::link_names(r.file())) {
    if (kFixedGroups.count(group_name)) continue;
    if (h5::object_type(r.file(), group_name) != H5I_GROUP) continue;
    StateGroup& sg = scene.state[group_name];
    Handle g = h5::check(H5Gopen2(r.file(), group_name.c_str(), H5P_DEFAULT), H5Gclose,
                         "/" + group_name + ": cannot open");
    for (const std::string& name : h5::link_names(g.get())) {
      const std::string full = "/" + group_name + "/" + name;
      if (h5::object_type(r.file(), full) != H5I_DATASET) continue; // nested groups: not ours
      sg[name] = read_state_array(r, full);
    }
  }

  validate_values(r, scene, info);
  if (out) *out = std::move(info);
  return scene;
}

} // namespace

void write_checkpoint(const std::string& path, const Scene& scene, const CheckpointInfo& info) {
  h5::silence_errors();
  try {
    validate(scene, info);
  } catch (const InvalidScene& e) {
    throw UserError(path + ": cannot write: " + e.what());
  }

  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const std::string& why) {
    std::remove(tmp.c_str());
    throw UserError(path + ": cannot write: " + why);
  };
  // Create the temporary file ourselves first: errno then says why a folder is unusable.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const std::string why = errno_text();
    throw UserError(path + ": cannot write: " + why + " (creating " + tmp + ")");
  }
  ::close(fd);

  try {
    Handle fapl = h5::check(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
    // Close every object with the file, so that a close always releases it.
    h5::check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "file access properties");
    Handle file = h5::check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                            H5Fclose, "cannot create " + tmp);
    write_contents(file.get(), scene, info);
    errno = 0;
    if (!file.close())
      throw h5::Error("HDF5 could not close " + tmp +
                      (errno ? " (" + errno_text() + ")" : std::string()));
  } catch (const h5::Error& e) {
    fail(e.what());
  } catch (const std::exception& e) {
    fail(e.what());
  }
  if (!sync_file(tmp)) fail(errno_text() + " (flushing " + tmp + ")");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(errno_text() + " (renaming " + tmp + ")");
  sync_parent_folder(path);
}

Scene read_checkpoint(const std::string& path, CheckpointInfo* info,
                      const std::vector<std::string>& accepted_stages) {
  h5::silence_errors();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UserError(path + ": cannot open: is a folder");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw UserError(path + ": cannot open: " + errno_text());
  ::close(fd);

  const std::string corrupt = path + ": not a readable HDF5 checkpoint (truncated or corrupt?)";
  if (H5Fis_hdf5(path.c_str()) <= 0) throw UserError(corrupt);
  Handle file;
  {
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw UserError(corrupt);
    file = Handle(id, H5Fclose);
  }
  const Reader reader(path, file.get());
  try {
    return read_contents(reader, info, accepted_stages);
  } catch (const h5::Error& e) {
    throw UserError(path + ": " + e.what() + " (truncated or corrupt?)");
  }
}

} // namespace gouge
