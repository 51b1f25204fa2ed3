// Checkpoints (docs/design.md §4.2): a write/read round trip must reproduce every number
// bit for bit (a resumed run continues bit-identically), and every bad input must
// end in a one-line UserError naming the file, never a crash or HDF5's own noise.
#include "io/checkpoint.hpp"

#include "core/restart_state.hpp"

#include "io_test_util.hpp"

#include <hdf5.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

namespace gouge {
namespace {

using test::expect_user_error;
using test::ScratchDir;

std::uint64_t bits(double d) {
  return std::bit_cast<std::uint64_t>(d);
}

void expect_same_bits(const Vec3& a, const Vec3& b, const std::string& what) {
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(bits(a[k]), bits(b[k])) << what << "[" << k << "]";
}

/// Doubles over many magnitudes plus the awkward ones (signed zero, subnormal, inf, NaN):
/// a conversion or a text detour anywhere would change some of their bits.
class RandomDoubles {
public:
  explicit RandomDoubles(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    static const double special[] = {0.0,
                                     -0.0,
                                     std::numeric_limits<double>::denorm_min(),
                                     -std::numeric_limits<double>::denorm_min(),
                                     std::numeric_limits<double>::max(),
                                     std::numeric_limits<double>::lowest(),
                                     std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::infinity(),
                                     std::numeric_limits<double>::quiet_NaN(),
                                     std::bit_cast<double>(0x7ff80000deadbeefULL),
                                     1.0 / 3.0};
    std::uniform_int_distribution<int> pick(0, 9);
    if (pick(rng_) == 0) {
      std::uniform_int_distribution<std::size_t> which(0, std::size(special) - 1);
      return special[which(rng_)];
    }
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> exponent(-30, 30);
    return normal(rng_) * std::pow(10.0, exponent(rng_));
  }
  Vec3 vec() {
    const double x = (*this)(), y = (*this)(), z = (*this)();
    return Vec3(x, y, z);
  }
  /// The finite ones (what the reader accepts in a state: -0, subnormals, max, lowest).
  double finite() {
    for (;;)
      if (const double v = (*this)(); std::isfinite(v)) return v;
  }
  /// Finite and > 0 (radii, masses, sizes): subnormals and max included.
  double positive() {
    for (;;)
      if (const double v = std::abs(finite()); v > 0) return v;
  }
  Vec3 finite_vec() {
    const double x = finite(), y = finite(), z = finite();
    return Vec3(x, y, z);
  }
  /// A unit vector (the reader allows |n| - 1 within 1e-6).
  Vec3 unit_vec() {
    std::normal_distribution<double> normal;
    const double x = normal(rng_), y = normal(rng_), z = normal(rng_);
    return Vec3(x, y, z).normalized();
  }
  std::mt19937_64& rng() { return rng_; }

private:
  std::mt19937_64 rng_;
};

/// A scene with every field filled with random values the reader accepts (it refuses
/// non-finite states, radii <= 0, particles outside the plates: read_checkpoint's value
/// rules); NaN payloads and infinities go to the time series, a record it does not check.
/// Ids differ from indices so that the id <-> index mapping of /contacts/pairs is really
/// exercised.
Scene random_scene(std::size_t n, std::uint64_t seed) {
  RandomDoubles r(seed);
  Scene s;
  s.particles.resize(n);
  Particles& p = s.particles;
  const double top = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < n; ++k) {
    p.id[k] = static_cast<std::int64_t>(1000 + 7 * (n - k)); // decreasing, not the index
    p.radius[k] = r.positive();
    p.mass[k] = r.positive();
    p.inertia[k] = r.positive();
    p.position[k] = r.finite_vec();
    if (std::abs(p.position[k].y()) == top) p.position[k].y() = 0; // between the plates
    p.velocity[k] = r.finite_vec();
    p.angular_velocity[k] = r.finite_vec();
    const Vec3 axis = r.unit_vec();
    const double w = std::normal_distribution<double>()(r.rng());
    // A unit quaternion with random bits in every component (not renormalised on reading).
    p.orientation[k] = Quat(w, axis.x(), axis.y(), axis.z()).normalized();
    p.rotation[k] = r.finite_vec();
    p.group[k] = static_cast<int>(k % 3);
    p.force[k] = r.vec(); // not checkpointed: must come back as zero
    p.torque[k] = r.vec();
  }
  s.cell.size = Vec3(r.positive(), r.positive(), r.positive());
  for (Plate& pl : s.plates) {
    pl.position = r.finite_vec();
    pl.velocity = r.finite_vec();
    pl.force = r.finite_vec();
  }
  s.plates[kBottom].position.y() = -top;
  s.plates[kTop].position.y() = top;
  auto contact = [&](std::int32_t i, std::int32_t j, bool touching) {
    Contact c;
    c.i = i;
    c.j = j;
    // A pair touches while F_n > 0 (the reader refuses anything else in the file).
    const double fn = std::abs(r.finite());
    c.normal_force = !touching ? 0 : fn > 0 ? fn : std::numeric_limits<double>::denorm_min();
    c.normal = r.unit_vec();
    c.shear_force = r.finite_vec();
    s.contacts.push_back(c);
  };
  if (n >= 4) {
    contact(0, 1, true);
    contact(0, kBottomPlateIndex, true);
    contact(1, 3, false); // not touching: not written
    contact(2, 3, true);
    contact(3, kTopPlateIndex, true);
    contact(static_cast<std::int32_t>(n - 2), static_cast<std::int32_t>(n - 1), true);
    contact(static_cast<std::int32_t>(n - 1), kTopPlateIndex, false);
  }
  s.clock.step = 123456789012LL;
  s.clock.time = std::abs(r.finite());
  s.clock.dt = std::abs(r.finite());

  StateArray table; // 2-D real
  table.columns = 4;
  for (int k = 0; k < 4 * 5; ++k)
    table.real.push_back(r.finite());
  StateArray awkward; // every double, NaN payloads and infinities included, in the record
  awkward.columns = 2;
  for (int k = 0; k < 2 * 40; ++k)
    awkward.real.push_back(r());
  StateArray ints; // 1-D integer
  for (int k = 0; k < 9; ++k)
    ints.integer.push_back(static_cast<std::int64_t>(r.rng()()) - (std::int64_t{1} << 62));
  StateArray int_table; // 2-D integer
  int_table.columns = 3;
  for (int k = 0; k < 6; ++k)
    int_table.integer.push_back(k - 3);
  StateArray empty_real; // empty, 3 columns
  empty_real.columns = 3;
  StateArray empty_1d; // empty, 1 column
  StateArray single;
  single.real = {r.finite()};
  s.state["time_series"]["awkward"] = awkward;
  s.state["fluid"]["table"] = table;
  s.state["fluid"]["ints"] = ints;
  s.state["fluid"]["int_table"] = int_table;
  s.state["fluid"]["empty_real"] = empty_real;
  s.state["fluid"]["empty_1d"] = empty_1d;
  s.state["plate_servo"]["single"] = single;
  s.state["no_arrays"]; // an empty group
  return s;
}

CheckpointInfo sample_info(const std::string& stage = "shear") {
  CheckpointInfo info;
  info.stage = stage;
  info.config_toml = "[sample]\ncount = 12000 # comment\n\n[shear]\nvelocity = 0.02\n"
                     "name = \"gouge \u00e9\u00e8 \u03bc\"\n";
  info.config_sha256 = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
  info.code_version = "v0.1.0-test";
  info.results["tau_ss"] = 3.2e6;
  info.results["mu_ss"] = 0.6400000000000001;
  info.results["porosity_ss"] = -0.0;
  info.results["tiny"] = std::numeric_limits<double>::denorm_min();
  info.labels["config_overrides"] = "shear.velocity=0.02";
  info.labels["snapshot"] = "";
  return info;
}

void expect_state_equal(const std::map<std::string, StateGroup>& a,
                        const std::map<std::string, StateGroup>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [group, arrays] : a) {
    ASSERT_TRUE(b.count(group)) << group;
    const StateGroup& other = b.at(group);
    ASSERT_EQ(arrays.size(), other.size()) << group;
    for (const auto& [name, x] : arrays) {
      ASSERT_TRUE(other.count(name)) << group << "/" << name;
      const StateArray& y = other.at(name);
      EXPECT_EQ(x.columns, y.columns) << group << "/" << name;
      EXPECT_EQ(x.integer, y.integer) << group << "/" << name;
      ASSERT_EQ(x.real.size(), y.real.size()) << group << "/" << name;
      for (std::size_t k = 0; k < x.real.size(); ++k)
        EXPECT_EQ(bits(x.real[k]), bits(y.real[k])) << group << "/" << name << "[" << k << "]";
    }
  }
}

/// Every field of `in` (touching contacts only) must come back with the same bits.
void expect_round_trip(const Scene& in, const Scene& out) {
  const Particles& a = in.particles;
  const Particles& b = out.particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.group, b.group);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string at = "particle " + std::to_string(k) + " ";
    EXPECT_EQ(bits(a.radius[k]), bits(b.radius[k])) << at << "radius";
    EXPECT_EQ(bits(a.mass[k]), bits(b.mass[k])) << at << "mass";
    EXPECT_EQ(bits(a.inertia[k]), bits(b.inertia[k])) << at << "inertia";
    expect_same_bits(a.position[k], b.position[k], at + "position");
    expect_same_bits(a.velocity[k], b.velocity[k], at + "velocity");
    expect_same_bits(a.angular_velocity[k], b.angular_velocity[k], at + "angular_velocity");
    expect_same_bits(a.rotation[k], b.rotation[k], at + "rotation");
    EXPECT_EQ(bits(a.orientation[k].w()), bits(b.orientation[k].w())) << at << "q.w";
    EXPECT_EQ(bits(a.orientation[k].x()), bits(b.orientation[k].x())) << at << "q.x";
    EXPECT_EQ(bits(a.orientation[k].y()), bits(b.orientation[k].y())) << at << "q.y";
    EXPECT_EQ(bits(a.orientation[k].z()), bits(b.orientation[k].z())) << at << "q.z";
  }
  // Forces and torques are recomputed each step: they come back sized N and zero.
  ASSERT_EQ(b.force.size(), a.size());
  ASSERT_EQ(b.torque.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(b.force[k], Vec3::Zero());
    EXPECT_EQ(b.torque[k], Vec3::Zero());
  }
  expect_same_bits(in.cell.size, out.cell.size, "cell.size");
  for (int k : {kBottom, kTop}) {
    expect_same_bits(in.plates[k].position, out.plates[k].position, "plate position");
    expect_same_bits(in.plates[k].velocity, out.plates[k].velocity, "plate velocity");
    expect_same_bits(in.plates[k].force, out.plates[k].force, "plate force");
  }
  std::vector<Contact> touching;
  for (const Contact& c : in.contacts)
    if (c.touching()) touching.push_back(c);
  ASSERT_EQ(out.contacts.size(), touching.size());
  for (std::size_t c = 0; c < touching.size(); ++c) {
    const Contact& x = touching[c];
    const Contact& y = out.contacts[c];
    EXPECT_EQ(x.i, y.i) << "contact " << c;
    EXPECT_EQ(x.j, y.j) << "contact " << c;
    EXPECT_TRUE(y.touching()) << "contact " << c;
    EXPECT_EQ(bits(x.normal_force), bits(y.normal_force)) << "contact " << c;
    expect_same_bits(x.normal, y.normal, "contact normal");
    expect_same_bits(x.shear_force, y.shear_force, "contact shear_force");
  }
  EXPECT_EQ(in.clock.step, out.clock.step);
  EXPECT_EQ(bits(in.clock.time), bits(out.clock.time));
  EXPECT_EQ(bits(in.clock.dt), bits(out.clock.dt));
  expect_state_equal(in.state, out.state);
}

/// Overwrites an integer root attribute in place, as a foreign tool could.
void patch_int_attribute(const std::string& path, const char* name, int value) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &value), 0);
  H5Aclose(a);
  ASSERT_GE(H5Fclose(f), 0);
}

void delete_link(const std::string& path, const char* name) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, name, H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(f), 0);
}

void replace_dataset(const std::string& path, const char* name, std::vector<hsize_t> dims,
                     hid_t type, const void* data) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, name, H5P_DEFAULT), 0);
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t ds = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  ASSERT_GE(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Dclose(ds);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(f), 0);
}

// Why: a resumed run must continue bit-identically, so every double (including -0,
// subnormals, infinities and NaN payloads), every id and every state array must survive
// a write/read unchanged; contacts must map ids back to the right indices.
TEST(Checkpoint, RoundTripIsBitIdentical) {
  ScratchDir dir;
  const Scene in = random_scene(40, 1);
  const CheckpointInfo info = sample_info();
  const std::string path = dir.file("out.h5");
  write_checkpoint(path, in, info);

  CheckpointInfo back;
  const Scene out = read_checkpoint(path, &back, {"compact", "shear"});
  expect_round_trip(in, out);

  EXPECT_EQ(back.schema_version, kSchemaVersion);
  EXPECT_EQ(back.stage, info.stage);
  EXPECT_EQ(back.step, in.clock.step);
  EXPECT_EQ(bits(back.time), bits(in.clock.time));
  EXPECT_EQ(back.config_toml, info.config_toml);
  EXPECT_EQ(back.config_sha256, info.config_sha256);
  EXPECT_EQ(back.code_version, info.code_version);
  // Results come back bit for bit, plus "dt" (the clock's time step, a numeric root attribute).
  std::map<std::string, double> expected = info.results;
  expected["dt"] = in.clock.dt;
  ASSERT_EQ(back.results.size(), expected.size());
  for (const auto& [name, value] : expected) {
    ASSERT_TRUE(back.results.count(name)) << name;
    EXPECT_EQ(bits(back.results.at(name)), bits(value)) << name;
  }
  EXPECT_EQ(back.labels, info.labels);
}

// Why: the contact list stores particle ids; with ids equal to indices (the usual
// case) and a particle-plate contact on each plate the mapping must be the identity.
TEST(Checkpoint, ContactsWithIdsEqualToIndices) {
  ScratchDir dir;
  Scene in = random_scene(6, 2);
  for (std::size_t k = 0; k < in.particles.size(); ++k)
    in.particles.id[k] = static_cast<std::int64_t>(k);
  const std::string path = dir.file("ids.h5");
  write_checkpoint(path, in, sample_info());
  const Scene out = read_checkpoint(path, nullptr, {});
  expect_round_trip(in, out);
  ASSERT_EQ(out.contacts.size(), 5u);
  EXPECT_EQ(out.contacts[1].j, kBottomPlateIndex);
  EXPECT_EQ(out.contacts[3].j, kTopPlateIndex);
}

// Why: a freshly generated scene may have no contacts and no state; zero-length
// datasets must round-trip (and an empty scene too) rather than fail.
TEST(Checkpoint, EmptySceneRoundTrips) {
  ScratchDir dir;
  Scene in;
  in.clock.dt = 1e-7;
  in.plates[kTop].position.y() = 1e-3; // the reader wants the top plate above the bottom one
  StateArray empty_int;
  empty_int.columns = 2;
  in.state["g"]["e"] = empty_int;
  const std::string path = dir.file("empty.h5");
  write_checkpoint(path, in, sample_info("generate"));
  CheckpointInfo back;
  const Scene out = read_checkpoint(path, &back, {"generate"});
  expect_round_trip(in, out);
  EXPECT_EQ(back.stage, "generate");
}

// Why: a checkpoint cut short (disk full, copy interrupted) must be reported as such,
// with the path, not crash or be read as a smaller scene.
TEST(Checkpoint, TruncatedFileIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("cut.h5");
  write_checkpoint(path, random_scene(200, 3), sample_info());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": ", "not a readable HDF5 checkpoint (truncated or corrupt?)"});
}

// Why: a wrong --in must name the file and say it cannot be opened.
TEST(Checkpoint, MissingFileIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("nope.h5");
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); }, {path + ": cannot open"});
  expect_user_error([&] { read_checkpoint(dir.path().string(), nullptr, {}); },
                    {dir.path().string() + ": cannot open"});
}

// Why: passing a config or CSV file as --in must give the checkpoint message, not HDF5 noise.
TEST(Checkpoint, NotAnHdf5FileIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("config.toml");
  std::ofstream(path) << "[sample]\ncount = 3\n";
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": not a readable HDF5 checkpoint"});
}

// Why: feeding a stage the output of the wrong stage must be refused by name.
TEST(Checkpoint, WrongStageIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("gen.h5");
  write_checkpoint(path, random_scene(5, 4), sample_info("generate"));
  expect_user_error([&] { read_checkpoint(path, nullptr, {"compact"}); },
                    {path + ": stage is 'generate', expected one of: compact"});
  expect_user_error(
      [&] {
        read_checkpoint(path, nullptr, {"shear", "inject"});
      },
      {path + ": stage is 'generate', expected one of: shear, inject"});
  CheckpointInfo info; // an empty list accepts any stage
  read_checkpoint(path, &info, {});
  EXPECT_EQ(info.stage, "generate");
}

// Why: a file of another layout version must not be misread; the version is checked first.
TEST(Checkpoint, WrongSchemaVersionIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("v.h5");
  write_checkpoint(path, random_scene(5, 5), sample_info());
  patch_int_attribute(path, "schema_version", kSchemaVersion + 1);
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": schema_version is " + std::to_string(kSchemaVersion + 1) +
                     ", expected " + std::to_string(kSchemaVersion)});
}

// Why: schema 1 kept restart state in positional arrays (/inject/progress of 14 values);
// schema 2 reads values by name, so a schema-1 file is refused rather than misread, with
// one line naming the file and saying what to do.
TEST(Checkpoint, SchemaOneIsRefusedSayingWhatToDo) {
  ScratchDir dir;
  const std::string path = dir.file("old.h5");
  write_checkpoint(path, random_scene(5, 5), sample_info());
  patch_int_attribute(path, "schema_version", 1);
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": schema_version is 1 (restart state in positional arrays), this "
                            "gouge reads 2: rerun the stage that wrote it",
                     "without --resume"});
}

// Why: schema 2 keeps each restart value as its own dataset of one value under its name
// (core/restart_state.hpp); the round trip must give back every value to the bit under
// the same name, and a value stored as anything but one number must be named when read.
TEST(Checkpoint, NamedRestartValuesRoundTripOneDatasetEach) {
  ScratchDir dir;
  const std::string path = dir.file("named.h5");
  Scene s = random_scene(5, 8);
  state_value(s, "inject", "critical_pressure") = 123456.789;
  state_value(s, "inject", "rupture_fired") = 1;
  state_integer(s, "fluid", "solve_step") = -(std::int64_t(1) << 40);
  write_checkpoint(path, s, sample_info());
  const Scene back = read_checkpoint(path, nullptr, {});
  const StateGroup& inject = back.state.at("inject");
  ASSERT_EQ(inject.size(), 2u);
  EXPECT_EQ(inject.at("critical_pressure").real.size(), 1u);
  EXPECT_EQ(bits(state_value(inject, "inject", "critical_pressure")), bits(123456.789));
  EXPECT_EQ(state_value(inject, "inject", "rupture_fired"), 1.0);
  EXPECT_EQ(state_integer(back.state.at("fluid"), "fluid", "solve_step"), -(std::int64_t(1) << 40));
  expect_user_error([&] { state_value(inject, "inject", "rupture_slip"); },
                    {"/inject/rupture_slip: missing"});
  expect_user_error([&] { state_integer(inject, "inject", "rupture_fired"); },
                    {"/inject/rupture_fired: expected one integer, found 1 real and 0 integer"});
  StateGroup wide;
  wide["progress"].real.assign(14, 0.0);
  expect_user_error([&] { state_value(wide, "inject", "progress"); },
                    {"/inject/progress: expected one number, found 14 real"});
}

// Why: a dataset removed by hand must be named in the message.
TEST(Checkpoint, MissingDatasetIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("m.h5");
  write_checkpoint(path, random_scene(5, 6), sample_info());
  delete_link(path, "/particles/radius");
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": /particles/radius: missing"});

  const std::string path2 = dir.file("m2.h5");
  write_checkpoint(path2, random_scene(5, 6), sample_info());
  delete_link(path2, "/contacts");
  expect_user_error([&] { read_checkpoint(path2, nullptr, {}); },
                    {path2 + ": /contacts/pairs: missing"});

  const std::string path3 = dir.file("m3.h5");
  write_checkpoint(path3, random_scene(5, 6), sample_info());
  delete_link(path3, "/particles/orientation");
  expect_user_error([&] { read_checkpoint(path3, nullptr, {}); },
                    {path3 + ": /particles/orientation: missing"});
}

// Why: an array of the wrong shape must be refused, naming the dataset and both shapes.
TEST(Checkpoint, WrongShapeIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("s.h5");
  write_checkpoint(path, random_scene(5, 7), sample_info());
  const std::vector<double> flat(10, 1.0);
  replace_dataset(path, "/particles/position", {5, 2}, H5T_NATIVE_DOUBLE, flat.data());
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": /particles/position: shape is (5, 2), expected (5, 3)"});

  const std::string path2 = dir.file("s2.h5");
  write_checkpoint(path2, random_scene(5, 7), sample_info());
  replace_dataset(path2, "/particles/mass", {4}, H5T_NATIVE_DOUBLE, flat.data());
  expect_user_error([&] { read_checkpoint(path2, nullptr, {}); },
                    {path2 + ": /particles/mass: shape is (4,), expected (5,)"});
}

// Why: a contact naming a particle id that does not exist would index out of bounds later.
TEST(Checkpoint, UnknownContactIdIsUserError) {
  ScratchDir dir;
  const std::string path = dir.file("c.h5");
  const Scene s = random_scene(5, 8);
  write_checkpoint(path, s, sample_info());
  const std::vector<std::int64_t> pairs = {s.particles.id[0], 999999, s.particles.id[1], -1,
                                           s.particles.id[2], -2};
  replace_dataset(path, "/contacts/pairs", {3, 2}, H5T_NATIVE_INT64, pairs.data());
  const std::vector<double> nf = {1, 2, 3}, v3(9, 0.5);
  replace_dataset(path, "/contacts/normal_force", {3}, H5T_NATIVE_DOUBLE, nf.data());
  replace_dataset(path, "/contacts/normal", {3, 3}, H5T_NATIVE_DOUBLE, v3.data());
  replace_dataset(path, "/contacts/shear_force", {3, 3}, H5T_NATIVE_DOUBLE, v3.data());
  expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                    {path + ": /contacts/pairs: row 0 names unknown particle id 999999"});
}

// Why: a pair touches while its normal force is positive and only touching pairs are
// written, so a stored contact with F_n <= 0 (or NaN) is a damaged file: reading it as a
// contact that does not touch would silently drop its shear history. Each bad value is
// named in its shortest form.
TEST(Checkpoint, StoredContactWithoutForceIsUserError) {
  ScratchDir dir;
  const Scene s = random_scene(5, 8);
  const std::vector<std::int64_t> pairs = {s.particles.id[0], s.particles.id[1], s.particles.id[2],
                                           -1};
  const std::vector<double> v3(6, 0.5);
  const std::pair<double, const char*> bad[] = {
      {0.0, "0"}, {-1e-9, "-1e-09"}, {std::numeric_limits<double>::quiet_NaN(), "nan"}};
  for (const auto& [force, shown] : bad) {
    const std::string path = dir.file(std::string("f") + shown + ".h5");
    write_checkpoint(path, s, sample_info());
    replace_dataset(path, "/contacts/pairs", {2, 2}, H5T_NATIVE_INT64, pairs.data());
    const std::vector<double> nf = {1, force};
    replace_dataset(path, "/contacts/normal_force", {2}, H5T_NATIVE_DOUBLE, nf.data());
    replace_dataset(path, "/contacts/normal", {2, 3}, H5T_NATIVE_DOUBLE, v3.data());
    replace_dataset(path, "/contacts/shear_force", {2, 3}, H5T_NATIVE_DOUBLE, v3.data());
    expect_user_error([&] { read_checkpoint(path, nullptr, {}); },
                      {path + ": /contacts/normal_force: row 1 is " + shown +
                       ", a stored contact must have a force > 0"});
  }
}

// Why: a write into a folder that does not exist must fail cleanly: UserError naming the
// output, and no file (not even a temporary one) anywhere.
TEST(Checkpoint, FailedWriteLeavesNothing) {
  ScratchDir dir;
  const std::string path = (dir.path() / "missing" / "out.h5").string();
  expect_user_error([&] { write_checkpoint(path, random_scene(5, 9), sample_info()); },
                    {path + ": cannot write"});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "missing"));
  EXPECT_TRUE(dir.entries().empty());
}

// Why: an invalid scene (a bug upstream) must not replace a good checkpoint, and the
// temporary file must be gone.
TEST(Checkpoint, FailedWriteKeepsTheOldFile) {
  ScratchDir dir;
  const std::string path = dir.file("out.h5");
  write_checkpoint(path, random_scene(5, 10), sample_info("compact"));
  Scene bad = random_scene(5, 11);
  bad.particles.mass.pop_back();
  expect_user_error([&] { write_checkpoint(path, bad, sample_info("shear")); },
                    {path + ": cannot write"});
  Scene clash = random_scene(5, 12);
  clash.state["particles"]["x"].real = {1.0};
  expect_user_error([&] { write_checkpoint(path, clash, sample_info("shear")); },
                    {path + ": cannot write", "particles"});
  CheckpointInfo info = sample_info("shear");
  info.results["step"] = 1.0; // a result may not shadow a fixed attribute
  expect_user_error([&] { write_checkpoint(path, random_scene(5, 13), info); },
                    {path + ": cannot write", "step"});
  CheckpointInfo back;
  read_checkpoint(path, &back, {});
  EXPECT_EQ(back.stage, "compact");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.h5"});
}

// Why: rewriting a checkpoint (a later snapshot) must replace it and leave no temp file.
TEST(Checkpoint, OverwriteReplacesAndLeavesNoTemp) {
  ScratchDir dir;
  const std::string path = dir.file("out.h5");
  write_checkpoint(path, random_scene(30, 14), sample_info("compact"));
  const Scene second = random_scene(8, 15);
  write_checkpoint(path, second, sample_info("shear"));
  CheckpointInfo back;
  const Scene out = read_checkpoint(path, &back, {"shear"});
  EXPECT_EQ(back.stage, "shear");
  expect_round_trip(second, out);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.h5"});
}

// Why: results are documented as root attributes that users read with any HDF5 tool:
// check them with the plain C API, independently of read_checkpoint.
TEST(Checkpoint, ResultsAreRootAttributes) {
  ScratchDir dir;
  const std::string path = dir.file("r.h5");
  Scene s = random_scene(5, 16);
  s.clock.dt = 2.5e-8;
  write_checkpoint(path, s, sample_info());
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  for (const auto& [name, want] :
       std::map<std::string, double>{{"tau_ss", 3.2e6}, {"dt", 2.5e-8}}) {
    hid_t a = H5Aopen(f, name.c_str(), H5P_DEFAULT);
    ASSERT_GE(a, 0) << name;
    double v = 0;
    ASSERT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, &v), 0);
    EXPECT_EQ(v, want) << name;
    H5Aclose(a);
  }
  hid_t a = H5Aopen(f, "step", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  long long step = 0;
  ASSERT_GE(H5Aread(a, H5T_NATIVE_LLONG, &step), 0);
  EXPECT_EQ(step, s.clock.step);
  H5Aclose(a);
  hid_t ds = H5Dopen2(f, "/particles/position", H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 0};
  EXPECT_EQ(H5Sget_simple_extent_ndims(space), 2);
  H5Sget_simple_extent_dims(space, dims, nullptr);
  EXPECT_EQ(dims[0], 5u);
  EXPECT_EQ(dims[1], 3u);
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
}

// Why: a damaged or hand-edited state must be refused when it is read, naming the dataset
// and the row, before it reaches a stage (a NaN position hung CGAL's triangulation, a zero
// mass froze time, a particle outside the plates ran to exit 0). Each edit below breaks one
// rule of read_checkpoint on an otherwise valid scene.
TEST(Checkpoint, ValuesOutOfRangeAreRefusedNamingDatasetAndRow) {
  ScratchDir dir;
  const std::string path = dir.file("x.h5");
  auto refused = [&](const std::function<void(Scene&)>& change, const std::string& what) {
    Scene s = random_scene(6, 21);
    change(s);
    write_checkpoint(path, s, sample_info());
    expect_user_error([&] { read_checkpoint(path, nullptr, {}); }, {path + ": " + what});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refused([&](Scene& s) { s.particles.position[4].y() = nan; }, "/particles/position[4]");
  refused([](Scene& s) { s.particles.mass[5] = 0; }, "/particles/mass[5] is 0");
  refused([](Scene& s) { s.particles.radius[2] = -1e-5; }, "/particles/radius[2] is -1e-05");
  refused([](Scene& s) { s.particles.inertia[1] = 0; }, "/particles/inertia[1]");
  refused([](Scene& s) { s.particles.group[3] = 7; }, "/particles/group[3] is 7");
  refused([](Scene& s) { s.particles.orientation[0].w() *= 2; }, "/particles/orientation[0]");
  refused([](Scene& s) { s.cell.size.x() = -1e-3; }, "/cell/size[0] is -0.001");
  refused([&](Scene& s) { s.cell.size.z() = nan; }, "/cell/size[2] is nan");
  refused([](Scene& s) { s.particles.position[1].y() = s.plates[kTop].position.y(); },
          "/particles/position[1] has y =");
  refused([](Scene& s) { s.clock.step = -5; }, "attribute step is -5");
  refused([](Scene& s) { s.contacts[0].shear_force.x() = INFINITY; }, "/contacts/shear_force[0]");
  refused([&](Scene& s) { s.state["fluid"]["table"].real[3] = nan; },
          "/fluid/table: element 3 is nan");
}

} // namespace
} // namespace gouge
