// bench-pfv_cell_stiffness: which pores are stiff against the time step, where the energy
// that sub-cycling (solve_interval = N) feeds at N = 5-10 can come from (issue 26, item 4).
// Two local measures on a checkpoint's packing (or the dense 12,000-sphere packing):
//  - per cell, its pressure's relaxation time τ_i = V_f,i / (K_f Σ_j k_ij) against dt (SI
//    eq. 8 without the volume rate: ζ_i dP_i/dt = −Σ_j k_ij (P_i − P_j), ζ_i = V_f,i/K_f);
//  - per particle, its viscous coupling to the fluid as a damper: moving at u, it drives
//    Q_t = a_t·u through each throat t it borders (a_t = (s + d) n_t, the slot's area
//    vector of PoreNetwork::particle_slot_force), whose pressure drop Q_t / k_t pushes
//    back with a_t Q_t / k_t, so c_p = Σ_t |a_t|² / k_t (local: the network's parallel
//    paths only lower it). Forward Euler on m du/dt = −c u is stable for c dt / m < 2; a
//    force held over N steps acts like one step of N dt, so a particle with
//    ψ_p = c_p dt / m_p above 2 / N can gain energy from the hold.
// Usage: bench-pfv_cell_stiffness [checkpoint.h5 [config.toml]]
// (config default configs/paper.toml: K_f, μ and the time step of [time]).
#include "bench_scene.hpp"
#include "pfv/pore_network_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

using namespace gouge;

int main(int argc, char** argv) {
  const std::string checkpoint = argc > 1 ? argv[1] : "";
  const std::string config = argc > 2 ? argv[2] : "";
  testing::BenchScene b;
  if (!checkpoint.empty()) {
    b = testing::load_bench_scene(checkpoint, config);
  } else {
    b.config = load_scene_config(std::string(GOUGE_SOURCE_DIR) + "/configs/paper.toml", {});
    b.scene = testing::checkpoint_or_dense_packing(nullptr, "bench-pfv_cell_stiffness");
    b.scene.clock.dt = choose_time_step(b.scene.particles, b.config.material.contact_modulus,
                                        b.config.time.step_factor,
                                        b.config.time.allow_unstable_step, b.config.file);
  }
  const FluidParams& fp = b.config.fluid;
  pfv::NetworkOptions options;
  options.viscosity = fp.viscosity;
  options.min_fluid_fraction = fp.min_fluid_fraction;
  const pfv::PoreNetwork net = pfv::build_pore_network(pfv::mesh_frame_of(b.scene), options);
  const std::size_t cells = net.fluid_volume.size();
  std::vector<double> conductance_sum(cells, 0.0);
  for (std::size_t t = 0; t < net.throat_cells.size(); ++t)
    for (std::int32_t c : net.throat_cells[t])
      if (c >= 0) conductance_sum[std::size_t(c)] += net.conductance[t];
  const double dt = b.scene.clock.dt;
  const double k_f = fp.bulk_modulus; // saturated water (the paper's scene)
  std::vector<double> ratio(cells);   // τ_i / dt
  for (std::size_t c = 0; c < cells; ++c)
    ratio[c] =
        conductance_sum[c] > 0 ? net.fluid_volume[c] / (k_f * conductance_sum[c]) / dt : INFINITY;
  std::vector<std::size_t> order(cells);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto c) { return ratio[a] < ratio[c]; });
  const auto quantile = [&](double q) {
    return ratio[order[std::min(cells - 1, std::size_t(q * double(cells)))]];
  };
  std::printf("bench-pfv_cell_stiffness: %zu particles, %zu cells, %zu throats; dt = %.4g s, "
              "K_f = %.3g Pa, mu = %.3g Pa s\n",
              b.scene.particles.size(), cells, net.throat_cells.size(), dt, k_f, fp.viscosity);
  std::printf("tau/dt quantiles: min %.3g, 0.1%% %.3g, 1%% %.3g, 10%% %.3g, median %.3g, "
              "max %.3g\n",
              quantile(0), quantile(0.001), quantile(0.01), quantile(0.1), quantile(0.5),
              ratio[order.back()]);
  for (int n : {1, 2, 5, 10}) {
    const auto below =
        std::size_t(std::lower_bound(order.begin(), order.end(), double(n),
                                     [&](auto c, double v) { return ratio[c] < v; }) -
                    order.begin());
    std::printf("cells with tau < %2d dt: %6zu (%.3f%%)\n", n, below,
                100.0 * double(below) / double(cells));
  }
  // Histogram of log10(τ/dt) in half decades.
  std::printf("histogram of log10(tau/dt):\n");
  const int lowest_bin = int(std::floor(2 * std::log10(quantile(0))));
  const int highest_bin = int(std::floor(2 * std::log10(ratio[order.back()])));
  for (int bin = lowest_bin; bin <= highest_bin; ++bin) {
    const double edge = 0.5 * bin;
    std::size_t n = 0;
    for (double r : ratio)
      n += std::log10(r) >= edge && std::log10(r) < edge + 0.5;
    std::printf("  [%5.1f, %5.1f) %7zu %s\n", edge, edge + 0.5, n,
                std::string(std::size_t(std::ceil(60.0 * double(n) / double(cells))), '#').c_str());
  }
  // Per particle: the lagged-damper number ψ_p = c_p dt / m_p.
  const std::size_t particles = b.scene.particles.size();
  std::vector<double> psi(particles, 0.0);
  for (std::size_t p = 0; p < particles; ++p) {
    double c = 0;
    for (auto k = net.particle_slot_offset[p]; k < net.particle_slot_offset[p + 1]; ++k)
      c += net.particle_slot_force[std::size_t(k)].squaredNorm() /
           net.conductance[std::size_t(net.particle_slot_throat[std::size_t(k)])];
    psi[p] = c * dt / b.scene.particles.mass[p];
  }
  std::vector<double> sorted_psi = psi;
  std::sort(sorted_psi.begin(), sorted_psi.end());
  const auto psi_quantile = [&](double q) {
    return sorted_psi[std::min(particles - 1, std::size_t(q * double(particles)))];
  };
  std::printf("particles' psi = c dt / m: median %.3g, 90%% %.3g, 99%% %.3g, 99.9%% %.3g, "
              "max %.3g\n",
              psi_quantile(0.5), psi_quantile(0.9), psi_quantile(0.99), psi_quantile(0.999),
              sorted_psi.back());
  for (int n : {1, 2, 5, 10}) {
    const auto above = std::size_t(sorted_psi.end() -
                                   std::upper_bound(sorted_psi.begin(), sorted_psi.end(), 2.0 / n));
    std::printf("particles with psi > 2/%-2d (a hold of %2d steps can feed them): %5zu "
                "(%.2f%%)\n",
                n, n, above, 100.0 * double(above) / double(particles));
  }
  {
    std::vector<std::size_t> by_psi(particles);
    std::iota(by_psi.begin(), by_psi.end(), 0);
    std::sort(by_psi.begin(), by_psi.end(), [&](auto a, auto c) { return psi[a] > psi[c]; });
    const std::size_t top = std::max<std::size_t>(1, particles / 100);
    double r_top = 0, r_all = 0;
    for (std::size_t k = 0; k < top; ++k)
      r_top += b.scene.particles.radius[by_psi[k]];
    for (double r : b.scene.particles.radius)
      r_all += r;
    std::printf("top 1%% by psi (%zu particles): mean radius %.3g m (all %.3g m)\n", top,
                r_top / double(top), r_all / double(particles));
    // The five largest: where they are, and the throat that makes most of their c_p.
    std::vector<double> k_sorted = net.conductance;
    std::sort(k_sorted.begin(), k_sorted.end());
    std::printf("throat conductances: median %.3g, 0.01%% %.3g, min %.3g m^3/(Pa s)\n",
                k_sorted[k_sorted.size() / 2], k_sorted[k_sorted.size() / 10000], k_sorted.front());
    const double gap = b.scene.plates[kTop].position.y() - b.scene.plates[kBottom].position.y();
    for (std::size_t k = 0; k < std::min<std::size_t>(5, particles); ++k) {
      const std::size_t p = by_psi[k];
      double c = 0, c_max = 0, k_of_max = 0;
      for (auto q = net.particle_slot_offset[p]; q < net.particle_slot_offset[p + 1]; ++q) {
        const double kt = net.conductance[std::size_t(net.particle_slot_throat[std::size_t(q)])];
        const double part = net.particle_slot_force[std::size_t(q)].squaredNorm() / kt;
        c += part;
        if (part > c_max) c_max = part, k_of_max = kt;
      }
      const double rank =
          double(std::lower_bound(k_sorted.begin(), k_sorted.end(), k_of_max) - k_sorted.begin()) /
          double(k_sorted.size());
      std::printf("  particle %zu: psi %.3g, radius %.3g m, height %.2f of the gap, group %d, "
                  "%d throats; one throat gives %.0f%% of c_p, its conductance %.3g m^3/(Pa s) "
                  "(quantile %.4f of all throats)\n",
                  p, psi[p], b.scene.particles.radius[p],
                  (b.scene.particles.position[p].y() - b.scene.plates[kBottom].position.y()) / gap,
                  b.scene.particles.group[p],
                  net.particle_slot_offset[p + 1] - net.particle_slot_offset[p], 100 * c_max / c,
                  k_of_max, rank);
    }
  }
  // The stiffest cells: at the fluid-fraction floor? against a plate?
  const std::size_t stiff = std::max<std::size_t>(1, cells / 1000);
  std::size_t floored = 0, plate = 0, floored_all = 0;
  for (std::size_t c = 0; c < cells; ++c)
    floored_all +=
        net.fluid_volume[c] <= fp.min_fluid_fraction * net.region_volume[c] * (1 + 1e-12);
  for (std::size_t k = 0; k < stiff; ++k) {
    const std::size_t c = order[k];
    floored += net.fluid_volume[c] <= fp.min_fluid_fraction * net.region_volume[c] * (1 + 1e-12);
    plate += net.plate_mask[c] != 0;
  }
  double fraction_sum = 0, fraction_all = 0;
  for (std::size_t k = 0; k < stiff; ++k)
    fraction_sum += net.fluid_volume[order[k]] / net.region_volume[order[k]];
  for (std::size_t c = 0; c < cells; ++c)
    fraction_all += net.fluid_volume[c] / net.region_volume[c];
  std::printf("stiffest 0.1%% (%zu cells): mean V_f/V_cell %.3f (all cells %.3f); at the "
              "V_f floor %zu (all cells %zu); plate cells %zu\n",
              stiff, fraction_sum / double(stiff), fraction_all / double(cells), floored,
              floored_all, plate);
}
