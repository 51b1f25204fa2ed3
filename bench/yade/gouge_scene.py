# Builds in YADE the drained-shear scene of a gouge HDF5 checkpoint (docs/design.md §1-§2, §4),
# for the side-by-side benchmarks (yade_dem_shear.py, yade_pfv.py). Imported from scripts
# run by `yade -n -x`, where the yade names (O, Vector3, FrictMat, ...) are builtins.
#
# Equivalence with gouge's shear stage, as far as timing goes:
#   - periodic cell, x and z with the checkpoint's periods; y is periodic too in YADE, so
#     its period is made large enough that nothing meets across it;
#   - spheres with FrictMat: young = contact_modulus (Ip2_FrictMat_FrictMat_FrictPhys gives
#     k_n = 2 E r1 r2 / (r1 + r2), and k_n = E r against a box, as gouge's plates),
#     poisson = stiffness_ratio (k_s / k_n), frictionAngle = friction_angle_rad, density;
#   - the plates are two Box bodies (allowBiggerThanPeriod) whose faces are at the
#     checkpoint's plate y; the bottom one is fixed, the top one moves along x at
#     [shear] velocity. The top plate's vertical servo is left out (its cost is negligible:
#     one force sum per step); the plate keeps its height;
#   - glued particles (group 1 / 2) have all their degrees of freedom blocked and move
#     with their plate's velocity (a rigid translation, as in gouge); collision masks keep
#     them out of contacts with their own plate and their own group, as gouge does;
#   - NewtonIntegrator with damping = [shear] damping (0); dt = step_factor r_min
#     sqrt(rho / E).
#   Contacts start from zero shear force (YADE rebuilds them); particle velocities and
#   spins are the checkpoint's.
import math
import sys
import tomllib

import h5py
import numpy as np

from yade import *  # noqa: F401,F403  O, Vector3, Matrix3, the engines
from yade.minieigenHP import Matrix3, Vector3
from yade.utils import box, sphere
from yade.wrapper import PeriodicFlowEngine

# Collision masks: bit 1 shared by everything; bit 2 bottom plate and its glued
# particles; bit 4 top plate and its glued particles. Pairs sharing bit 2 or 4 do not
# collide (avoidSelfInteractionMask).
MASK_FREE, MASK_BOTTOM, MASK_TOP = 1, 1 | 2, 1 | 4
AVOID_SELF = 2 | 4


def read_config(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def read_checkpoint(path):
    with h5py.File(path, "r") as h:
        return {
            "position": h["/particles/position"][()],
            "radius": h["/particles/radius"][()],
            "group": h["/particles/group"][()],
            "velocity": h["/particles/velocity"][()],
            "angular_velocity": h["/particles/angular_velocity"][()],
            "cell": h["/cell/size"][()],
            "plates": h["/plates/position"][()],
            "stage": h.attrs["stage"].decode() if isinstance(h.attrs["stage"], bytes)
            else str(h.attrs["stage"]),
            "step": int(h.attrs["step"]),
        }


def glue_touching(ck, distance):
    """A compacted checkpoint has no glued particles yet: glue, as gouge-shear does, the
    particles within `distance` of a plate (bottom first)."""
    g = ck["group"].copy()
    if np.any(g != 0):
        return g
    y, r = ck["position"][:, 1], ck["radius"]
    bottom = y - r <= ck["plates"][0, 1] + distance
    top = ~bottom & (y + r >= ck["plates"][1, 1] - distance)
    g[bottom], g[top] = 1, 2
    return g


def build(checkpoint, config):
    """Fills O with the scene; returns a dict with the body ids and the parameters used."""
    cfg = read_config(config)
    ck = read_checkpoint(checkpoint)
    mat = cfg["material"]
    E = float(mat["contact_modulus"])
    ratio = float(mat.get("stiffness_ratio", 0.25))
    phi = float(mat.get("friction_angle_rad", 0.5236))
    rho = float(cfg["sample"].get("density", 2600.0))
    shear = cfg.get("shear", {})
    v_shear = float(shear.get("velocity", 0.02))
    damping = float(shear.get("damping", 0.0))
    step_factor = float(cfg.get("time", {}).get("step_factor", 0.5))

    pos, rad = ck["position"], ck["radius"]
    group = glue_touching(ck, float(shear.get("glue_distance", 0.0)))
    Lx, Lz = float(ck["cell"][0]), float(ck["cell"][2])
    y_bottom, y_top = float(ck["plates"][0, 1]), float(ck["plates"][1, 1])
    gap = y_top - y_bottom
    thickness = 4 * float(rad.max())
    # y period: the layer, both plate boxes and as much again of empty space.
    Ly = max(float(ck["cell"][1]), 2.5 * (gap + 2 * thickness))

    O.reset()
    O.periodic = True
    O.materials.append(FrictMat(young=E, poisson=ratio, frictionAngle=phi, density=rho,
                                label="grains"))

    # Plates: boxes spanning the cell in x and z (twice the period; the collider treats
    # them as unbounded there), their faces at the plate positions. The cell starts at
    # y = y_bottom - thickness so nothing wraps in y.
    y0 = y_bottom - thickness - 0.25 * (Ly - gap - 2 * thickness)
    O.cell.hSize = Matrix3(Lx, 0, 0, 0, Ly, 0, 0, 0, Lz)
    shift = Vector3(0, -y0, 0)  # YADE's cell starts at the origin
    half = Vector3(Lx, thickness / 2, Lz)
    bottom = box(center=Vector3(Lx / 2, y_bottom - thickness / 2, Lz / 2) + shift,
                 extents=half, fixed=True, material="grains", mask=MASK_BOTTOM)
    top = box(center=Vector3(Lx / 2, y_top + thickness / 2, Lz / 2) + shift,
              extents=half, fixed=True, material="grains", mask=MASK_TOP)
    ids_plates = O.bodies.append([bottom, top])
    O.bodies[ids_plates[1]].state.vel = Vector3(v_shear, 0, 0)

    bodies = []
    for i in range(len(rad)):
        g = int(group[i])
        b = sphere(Vector3(*pos[i]) + shift, float(rad[i]), material="grains",
                   mask=(MASK_FREE, MASK_BOTTOM, MASK_TOP)[g])
        if g == 0:
            b.state.vel = Vector3(*ck["velocity"][i])
            b.state.angVel = Vector3(*ck["angular_velocity"][i])
        else:
            b.state.blockedDOFs = "xyzXYZ"
            b.state.vel = Vector3(v_shear, 0, 0) if g == 2 else Vector3(0, 0, 0)
        bodies.append(b)
    ids_spheres = O.bodies.append(bodies)

    O.dt = step_factor * float(rad.min()) * math.sqrt(rho / E)
    newton = NewtonIntegrator(damping=damping, label="newton")
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()], allowBiggerThanPeriod=True,
                              avoidSelfInteractionMask=AVOID_SELF, label="collider"),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                        [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()], label="iloop"),
        newton,
    ]
    return {
        "bottom": ids_plates[0], "top": ids_plates[1], "spheres": ids_spheres,
        "glued": (int(np.sum(group == 1)), int(np.sum(group == 2))), "stage": ck["stage"],
        "step": ck["step"], "dt": O.dt, "cfg": cfg, "count": len(rad),
        "thickness": thickness, "r_max": float(rad.max()),
    }


def add_flow_engine(s, interval, multithread):
    """Inserts before NewtonIntegrator a PeriodicFlowEngine with the config's [fluid]
    viscosity and bulk modulus, a remesh every `interval` steps (defTolerance 0: no
    deformation trigger), an imposed pressure (0) on the bottom plate and no flux through
    the top one. Dead until the caller sets flow.dead = False. multithread = True builds
    each new mesh and its factor in YADE's background thread (Caulk et al. 2020)."""
    fluid_cfg = s["cfg"].get("fluid", {})
    flow = PeriodicFlowEngine(
        label="flow", dead=True,
        viscosity=float(fluid_cfg.get("viscosity", 1e-3)),
        fluidBulkModulus=float(fluid_cfg.get("bulk_modulus", 2.2e9)),
        meshUpdateInterval=interval, defTolerance=0, multithread=multithread, useSolver=3,
        # Periodic images within two diameters of the x and z faces (the default, 0.06,
        # is in metres: it would copy every sphere of this mm-sized cell 26 times).
        duplicateThreshold=4 * s["r_max"],
        wallIds=[-1, -1, s["bottom"], s["top"], -1, -1], wallThickness=s["thickness"],
        boundaryUseMaxMin=[0, 0, 0, 0, 0, 0],
        bndCondIsPressure=[0, 0, 1, 0, 0, 0], bndCondValue=[0, 0, 0, 0, 0, 0])
    O.engines = O.engines[:-1] + [flow] + O.engines[-1:]
    return flow


def plate_stress(s):
    """Normal and shear stress on the top plate and its glued particles (Pa), from the
    forces of the last step: the check that the scene carries the checkpoint's load."""
    f = O.forces.f(s["top"])
    for i in s["spheres"]:
        if O.bodies[i].mask == MASK_TOP:
            f = f + O.forces.f(i)
    area = O.cell.hSize[0, 0] * O.cell.hSize[2, 2]
    return f[1] / area, -f[0] / area


def count_touching():
    return sum(1 for i in O.interactions if i.isReal)


def args(usage, n_min):
    a = sys.argv[1:]
    if len(a) < n_min:
        print(usage, file=sys.stderr)
        sys.exit(1)
    return a
