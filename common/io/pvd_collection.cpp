#include "io/pvd_collection.hpp"

#include "core/errors.hpp"
#include "io/vtk_write.hpp"

#include <cstdio>
#include <fstream>

namespace gouge {

namespace {
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  }
  return out;
}
} // namespace

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw UserError(path + ": cannot write the collection file");
    f << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
    char t[40];
    for (const PvdEntry& e : entries) {
      std::snprintf(t, sizeof t, "%.17g", e.time);
      f << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\""
        << xml_escape(e.file) << "\"/>\n";
    }
    f << "  </Collection>\n</VTKFile>\n";
    if (!f.flush()) throw UserError(path + ": cannot write the collection file");
  }
  commit_temporary(tmp, path);
}

} // namespace gouge
