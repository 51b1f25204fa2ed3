// gouge-permeability: the diagonal of the permeability tensor of a
// checkpoint's packing, from steady Darcy flow through its PFV pore network
// (k_y: pressure difference between the plates; k_x, k_z: a macroscopic
// gradient across the periodic directions). Prints "k_x k_y k_z" in m^2 and
// writes them, with the core values and porosities, to a CSV.
#include "config/scene_config.hpp"
#include "core/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/stage_cli.hpp"
#include "pfv/permeability.hpp"
#include "pfv/pore_network_builder.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace gouge;

int main(int argc, char** argv) {
  std::string csv;
  StageSpec spec{"gouge-permeability",
                 "Permeability k_x k_y k_z (m^2) of a checkpoint's packing (PFV network)",
                 false,
                 true,
                 false,
                 false,
                 [&csv](CLI::App& app) {
                   app.add_option("--out", csv, "CSV file (default: <in stem>-permeability.csv)");
                 }};
  return run_stage(argc, argv, spec, [&csv](const StageOptions& o) {
    CheckpointInfo info;
    const Scene scene = read_checkpoint(o.in, &info, {});
    // The fluid's viscosity comes from --config, else from the config the checkpoint was made with.
    const SceneConfig cfg =
        o.config.empty() ? parse_scene_config(info.config_toml, o.in + ":/config_toml", o.set)
                         : load_scene_config(o.config, o.set);
    if (csv.empty()) {
      std::filesystem::path p(o.in);
      csv = (p.parent_path() / (p.stem().string() + "-permeability.csv")).string();
    }
    prepare_output_path(csv, o.in, false);

    pfv::MeshFrame frame = pfv::mesh_frame_of(scene);
    pfv::NetworkOptions opt;
    opt.viscosity = cfg.fluid.viscosity;
    opt.min_fluid_fraction = cfg.fluid.min_fluid_fraction;
    const pfv::PoreNetwork net = pfv::build_pore_network(std::move(frame), opt);
    const pfv::PermeabilityResult r = pfv::measure_permeability(net);

    std::printf("%.6e %.6e %.6e\n", r.kx, r.ky, r.kz);
    std::fflush(stdout);
    if (!o.quiet)
      std::fprintf(stderr,
                   "gouge-permeability: %zu particles, %zu pore cells; porosity %.4f (gap), fluid "
                   "cells %.4f; core (central half of the gap) k_x %.4e k_z %.4e m^2; mass balance "
                   "out/in - 1 = %.2e\n",
                   scene.particles.size(), r.cells, r.porosity, r.fluid_porosity, r.kx_core,
                   r.kz_core, r.outflow / r.inflow - 1);
    const std::string tmp = csv + ".tmp";
    {
      std::ofstream out(tmp);
      if (!out) throw UserError(csv + ": cannot write");
      out << "k_x [m^2],k_y [m^2],k_z [m^2],k_x_core [m^2],k_z_core [m^2],porosity_gap [1],"
             "porosity_fluid_cells [1],pore_cells [1],viscosity [Pa s]\n";
      char line[400];
      std::snprintf(line, sizeof line, "%.9e,%.9e,%.9e,%.9e,%.9e,%.6f,%.6f,%zu,%.6e\n", r.kx, r.ky,
                    r.kz, r.kx_core, r.kz_core, r.porosity, r.fluid_porosity, r.cells,
                    cfg.fluid.viscosity);
      out << line;
      if (!out) throw UserError(csv + ": write failed");
    }
    std::filesystem::rename(tmp, csv);
  });
}
