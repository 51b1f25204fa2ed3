// The VTK writer of the pore pressure field reads back as written.
#include "io/pore_pressure_vtu.hpp"
#include "packings.hpp"
#include "pfv/pore_network_builder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace gouge::pfv {
namespace {

// Every pore cell with a volume is one VTK cell carrying its pressure, and the
// cells' own volumes (tetrahedra positively oriented, wedges down to the plate)
// add up to the layer, as the network's do.
TEST(PorePressureVtu, ReadsBackCellsPressuresAndVolumes) {
  const Scene s = testing::random_packing({});
  MeshFrame f;
  f.position = s.particles.position;
  f.radius = s.particles.radius;
  f.cell_size = s.cell.size;
  f.plate_y = {s.plates[kBottom].position.y(), s.plates[kTop].position.y()};
  const PoreNetwork net = build_pore_network(f, {});
  std::vector<double> p(net.cell_count());
  for (std::size_t c = 0; c < p.size(); ++c)
    p[c] = 1e3 * net.centre[c].y() + c;
  const auto path =
      (std::filesystem::temp_directory_path() / "gouge_pore_pressure_test.vtu").string();
  write_pore_pressure_vtu(path, net, p);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  std::size_t shown = 0;
  for (std::size_t c = 0; c < net.cell_count(); ++c)
    shown += net.plate_mask[c] != 3; // both plates: flat, not shown
  ASSERT_EQ(static_cast<std::size_t>(grid->GetNumberOfCells()), shown);
  vtkDataArray* pressure = grid->GetCellData()->GetArray("pressure");
  ASSERT_NE(pressure, nullptr);
  double volume = 0;
  for (vtkIdType i = 0, c = 0; i < grid->GetNumberOfCells(); ++i, ++c) {
    while (net.plate_mask[c] == 3)
      ++c;
    EXPECT_EQ(pressure->GetTuple1(i), p[c]);
    vtkIdType n;
    const vtkIdType* ids;
    grid->GetCellPoints(i, n, ids);
    auto x = [&](int k) {
      double q[3];
      grid->GetPoint(ids[k], q);
      return Vec3(q[0], q[1], q[2]);
    };
    if (n == 4) {
      const double v = (x(1) - x(0)).cross(x(2) - x(0)).dot(x(3) - x(0)) / 6;
      EXPECT_GT(v, 0.0);
      volume += v;
    } else {
      ASSERT_EQ(n, 6);
      // Wedge with a horizontal base: area of the base times the mean height of the top.
      const double area = 0.5 * std::abs((x(1) - x(0)).cross(x(2) - x(0)).y());
      volume += area *
                (std::abs(x(3).y() - x(0).y()) + std::abs(x(4).y() - x(1).y()) +
                 std::abs(x(5).y() - x(2).y())) /
                3;
    }
  }
  EXPECT_NEAR(volume / layer_volume(net.frame), 1.0, 1e-10);
  std::filesystem::remove(path);
}

} // namespace
} // namespace gouge::pfv
