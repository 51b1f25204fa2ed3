# YADE side of the drained-shear step-rate benchmark (issue 3).
#   yade -n -x -j2 bench/yade/yade_dem_shear.py CHECKPOINT.h5 CONFIG.toml [STEPS] [WARMUP]
# Builds the gouge checkpoint's shear scene in YADE (gouge_scene.py says how it matches
# gouge's), runs WARMUP steps, then times STEPS steps and prints one parseable line:
#   YADE_DEM threads=2 particles=12000 steps=300 seconds=... steps_per_s=...
import os
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import gouge_scene  # noqa: E402
from yade import O  # noqa: E402

a = gouge_scene.args("usage: yade -n -x yade_dem_shear.py CHECKPOINT.h5 CONFIG.toml [STEPS] [WARMUP]",
                     2)
steps = int(a[2]) if len(a) > 2 else 300
warmup = int(a[3]) if len(a) > 3 else 100

t0 = time.time()
s = gouge_scene.build(a[0], a[1])
print("yade-dem_shear: %d particles from %s (stage %s, step %d), glued %d/%d, dt = %.3e s, "
      "built in %.1f s" % (s["count"], a[0], s["stage"], s["step"], s["glued"][0], s["glued"][1],
                           s["dt"], time.time() - t0), flush=True)
t0 = time.time()
O.run(warmup, True)
print("warm-up %d steps: %.1f s, touching contacts %d" %
      (warmup, time.time() - t0, gouge_scene.count_touching()), flush=True)
t0 = time.time()
O.run(steps, True)
wall = time.time() - t0
sigma, tau = gouge_scene.plate_stress(s)
print("touching contacts %d, top plate: sigma_n %.3f MPa, tau %.3f MPa" %
      (gouge_scene.count_touching(), 1e-6 * sigma, 1e-6 * tau))
print("YADE_DEM threads=%d particles=%d steps=%d seconds=%.4f steps_per_s=%.3f" %
      (O.numThreads, s["count"], steps, wall, steps / wall), flush=True)
sys.exit(0)
