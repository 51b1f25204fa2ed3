// gouge-compare: identical files agree; a perturbed dataset beyond the tolerance
// fails and is named; within rtol or atol it passes; attributes and the set of
// objects are compared too; --ignore skips a name; bad input exits 1.
#include "io/hdf5_file.hpp"
#include "post_fixture.hpp"

#include <hdf5.h>

using namespace gouge;
using namespace gouge::post_test;
namespace fs = std::filesystem;

namespace {
/// Multiplies element 0 of a float64 dataset by (1 + rel), in place.
void perturb(const fs::path& file, const char* dataset, double rel) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  hid_t space = H5Dget_space(d);
  std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  v[0] *= 1 + rel;
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}
void set_root_string(const fs::path& file, const char* name, const std::string& value) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name);
  h5::write_attribute(f, name, value);
  H5Fclose(f);
}
struct Files {
  fs::path dir, a, b;
};
Files two_copies() {
  Files f;
  f.dir = scratch_dir();
  f.a = compacted(f.dir);
  f.b = f.dir / "copy.h5";
  fs::copy_file(f.a, f.b);
  return f;
}
RunResult compare(const Files& f, const std::string& extra) {
  return run_program("compare", f.a.string() + " " + f.b.string() + " " + extra, f.dir);
}
} // namespace

// A file and its byte copy agree bit for bit, every dataset listed with zero difference.
TEST(Compare, IdenticalFilesAgree) {
  const Files f = two_copies();
  const RunResult r = compare(f, "");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("/particles/position"), std::string::npos);
  EXPECT_NE(r.output.find("/contacts/shear_force"), std::string::npos);
  EXPECT_NE(r.output.find(": 0 differ"), std::string::npos) << r.output;
}

// One radius changed by a relative 1e-6 (≈ 5e-11 m on a 5e-5 m radius): bit-exact fails
// naming /particles/radius; rtol 1e-5 passes (1e-6 < 1e-5); rtol 1e-7 fails; atol 1e-9 m
// passes (5e-11 < 1e-9) and atol 1e-12 m fails.
TEST(Compare, PerturbedDatasetAgainstTolerances) {
  const Files f = two_copies();
  perturb(f.b, "/particles/radius", 1e-6);
  RunResult r = compare(f, "");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/particles/radius"), std::string::npos);
  const auto line = r.output.substr(r.output.find("/particles/radius"), 60);
  EXPECT_NE(line.find("DIFFERS"), std::string::npos) << line;
  EXPECT_EQ(compare(f, "--rtol 1e-5").exit_code, 0);
  EXPECT_EQ(compare(f, "--rtol 1e-7").exit_code, 1);
  EXPECT_EQ(compare(f, "--atol 1e-9").exit_code, 0);
  EXPECT_EQ(compare(f, "--atol 1e-12").exit_code, 1);
}

// Attributes count: a different code_version fails and is named; --ignore code_version
// passes. A dataset missing from one file fails whatever the tolerance.
TEST(Compare, AttributesMissingObjectsAndIgnore) {
  const Files f = two_copies();
  set_root_string(f.b, "code_version", "something-else");
  RunResult r = compare(f, "--rtol 1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("@code_version"), std::string::npos) << r.output;
  EXPECT_EQ(compare(f, "--ignore code_version").exit_code, 0);

  hid_t h = H5Fopen(f.b.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  H5Ldelete(h, "/particles/rotation", H5P_DEFAULT);
  H5Fclose(h);
  r = compare(f, "--ignore code_version --rtol 1 --atol 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/particles/rotation"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
}

// Bad input: a missing file or a non-HDF5 file exits 2 ("could not compare", apart from
// 1 "differ") naming it; one file is a usage error, also 2.
TEST(Compare, BadInput) {
  const Files f = two_copies();
  RunResult r = run_program("compare", f.a.string() + " " + (f.dir / "nope.h5").string(), f.dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nope.h5"), std::string::npos);
  { std::ofstream(f.dir / "junk.h5") << "junk"; }
  r = run_program("compare", f.a.string() + " " + (f.dir / "junk.h5").string(), f.dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("junk.h5"), std::string::npos);
  EXPECT_EQ(run_program("compare", f.a.string(), f.dir).exit_code, 2);
}
