#include "io/png_figure.hpp"

#include "core/errors.hpp"
#include "io/vtk_write.hpp"

#include <cstring>
#include <filesystem>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

namespace gouge::figure {

void write_png(const std::string& path, const Canvas& canvas) {
  const int w = canvas.width(), h = canvas.height();
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  // VTK images start at the bottom row; the canvas at the top.
  const auto& src = canvas.pixels();
  auto* dst = static_cast<unsigned char*>(image->GetScalarPointer());
  const std::size_t row = std::size_t(w) * 3;
  for (int y = 0; y < h; ++y)
    std::memcpy(dst + std::size_t(h - 1 - y) * row, src.data() + std::size_t(y) * row, row);
  const std::string tmp = path + ".tmp";
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(image);
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(tmp, ec) ||
      std::filesystem::file_size(tmp, ec) == 0) {
    std::filesystem::remove(tmp, ec);
    throw UserError(path + ": cannot write the PNG file");
  }
  commit_temporary(tmp, path);
}

} // namespace gouge::figure
