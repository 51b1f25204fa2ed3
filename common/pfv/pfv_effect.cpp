#include "pfv/pfv_effect.hpp"
#include "pfv/cell_volume_batch.hpp"
#include "pfv/elimination_order_carry.hpp"

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "core/restart_state.hpp"
#include "pfv/fluid_forces.hpp"
#include "pfv/periodic_triangulation.hpp"
#include "pfv/pore_geometry.hpp"
#include "pfv/pore_network_builder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <omp.h>
#include <string>
#include <thread>
#include <unordered_map>

namespace gouge::pfv {

NetworkOptions network_options(const FluidParams& fluid) {
  NetworkOptions o;
  o.viscosity = fluid.viscosity;
  o.min_fluid_fraction = fluid.min_fluid_fraction;
  o.clamp.enabled = fluid.yade_conductance_clamp;
  o.clamp.min_ratio = fluid.conductance_clamp_min_ratio;
  o.clamp.max_ratio = fluid.conductance_clamp_max_ratio;
  return o;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The packing as it is now, positions wrapped as the scene keeps them.
MeshFrame reference_frame(const Scene& scene) {
  return mesh_frame_of(scene);
}

StateArray real_array(std::vector<double> v, std::size_t columns = 1) {
  StateArray a;
  a.real = std::move(v);
  a.columns = columns;
  return a;
}

StateArray integer_value(std::int64_t v) {
  StateArray a;
  a.integer = {v};
  return a;
}

/// A mesh frame as /fluid/<prefix>_position (n × 3), _cell_size (x, y, z), _bottom_plate_y
/// and _top_plate_y.
void write_frame(StateGroup& g, const std::string& prefix, const MeshFrame& f) {
  g[prefix + "_position"] = real_array(flatten(f.position), 3);
  g[prefix + "_cell_size"] = real_array({f.cell_size.x(), f.cell_size.y(), f.cell_size.z()});
  g[prefix + "_bottom_plate_y"] = real_array({f.plate_y[kBottom]});
  g[prefix + "_top_plate_y"] = real_array({f.plate_y[kTop]});
}

const StateArray& state_entry(const StateGroup& g, const std::string& name, std::size_t size) {
  const auto it = g.find(name);
  if (it == g.end()) throw UserError("/fluid/" + name + ": missing");
  const std::size_t have =
      it->second.real.empty() ? it->second.integer.size() : it->second.real.size();
  if (have != size)
    throw UserError("/fluid/" + name + ": has " + std::to_string(have) + " values, expected " +
                    std::to_string(size));
  return it->second;
}

void read_frame(const StateGroup& g, const std::string& prefix, std::size_t n, MeshFrame& f) {
  const auto& pos = state_entry(g, prefix + "_position", 3 * n).real;
  const auto& size = state_entry(g, prefix + "_cell_size", 3).real;
  f.position.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    f.position[i] = Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
  f.cell_size = Vec3(size[0], size[1], size[2]);
  f.plate_y = {state_value(g, "fluid", prefix + "_bottom_plate_y"),
               state_value(g, "fluid", prefix + "_top_plate_y")};
}

void compute_volumes(const PoreNetwork& net, const MeshFrame& frame, double min_fluid_fraction,
                     std::vector<double>& fluid, std::vector<double>* region) {
  const auto nc = static_cast<std::int64_t>(net.cell_count());
  fluid.resize(nc);
  if (region) region->resize(nc);
  // Fixed chunks of cells; in each, the interior cells go through the batched kernel as
  // they come, capacity at a time (the last batch padded with copies of its first cell),
  // any other cell through cell_volume. Both give the same bits, so neither the chunks
  // nor the batches change a volume.
  constexpr std::int64_t kChunk = 512;
  constexpr int kLanes = CellVolumeBatch::capacity;
  const std::int64_t chunks = (nc + kChunk - 1) / kChunk;
  const auto& cells = net.topology.cells;
  const double lx = frame.cell_size.x(), lz = frame.cell_size.z();
#pragma omp parallel for schedule(static) if (nc >= min_parallel_items())
  for (std::int64_t g = 0; g < chunks; ++g) {
    const std::int64_t first = g * kChunk, last = std::min(nc, first + kChunk);
    CellVolumeBatch batch;
    std::int64_t lane_cell[kLanes];
    int lanes = 0;
    const auto run = [&] {
      for (int l = lanes; l < kLanes; ++l) // padding: results not used
        for (int k = 0; k < 4; ++k) {
          batch.x[k][l] = batch.x[k][0], batch.y[k][l] = batch.y[k][0];
          batch.z[k][l] = batch.z[k][0], batch.r[k][l] = batch.r[k][0];
        }
      interior_cell_volumes(batch, min_fluid_fraction);
      for (int l = 0; l < lanes; ++l) {
        fluid[lane_cell[l]] = batch.fluid[l];
        if (region) (*region)[lane_cell[l]] = batch.signed_region[l];
      }
      lanes = 0;
    };
    for (std::int64_t c = first; c < last; ++c) {
      bool interior = true;
      for (const MeshVertex& v : cells[c])
        interior = interior && !v.is_plate();
      if (!interior) {
        const CellVolume v = cell_volume(frame, cells[c], min_fluid_fraction);
        fluid[c] = v.fluid;
        if (region) (*region)[c] = v.signed_region;
        continue;
      }
      // Component by component, the sum vertex_position forms (its shift's y is the + 0.0):
      // through a Vec3 temporary GCC stores x and z separately and reloads them as a pair,
      // a store-forwarding stall per vertex that cost more than the kernel.
      const int l = lanes++;
      lane_cell[l] = c;
      for (int k = 0; k < 4; ++k) {
        const MeshVertex& v = cells[c][k];
        const Vec3& p = frame.position[v.particle];
        batch.x[k][l] = p.x() + v.sx * lx;
        batch.y[k][l] = p.y() + 0.0;
        batch.z[k][l] = p.z() + v.sz * lz;
        batch.r[k][l] = frame.radius[v.particle];
      }
      if (lanes == kLanes) run();
    }
    if (lanes > 0) run();
  }
}

/// Remeshes between two METIS orderings; in between the previous mesh's order
/// is carried over (carry_elimination_order), which keeps the fill within a few
/// percent and saves the ordering's cost (most of the analysis).
constexpr std::int64_t kOrderingRefresh = 10;

/// Fluid steps in a row at which a failed remesh is put off before it is an error.
constexpr std::int64_t kMaxRemeshRetries = 100;

/// True when a particle moved more than a quarter period from its place in `ref`: positions
/// are continued from the reference by the shortest periodic displacement, which is only
/// right below half a period.
bool beyond_continuation(const MeshFrame& now, const MeshFrame& ref, const Scene& scene) {
  const double limit = 0.25 * std::min(scene.cell.size.x(), scene.cell.size.z());
  const auto np = static_cast<std::int64_t>(now.position.size());
  bool beyond = false;
#pragma omp parallel for schedule(static) if (np >= min_parallel_items()) reduction(|| : beyond)
  for (std::int64_t p = 0; p < np; ++p)
    if ((now.position[p] - ref.position[p]).norm() > limit) beyond = true;
  return beyond;
}

/// Per cell of `next`, the cell of `old` with the same periodic key (the first), or -1.
std::vector<std::int64_t> matching_cells(const PoreNetwork& old, const PoreNetwork& next) {
  std::unordered_map<CellKey, std::int64_t, CellKeyHash> index;
  index.reserve(old.cell_count());
  for (std::size_t c = 0; c < old.cell_count(); ++c)
    index.emplace(periodic_cell_key(old.topology.cells[c]), static_cast<std::int64_t>(c));
  std::vector<std::int64_t> kept(next.cell_count(), -1);
  for (std::size_t c = 0; c < kept.size(); ++c) {
    const auto it = index.find(periodic_cell_key(next.topology.cells[c]));
    if (it != index.end()) kept[c] = it->second;
  }
  return kept;
}

struct CarriedOrder {
  std::vector<double> order;
  std::int64_t age = 0;
};

/// The elimination order for `next`: `order` (of `old`, `age` remeshes after its METIS
/// ordering) carried over, or none (METIS orders) every kOrderingRefresh remeshes.
CarriedOrder carried_order(const PoreNetwork& old, const std::vector<double>& order,
                           std::int64_t age, const PoreNetwork& next) {
  if (order.size() == old.cell_count() && age + 1 < kOrderingRefresh)
    return {carry_elimination_order(old, order, next), age + 1};
  return {std::vector<double>(next.cell_count(), std::numeric_limits<double>::quiet_NaN()), 0};
}

struct FactorTimes {
  double assembly = 0, analysis = 0, factorization = 0;
  std::int64_t analyses = 0, metis_orderings = 0, double_factorizations = 0;
};

/// Assembles and factorizes the fluid step's system (storage V_f / (K_f dt)) on `net` with
/// `order`; returns the factor's elimination order per cell (NaN where known).
std::vector<double> factorize_system(PressureSolver& solver, const PoreNetwork& net,
                                     double bulk_modulus, double dt,
                                     const std::array<bool, 2>& dirichlet,
                                     std::span<const double> order, FactorTimes& t) {
  std::vector<double> storage(net.cell_count());
  for (std::size_t c = 0; c < storage.size(); ++c)
    storage[c] = net.fluid_volume[c] / (bulk_modulus * dt);
  const std::int64_t analyses = solver.analyses(), metis = solver.metis_orderings();
  const std::int64_t fallbacks = solver.factorization_fallbacks();
  solver.prepare(net, storage, dirichlet, -1, &t.assembly, &t.analysis, &t.factorization, order);
  t.analyses += solver.analyses() - analyses;
  t.metis_orderings += solver.metis_orderings() - metis;
  t.double_factorizations += solver.factorization_fallbacks() - fallbacks;
  std::vector<double> ranks = solver.elimination_order();
  for (double& r : ranks)
    if (r < 0) r = std::numeric_limits<double>::quiet_NaN();
  return ranks;
}

void add_factor_times(PfvTimings& t, const FactorTimes& f) {
  t.assembly += f.assembly;
  t.analysis += f.analysis;
  t.factorization += f.factorization;
  t.remesh_seconds += f.assembly + f.analysis + f.factorization;
  t.analyses += f.analyses;
  t.metis_orderings += f.metis_orderings;
  t.double_factorizations += f.double_factorizations;
}

std::unique_ptr<PressureSolver> new_solver(const FluidParams& p, double metis_flops_per_unknown) {
  auto solver = std::make_unique<PressureSolver>();
  SolvePrecision precision{p.mixed_precision_solve, p.solve_tolerance};
  precision.single_factorization = p.single_factorization;
  solver->set_precision(precision);
  solver->set_metis_flops_per_unknown(metis_flops_per_unknown);
  return solver;
}

} // namespace

/// Everything a lagged remesh needs, taken at its trigger (the snapshot; also its
/// restart state), and what its build makes. The build reads the old mesh, which
/// stays as it is until the switch.
struct PfvEffect::RemeshJob {
  std::int64_t snapshot_step = 0, switch_step = 0;
  bool by_deformation = false;
  MeshFrame frame; ///< the packing at the snapshot
  std::vector<double> old_order;
  std::int64_t old_ordering_age = 0;
  double metis_flops_per_unknown = 0;
  std::array<bool, 2> dirichlet{false, false};
  double dt = 0;

  PoreNetwork network;
  NetworkBuildTimes times;
  std::string failure; ///< the triangulation's NumericalError: retried as remesh() does
  std::vector<std::int64_t> kept;
  CarriedOrder order;
  ShearEdges shear;
  std::unique_ptr<PressureSolver> solver;
  std::vector<double> factor_order;
  FactorTimes factor_times;
  std::exception_ptr error; ///< any other failure, rethrown at the switch

  int team = 0; ///< the step loop's OpenMP threads before the build took one (0: no thread)
  std::thread worker;
  std::atomic<bool> done{false};

  void build(const PoreNetwork& old, const FluidParams& params, double bulk_modulus) {
    try {
      try {
        network = build_pore_network(frame, network_options(params), &times);
      } catch (const NumericalError& e) {
        failure = e.what();
        return;
      }
      kept = matching_cells(old, network);
      order = carried_order(old, old_order, old_ordering_age, network);
      if (params.viscous_shear) shear = shear_edges(network);
      solver = new_solver(params, metis_flops_per_unknown);
      factor_order = factorize_system(*solver, network, bulk_modulus, dt, dirichlet, order.order,
                                      factor_times);
    } catch (...) {
      error = std::current_exception();
    }
  }

  /// Joins the build's thread and gives the step loop its thread back; true if it had to wait.
  bool join(double* waited) {
    if (!worker.joinable()) return false;
    const bool waits = !done.load();
    const auto t0 = std::chrono::steady_clock::now();
    worker.join();
    if (waited) *waited += seconds_since(t0);
    omp_set_num_threads(team);
    return waits;
  }
};

double fluid_bulk_modulus(const FluidParams& p) {
  if (p.saturation >= 1.0) return p.bulk_modulus;
  return 1.0 / (p.saturation / p.bulk_modulus + (1.0 - p.saturation) / p.air_bulk_modulus);
}

std::string solve_precision_summary(const FluidParams& p, const PfvTimings& t) {
  if (!p.mixed_precision_solve) return "double precision";
  char text[160];
  std::snprintf(text, sizeof text,
                "mixed precision, %.2f single-precision corrections per solve, %lld double "
                "fallbacks",
                t.fluid_steps > 0 ? double(t.single_corrections) / double(t.fluid_steps) : 0.0,
                static_cast<long long>(t.double_fallbacks));
  if (!p.single_factorization) return text;
  return std::string(text) + ", single-precision factorization (" +
         std::to_string(t.double_factorizations) + " double factorizations)";
}

std::string remesh_lag_summary(const FluidParams& p, const PfvTimings& t) {
  if (p.remesh_lag == 0) return "";
  char text[300];
  std::snprintf(text, sizeof text,
                "remeshes switched %lld steps after their snapshot: %lld, %lld waited for their "
                "build (%.3f s), %lld brought forward, %lld due again at their switch; %.3f s "
                "of the step loop at the snapshots and switches",
                static_cast<long long>(p.remesh_lag), static_cast<long long>(t.lagged_remeshes),
                static_cast<long long>(t.lag_waits), t.lag_wait_seconds,
                static_cast<long long>(t.early_switches),
                static_cast<long long>(t.back_to_back_remeshes), t.lag_step_loop_seconds);
  return text;
}

PfvEffect::PfvEffect(const FluidParams& params, const Scene& scene)
    : params_(params), bulk_modulus_(fluid_bulk_modulus(params)) {
  if (scene.particles.size() < 4) throw UserError("pfv: the scene needs at least 4 particles");
  solver_ = new_solver(params_, 0.0);
  if (scene.state.count("fluid")) {
    restore(scene);
  } else {
    NetworkBuildTimes times;
    network_ = build_pore_network(reference_frame(scene), network_options(params_), &times);
    timings_.triangulation = times.triangulation;
    timings_.geometry = times.geometry;
    timings_.remesh_seconds = times.triangulation + times.geometry;
    timings_.remeshes = 1;
    pressure_.assign(network_.cell_count(), 0.0);
  }
  if (params_.viscous_shear) shear_edges_ = shear_edges(network_);
  force_.assign(scene.particles.size(), Vec3::Zero());
  update_forces();
}

PfvEffect::~PfvEffect() {
  if (job_) job_->join(nullptr);
}

void PfvEffect::set_plate_pressure(int plate, double pascal) {
  if (!boundary_.plate_dirichlet[plate]) system_dirty_ = true;
  boundary_.plate_dirichlet[plate] = true;
  boundary_.plate_pressure[plate] = pascal;
}

void PfvEffect::set_no_flux(int plate) {
  if (boundary_.plate_dirichlet[plate]) system_dirty_ = true;
  boundary_.plate_dirichlet[plate] = false;
  boundary_.plate_pressure[plate] = 0.0;
}

void PfvEffect::set_pressure_gradient(const Vec3& gradient) {
  boundary_.gradient = gradient;
}

PressureStats PfvEffect::pressure_stats() const {
  PressureStats s;
  if (pressure_.empty()) return s;
  double weighted = 0, volume = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  for (std::size_t c = 0; c < pressure_.size(); ++c) {
    weighted += pressure_[c] * network_.fluid_volume[c];
    volume += network_.fluid_volume[c];
    s.min = std::min(s.min, pressure_[c]);
    s.max = std::max(s.max, pressure_[c]);
  }
  s.mean = volume > 0 ? weighted / volume : 0.0;
  return s;
}

MeshFrame PfvEffect::frame_of(const Scene& scene, const MeshFrame& reference) const {
  MeshFrame f;
  const std::size_t n = scene.particles.size();
  f.position.resize(n);
  const auto np = static_cast<std::int64_t>(n);
  const Vec3 size = scene.cell.size;
  // ref + Cell::shortest(position - ref), component by component (the same operations;
  // through Vec3 temporaries GCC stores x and z apart and reloads them as a pair).
#pragma omp parallel for schedule(static) if (np >= min_parallel_items())
  for (std::int64_t p = 0; p < np; ++p) {
    const Vec3 &ref = reference.position[p], &x = scene.particles.position[p];
    double dx = x.x() - ref.x(), dz = x.z() - ref.z();
    const double dy = x.y() - ref.y();
    dx -= size.x() * std::nearbyint(dx / size.x());
    dz -= size.z() * std::nearbyint(dz / size.z());
    f.position[p] = Vec3(ref.x() + dx, ref.y() + dy, ref.z() + dz);
  }
  f.radius = scene.particles.radius;
  f.cell_size = scene.cell.size;
  f.plate_y = {scene.plates[kBottom].position.y(), scene.plates[kTop].position.y()};
  return f;
}

void PfvEffect::carry_pressure(const PoreNetwork& old_net, const std::vector<std::int64_t>& kept) {
  // Cells that survive the remesh keep their pressure; a new cell takes the
  // mean, over its spheres, of the mean pressure of the old cells around each.
  const std::vector<double> old_p = std::move(pressure_);
  const std::size_t np = old_net.frame.position.size();
  std::vector<double> sum(np, 0.0);
  std::vector<int> count(np, 0);
  for (std::size_t c = 0; c < old_net.cell_count(); ++c)
    for (const MeshVertex& v : old_net.topology.cells[c])
      if (!v.is_plate()) {
        sum[v.particle] += old_p[c];
        ++count[v.particle];
      }
  const std::size_t nc = network_.cell_count();
  pressure_.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    if (kept[c] >= 0) {
      pressure_[c] = old_p[kept[c]];
      continue;
    }
    double s = 0;
    int m = 0;
    for (const MeshVertex& v : network_.topology.cells[c])
      if (!v.is_plate() && count[v.particle] > 0) {
        s += sum[v.particle] / count[v.particle];
        ++m;
      }
    pressure_[c] = m > 0 ? s / m : 0.0;
  }
}

void PfvEffect::count_failed_remesh(std::int64_t step, const std::string& what) {
  ++timings_.remesh_retries;
  if (++failed_remeshes_ > kMaxRemeshRetries)
    throw NumericalError("step " + std::to_string(step) + ": " + what + " (the remesh failed at " +
                         std::to_string(failed_remeshes_) + " fluid steps in a row)");
}

PoreNetwork PfvEffect::adopt_network(const Scene& scene, PoreNetwork built,
                                     const NetworkBuildTimes& times,
                                     const std::vector<std::int64_t>& kept) {
  failed_remeshes_ = 0;
  PoreNetwork old = std::move(network_);
  network_ = std::move(built);
  timings_.triangulation = times.triangulation;
  timings_.geometry = times.geometry;
  timings_.remesh_seconds += times.triangulation + times.geometry;
  timings_.assembly = timings_.analysis = timings_.factorization = 0;
  ++timings_.remeshes;
  carry_pressure(old, kept);
  // The previous fluid step's positions, continued from the new reference, give
  // the new cells' volumes at that time: dV/dt stays a difference over one mesh.
  const MeshFrame& ref = network_.frame;
  for (std::size_t p = 0; p < ref.position.size(); ++p)
    last_frame_.position[p] =
        ref.position[p] + scene.cell.shortest(last_frame_.position[p] - ref.position[p]);
  compute_volumes(network_, last_frame_, params_.min_fluid_fraction, last_volume_, nullptr);
  return old;
}

bool PfvEffect::remesh(const Scene& scene) {
  NetworkBuildTimes times;
  PoreNetwork built;
  try {
    built = build_pore_network(reference_frame(scene), network_options(params_), &times);
  } catch (const NumericalError& e) {
    count_failed_remesh(scene.clock.step, e.what());
    return false;
  }
  const std::vector<std::int64_t> kept = matching_cells(network_, built);
  const PoreNetwork old = adopt_network(scene, std::move(built), times, kept);
  CarriedOrder carried = carried_order(old, order_, ordering_age_, network_);
  order_ = std::move(carried.order);
  ordering_age_ = carried.age;
  if (params_.viscous_shear) shear_edges_ = shear_edges(network_);
  system_dirty_ = true;
  remesh_step_ = scene.clock.step;
  return true;
}

void PfvEffect::start_remesh(const Scene& scene, double dt, bool by_deformation) {
  const auto t0 = std::chrono::steady_clock::now();
  auto job = std::make_unique<RemeshJob>();
  job->snapshot_step = scene.clock.step;
  job->switch_step = scene.clock.step + params_.remesh_lag;
  job->by_deformation = by_deformation;
  job->frame = reference_frame(scene);
  job->old_order = order_;
  job->old_ordering_age = ordering_age_;
  job->metis_flops_per_unknown = solver_->metis_flops_per_unknown();
  job->dirichlet = boundary_.plate_dirichlet;
  job->dt = dt;
  job_ = std::move(job);
  launch_remesh();
  timings_.lag_step_loop_seconds += seconds_since(t0);
}

void PfvEffect::launch_remesh() {
  RemeshJob& job = *job_;
  const int team = omp_get_max_threads();
  if (team < 2) { // one thread: build now, switch at the same step as two threads would
    job.build(network_, params_, bulk_modulus_);
    return;
  }
  job.team = team;
  omp_set_num_threads(team - 1);
  job.worker = std::thread([&job, this] {
    omp_set_num_threads(1);
    job.build(network_, params_, bulk_modulus_);
    job.done.store(true, std::memory_order_release);
  });
}

bool PfvEffect::finish_remesh(const Scene& scene) {
  const std::unique_ptr<RemeshJob> job = std::move(job_);
  if (job->join(&timings_.lag_wait_seconds)) ++timings_.lag_waits;
  const std::int64_t step = scene.clock.step;
  if (job->error) try {
      std::rethrow_exception(job->error);
    } catch (const NumericalError& e) {
      throw NumericalError("step " + std::to_string(step) + ": " + e.what());
    }
  if (!job->failure.empty()) {
    count_failed_remesh(step, job->failure);
    return false;
  }
  adopt_network(scene, std::move(job->network), job->times, job->kept);
  order_ = std::move(job->factor_order);
  ordering_age_ = job->order.age;
  if (params_.viscous_shear) shear_edges_ = std::move(job->shear);
  solver_ = std::move(job->solver);
  add_factor_times(timings_, job->factor_times);
  factored_dt_ = job->dt;
  system_dirty_ = job->dirichlet != boundary_.plate_dirichlet; // changed since the snapshot
  remesh_step_ = job->snapshot_step;
  ++timings_.lagged_remeshes;
  if (job->by_deformation) ++timings_.deformation_remeshes;
  return true;
}

// One fluid step (SI eqs. 8-9): the mesh's volumes on the new positions (remeshed when
// deformed or due), the factor when the system or dt changed, the pressures from the
// volume rates, and the forces they put on the particles and plates.
void PfvEffect::before_forces(Scene& scene) {
  ++timings_.steps;
  const std::int64_t step = scene.clock.step;
  // A build done before its switch gives its thread back to the step loop at once (the
  // bits do not depend on the team's size); its result waits for the switch step.
  if (job_ && job_->done.load(std::memory_order_acquire)) job_->join(nullptr);
  if (!started_) {
    start_fluid(scene);
    return;
  }
  if (step - solve_step_ < params_.solve_interval) return;
  const double dt = static_cast<double>(step - solve_step_) * scene.clock.dt;
  if (!(dt > 0)) return;
  MeshFrame now = update_mesh(scene, dt);
  factorize_if_changed(step, dt);
  solve_pressure(step, dt);
  last_volume_.swap(volume_now_);
  last_frame_ = std::move(now);
  solve_step_ = step;
  update_forces();
}

void PfvEffect::start_fluid(const Scene& scene) {
  last_frame_ = frame_of(scene, network_.frame);
  compute_volumes(network_, last_frame_, params_.min_fluid_fraction, last_volume_, nullptr);
  solve_step_ = scene.clock.step;
  remesh_step_ = scene.clock.step;
  started_ = true;
}

MeshFrame PfvEffect::update_mesh(const Scene& scene, double dt) {
  const std::int64_t step = scene.clock.step;
  auto t0 = std::chrono::steady_clock::now();
  MeshFrame now = frame_of(scene, network_.frame);
  // A lagged remesh switches at its step, or earlier when the old mesh's continued
  // positions near their limit; until then the triggers wait (the mesh is coming).
  bool switched = false;
  if (job_ && (step >= job_->switch_step || beyond_continuation(now, network_.frame, scene))) {
    if (step < job_->switch_step) ++timings_.early_switches;
    timings_.volume_update += seconds_since(t0);
    const double waited = timings_.lag_wait_seconds;
    t0 = std::chrono::steady_clock::now();
    switched = finish_remesh(scene);
    // The switch's own time on the step loop: its wait for the build is counted apart.
    timings_.lag_step_loop_seconds += seconds_since(t0) - (timings_.lag_wait_seconds - waited);
    t0 = std::chrono::steady_clock::now();
    if (switched) now = frame_of(scene, network_.frame);
  }
  compute_volumes(network_, now, params_.min_fluid_fraction, volume_now_, &region_now_);
  const bool deformed = !job_ && mesh_deformed(scene, now);
  timings_.volume_update += seconds_since(t0);

  if (!job_ && (deformed || step - remesh_step_ >= params_.remesh_interval)) {
    const bool by_deformation = step - remesh_step_ < params_.remesh_interval;
    if (params_.remesh_lag > 0) {
      if (switched) ++timings_.back_to_back_remeshes;
      start_remesh(scene, dt, by_deformation);
    } else if (remesh(scene)) {
      if (by_deformation) ++timings_.deformation_remeshes;
      now = network_.frame;
      volume_now_ = network_.fluid_volume;
    }
  }
  return now;
}

bool PfvEffect::mesh_deformed(const Scene& scene, const MeshFrame& now) const {
  bool deformed = false;
  const auto nc = static_cast<std::int64_t>(network_.cell_count());
  double mean = 0;
  for (double v : network_.region_volume)
    mean += v;
  mean /= std::max<std::int64_t>(1, nc);
  const double tol = params_.remesh_strain_tolerance;
#pragma omp parallel for schedule(static) if (nc >= min_parallel_items()) reduction(|| : deformed)
  for (std::int64_t c = 0; c < nc; ++c) {
    const double v0 = network_.region_volume[c];
    const bool tet = network_.plate_mask[c] == 0;
    if ((tet && region_now_[c] <= 0) || std::abs(region_now_[c] - v0) > tol * std::max(v0, mean))
      deformed = true;
  }
  // Remesh well before the continued positions' limit.
  if (beyond_continuation(now, network_.frame, scene)) deformed = true;
  return deformed;
}

void PfvEffect::factorize_if_changed(std::int64_t step, double dt) {
  if (!system_dirty_ && dt == factored_dt_) return;
  FactorTimes times;
  try {
    order_ = factorize_system(*solver_, network_, bulk_modulus_, dt, boundary_.plate_dirichlet,
                              order_, times);
  } catch (const NumericalError& e) {
    throw NumericalError("step " + std::to_string(step) + ": " + e.what());
  }
  add_factor_times(timings_, times);
  factored_dt_ = dt;
  system_dirty_ = false;
}

void PfvEffect::solve_pressure(std::int64_t step, double dt) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto cells = static_cast<std::int64_t>(network_.cell_count());
  volume_rate_.resize(network_.cell_count());
#pragma omp parallel for schedule(static) if (cells >= min_parallel_items())
  for (std::int64_t c = 0; c < cells; ++c)
    volume_rate_[c] = (volume_now_[c] - last_volume_[c]) / dt;
  const std::int64_t double_factorizations = solver_->factorization_fallbacks();
  solver_->solve(network_, pressure_, volume_rate_, boundary_, pressure_);
  timings_.double_factorizations += solver_->factorization_fallbacks() - double_factorizations;
  timings_.single_corrections += solver_->last_corrections();
  timings_.double_fallbacks += solver_->last_fell_back() ? 1 : 0;
  double sum = 0; // finite unless some pressure is not
#pragma omp parallel for schedule(static) if (cells >= min_parallel_items()) reduction(+ : sum)
  for (std::int64_t c = 0; c < cells; ++c)
    sum += pressure_[c] * 0.0;
  if (!std::isfinite(sum))
    for (std::size_t c = 0; c < pressure_.size(); ++c)
      if (!std::isfinite(pressure_[c]))
        throw NumericalError("step " + std::to_string(step) +
                             ": pfv: non-finite pore pressure in cell " + std::to_string(c) +
                             " of " + std::to_string(pressure_.size()));
  timings_.solve += seconds_since(t0);
  ++timings_.fluid_steps;
}

void PfvEffect::update_forces() {
  const auto t0 = std::chrono::steady_clock::now();
  drop_.resize(network_.throat_count());
  throat_pressure_drops(network_, pressure_, boundary_.gradient, drop_);
  particle_fluid_forces(network_, drop_, force_);
  plate_force_ = plate_fluid_forces(network_, pressure_);
  timings_.forces += seconds_since(t0);
}

void PfvEffect::add_forces(Scene& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = static_cast<std::int64_t>(scene.particles.size());
#pragma omp parallel for schedule(static) if (n >= min_parallel_items())
  for (std::int64_t p = 0; p < n; ++p)
    scene.particles.force[p] += force_[p];
  for (int k = 0; k < 2; ++k)
    scene.plates[k].force += plate_force_[k];
  if (params_.viscous_shear) add_viscous_shear(shear_edges_, params_.viscosity, scene);
  timings_.forces += seconds_since(t0);
}

void PfvEffect::save_state(Scene& scene) const {
  StateGroup g;
  write_frame(g, "remesh", network_.frame);
  if (started_) {
    write_frame(g, "last_solve", last_frame_);
    g["last_solve_fluid_volume"] = real_array(last_volume_);
  }
  g["pressure"] = real_array(pressure_);
  if (order_.size() == network_.cell_count()) g["ordering"] = real_array(order_);
  g["ordering_reference_flops"] = real_array({solver_->metis_flops_per_unknown()});
  g["remesh_step"] = integer_value(remesh_step_);
  g["solve_step"] = integer_value(solve_step_);
  g["started"] = integer_value(started_ ? 1 : 0);
  g["cell_count"] = integer_value(static_cast<std::int64_t>(network_.cell_count()));
  g["ordering_age"] = integer_value(ordering_age_);
  g["remesh_failures"] = integer_value(failed_remeshes_);
  if (job_) { // a lagged remesh between its snapshot and its switch: rebuilt on restore
    const RemeshJob& j = *job_;
    write_frame(g, "pending_remesh", j.frame);
    g["pending_remesh_snapshot_step"] = integer_value(j.snapshot_step);
    g["pending_remesh_switch_step"] = integer_value(j.switch_step);
    g["pending_remesh_by_deformation"] = integer_value(j.by_deformation ? 1 : 0);
    g["pending_remesh_old_ordering_age"] = integer_value(j.old_ordering_age);
    g["pending_remesh_bottom_dirichlet"] = integer_value(j.dirichlet[0] ? 1 : 0);
    g["pending_remesh_top_dirichlet"] = integer_value(j.dirichlet[1] ? 1 : 0);
    g["pending_remesh_ordering_size"] =
        integer_value(static_cast<std::int64_t>(j.old_order.size()));
    g["pending_remesh_metis_flops_per_unknown"] = real_array({j.metis_flops_per_unknown});
    g["pending_remesh_dt"] = real_array({j.dt});
    if (!j.old_order.empty()) g["pending_remesh_ordering"] = real_array(j.old_order);
  }
  scene.state["fluid"] = std::move(g);
}

void PfvEffect::restore(const Scene& scene) {
  const StateGroup& g = scene.state.at("fluid");
  const std::size_t n = scene.particles.size();
  auto integer = [&](const std::string& key) { return state_integer(g, "fluid", key); };
  MeshFrame ref;
  read_frame(g, "remesh", n, ref);
  ref.radius = scene.particles.radius;
  network_ = build_pore_network(ref, network_options(params_));
  const std::int64_t saved_cells = integer("cell_count");
  if (saved_cells < 0 || network_.cell_count() != static_cast<std::size_t>(saved_cells))
    throw UserError("/fluid/cell_count: the saved mesh had " + std::to_string(saved_cells) +
                    " cells, the rebuilt one has " + std::to_string(network_.cell_count()));
  const auto nc = static_cast<std::size_t>(saved_cells);
  pressure_ = state_entry(g, "pressure", nc).real;
  if (g.count("ordering")) order_ = state_entry(g, "ordering", nc).real;
  if (g.count("ordering_reference_flops"))
    solver_->set_metis_flops_per_unknown(state_value(g, "fluid", "ordering_reference_flops"));
  ordering_age_ = integer("ordering_age");
  if (g.count("remesh_failures")) failed_remeshes_ = integer("remesh_failures");
  remesh_step_ = integer("remesh_step");
  solve_step_ = integer("solve_step");
  started_ = integer("started") != 0;
  if (started_) {
    read_frame(g, "last_solve", n, last_frame_);
    last_frame_.radius = scene.particles.radius;
    last_volume_ = state_entry(g, "last_solve_fluid_volume", nc).real;
  }
  if (g.count("pending_remesh_snapshot_step")) {
    auto job = std::make_unique<RemeshJob>();
    read_frame(g, "pending_remesh", n, job->frame);
    job->frame.radius = scene.particles.radius;
    job->snapshot_step = integer("pending_remesh_snapshot_step");
    job->switch_step = integer("pending_remesh_switch_step");
    job->by_deformation = integer("pending_remesh_by_deformation") != 0;
    job->old_ordering_age = integer("pending_remesh_old_ordering_age");
    job->dirichlet = {integer("pending_remesh_bottom_dirichlet") != 0,
                      integer("pending_remesh_top_dirichlet") != 0};
    job->metis_flops_per_unknown =
        state_value(g, "fluid", "pending_remesh_metis_flops_per_unknown");
    job->dt = state_value(g, "fluid", "pending_remesh_dt");
    const std::int64_t ordering_size = integer("pending_remesh_ordering_size");
    if (ordering_size < 0 || ordering_size > std::int64_t(1) << 40)
      throw UserError("/fluid/pending_remesh_ordering_size: " + std::to_string(ordering_size));
    if (ordering_size > 0)
      job->old_order =
          state_entry(g, "pending_remesh_ordering", static_cast<std::size_t>(ordering_size)).real;
    job_ = std::move(job);
    launch_remesh();
  }
}

} // namespace gouge::pfv
