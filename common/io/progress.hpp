// A progress line on stderr for long loops: step, simulated time, steps/s, ETA.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace gouge {

class Progress {
public:
  /// total_steps <= 0: unknown (no ETA). interval: seconds of wall time between lines.
  Progress(std::string label, std::int64_t total_steps, bool quiet, double interval = 2.0);
  /// Prints when `interval` has passed since the last line. `extra` is appended.
  void update(std::int64_t step, double sim_time, const std::string& extra = "");
  /// Final line with the mean rate.
  void finish(std::int64_t step, double sim_time, const std::string& extra = "");
  double elapsed() const;
  /// True when the next update() will print (so callers build `extra` only then).
  bool due() const;

private:
  std::string label_;
  std::int64_t total_;
  bool quiet_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  std::int64_t first_step_ = -1;
};

} // namespace gouge
