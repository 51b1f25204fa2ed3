#include "io/vtk_write.hpp"

#include "core/errors.hpp"

#include <filesystem>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

namespace gouge {

void commit_temporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw UserError(path + ": cannot rename " + tmp + " into place");
  }
}

void write_polydata_atomic(const std::string& path, vtkPolyData* data) {
  const std::string tmp = path + ".tmp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  if (writer->Write() != 1) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw UserError(path + ": cannot write the VTK file");
  }
  commit_temporary(tmp, path);
}

} // namespace gouge
