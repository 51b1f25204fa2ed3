// Packings for the PFV tests: a dense random packing made by overlap
// relaxation in a periodic box between two plates, and a simple cubic lattice.
#pragma once

#include "core/scene.hpp"

#include <cstdint>

namespace gouge::pfv::testing {

struct RandomPackingSpec {
  int count = 400;
  double diameter_min = 0.066e-3; ///< m
  double diameter_max = 0.133e-3; ///< m
  double cell = 0.8e-3;           ///< m, Lx = Lz
  double solid_fraction = 0.58;   ///< of the box before relaxation
  int iterations = 300;           ///< overlap relaxation sweeps
  std::uint64_t seed = 7;
};

/// About `count` spheres (a whole number of grid layers) on a jittered grid,
/// then pairwise overlap removal (Jacobi sweeps with the plates as walls). Positions wrapped into
/// [0, L) along x and z; plates at y = 0 and y = H.
Scene random_packing(const RandomPackingSpec& spec);

/// nx * ny * nz spheres of radius r on a cubic lattice of spacing a (every
/// 8 neighbours cospherical), plates a/2 below and above the end layers.
Scene cubic_lattice(int nx, int ny, int nz, double r, double a);

/// A bare DEM for coupled tests: frictionless linear springs k_n = 2 E r1 r2 /
/// (r1 + r2) between overlapping spheres and against the plates, added to
/// particles.force (O(N^2), for a few hundred spheres).
void add_spring_forces(Scene& s, double modulus);
/// Leapfrog: v += F / m dt, x += v dt, positions wrapped; forces reset to 0.
void leapfrog(Scene& s);

/// Mean diameter and porosity 1 - V_solid / (gap Lx Lz) of a packing.
double mean_diameter(const Scene& s);
double porosity(const Scene& s);

} // namespace gouge::pfv::testing
