// When an injection's slip leaves creep: the pressure at the onset of fast slip, read
// from the injection's time series. Two measures (issue 25, item 4):
//  - at_threshold: the first row whose slip velocity exceeds a fixed velocity, as the
//    stage's rupture trigger does; the answer moves with the threshold chosen;
//  - onset: the first row whose slip velocity exceeds `factor` times the creep velocity
//    (the median over the pressure levels completed so far of each level's mean slip
//    velocity, its slip over its duration), located between that row and the one before
//    by interpolating log v in time, with the mean pore pressure interpolated at that
//    time: a pressure that is not quantised to the pressure step and scales with the
//    creep instead of a fixed speed.
// Why level means: each pressure step sends a slip pulse through a relaxed layer (on a
// 1,600-sphere layer at 0.6 τ_ss, 1.4e-2 m/s two rows in, then back-slip at -5e-4 m/s
// for half the level), so a level's median row sits near zero and ten times it is passed
// by the next pulse, long before the run-away (0.2 against 1.9 MPa there). A level's mean
// counts the pulse: the pulses peak at 2-4 times it, and ten times it is passed only when
// the slip leaves the creep.
// Rows of the first pressure level are never an onset (the stage's trigger is armed only
// after it). Pure function; no I/O.
#pragma once

#include <vector>

namespace gouge {

struct InjectionRows {
  std::vector<double> time;               ///< s, row end
  std::vector<double> imposed_pressure;   ///< Pa, the level the row's steps imposed
  std::vector<double> mean_pore_pressure; ///< Pa
  std::vector<double> slip_velocity;      ///< m/s, mean over the row's interval
};

struct SlipOnset {
  bool found = false;
  std::size_t row = 0;           ///< first row past the criterion
  double time = 0;               ///< s, interpolated crossing time
  double imposed_pressure = 0;   ///< Pa, the level of that row
  double mean_pore_pressure = 0; ///< Pa, interpolated at `time`
  double creep_velocity = 0;     ///< m/s, the reference (onset only; 0 for a threshold)
};

/// The first armed row whose slip velocity exceeds `velocity` (m/s).
SlipOnset slip_at_threshold(const InjectionRows& rows, double velocity);

/// The first armed row whose slip velocity exceeds factor × the creep velocity of the
/// levels completed before it (none found while no armed level is complete). The rows'
/// velocities are means over their intervals, the interval of row r ending at time[r] and
/// starting at time[r - 1].
SlipOnset slip_onset(const InjectionRows& rows, double factor);

} // namespace gouge
