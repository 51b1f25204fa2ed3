# YADE side of the coupled-step window benchmark (issue 26, item 5): PeriodicFlowEngine
# on a gouge checkpoint's scene, timed step by step over a window that holds remeshes.
#   yade -n -x -jT bench/yade/yade_pfv_window.py CHECKPOINT.h5 CONFIG.toml WINDOW INTERVAL MT
#       [MAX_SECONDS]
# WINDOW coupled steps with a remesh every INTERVAL steps, stopped early after MAX_SECONDS
# of window (the figures are then over the steps done). MT selects where the new mesh and
# its factor are built:
#   0  in the step (multithread = False);
#   1  in YADE's background thread (multithread = True), as YADE 2023.02a ships it. Its
#      PeriodicFlowEngine::action never clears updateTriangulation in the multithread
#      branch (FlowEngine's does), so from the first due remesh on every step waits for a
#      whole background build and switches to it;
#   2  the same with that one reset done from Python after each step (a PyRunner sets
#      flow.updateTriangulation = False): a switch every INTERVAL steps to a mesh built in
#      the background from the positions of the previous switch.
# The scene and the engine are gouge_scene.build's and add_flow_engine's (the same as
# yade_pfv.py).
# A new mesh is counted where the cell count changes. Prints one parseable line:
#   YADE_PFV_WINDOW threads=T multithread=MT steps=N interval=I dem_ms=... mean_ms=...
#     median_ms=... slow_steps=... slow_seconds=... meshes=... fluid_ms=...
# mean_ms is the window's wall time over its steps (the figure to compare); slow steps
# are those above 5x the median (the remeshes of multithread = 0); fluid_ms is the
# engine's own time per step (O.timingEnabled).
import os
import statistics
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import gouge_scene  # noqa: E402
from yade import O, PyRunner  # noqa: E402

a = gouge_scene.args("usage: yade -n -x yade_pfv_window.py CHECKPOINT.h5 CONFIG.toml WINDOW "
                     "INTERVAL MT(0|1|2) [MAX_SECONDS]", 5)
window, interval, mode = int(a[2]), int(a[3]), a[4]
max_seconds = float(a[5]) if len(a) > 5 else float("inf")
if window < 1 or interval < 1 or mode not in ("0", "1", "2") or not max_seconds > 0:
    sys.exit("yade_pfv_window: WINDOW and INTERVAL at least 1, MT 0, 1 or 2, MAX_SECONDS > 0")
multithread, reset_after_switch = mode != "0", mode == "2"

s = gouge_scene.build(a[0], a[1])
flow = gouge_scene.add_flow_engine(s, interval, multithread)
print("yade-pfv-window: %d particles from %s, dt = %.3e s, %d threads, multithread %d, "
      "remesh every %d steps, %d steps" % (s["count"], a[0], s["dt"], O.numThreads,
                                           int(mode), interval, window), flush=True)


def timed(n):
    t0 = time.time()
    O.run(n, True)
    return time.time() - t0


O.timingEnabled = True
timed(10)  # DEM warm-up: contact lists built
dem = timed(50) / 50
flow.dead = False
first = timed(1)
timed(2)  # settles the solver

# One O.run over the window (a call per step would add the loop's start-up to each step);
# a PyRunner after the integrator stamps the time and the mesh's cell count at each step,
# and a change of the count marks a new mesh (a remesh, or multithread's switch).
stamps = []


def stamp():
    stamps.append((time.time(), flow.nCells()))
    if reset_after_switch and flow.updateTriangulation:
        flow.updateTriangulation = False
    if stamps[-1][0] - t_window > max_seconds:
        O.pause()


O.engines = O.engines + [PyRunner(command="stamp()", iterPeriod=1, label="stamper")]
e0 = flow.execTime
t_window = time.time()
stamp()
O.run(window, True)
total = time.time() - t_window
steps = [b[0] - a[0] for a, b in zip(stamps, stamps[1:])]
window = len(steps)  # fewer than asked when MAX_SECONDS stopped the run
meshes = sum(1 for a, b in zip(stamps, stamps[1:]) if a[1] != b[1])
fluid = (flow.execTime - e0) * 1e-9 / window
median = statistics.median(steps)
slow = [t for t in steps if t > 5 * median]
print("dry step %.2f ms; first coupled step %.2f s; window %.2f s: %.2f ms/step "
      "(median %.2f ms, %d slow steps, %.2f s in them; %d new meshes; fluid engine %.2f "
      "ms/step)" % (1e3 * dem, first, total, 1e3 * total / window, 1e3 * median, len(slow),
                    sum(slow), meshes, 1e3 * fluid), flush=True)
print("YADE_PFV_WINDOW threads=%d multithread=%s steps=%d interval=%d dem_ms=%.3f "
      "mean_ms=%.3f median_ms=%.3f slow_steps=%d slow_seconds=%.3f meshes=%d fluid_ms=%.3f" %
      (O.numThreads, mode, window, interval, 1e3 * dem, 1e3 * total / window,
       1e3 * median, len(slow), sum(slow), meshes, 1e3 * fluid), flush=True)
sys.exit(0)
