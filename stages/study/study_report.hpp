// The study's outputs: one CSV row and one Markdown table line per run; study.md links
// per knob <knob>.png, each error against the run's wall time, which
// scripts/figures/study.py draws from study.csv.
#pragma once

#include "study_runs.hpp"

#include <string>
#include <vector>

namespace gouge::study {

/// A column of the report: an observable and how it is shown.
struct Column {
  std::string key;   ///< key in RunResult::observables
  std::string title; ///< header text, with unit
  double factor = 1; ///< displayed value = factor × stored value
};

struct KnobReport {
  std::string knob;
  std::string summary;         ///< one sentence: what the knob costs and buys
  std::vector<Column> columns; ///< observables and their errors, in table order
  std::vector<Column> errors;  ///< the error columns plotted against wall time
  std::vector<RunResult> runs;
};

/// Writes <dir>/study.csv and <dir>/study.md (atomically).
void write_study(const std::string& dir, const std::string& scene,
                 const std::vector<KnobReport>& knobs);

} // namespace gouge::study
