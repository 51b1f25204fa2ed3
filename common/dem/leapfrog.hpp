// Leapfrog integration (velocities at half steps, positions at full steps) of
// free spheres, with rotations (orientation quaternion and the accumulated
// rotation vector ∫ω dt). Glued particles and plates move rigidly with their
// plate's velocity. Not an effect: every scene integrates.
#pragma once

#include "core/scene.hpp"

namespace gouge {

/// Which code integrates: `best` takes four free particles at a time with AVX2 where the
/// processor has it (leapfrog_lanes.hpp), `scalar` one particle at a time; both give the
/// same bits (the scalar path is the tests' reference).
enum class LeapfrogPath { best, scalar };

void integrate_leapfrog(Scene& scene, LeapfrogPath path = LeapfrogPath::best);

/// Adds the forces on glued particles to their plate (after all force effects ran),
/// so plate.force is the total force the sample and fluid exert on the plate.
void collect_glued_forces(Scene& scene);

} // namespace gouge
