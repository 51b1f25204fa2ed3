// The "pfv" effect: the compressible pore fluid of DEM-PFV (SI section 1;
// docs/design.md §2.4). Before the forces of a step it keeps the pore
// network up to date (remesh every [fluid].remesh_interval steps, or earlier
// when a cell's volume changed by remesh_strain_tolerance) and every
// solve_interval steps takes one backward-Euler fluid step (SI eq. 8) over the
// elapsed time, with dV/dt from the fluid volumes at the two ends of it; at the
// forces hook it adds the fluid forces of the latest pressure field (SI eq. 9).
//
// A remesh whose triangulation cannot be made periodic (an image of a sphere
// that rounds differently from its original in a near-degenerate spot: rare,
// seen once in a fast-slip paper run) keeps the old network and is retried at
// the next fluid step, when the spheres have moved; only kMaxRemeshRetries
// failures in a row are an error.
//
// With [fluid] remesh_lag = L > 0 a trigger only snapshots the packing: the
// new mesh, its pressure carry-over plan, ordering and factor are built from the
// snapshot on a second thread (the step loop's OpenMP team one thread smaller
// meanwhile) while the steps go on with the old mesh and factor, and the switch
// comes at the first fluid step L or more steps after the snapshot, waiting for
// the build if it is not done. One thread builds at the snapshot and switches
// at the same step: the bits never depend on the thread count or on when the
// build finished. L = 0 builds and switches at the trigger.
//
// Boundaries: both plates no-flux by default; set_plate_pressure() imposes a
// pressure on the cells touching a plate. Restart: save_state() writes
// everything needed to continue bit-identically into scene.state["fluid"], and
// the constructor restores from it when present.
#pragma once

#include "core/effect.hpp"
#include "pfv/fluid_params.hpp"
#include "pfv/pore_network.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"
#include "pfv/viscous_shear.hpp"

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace gouge::pfv {

/// The pore-network options [fluid] sets (viscosity, min_fluid_fraction,
/// conductance_clamp and its ratios): what this effect builds its mesh with, and
/// what any other program building the network of a scene's config should use.
NetworkOptions network_options(const FluidParams& fluid);

/// Wall-clock seconds. The remesh figures are those of the latest remesh (with
/// the factorization that follows it); the step figures are accumulated.
struct PfvTimings {
  double triangulation = 0;
  double geometry = 0;
  double assembly = 0;
  double analysis = 0;
  double factorization = 0;
  double volume_update = 0; ///< accumulated over fluid steps
  double solve = 0;         ///< accumulated over fluid steps
  double forces = 0;        ///< accumulated over fluid steps and steps
  std::int64_t remeshes = 0;
  /// Every remesh's and refactorization's seconds (triangulation, geometry, assembly,
  /// analysis, factorization); the fields above hold the latest remesh's.
  double remesh_seconds = 0;
  std::int64_t analyses = 0;             ///< symbolic analyses (one per new mesh)
  std::int64_t metis_orderings = 0;      ///< of which METIS ordered (the others carried the order)
  std::int64_t deformation_remeshes = 0; ///< of which triggered by the deformation tolerance
  std::int64_t remesh_retries = 0;       ///< remeshes put off by a step (see PfvEffect::remesh)
  /// [fluid] remesh_lag > 0: remeshes built from a snapshot and switched to later (on a
  /// second thread when there are two), switches that waited for their build and the
  /// seconds they waited, switches brought forward by a particle nearing the limit of
  /// the old mesh's continued positions, and triggers at a switch step (the new mesh
  /// was due again when it came in: a deformation remesh every lag steps or fewer).
  std::int64_t lagged_remeshes = 0;
  std::int64_t lag_waits = 0;
  double lag_wait_seconds = 0;
  std::int64_t early_switches = 0;
  std::int64_t back_to_back_remeshes = 0;
  /// The step loop's own seconds on lagged remeshes, waits excluded: the snapshots and
  /// thread starts (with one thread, the whole builds) and the switches to the new mesh.
  /// The remesh's share of the critical path when no switch waits.
  double lag_step_loop_seconds = 0;
  std::int64_t fluid_steps = 0;
  std::int64_t steps = 0;
  std::int64_t single_corrections = 0; ///< mixed-precision solve: corrections, all fluid steps
  std::int64_t double_fallbacks = 0;   ///< mixed-precision solve: steps that needed a double solve
  std::int64_t double_factorizations = 0; ///< [fluid] factorization "single": its fallbacks
  double remesh_total() const {
    return triangulation + geometry + assembly + analysis + factorization;
  }
};

/// "double precision" or "mixed precision, 1.02 corrections per solve, 0 double
/// fallbacks": how the fluid steps counted in `t` were solved.
std::string solve_precision_summary(const FluidParams& p, const PfvTimings& t);
/// "remeshes switched 40 steps after their snapshot: 12, 1 waited for its build (0.210 s),
/// 0 brought forward, 0 due again at their switch", or "" with [fluid] remesh_lag 0.
std::string remesh_lag_summary(const FluidParams& p, const PfvTimings& t);

struct PressureStats {
  double mean = 0; ///< Pa, weighted by the cells' fluid volumes
  double min = 0;  ///< Pa
  double max = 0;  ///< Pa
};

/// K_f from [fluid]: the water modulus, or SI eq. 5 for a saturation below 1.
double fluid_bulk_modulus(const FluidParams& p);

class PfvEffect final : public Effect {
public:
  /// Builds the pore network of the scene's packing, or the one saved in
  /// scene.state["fluid"] with its pressures when present.
  PfvEffect(const FluidParams& params, const Scene& scene);
  /// Waits for a background remesh still running.
  ~PfvEffect() override;

  std::string_view name() const override { return "pfv"; }
  unsigned hooks() const override { return kBeforeForces | kForces; }
  void before_forces(Scene& scene) override;
  void add_forces(Scene& scene) override;

  /// Imposes `pascal` on the cells touching the plate (kBottom or kTop).
  void set_plate_pressure(int plate, double pascal);
  /// Makes the plate impervious (the default for both).
  void set_no_flux(int plate);
  /// Macroscopic pressure gradient across the periodic directions (x, z), Pa/m.
  void set_pressure_gradient(const Vec3& gradient);

  PressureStats pressure_stats() const;
  std::size_t cell_count() const { return network_.cell_count(); }
  const PoreNetwork& network() const { return network_; }
  std::span<const double> pressure() const { return pressure_; }
  const PfvTimings& timings() const { return timings_; }
  double bulk_modulus() const { return bulk_modulus_; }
  /// Unknowns and non-zeros of the current Cholesky factor (0 before the first fluid step).
  std::size_t unknowns() const { return solver_->prepared() ? solver_->unknowns() : 0; }
  double factor_nonzeros() const { return solver_->factor_nonzeros(); }
  /// Share of the factor in the top separators, above the two subtrees the substitution runs
  /// side by side: one thread solves them.
  double top_factor_share() const { return solver_->top_factor_share(); }
  /// Fluid force on each particle from the latest pressure field, N.
  std::span<const Vec3> particle_forces() const { return force_; }
  /// Fluid force on each plate from the latest pressure field, N.
  const std::array<Vec3, 2>& plate_forces() const { return plate_force_; }

  /// Writes the restart state into scene.state["fluid"].
  void save_state(Scene& scene) const override;

private:
  // The parts of before_forces, in its order.
  /// The first fluid step: positions and volumes the next one's volume rates start from.
  void start_fluid(const Scene& scene);
  /// The frame of the new positions and the cells' volumes on it (volume_now_); a due
  /// remesh (or the switch to a lagged one) first.
  MeshFrame update_mesh(const Scene& scene, double dt);
  /// A cell's region volume strained past remesh_strain_tolerance (or a tetrahedron
  /// turned inside out), or positions near the continued mesh's limit.
  bool mesh_deformed(const Scene& scene, const MeshFrame& now) const;
  /// A new Cholesky factor when the mesh or dt changed.
  void factorize_if_changed(std::int64_t step, double dt);
  /// The pressures from the cells' volume rates over dt; NumericalError if one is not finite.
  void solve_pressure(std::int64_t step, double dt);

  MeshFrame frame_of(const Scene& scene, const MeshFrame& reference) const;
  /// Rebuilds the network from the scene; false (old network kept) when the
  /// triangulation cannot be made periodic at this step, up to kMaxRemeshRetries
  /// fluid steps in a row.
  bool remesh(const Scene& scene);
  /// Counts a remesh whose triangulation failed; throws after kMaxRemeshRetries in a row.
  void count_failed_remesh(std::int64_t step, const std::string& what);
  /// Makes `built` the mesh (the old one is returned): timings, the pressures carried
  /// over by `kept` (per new cell, the old cell with its key or -1), and the last fluid
  /// step's positions and volumes on the new mesh.
  PoreNetwork adopt_network(const Scene& scene, PoreNetwork built, const NetworkBuildTimes& times,
                            const std::vector<std::int64_t>& kept);
  void carry_pressure(const PoreNetwork& old_network, const std::vector<std::int64_t>& kept);
  /// remesh_lag > 0: the snapshot at a trigger, the build (on a second thread when the
  /// team has two), and the switch (false: the triangulation failed, old mesh kept).
  void start_remesh(const Scene& scene, double dt, bool by_deformation);
  void launch_remesh();
  bool finish_remesh(const Scene& scene);
  void update_forces();
  void restore(const Scene& scene);

  FluidParams params_;
  double bulk_modulus_ = 0;
  PoreNetwork network_;
  std::unique_ptr<PressureSolver> solver_;
  PressureBoundary boundary_;
  bool system_dirty_ = true;
  double factored_dt_ = 0;

  /// Per cell, its rank in the factor's elimination order (NaN: none), carried
  /// across remeshes so that METIS runs only every kOrderingRefresh remeshes.
  std::vector<double> order_;
  std::int64_t ordering_age_ = 0; ///< remeshes since the last METIS ordering
  std::vector<double> pressure_;
  std::vector<double> last_volume_; ///< fluid volumes at the last fluid step
  MeshFrame last_frame_;            ///< positions at the last fluid step (continuous)
  std::int64_t remesh_step_ = 0;
  std::int64_t failed_remeshes_ = 0; ///< consecutive failed attempts (restart state)
  std::int64_t solve_step_ = 0;
  bool started_ = false;

  std::vector<double> volume_now_, region_now_, volume_rate_, drop_;
  std::vector<Vec3> force_;
  std::array<Vec3, 2> plate_force_{Vec3::Zero(), Vec3::Zero()};
  ShearEdges shear_edges_; ///< when [fluid] viscous_shear
  PfvTimings timings_;

  struct RemeshJob; ///< a lagged remesh from its snapshot to its switch (pfv_effect.cpp)
  std::unique_ptr<RemeshJob> job_;
};

} // namespace gouge::pfv
