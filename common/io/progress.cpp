#include "io/progress.hpp"

#include <cmath>
#include <cstdio>

namespace gouge {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// "42s", "38m32s", "2h05m", "3d04h".
std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = std::llround(s);
  char buf[64];
  if (t < 60)
    std::snprintf(buf, sizeof buf, "%llds", t);
  else if (t < 3600)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  else if (t < 86400)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t % 3600) / 60);
  else
    std::snprintf(buf, sizeof buf, "%lldd%02lldh", t / 86400, (t % 86400) / 3600);
  return buf;
}

std::string rate_text(double rate) {
  char buf[64];
  std::snprintf(buf, sizeof buf, rate >= 100 ? "%.0f steps/s" : "%.3g steps/s", rate);
  return buf;
}

std::string time_text(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t=%.2e s", t);
  return buf;
}

/// One line, one write: lines from several threads or processes do not interleave.
void emit(std::string line, const std::string& extra) {
  if (!extra.empty()) line += "  " + extra;
  line += '\n';
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

} // namespace

Progress::Progress(std::string label, std::int64_t total_steps, bool quiet, double interval)
    : label_(std::move(label)), total_(total_steps), quiet_(quiet), interval_(interval),
      start_(Clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return seconds(Clock::now() - start_);
}

bool Progress::due() const {
  return !quiet_ && seconds(Clock::now() - last_) >= interval_;
}

void Progress::update(std::int64_t step, double sim_time, const std::string& extra) {
  // The rate counts the steps after the first update over the wall time since construction.
  if (first_step_ < 0) first_step_ = step;
  if (quiet_) return;
  const Clock::time_point now = Clock::now();
  if (seconds(now - last_) < interval_) return;
  last_ = now;

  std::string line = "[" + label_ + "] step " + std::to_string(step);
  if (total_ > 0) line += "/" + std::to_string(total_);
  line += "  " + time_text(sim_time);
  const double wall = seconds(now - start_);
  const double rate = wall > 0 ? static_cast<double>(step - first_step_) / wall : 0.0;
  line += "  " + rate_text(rate);
  if (total_ > 0) {
    const double remaining = static_cast<double>(total_ > step ? total_ - step : 0);
    line += "  ETA " + (remaining == 0 ? std::string("0s")
                        : rate > 0     ? duration_text(remaining / rate)
                                       : std::string("?"));
  }
  emit(std::move(line), extra);
}

void Progress::finish(std::int64_t step, double sim_time, const std::string& extra) {
  if (quiet_) return;
  const double wall = elapsed();
  std::string line = "[" + label_ + "] done: step " + std::to_string(step) + "  " +
                     time_text(sim_time) + "  wall " + duration_text(wall);
  if (first_step_ >= 0 && wall > 0)
    line += "  mean " + rate_text(static_cast<double>(step - first_step_) / wall);
  emit(std::move(line), extra);
}

} // namespace gouge
