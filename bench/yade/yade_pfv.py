# YADE side of the fluid benchmarks (issues 4 and 5): PeriodicFlowEngine on the gouge
# checkpoint's shear scene.
#   yade -n -x -j2 bench/yade/yade_pfv.py CHECKPOINT.h5 CONFIG.toml [STEPS] [DRY_STEPS]
# The scene is gouge_scene.build's (the drained shear of yade_dem_shear.py) plus a
# PeriodicFlowEngine with [fluid]'s viscosity, bulk modulus and remesh interval, an
# imposed pressure (0) on the bottom plate and no flux through the top one, the mesh
# built and factorized in the engine's own step (multithread = False, so every cost is
# on the clock). It times:
#   - DRY_STEPS steps with the engine dead (the DEM share of a coupled step);
#   - the first coupled step (first triangulation + factorization);
#   - STEPS coupled steps between remeshes (per-step fluid cost = the engine's execTime);
#   - one forced remesh (updateTriangulation = True): the step that rebuilds and the
#     step after, less two mean coupled steps.
# and prints parseable lines:
#   YADE_PFV_REMESH seconds=...         one remesh (triangulation .. factorization)
#   YADE_PFV_STEP fluid_ms=... dem_ms=... coupled_ms=... coupled_steps_per_s=...
#   YADE_PFV_AMORTIZED remesh_interval=1000 coupled_steps_per_s=...
import os
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import gouge_scene  # noqa: E402
from yade import O, timing  # noqa: E402

a = gouge_scene.args("usage: yade -n -x yade_pfv.py CHECKPOINT.h5 CONFIG.toml [STEPS] [DRY_STEPS]",
                     2)
steps = int(a[2]) if len(a) > 2 else 20
dry_steps = int(a[3]) if len(a) > 3 else 50

s = gouge_scene.build(a[0], a[1])
interval = int(s["cfg"].get("fluid", {}).get("remesh_interval", 1000))
flow = gouge_scene.add_flow_engine(s, interval, multithread=False)
print("yade-pfv: %d particles from %s (stage %s), dt = %.3e s, %d threads" %
      (s["count"], a[0], s["stage"], s["dt"], O.numThreads), flush=True)


def timed(n):
    t0 = time.time()
    O.run(n, True)
    return time.time() - t0


def flow_seconds():
    return flow.execTime * 1e-9  # ns, counted when O.timingEnabled


O.timingEnabled = True
timed(10)  # DEM warm-up: contact lists built
dem = timed(dry_steps) / dry_steps
print("dry step (engine dead) %.2f ms" % (1e3 * dem), flush=True)

flow.dead = False
first = timed(1)
print("first coupled step %.3f s (first triangulation + factorization), %d cells" %
      (first, flow.nCells()), flush=True)
timed(2)  # settles the solver

e0 = flow_seconds()
coupled = timed(steps) / steps
fluid = (flow_seconds() - e0) / steps
print("coupled step %.2f ms: fluid engine %.2f ms" % (1e3 * coupled, 1e3 * fluid), flush=True)

flow.updateTriangulation = True
e0 = flow_seconds()
t_remesh_steps = timed(2)
remesh = t_remesh_steps - 2 * coupled
remesh_engine = flow_seconds() - e0 - 2 * fluid
print("forced remesh: 2 steps %.3f s -> remesh %.3f s (engine share %.3f s)" %
      (t_remesh_steps, remesh, remesh_engine), flush=True)
print("engine timing breakdown (all steps so far):")
timing.stats()

print("YADE_PFV_REMESH threads=%d seconds=%.4f first_seconds=%.4f cells=%d" %
      (O.numThreads, remesh, first, flow.nCells()))
print("YADE_PFV_STEP threads=%d steps=%d fluid_ms=%.3f dem_ms=%.3f coupled_ms=%.3f "
      "coupled_steps_per_s=%.3f" % (O.numThreads, steps, 1e3 * fluid, 1e3 * dem,
                                    1e3 * coupled, 1 / coupled))
print("YADE_PFV_AMORTIZED threads=%d remesh_interval=%d coupled_steps_per_s=%.3f" %
      (O.numThreads, interval, 1 / (coupled + remesh / interval)), flush=True)
sys.exit(0)
