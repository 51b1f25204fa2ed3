// [fluid]: the parameters of the pfv effect (pfv_effect.hpp), each key declared once
// (config/keys.hpp).
#pragma once

#include "config/keys.hpp"

#include <cstdint>

namespace gouge {

struct FluidParams {
  double viscosity = 1e-3;
  double bulk_modulus = 2.2e9;
  double saturation = 1.0;
  double air_bulk_modulus = 1.0e5;
  std::int64_t remesh_interval = 1000;
  double remesh_strain_tolerance = 0.05;
  std::int64_t remesh_lag = 0;
  std::int64_t solve_interval = 1;
  double min_fluid_fraction = 0.01;
  bool viscous_shear = false;
  /// [fluid] solve_precision: false ("double") = one double-precision substitution per
  /// fluid step; true ("mixed") = refinement from the previous pressures by a
  /// single-precision copy of the factor until the componentwise backward error is at
  /// most solve_tolerance.
  bool mixed_precision_solve = true;
  double solve_tolerance = 1e-8;
  /// [fluid] factorization: false ("double", CHOLMOD) or true ("single": the float32
  /// supernodal factorization of single_cholesky.hpp, the double one only as a fallback).
  bool single_factorization = false;
  /// [fluid] conductance_clamp: false ("none", the published model) or true ("yade":
  /// YADE's clampKValues, every throat conductance into [min, max] ratio x globalK).
  bool yade_conductance_clamp = false;
  double conductance_clamp_min_ratio = 1e-4;
  double conductance_clamp_max_ratio = 100;
};

inline void declare_keys(Keys& k, FluidParams& p) {
  k.number("viscosity", p.viscosity, "Pa s", Range::positive(), "μ of the fluid");
  k.number("bulk_modulus", p.bulk_modulus, "Pa", Range::positive(), "K_w, water");
  k.number("saturation", p.saturation, "–", {0, 1, true, false},
           "S_r; below 1, K_f = 1 / (S_r/K_w + (1 − S_r)/K_a) (SI eq. 5)");
  k.number("air_bulk_modulus", p.air_bulk_modulus, "Pa", Range::positive(), "K_a");
  k.integer("remesh_interval", p.remesh_interval, "steps", {1}, "steps between pore-mesh rebuilds");
  k.number("remesh_strain_tolerance", p.remesh_strain_tolerance, "–", Range::positive(),
           "remesh early when a cell's volume changed by this fraction");
  k.integer("remesh_lag", p.remesh_lag, "steps", {0},
            "steps from a remesh trigger (the snapshot the new mesh is built from) to the switch "
            "to the new mesh; above 0 the mesh and its factor are built on a second thread "
            "meanwhile; 0 = build and switch at the trigger");
  k.integer("solve_interval", p.solve_interval, "steps", {1},
            "DEM steps per fluid step (sub-cycling)");
  k.number("min_fluid_fraction", p.min_fluid_fraction, "–", {0, 1, true, true},
           "floor of V_f / V_cell and of a throat's fluid area");
  k.boolean("viscous_shear", p.viscous_shear, "add the viscous shear force (SI eq. 9, third term)");
  k.choice("solve_precision", p.mixed_precision_solve, "double", "mixed",
           "\"mixed\": refine the previous pressures with a single-precision copy of the "
           "factor; \"double\": one double-precision substitution per fluid step");
  k.number("solve_tolerance", p.solve_tolerance, "–", {0, 1e-6, false, true},
           "componentwise backward error the mixed solve reaches");
  k.choice("factorization", p.single_factorization, "double", "single",
           "\"single\": factorize in float32 only (about half the time; needs solve_precision = "
           "\"mixed\"), the double factor made only when the corrections do not converge or a "
           "float pivot fails (counted); \"double\": CHOLMOD in double");
  k.check(!p.single_factorization || p.mixed_precision_solve, "factorization",
          "\"single\" needs solve_precision = \"mixed\"", nullptr);
  k.choice("conductance_clamp", p.yade_conductance_clamp, "none", "yade",
           "\"none\": the conductances as published (Chareyre et al. 2012); \"yade\": YADE's "
           "clampKValues, every throat conductance into [min, max] ratio × the mean");
  k.number("conductance_clamp_min_ratio", p.conductance_clamp_min_ratio, "–", Range::non_negative(),
           "YADE's minKdivKmean; used with \"yade\" only");
  k.number("conductance_clamp_max_ratio", p.conductance_clamp_max_ratio, "–", Range::positive(),
           "YADE's maxKdivKmean; used with \"yade\" only");
  k.check(p.conductance_clamp_max_ratio >= p.conductance_clamp_min_ratio,
          "conductance_clamp_max_ratio", "must be >= conductance_clamp_min_ratio", nullptr);
}

} // namespace gouge
