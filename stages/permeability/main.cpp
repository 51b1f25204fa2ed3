// gouge-permeability: the diagonal of the permeability tensor of a
// checkpoint's packing, from steady Darcy flow through its PFV pore network
// (k_y: pressure difference between the plates; k_x, k_z: a macroscopic
// gradient across the periodic directions). Prints "k_x k_y k_z" in m^2 and
// writes them, with the core values and porosities, to a CSV; with --slabs N
// also the profile across the gap (porosity, k_x, k_y, k_z per slab) to
// <CSV stem>-profile.csv.
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "dem/analysis_slice.hpp"
#include "dem/overlap_check.hpp"
#include "io/checkpoint.hpp"
#include "io/stage_cli.hpp"
#include "io/time_series.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pfv_effect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace gouge;

int main(int argc, char** argv) {
  std::string csv;
  int slabs = 0;
  StageSpec spec{.program = "gouge-permeability",
                 .description =
                     "Permeability k_x k_y k_z (m^2) of a checkpoint's packing (PFV network)",
                 .needs_config = false,
                 .needs_out = false,
                 .extra_flags = [&csv, &slabs](CLI::App& app) {
                   app.add_option("--out", csv, "CSV file (default: <in stem>-permeability.csv)");
                   app.add_option("--slabs", slabs,
                                  "also the profile across the gap in N equal slabs, each of "
                                  "several particle diameters, to <CSV stem>-profile.csv "
                                  "(default 0: none)")
                       ->check(CLI::Range(0, 1000));
                 }};
  return run_stage(argc, argv, spec, [&csv, &slabs](const StageOptions& o) {
    CheckpointInfo info;
    const Scene scene = read_checkpoint(o.in, &info, {});
    // The fluid's viscosity comes from --config, else from the config the checkpoint was made with.
    const SceneConfig cfg =
        o.config.empty() ? parse_scene_config(info.config_toml, o.in + ":/config_toml", o.set)
                         : load_scene_config(o.config, o.set);
    // The stages refuse such packings before their first step; so does the mesh here.
    refuse_implausible_packing(scene, cfg.time.max_overlap_ratio, o.in, "[time] max_overlap_ratio");
    if (csv.empty()) {
      std::filesystem::path p(o.in);
      csv = (p.parent_path() / (p.stem().string() + "-permeability.csv")).string();
    }
    const OutputFiles outputs{{o.in},
                              slabs > 0 ? std::vector<std::string>{"-profile.csv"}
                                        : std::vector<std::string>{},
                              ".csv",
                              "--out"};
    prepare_output_path(csv, outputs, false);
    const std::string profile_csv = (std::filesystem::path(csv).parent_path() /
                                     (std::filesystem::path(csv).stem().string() + "-profile.csv"))
                                        .string();

    pfv::MeshFrame frame = pfv::mesh_frame_of(scene);
    // The same network options as the pfv effect: viscosity, fluid fraction, the clamp.
    const pfv::PoreNetwork net =
        pfv::build_pore_network(std::move(frame), pfv::network_options(cfg.fluid));
    const pfv::PermeabilityResult r = pfv::measure_permeability(net, slabs);

    std::printf("%.6e %.6e %.6e\n", r.kx, r.ky, r.kz);
    std::fflush(stdout);
    if (!o.quiet)
      std::fprintf(stderr,
                   "gouge-permeability: %zu particles, %zu pore cells; porosity %.4f (gap), fluid "
                   "cells %.4f; core (central half of the gap) k_x %.4e k_z %.4e m^2; mass balance "
                   "out/in - 1 = %.2e\n",
                   scene.particles.size(), r.cells, r.porosity, r.fluid_porosity, r.kx_core,
                   r.kz_core, r.outflow / r.inflow - 1);
    TimeSeries k({{"k_x", "m^2"},
                  {"k_y", "m^2"},
                  {"k_z", "m^2"},
                  {"k_x_core", "m^2"},
                  {"k_z_core", "m^2"},
                  {"porosity_gap", "1"},
                  {"porosity_fluid_cells", "1"},
                  {"pore_cells", "1"},
                  {"viscosity", "Pa s"}});
    k.add_row({r.kx, r.ky, r.kz, r.kx_core, r.kz_core, r.porosity, r.fluid_porosity,
               static_cast<double>(r.cells), cfg.fluid.viscosity});
    k.write_csv(csv);
    if (slabs == 0) return;

    // The profile, and what the layering alone makes of it: slabs side by side for k_x
    // (arithmetic mean), in series for k_y (harmonic mean).
    double kx_mean = 0, ky_harmonic = 0, ratio_min = INFINITY, ratio_max = 0;
    int ky_slabs = 0;
    TimeSeries profile({{"slab", "1"},
                        {"y_low", "m"},
                        {"y_high", "m"},
                        {"porosity_fluid_cells", "1"},
                        {"pore_cells", "1"},
                        {"k_x", "m^2"},
                        {"k_y", "m^2"},
                        {"k_z", "m^2"}});
    for (std::size_t b = 0; b < r.profile.size(); ++b) {
      const pfv::PermeabilitySlab& s = r.profile[b];
      profile.add_row({static_cast<double>(b), s.y_low, s.y_high, s.porosity,
                       static_cast<double>(s.cells), s.kx, s.ky, s.kz});
      kx_mean += s.kx / static_cast<double>(r.profile.size());
      if (std::isfinite(s.ky)) {
        ky_harmonic += 1 / s.ky;
        ++ky_slabs;
        ratio_min = std::min(ratio_min, s.kx / s.ky);
        ratio_max = std::max(ratio_max, s.kx / s.ky);
      }
    }
    profile.write_csv(profile_csv);
    if (o.quiet) return;
    const double diameter = mean_diameter(scene.particles);
    const double thickness = r.profile[0].y_high - r.profile[0].y_low;
    if (thickness < 2 * diameter)
      std::fprintf(stderr,
                   "gouge-permeability: warning: slabs of %.3g m are under two mean diameters "
                   "(%.3g m): a slab's flow and gradient are then those of single throats, "
                   "not of a packing; use fewer slabs\n",
                   thickness, diameter);
    if (ky_slabs < static_cast<int>(r.profile.size()))
      std::fprintf(stderr,
                   "gouge-permeability: warning: %d of %d slabs have too few free pore cells "
                   "for a k_y (nan in %s); the means below leave them out\n",
                   static_cast<int>(r.profile.size()) - ky_slabs,
                   static_cast<int>(r.profile.size()), profile_csv.c_str());
    if (ky_slabs == 0) return;
    ky_harmonic = ky_slabs / ky_harmonic;
    std::fprintf(stderr,
                 "gouge-permeability: profile in %d slabs -> %s: k_x / k_y within a slab "
                 "%.2f to %.2f; the slabs' k_x mean %.4e and k_y harmonic mean %.4e m^2 "
                 "(ratio %.2f, against %.2f for the layer)\n",
                 slabs, profile_csv.c_str(), ratio_min, ratio_max, kx_mean, ky_harmonic,
                 kx_mean / ky_harmonic, r.kx / r.ky);
  });
}
