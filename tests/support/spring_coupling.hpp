// The pfv effect coupled to the bare spring DEM of packings.hpp: the time step, random
// agitation, mechanical energy and the step loop of the coupled fluid tests.
#pragma once

#include "packings.hpp"
#include "pfv/pfv_effect.hpp"

#include <cstdint>

namespace gouge::pfv::testing {

inline constexpr double kSpringModulus = 1e9; // Pa, the paper's contact modulus

/// The paper's time step 0.5 r_min sqrt(rho / E) for density 2600 kg/m3.
double paper_time_step(const Scene& s);
/// Uniform random velocities in [-speed, speed] per component.
void shake(Scene& s, double speed, std::uint64_t seed);
/// Kinetic plus spring energy of the spring DEM (J).
double mechanical_energy(const Scene& s);
/// `steps` coupled steps: fluid remesh/solve, springs, fluid forces, leapfrog.
void run_coupled(Scene& s, PfvEffect& fluid, int steps);

} // namespace gouge::pfv::testing
