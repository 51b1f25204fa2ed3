// gouge-post: the analysis of SI section 2 on one or several checkpoints (by
// default the injection snapshots: start, creep, rupture), written under --out DIR:
//   <name>-particles.vtp  all particles (radius, velocity, displacement since the first
//                         checkpoint given, accumulated rotation, group, id)
//   <name>-slice.vtp      the same for the vertical slice (SI §2.1)
//   <name>-forces.vtp     force network, normal force normalised over all inputs (§2.3)
//   <name>-sliding.vtp    sliding contacts away from the plates (§2.4)
//   <name>-pressure.vtu   pore pressure field, when the checkpoint has fluid
//   particles.pvd, slice.pvd, forces.pvd, sliding.pvd, pressure.pvd   series
// The PNG figures are made by the matplotlib scripts in scripts/figures/ (docs/figures.md).
#include "core/errors.hpp"
#include "dem/analysis_contacts.hpp"
#include "dem/analysis_displacement.hpp"
#include "dem/analysis_forces.hpp"
#include "dem/analysis_slice.hpp"
#include "effects/stage_context.hpp"
#include "io/pore_pressure_vtu.hpp"
#include "io/pvd_collection.hpp"
#include "io/stage_io.hpp"
#include "io/vtk_contacts.hpp"
#include "io/vtk_particles.hpp"
#include "pfv/pfv_effect.hpp"
#include "post_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

using namespace gouge;
using namespace gouge::post;

namespace {

/// The config: --config, else the one recorded in the first checkpoint (with its overrides).
SceneConfig post_config(const StageOptions& o, const PostInput& first) {
  if (!o.config.empty()) return load_scene_config(o.config, o.set);
  std::vector<std::string> overrides;
  std::stringstream s(first.info.labels.contains("config_overrides")
                          ? first.info.labels.at("config_overrides")
                          : "");
  for (std::string line; std::getline(s, line);)
    if (!line.empty()) overrides.push_back(line);
  overrides.insert(overrides.end(), o.set.begin(), o.set.end());
  return parse_scene_config(first.info.config_toml, first.path + " (config_toml)", overrides);
}

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> in_paths;
  StageSpec spec{.program = "gouge-post",
                 .description = "Analysis of checkpoints to VTK files (SI section 2)",
                 .needs_config = false,
                 .needs_in = false,
                 .extra_flags = [&](CLI::App& app) {
                   app.add_option("--in", in_paths,
                                  "checkpoint, inject output or folder (its injection "
                                  "snapshots); repeatable")
                       ->required();
                 }};
  return run_stage(argc, argv, spec, [&](const StageOptions& o) {
    namespace fs = std::filesystem;
    // Everything is read and checked before anything is written.
    if (!o.config.empty()) require_input_file("--config", o.config);
    std::vector<PostInput> inputs = load_inputs(resolve_inputs(in_paths));
    const SceneConfig cfg = post_config(o, inputs.front());
    const PostParams& pp = cfg.post;
    const fs::path dir(o.out);
    if (fs::exists(dir) && !fs::is_directory(dir))
      throw UserError(o.out + ": --out must be a folder");
    for (const auto& in : inputs)
      if (fs::exists(dir) && fs::equivalent(fs::absolute(in.path).parent_path(), dir))
        throw UserError(o.out + ": --out must not be the inputs' folder");

    // Sliding is judged with the law of the shear and the injection (the snapshots' stages).
    const double tan_phi = stage_contact_law(cfg, "inject").tan_friction();
    const std::size_t n = inputs.size();
    std::vector<Slice> slices(n);
    std::vector<std::vector<std::size_t>> slice_particles(n), network(n), sliding(n);
    ForceRange range;
    for (std::size_t k = 0; k < n; ++k) {
      const Scene& s = inputs[k].scene;
      slices[k] = make_slice(s, pp.slice_thickness_diameters, pp.slice_center_z);
      slice_particles[k] = particles_in_slice(s, slices[k]);
      network[k] = particle_contacts(s);
      const double exclusion =
          pp.plate_exclusion >= 0 ? pp.plate_exclusion : 2 * mean_diameter(s.particles);
      sliding[k] = sliding_contacts(s, tan_phi, exclusion);
      range.include(s);
    }

    fs::create_directories(dir);
    auto out = [&](const std::string& file) { return (dir / file).string(); };
    auto say = [&](const std::string& file, const std::string& what) {
      if (!o.quiet) std::printf("gouge-post: %s: %s\n", out(file).c_str(), what.c_str());
    };
    std::map<std::string, std::vector<PvdEntry>> series;
    for (std::size_t k = 0; k < n; ++k) {
      const PostInput& in = inputs[k];
      const Scene& s = in.scene;
      const std::string& name = in.name;
      const std::vector<Vec3> disp = displacement_since(inputs.front().scene, s);
      std::vector<std::size_t> all(s.particles.size());
      for (std::size_t p = 0; p < all.size(); ++p)
        all[p] = p;
      auto vtk = [&](const std::string& kind, const std::string& ext) {
        const std::string f = name + "-" + kind + ext;
        series[kind].push_back({in.info.time, f});
        return f;
      };
      std::string f = vtk("particles", ".vtp");
      write_particles_vtp(out(f), s, all, disp);
      say(f, std::to_string(all.size()) + " particles");
      f = vtk("slice", ".vtp");
      write_particles_vtp(out(f), s, slice_particles[k], disp);
      say(f, std::to_string(slice_particles[k].size()) + " particles in the slice");
      f = vtk("forces", ".vtp");
      write_force_network_vtp(out(f), s, network[k], range, slices[k]);
      say(f, std::to_string(network[k].size()) + " contacts");
      f = vtk("sliding", ".vtp");
      write_sliding_contacts_vtp(out(f), s, sliding[k], tan_phi, slices[k]);
      say(f, std::to_string(sliding[k].size()) + " sliding contacts");
      if (s.state.contains("fluid")) {
        const pfv::PfvEffect fluid(cfg.fluid, s);
        f = vtk("pressure", ".vtu");
        write_pore_pressure_vtu(out(f), fluid.network(), fluid.pressure());
        say(f, std::to_string(fluid.cell_count()) + " pore cells");
      }
    }
    for (const auto& [kind, entries] : series) {
      const std::string f = kind + ".pvd";
      write_pvd(out(f), entries);
      say(f, std::to_string(entries.size()) + " files");
    }
  });
}
