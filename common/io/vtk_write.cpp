#include "io/vtk_write.hpp"

#include "core/errors.hpp"

#include <filesystem>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLWriter.h>

namespace gouge {

void commit_temporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw UserError(path + ": cannot rename " + tmp + " into place");
  }
}

void write_xml_atomic(const std::string& path, vtkXMLWriter* writer, const std::string& what) {
  const std::string tmp = path + ".tmp";
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToAppended();
  if (writer->Write() != 1) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw UserError(path + ": cannot write the " + what);
  }
  commit_temporary(tmp, path);
}

void write_polydata_atomic(const std::string& path, vtkPolyData* data) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(data);
  write_xml_atomic(path, writer, "VTK file");
}

} // namespace gouge
