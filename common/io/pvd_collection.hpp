// ParaView data collection (.pvd): one file listing a series of VTK files with
// their times, so ParaView opens a stage series in one step.
#pragma once

#include <string>
#include <vector>

namespace gouge {

struct PvdEntry {
  double time = 0;  ///< s
  std::string file; ///< path relative to the .pvd's folder
};

/// Writes the collection atomically; throws UserError when it cannot write.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

} // namespace gouge
