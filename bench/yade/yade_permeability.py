# YADE side of the conductance-clamp comparison (issue 25, item 7): k_y of a gouge
# checkpoint's packing from YADE's PeriodicFlowEngine, without its conductance clamp
# (clampKValues = False) and with it (True, YADE's default), written to a CSV:
#   yade -n -x -j1 bench/yade/yade_permeability.py CHECKPOINT.h5 CONFIG.toml OUT.csv
# The committed reference, bench/yade/yade_permeability.csv, is
#   yade -n -x -j1 bench/yade/yade_permeability.py \
#       bench/yade/clamp_packing.h5 configs/test_small.toml \
#       bench/yade/yade_permeability.csv
# (clamp_packing.h5: `gouge-generate` then `gouge-compact` with configs/test_small.toml,
# 300 spheres; tests/pfv/conductance_clamp_test.cpp compares gouge with it.)
# The spheres and plates are gouge_scene.build's (the plates' faces at the checkpoint's
# plate y, everything at rest; the flow engine's planes at the faces, see below); each engine has [fluid]'s viscosity, an incompressible
# fluid (fluidBulkModulus = 0: one steady solve), p = 1 Pa imposed on the bottom plate
# and 0 on the top one, gouge-permeability's k_y problem (pfv/permeability.hpp):
#   k_y = Q mu gap / (L_x L_z dP), Q the flux through the bottom plate.
# The clamp has YADE's defaults minKdivKmean = 1e-4, maxKdivKmean = 100. The engine
# runs with debug on: its line "globalK = ..." (computePermeability) is the reference
# globalK, printed and written. Prints one line per case:
#   YADE_PERMEABILITY clamp=0|1 k_y=... globalK=... cells=... particles=...
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import gouge_scene  # noqa: E402
import yade.config  # noqa: E402
from yade import O  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
from yade.wrapper import PeriodicFlowEngine  # noqa: E402

a = gouge_scene.args("usage: yade -n -x -j1 yade_permeability.py CHECKPOINT.h5 CONFIG.toml "
                     "OUT.csv", 3)
DP = 1.0  # Pa


def measure(s, clamp):
    """k_y and YADE's globalK with a fresh engine (a new triangulation) on the scene."""
    viscosity = float(s["cfg"].get("fluid", {}).get("viscosity", 1e-3))
    flow = PeriodicFlowEngine(
        label="flow", viscosity=viscosity, fluidBulkModulus=0, useSolver=3,
        multithread=False, clampKValues=clamp, debug=True,
        # Periodic images within two diameters of the x and z faces (the default, 0.06,
        # is in metres: it would copy every sphere of this mm-sized cell 26 times).
        duplicateThreshold=4 * s["r_max"],
        wallIds=[-1, -1, s["bottom"], s["top"], -1, -1], wallThickness=0,
        boundaryUseMaxMin=[0, 0, 0, 0, 0, 0],
        bndCondIsPressure=[0, 0, 1, 1, 0, 0], bndCondValue=[0, 0, DP, 0, 0, 0])
    O.engines = s["engines"] + [flow]
    # The engine's debug lines go to the C++ stdout: through a file, to read globalK.
    log = os.path.join(os.environ.get("TMPDIR", "/tmp"),
                       "yade_permeability.%d.log" % os.getpid())
    sys.stdout.flush()
    saved = os.dup(1)
    with open(log, "w") as f:
        os.dup2(f.fileno(), 1)
        flow.emulateAction()  # triangulation, conductances (and the clamp), one solve
        sys.stdout.flush()
        os.dup2(saved, 1)
    os.close(saved)
    with open(log) as f:
        debug = f.read()
    os.remove(log)
    g = re.findall(r"^globalK = ([-+.\deE]+)", debug, re.M)
    h = O.cell.hSize
    gap = O.bodies[s["top"]].state.pos[1] - O.bodies[s["bottom"]].state.pos[1]
    q_in = abs(flow.getBoundaryFlux(s["bottom"]))
    q_out = abs(flow.getBoundaryFlux(s["top"]))
    k_y = q_in * viscosity * gap / (h[0, 0] * h[2, 2] * DP)
    print("yade-permeability: clampKValues=%s (minKdivKmean %g, maxKdivKmean %g): flux in "
          "%.6e out %.6e m^3/s" % (clamp, flow.minKdivKmean, flow.maxKdivKmean, q_in, q_out))
    print("YADE_PERMEABILITY clamp=%d k_y=%.6e globalK=%.6e cells=%d particles=%d" %
          (int(clamp), k_y, float(g[-1]) if g else float("nan"), flow.nCells(), s["count"]),
          flush=True)
    return {"k_y": k_y, "globalK": float(g[-1]) if g else float("nan"),
            "cells": flow.nCells()}


s = gouge_scene.build(a[0], a[1])
for b in O.bodies:  # the packing at rest: no volume change enters the steady solve
    b.state.vel = Vector3(0, 0, 0)
    b.state.angVel = Vector3(0, 0, 0)
# The flow engine's boundary planes at the plate faces: YADE's plate facets reach its
# Boundary::p, the wall body's centre (Network::addBoundingPlane; only the fictitious
# sphere is offset by wallThickness / 2), so with gouge_scene's thick boxes and
# wallThickness > 0 they would span half a box more than the layer and add that to
# globalK's sum of pore volumes. With the boxes' centres on the faces and wallThickness =
# 0 (YADE's default) the facets end at the faces, as gouge's. The flow engine uses the
# walls' positions only; no DEM step is run.
half = s["thickness"] / 2
O.bodies[s["bottom"]].state.pos += Vector3(0, half, 0)
O.bodies[s["top"]].state.pos -= Vector3(0, half, 0)
s["engines"] = list(O.engines)
rows = [("none", measure(s, False)), ("yade", measure(s, True))]
with open(a[2], "w") as f:
    f.write("# k_y of %s (%d spheres) from YADE %s's PeriodicFlowEngine, 1 thread, without\n"
            "# (none) and with (yade) clampKValues, minKdivKmean 1e-4, maxKdivKmean 100;\n"
            "# globalK as YADE's debug output prints it. Made by\n"
            "#   yade -n -x -j1 bench/yade/yade_permeability.py %s %s %s\n" %
            (os.path.basename(a[0]), s["count"], yade.config.version, a[0], a[1], a[2]))
    f.write("clamp,k_y,globalK,cells\n")
    for name, r in rows:
        f.write("%s,%.6e,%.6e,%d\n" % (name, r["k_y"], r["globalK"], r["cells"]))
sys.exit(0)
