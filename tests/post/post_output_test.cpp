// gouge-post end to end: its VTK files, opened with VTK's own readers, against the
// checkpoints they came from (counts, slice thickness, the sliding criterion and the
// plate band, force normalisation over all the stages given, displacement), the PVD
// series, the default inputs, and bad input. It writes no PNG: the figures are the
// scripts' (figure_scripts_test.cpp).
#include "config/scene_config.hpp"
#include "dem/analysis_slice.hpp"
#include "dem/linear_coulomb_contact.hpp"
#include "io/checkpoint.hpp"
#include "packings.hpp"
#include "pfv/pfv_effect.hpp"
#include "post_fixture.hpp"

#include <cmath>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

using namespace gouge;
using namespace gouge::post_test;
namespace fs = std::filesystem;

namespace {

constexpr double kTanPhi = 0.57735026918962573; // tan(0.5236 rad), [material] of test_small

struct Polys {
  vtkNew<vtkXMLPolyDataReader> reader;
  vtkPolyData* data = nullptr;
  explicit Polys(const fs::path& path) {
    reader->SetFileName(path.c_str());
    reader->Update();
    data = reader->GetOutput();
  }
  vtkDataArray* point(const char* name) const { return data->GetPointData()->GetArray(name); }
  vtkDataArray* cell(const char* name) const { return data->GetCellData()->GetArray(name); }
};

std::size_t particle_contact_count(const Scene& s) {
  std::size_t n = 0;
  for (const Contact& c : s.contacts)
    n += c.touching() && !c.with_plate();
  return n;
}

/// A second stage from the compacted one: every third particle-particle contact made
/// sliding (|F_t| = 1.01 F_n tan φ), the largest normal force doubled, particles moved
/// by a known amount along x.
std::string make_second_stage(const std::string& first, const fs::path& dir) {
  CheckpointInfo info;
  Scene s = read_checkpoint(first, &info, {});
  double fmax = 0;
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    Contact& c = s.contacts[k];
    if (c.with_plate()) continue;
    if (k % 3 == 0) {
      Vec3 t = c.normal.cross(Vec3(0, 0, 1));
      if (t.norm() < 1e-6) t = c.normal.cross(Vec3(1, 0, 0));
      c.shear_force = t.normalized() * (1.01 * c.normal_force * kTanPhi);
    }
    if (c.normal_force > fmax) fmax = c.normal_force, kmax = k;
  }
  s.contacts[kmax].normal_force *= 2;
  for (std::size_t p = 0; p < s.particles.size(); ++p)
    s.particles.position[p] =
        s.cell.wrap(s.particles.position[p] + Vec3(1e-6 * double(s.particles.id[p] % 7), 0, 0));
  s.clock.time += 1e-3;
  const std::string out = (dir / "second.h5").string();
  write_checkpoint(out, s, info);
  return out;
}

} // namespace

// The particle files hold every particle (whole sample) with its radius and id in
// checkpoint order; the force file one line per touching particle-particle contact;
// no pressure file for a dry checkpoint. Counts are exact.
TEST(PostOutputs, CountsMatchTheCheckpoint) {
  const auto dir = scratch_dir();
  const auto in = compacted(dir);
  const RunResult r = run_program(
      "post", "--config " + kConfig + " --in " + in + " --out " + (dir / "post").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  const Scene s = read_checkpoint(in, &info, {});
  Polys p(dir / "post/compact-particles.vtp");
  ASSERT_EQ(p.data->GetNumberOfPoints(), vtkIdType(s.particles.size()));
  for (vtkIdType k = 0; k < p.data->GetNumberOfPoints(); ++k) {
    EXPECT_EQ(p.point("radius")->GetTuple1(k), s.particles.radius[std::size_t(k)]);
    EXPECT_EQ(p.point("id")->GetTuple1(k), double(s.particles.id[std::size_t(k)]));
    EXPECT_EQ(p.point("group")->GetTuple1(k), s.particles.group[std::size_t(k)]);
    // A single checkpoint is its own reference: zero displacement.
    EXPECT_EQ(p.point("displacement")->GetTuple3(k)[0], 0.0);
  }
  Polys f(dir / "post/compact-forces.vtp");
  EXPECT_EQ(f.data->GetNumberOfLines(), vtkIdType(particle_contact_count(s)));
  EXPECT_GT(f.data->GetNumberOfLines(), 0);
  EXPECT_FALSE(fs::exists(dir / "post/compact-pressure.vtu"));
  for (const auto& e : fs::directory_iterator(dir / "post"))
    EXPECT_NE(e.path().extension(), ".png") << e.path(); // the figure scripts draw those
}

// With a slab of 3 mean diameters (thinner than the 0.66 mm cell), the slice file holds
// exactly the particles whose centre is within half the thickness of the centre plane
// (periodic in z), counted here independently from the checkpoint. Its thickness in z
// is at most the slab's.
TEST(PostOutputs, SliceHoldsTheSlabAndOnlyIt) {
  const auto dir = scratch_dir();
  const auto in = compacted(dir);
  const RunResult r =
      run_program("post",
                  "--config " + kConfig + " --in " + in + " --out " + (dir / "post").string() +
                      " --set post.slice_thickness_diameters=3",
                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  const Scene s = read_checkpoint(in, &info, {});
  const double mean_d = pfv::testing::mean_diameter(s);
  const double half = 1.5 * mean_d, lz = s.cell.size.z(), zc = 0.5 * lz;
  ASSERT_LT(2 * half, lz);
  std::size_t expected = 0;
  for (const Vec3& x : s.particles.position) {
    const double d = x.z() - zc;
    expected += std::abs(d - lz * std::nearbyint(d / lz)) <= half;
  }
  Polys p(dir / "post/compact-slice.vtp");
  EXPECT_EQ(p.data->GetNumberOfPoints(), vtkIdType(expected));
  EXPECT_GT(expected, 0u);
  EXPECT_LT(expected, s.particles.size());
  for (vtkIdType k = 0; k < p.data->GetNumberOfPoints(); ++k) {
    const double d = p.data->GetPoint(k)[2] - zc;
    EXPECT_LE(std::abs(d - lz * std::nearbyint(d / lz)), half);
  }
}

// Two stages: every point of the sliding file satisfies |F_t| >= F_n tan φ (to the
// criterion's 1e-9 round-off) and lies at least the plate exclusion (2 mean diameters by
// default) from both plate faces; its count equals an independent count, which is not
// zero and leaves some sliding contacts out in the plate bands. The normalised normal
// force spans exactly [0, 1] over both stages, while the first stage alone stays below
// 1 (the second holds the largest force). Displacement is the known shift of the second.
TEST(PostOutputs, SlidingContactsAndNormalisationOverStages) {
  const auto dir = scratch_dir();
  const auto first = compacted(dir);
  const auto second = make_second_stage(first, dir);
  const RunResult r = run_program("post",
                                  "--config " + kConfig + " --in " + first + " --in " + second +
                                      " --out " + (dir / "post").string(),
                                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckpointInfo info;
  const Scene s = read_checkpoint(second, &info, {});
  const double mean_d = pfv::testing::mean_diameter(s);
  const double band = 2 * mean_d;
  const double yb = s.plates[kBottom].position.y(), yt = s.plates[kTop].position.y();
  std::size_t expected = 0, in_band = 0;
  for (const Contact& c : s.contacts) {
    if (c.with_plate() || !is_sliding(c, kTanPhi)) continue;
    const Vec3& xi = s.particles.position[std::size_t(c.i)];
    const double y =
        xi.y() + 0.5 * s.cell.shortest(s.particles.position[std::size_t(c.j)] - xi).y();
    (y - yb >= band && yt - y >= band ? expected : in_band) += 1;
  }
  ASSERT_GT(expected, 0u);
  ASSERT_GT(in_band, 0u);
  Polys sl(dir / "post/second-sliding.vtp");
  EXPECT_EQ(sl.data->GetNumberOfPoints(), vtkIdType(expected));
  for (vtkIdType k = 0; k < sl.data->GetNumberOfPoints(); ++k) {
    const double y = sl.data->GetPoint(k)[1];
    EXPECT_GE(y - yb, band);
    EXPECT_GE(yt - y, band);
    EXPECT_GE(sl.point("shear_force")->GetTuple1(k),
              sl.point("normal_force")->GetTuple1(k) * kTanPhi * (1 - 1e-9));
  }

  double lo = 1, hi = 0, hi_first = 0;
  for (const char* name : {"compact", "second"}) {
    Polys f(dir / "post" / (std::string(name) + "-forces.vtp"));
    vtkDataArray* a = f.cell("normal_force_normalised");
    ASSERT_NE(a, nullptr);
    for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k) {
      const double v = a->GetTuple1(k);
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      if (std::string(name) == "compact") hi_first = std::max(hi_first, v);
    }
  }
  EXPECT_EQ(lo, 0.0); // (min − min) / (max − min) is exactly 0 and (max − min)/(max − min) 1
  EXPECT_EQ(hi, 1.0);
  EXPECT_LT(hi_first, 0.9); // the doubled force: the first stage's max is about 0.5

  // Displacement since the first stage: the shift 1e-6 m × (id mod 7) along x; the
  // positions are ~1e-3 m, so wrapping and subtracting lose at most ~1e-18 m.
  Polys p(dir / "post/second-particles.vtp");
  for (vtkIdType k = 0; k < p.data->GetNumberOfPoints(); ++k) {
    const double* d = p.point("displacement")->GetTuple3(k);
    EXPECT_NEAR(d[0], 1e-6 * double(s.particles.id[std::size_t(k)] % 7), 1e-15);
    EXPECT_NEAR(d[1], 0.0, 1e-15);
  }
  // The PVD series lists both stages in input order, and every file exists.
  for (const char* kind : {"particles", "slice", "forces", "sliding"}) {
    std::ifstream f(dir / "post" / (std::string(kind) + ".pvd"));
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    const auto a = text.find(std::string("compact-") + kind),
               b = text.find(std::string("second-") + kind);
    EXPECT_NE(a, std::string::npos) << kind;
    EXPECT_NE(b, std::string::npos) << kind;
    EXPECT_LT(a, b) << kind;
  }
}

// A checkpoint with fluid state gets a pore-pressure .vtu readable by VTK, with one cell
// per pore cell of the network that has volume (the writer leaves out cells flat between
// the two plates), and the pressure it holds (zero: a fresh network).
TEST(PostOutputs, PressureFieldWhereTheCheckpointHasFluid) {
  const auto dir = scratch_dir();
  const auto in = compacted(dir);
  CheckpointInfo info;
  Scene s = read_checkpoint(in, &info, {});
  const SceneConfig cfg = load_scene_config(kConfig, {});
  std::size_t cells = 0;
  {
    pfv::PfvEffect fluid(cfg.fluid, s);
    fluid.save_state(s);
    cells = fluid.cell_count();
  }
  const std::string wet = (dir / "wet.h5").string();
  write_checkpoint(wet, s, info);
  const RunResult r = run_program(
      "post", "--config " + kConfig + " --in " + wet + " --out " + (dir / "post").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir / "post/wet-pressure.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* g = reader->GetOutput();
  EXPECT_GT(g->GetNumberOfCells(), vtkIdType(cells / 2));
  EXPECT_LE(g->GetNumberOfCells(), vtkIdType(cells));
  vtkDataArray* p = g->GetCellData()->GetArray("pressure");
  ASSERT_NE(p, nullptr);
  for (vtkIdType k = 0; k < p->GetNumberOfTuples(); ++k)
    EXPECT_EQ(p->GetTuple1(k), 0.0);
  EXPECT_TRUE(fs::exists(dir / "post/pressure.pvd"));
}

// A folder stands for its injection snapshots, in test order: start, creep by pressure
// (numerically: 50 kPa before 400 kPa), rupture; other checkpoints there are not read.
TEST(PostOutputs, FolderMeansTheInjectionSnapshots) {
  const auto dir = scratch_dir();
  const auto in = compacted(dir);
  const fs::path runs = dir / "runs";
  fs::create_directories(runs);
  for (const char* n : {"inject-start.h5", "inject-creep-400kPa.h5", "inject-creep-50kPa.h5",
                        "inject-rupture.h5", "other.h5"})
    fs::copy_file(in, runs / n);
  const RunResult r =
      run_program("post", "--in " + runs.string() + " --out " + (dir / "post").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream f(dir / "post/particles.pvd");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  const auto a = t.find("inject-start"), b = t.find("inject-creep-50kPa"),
             c = t.find("inject-creep-400kPa"), d = t.find("inject-rupture");
  ASSERT_NE(d, std::string::npos) << t;
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_LT(c, d);
  EXPECT_EQ(t.find("other"), std::string::npos);
}

// Bad input: exit 1 with a one-line message naming the file, and nothing written.
TEST(PostOutputs, BadInputWritesNothing) {
  const auto dir = scratch_dir();
  const auto in = compacted(dir);
  const auto out = dir / "post";
  RunResult r = run_program(
      "post", "--in " + in + " --in " + (dir / "missing.h5").string() + " --out " + out.string(),
      dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  { std::ofstream(dir / "junk.h5") << "not hdf5"; }
  r = run_program("post", "--in " + (dir / "junk.h5").string() + " --out " + out.string(), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("junk.h5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_program("post", "--in " + in + " --out " + out.string() + " --set post.nope=1", dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_FALSE(fs::exists(out));
}
