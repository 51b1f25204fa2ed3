// Atomic writing of VTK XML files: to "<path>.tmp" in the same folder, then
// renamed into place, so an interrupted write never leaves a half file.
#pragma once

#include <string>

class vtkPolyData;
class vtkXMLWriter;

namespace gouge {

/// Runs a VTK XML writer (its input already set) in appended binary mode on "<path>.tmp",
/// then renames it into place. Throws UserError naming the path ("cannot write the <what>").
void write_xml_atomic(const std::string& path, vtkXMLWriter* writer, const std::string& what);

/// Writes binary appended VTK XML PolyData. Throws UserError naming the path on failure.
void write_polydata_atomic(const std::string& path, vtkPolyData* data);

/// Renames tmp onto path, or removes tmp and throws UserError naming path.
void commit_temporary(const std::string& tmp, const std::string& path);

} // namespace gouge
