#include "io/vtk_particles.hpp"

#include "io/vtk_write.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>

namespace gouge {

namespace {
void set_vector(vtkDoubleArray* a, const char* name, vtkIdType n) {
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n);
}
void set_scalar(vtkDataArray* a, const char* name, vtkIdType n) {
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(n);
}
} // namespace

void write_particles_vtp(const std::string& path, const Scene& scene,
                         std::span<const std::size_t> subset, std::span<const Vec3> displacement) {
  const Particles& p = scene.particles;
  const vtkIdType n = vtkIdType(subset.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkDoubleArray> radius, velocity, disp, rotation, rot_mag, rot_z;
  vtkNew<vtkIntArray> group;
  vtkNew<vtkTypeInt64Array> id;
  set_scalar(radius, "radius", n);
  set_vector(velocity, "velocity", n);
  set_vector(disp, "displacement", n);
  set_vector(rotation, "rotation", n);
  set_scalar(rot_mag, "rotation_magnitude", n);
  set_scalar(rot_z, "rotation_z", n);
  set_scalar(group, "group", n);
  set_scalar(id, "id", n);
  for (vtkIdType k = 0; k < n; ++k) {
    const std::size_t q = subset[std::size_t(k)];
    const Vec3& x = p.position[q];
    points->SetPoint(k, x.x(), x.y(), x.z());
    verts->InsertNextCell(1, &k);
    radius->SetValue(k, p.radius[q]);
    velocity->SetTuple3(k, p.velocity[q].x(), p.velocity[q].y(), p.velocity[q].z());
    disp->SetTuple3(k, displacement[q].x(), displacement[q].y(), displacement[q].z());
    const Vec3& r = p.rotation[q];
    rotation->SetTuple3(k, r.x(), r.y(), r.z());
    rot_mag->SetValue(k, r.norm());
    rot_z->SetValue(k, r.z());
    group->SetValue(k, p.group[q]);
    id->SetValue(k, p.id[q]);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(verts);
  vtkPointData* pd = data->GetPointData();
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(radius), static_cast<vtkDataArray*>(velocity),
                          static_cast<vtkDataArray*>(disp), static_cast<vtkDataArray*>(rotation),
                          static_cast<vtkDataArray*>(rot_mag), static_cast<vtkDataArray*>(rot_z),
                          static_cast<vtkDataArray*>(group), static_cast<vtkDataArray*>(id)})
    pd->AddArray(a);
  pd->SetActiveScalars("radius");
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->InsertNextValue(scene.clock.time);
  data->GetFieldData()->AddArray(time);
  write_polydata_atomic(path, data);
}

} // namespace gouge
