#include "io/vtk_contacts.hpp"

#include "dem/analysis_contacts.hpp"
#include "io/vtk_write.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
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
template <class A>
void named(A* a, const char* name, vtkIdType n) {
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(n);
}
void add_time(vtkPolyData* data, double t) {
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->InsertNextValue(t);
  data->GetFieldData()->AddArray(time);
}
} // namespace

void write_force_network_vtp(const std::string& path, const Scene& scene,
                             std::span<const std::size_t> contacts, const ForceRange& range,
                             const Slice& slice) {
  const vtkIdType n = vtkIdType(contacts.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(2 * n);
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> fn, ft, fn_norm;
  vtkNew<vtkIntArray> in;
  vtkNew<vtkTypeInt64Array> pi, pj;
  named(fn.Get(), "normal_force", n);
  named(ft.Get(), "shear_force", n);
  named(fn_norm.Get(), "normal_force_normalised", n);
  named(in.Get(), "in_slice", n);
  named(pi.Get(), "particle_i", n);
  named(pj.Get(), "particle_j", n);
  for (vtkIdType k = 0; k < n; ++k) {
    const Contact& c = scene.contacts[contacts[std::size_t(k)]];
    const Branch b = contact_branch(scene, c);
    points->SetPoint(2 * k, b.from.x(), b.from.y(), b.from.z());
    points->SetPoint(2 * k + 1, b.to.x(), b.to.y(), b.to.z());
    const vtkIdType ids[2] = {2 * k, 2 * k + 1};
    lines->InsertNextCell(2, ids);
    fn->SetValue(k, c.normal_force);
    ft->SetValue(k, c.shear_force.norm());
    fn_norm->SetValue(k, range.normalise(c.normal_force));
    in->SetValue(k, in_slice(slice, b.midpoint().z(), scene.cell.size.z()) ? 1 : 0);
    pi->SetValue(k, scene.particles.id[std::size_t(c.i)]);
    pj->SetValue(k, scene.particles.id[std::size_t(c.j)]);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(lines);
  vtkCellData* cd = data->GetCellData();
  cd->AddArray(fn);
  cd->AddArray(ft);
  cd->AddArray(fn_norm);
  cd->AddArray(in);
  cd->AddArray(pi);
  cd->AddArray(pj);
  cd->SetActiveScalars("normal_force_normalised");
  add_time(data, scene.clock.time);
  write_polydata_atomic(path, data);
}

void write_sliding_contacts_vtp(const std::string& path, const Scene& scene,
                                std::span<const std::size_t> contacts, double tan_phi,
                                const Slice& slice) {
  const vtkIdType n = vtkIdType(contacts.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkDoubleArray> fn, ft, mobilised;
  vtkNew<vtkIntArray> in;
  named(fn.Get(), "normal_force", n);
  named(ft.Get(), "shear_force", n);
  named(mobilised.Get(), "mobilised_friction", n);
  named(in.Get(), "in_slice", n);
  for (vtkIdType k = 0; k < n; ++k) {
    const Contact& c = scene.contacts[contacts[std::size_t(k)]];
    const Vec3 m = contact_midpoint(scene, c);
    points->SetPoint(k, m.x(), m.y(), m.z());
    verts->InsertNextCell(1, &k);
    fn->SetValue(k, c.normal_force);
    ft->SetValue(k, c.shear_force.norm());
    const double cap = c.normal_force * tan_phi;
    mobilised->SetValue(k, cap > 0 ? c.shear_force.norm() / cap : 0.0);
    in->SetValue(k, in_slice(slice, m.z(), scene.cell.size.z()) ? 1 : 0);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(verts);
  vtkPointData* pd = data->GetPointData();
  pd->AddArray(fn);
  pd->AddArray(ft);
  pd->AddArray(mobilised);
  pd->AddArray(in);
  add_time(data, scene.clock.time);
  write_polydata_atomic(path, data);
}

} // namespace gouge
