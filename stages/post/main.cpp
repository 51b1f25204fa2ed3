// gouge-post: the analysis of SI section 2 on one or several checkpoints (by
// default the injection snapshots: start, creep, rupture), written under --out DIR:
//   <name>-particles.vtp  all particles (radius, velocity, displacement since the first
//                         checkpoint given, accumulated rotation, group, id)
//   <name>-slice.vtp      the same for the vertical slice (SI §2.1)
//   <name>-forces.vtp     force network, normal force normalised over all inputs (§2.3)
//   <name>-sliding.vtp    sliding contacts away from the plates (§2.4)
//   <name>-pressure.vtu   pore pressure field, when the checkpoint has fluid
//   <name>-rotation.png, <name>-forces.png, <name>-sliding.png   the slice along z
//   particles.pvd, slice.pvd, forces.pvd, sliding.pvd, pressure.pvd   series
//   <stage>-series.png    time series of each stage CSV beside the inputs
#include "core/errors.hpp"
#include "dem/analysis_contacts.hpp"
#include "dem/analysis_displacement.hpp"
#include "io/pore_pressure_vtu.hpp"
#include "io/pvd_collection.hpp"
#include "io/stage_io.hpp"
#include "io/vtk_contacts.hpp"
#include "io/vtk_particles.hpp"
#include "pfv/pfv_effect.hpp"
#include "post_inputs.hpp"
#include "series_figure.hpp"
#include "slice_figures.hpp"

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

std::string title_of(const PostInput& in) {
  char b[200];
  std::snprintf(b, sizeof b, "%s   stage %s, step %lld, t = %.5g s", in.name.c_str(),
                in.info.stage.c_str(), static_cast<long long>(in.info.step), in.info.time);
  std::string t = b;
  if (in.info.results.contains("imposed_pressure")) {
    std::snprintf(b, sizeof b, ", P = %.4g kPa", in.info.results.at("imposed_pressure") / 1e3);
    t += b;
  }
  return t;
}

/// The 98th percentile of |rotation z| of free slice particles over all inputs, so a few
/// spinning grains do not wash out the colours; 0.01 rad when all are still.
double rotation_limit(const std::vector<PostInput>& inputs,
                      const std::vector<std::vector<std::size_t>>& slices) {
  std::vector<double> v;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    for (std::size_t p : slices[k])
      if (inputs[k].scene.particles.is_free(p))
        v.push_back(std::abs(inputs[k].scene.particles.rotation[p].z()));
  if (v.empty()) return 0.01;
  const std::size_t at = std::min(v.size() - 1, std::size_t(0.98 * double(v.size())));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(at), v.end());
  return v[at] > 0 ? v[at] : 0.01;
}

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> in_paths;
  StageSpec spec{"gouge-post",
                 "Analysis of checkpoints to VTK and PNG figures (SI section 2)",
                 false,
                 false,
                 true,
                 false,
                 [&](CLI::App& app) {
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
    std::vector<SeriesTable> tables;
    for (const std::string& csv : series_csv_paths(inputs))
      if (auto t = read_series_csv(csv)) tables.push_back(std::move(*t));
    const fs::path dir(o.out);
    if (fs::exists(dir) && !fs::is_directory(dir))
      throw UserError(o.out + ": --out must be a folder");
    for (const auto& in : inputs)
      if (fs::exists(dir) && fs::equivalent(fs::absolute(in.path).parent_path(), dir))
        throw UserError(o.out + ": --out must not be the inputs' folder");

    const double tan_phi = std::tan(cfg.material.friction_angle_rad);
    const std::size_t n = inputs.size();
    std::vector<Slice> slices(n);
    std::vector<std::vector<std::size_t>> slice_particles(n), network(n), sliding(n);
    std::vector<double> exclusion(n);
    ForceRange range;
    for (std::size_t k = 0; k < n; ++k) {
      const Scene& s = inputs[k].scene;
      slices[k] = make_slice(s, pp.slice_thickness_diameters, pp.slice_center_z);
      slice_particles[k] = particles_in_slice(s, slices[k]);
      network[k] = particle_contacts(s);
      exclusion[k] = pp.plate_exclusion >= 0 ? pp.plate_exclusion : 2 * mean_diameter(s.particles);
      sliding[k] = sliding_contacts(s, tan_phi, exclusion[k]);
      range.include(s);
    }
    const double rot_limit = rotation_limit(inputs, slice_particles);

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

      SliceView view{&s, title_of(in), slices[k], slice_particles[k]};
      f = name + "-rotation.png";
      write_rotation_figure(out(f), view, rot_limit);
      say(f, "slice rotations");
      std::vector<std::size_t> in_net, in_sliding;
      for (std::size_t c : network[k])
        if (in_slice(slices[k], contact_branch(s, s.contacts[c]).midpoint().z(), s.cell.size.z()))
          in_net.push_back(c);
      for (std::size_t c : sliding[k])
        if (in_slice(slices[k], contact_branch(s, s.contacts[c]).midpoint().z(), s.cell.size.z()))
          in_sliding.push_back(c);
      f = name + "-forces.png";
      write_force_figure(out(f), view, in_net, range);
      say(f, "slice force network, " + std::to_string(in_net.size()) + " contacts");
      f = name + "-sliding.png";
      write_sliding_figure(out(f), view, in_sliding, exclusion[k]);
      say(f, "slice sliding contacts, " + std::to_string(in_sliding.size()));
    }
    for (const auto& [kind, entries] : series) {
      const std::string f = kind + ".pvd";
      write_pvd(out(f), entries);
      say(f, std::to_string(entries.size()) + " files");
    }
    for (const SeriesTable& t : tables) {
      std::vector<Marker> markers;
      for (const auto& in : inputs)
        if (in.info.stage == t.stage)
          markers.push_back({in.info.time, in.info.labels.contains("snapshot")
                                               ? in.info.labels.at("snapshot")
                                               : in.name});
      const std::string f = t.stage + "-series.png";
      if (const int panels = write_series_figure(out(f), t, markers))
        say(f, std::to_string(panels) + " panels from " + t.path);
    }
  });
}
