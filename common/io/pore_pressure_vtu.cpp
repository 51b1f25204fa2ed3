#include "io/pore_pressure_vtu.hpp"
#include "io/vtk_write.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace gouge {

void write_pore_pressure_vtu(const std::string& path, const pfv::PoreNetwork& net,
                             std::span<const double> pressure) {
  const pfv::MeshFrame& f = net.frame;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkDoubleArray> p_data, vf_data, n_data;
  vtkNew<vtkIntArray> plate_data;
  p_data->SetName("pressure");
  vf_data->SetName("fluid_volume");
  n_data->SetName("porosity");
  plate_data->SetName("plate");
  grid->Allocate(static_cast<vtkIdType>(net.cell_count()));
  auto add_point = [&](const Vec3& x) { return points->InsertNextPoint(x.x(), x.y(), x.z()); };
  for (std::size_t c = 0; c < net.cell_count(); ++c) {
    const auto& cell = net.topology.cells[c];
    std::array<Vec3, 4> x;
    int plates = 0, plate = 0, reals = 0;
    for (const pfv::MeshVertex& v : cell) {
      if (v.is_plate()) {
        ++plates;
        plate = v.plate();
      } else {
        x[reals++] = f.vertex_position(v);
      }
    }
    if (plates == 0) {
      if ((x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) < 0) std::swap(x[1], x[2]);
      vtkIdType ids[4];
      for (int k = 0; k < 4; ++k)
        ids[k] = add_point(x[k]);
      grid->InsertNextCell(VTK_TETRA, 4, ids);
    } else if (plates == 1) {
      // Base triangle on the plate, its normal pointing away from the spheres' triangle.
      std::array<Vec3, 3> top{x[0], x[1], x[2]}, base;
      for (int k = 0; k < 3; ++k)
        base[k] = Vec3(top[k].x(), f.plate_y[plate], top[k].z());
      const Vec3 away = plate == kBottom ? Vec3(0, -1, 0) : Vec3(0, 1, 0);
      if ((base[1] - base[0]).cross(base[2] - base[0]).dot(away) < 0) {
        std::swap(base[1], base[2]);
        std::swap(top[1], top[2]);
      }
      vtkIdType ids[6];
      for (int k = 0; k < 3; ++k)
        ids[k] = add_point(base[k]);
      for (int k = 0; k < 3; ++k)
        ids[3 + k] = add_point(top[k]);
      grid->InsertNextCell(VTK_WEDGE, 6, ids);
    } else {
      continue; // a flat cell between two spheres spanning the layer: no volume to show
    }
    p_data->InsertNextValue(pressure[c]);
    vf_data->InsertNextValue(net.fluid_volume[c]);
    n_data->InsertNextValue(net.region_volume[c] > 0 ? net.fluid_volume[c] / net.region_volume[c]
                                                     : 0.0);
    plate_data->InsertNextValue(plates == 0 ? 0 : plate + 1);
  }
  grid->SetPoints(points);
  grid->GetCellData()->AddArray(p_data);
  grid->GetCellData()->AddArray(vf_data);
  grid->GetCellData()->AddArray(n_data);
  grid->GetCellData()->AddArray(plate_data);
  grid->GetCellData()->SetActiveScalars("pressure");

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  write_xml_atomic(path, writer, "pore pressure VTK file");
}

} // namespace gouge
