// gouge-inject: the pore-pressure-step creep test of the paper on a sheared layer
// (stages/inject/injection_protocol.hpp): τ held at shear_stress_ratio × tau_ss and σ_n at
// [compact] normal_stress; a dry, damped relaxation, then the pore pressure on the bottom
// plate's cells raised in steps until the layer slips.
#include "injection_protocol.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  const StageSpec spec{.program = "gouge-inject",
                       .description = "Pore-pressure-step creep test on a sheared layer (DEM-PFV)",
                       .has_resume = true};
  return run_stage(argc, argv, spec, [](const StageOptions& o) {
    StageStart start = start_stage(o, {"shear"}, "inject");
    const InjectParams& ip = start.in.config.inject;
    InjectionTest test(o, start);
    StageTimer timer(start.in.scene);
    if (!test.relaxed()) test.relax(relaxation_effects(ip));
    test.run_pressure_steps(pressure_phase_effects(ip));
    timer.stop(start.in.scene);
    test.write(timer);
  });
}
