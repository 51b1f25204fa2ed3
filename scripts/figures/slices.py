#!/usr/bin/python3
"""The three injection stages side by side on the vertical x-y slice (SI section 2),
as three figures in --out:

  slice-rotation.png  particle rotation about z since the injection start
  slice-forces.png    the normal-force network, one colour and width scale for all stages
  slice-sliding.png   sliding contacts (|F_t| >= F_n tan phi) away from the plate bands

The stages are the injection snapshots P = 0 (<stem>-start.h5), steady creep
(<stem>-creep-<kPa>kPa.h5) and accelerated slip (<stem>-rupture.h5): give the three
files, or --stem for gouge-inject's output stem (runs/demo/inject). The slice and the
plate bands are gouge-post's: a slab normal to z, [post] slice_thickness_diameters mean
diameters thick (15), centred at slice_center_z (the middle of the cell when negative),
holding the particles whose centre and the contacts whose branch midpoint lie in it;
sliding contacts closer to a plate than plate_exclusion (2 mean diameters when
negative), or touching a glued particle or a plate, are left out. phi is [material]
friction_angle_rad. All are read from the config recorded in the first checkpoint.
"""
import glob
import os
import re

import gouge_figures as gf
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize
from matplotlib.patches import Rectangle

SLICE_DPI = 120  # three panels side by side: 1700 px wide
STAGE_TITLES = ("P = 0 (injection start)", "steady creep", "accelerated slip")


def stage_files(args):
    if args.files:
        if len(args.files) != 3:
            raise gf.FigureError("give three checkpoints (start, creep, rupture) or --stem")
        return args.files
    if not args.stem:
        raise gf.FigureError("give three checkpoints (start, creep, rupture) or --stem")
    start, rupture = args.stem + "-start.h5", args.stem + "-rupture.h5"
    if args.creep_kpa is not None:
        creep = f"{args.stem}-creep-{args.creep_kpa:g}kPa.h5"
    else:
        found = sorted(
            glob.glob(glob.escape(args.stem) + "-creep-*kPa.h5"),
            key=lambda p: float(re.search(r"-creep-([0-9.eE+-]+)kPa\.h5$", p).group(1)),
        )
        creep = found[0] if found else args.stem + "-creep-<kPa>kPa.h5"
    return [start, creep, rupture]


class SliceStage:
    """One checkpoint with its slice: particles far to near, contacts in the slab."""

    def __init__(self, cp, thickness, center_z):
        self.cp = cp
        lz = cp.cell[2]
        self.center = 0.5 * lz if center_z < 0 else center_z % lz
        self.thickness = thickness

        def offset(z):
            d = z - self.center
            return d - lz * np.rint(d / lz)

        self.offset = offset
        inside = np.abs(offset(cp.position[:, 2])) <= 0.5 * thickness
        p = np.nonzero(inside)[0]
        self.particles = p[np.argsort(offset(cp.position[p, 2]), kind="stable")]  # far to near
        k, a, b = cp.branches()
        keep = np.abs(offset(0.5 * (a[:, 2] + b[:, 2]))) <= 0.5 * thickness
        self.contacts, self.frm, self.to = k[keep], a[keep], b[keep]


def draw_particles(ax, st, colors, edge=(0, 0, 0, 0.35)):
    """Particles of the slice as circles (mm), with the periodic images that show in x."""
    cp, lx = st.cp, st.cp.cell[0]
    xy, size, col = [], [], []
    for n, p in enumerate(st.particles):
        x, y, r = cp.position[p, 0], cp.position[p, 1], cp.radius[p]
        for shift in (-lx, 0.0, lx):
            if x + shift + r >= 0 and x + shift - r <= lx:
                xy.append(((x + shift) * gf.MM, y * gf.MM))
                size.append(2 * r * gf.MM)
                col.append(colors[n])
    if not xy:
        return
    ax.add_collection(
        EllipseCollection(
            size, size, np.zeros(len(size)), units="xy", offsets=xy, offset_transform=ax.transData,
            facecolors=col, edgecolors=edge, linewidths=0.3,
        )
    )


def frame(ax, st, title):
    """Equal x-y scales, the cell width, the layer and its plates as dark bands."""
    cp = st.cp
    lx = cp.cell[0] * gf.MM
    yb, yt = cp.plate_y * gf.MM
    pad = 0.04 * (yt - yb)
    ax.set_xlim(0, lx)
    ax.set_ylim(yb - pad, yt + pad)
    ax.set_aspect("equal")
    for y0, y1 in ((yb - pad, yb), (yt, yt + pad)):
        ax.add_patch(Rectangle((0, y0), lx, y1 - y0, color=(0.35, 0.35, 0.38), zorder=3))
    ax.set_xlabel("x [mm]")
    ax.set_title(title, fontsize=9)


def slice_note(st):
    lz = st.cp.cell[2]
    if st.thickness >= lz:
        return (f"slice = the whole cell (its thickness {st.thickness * gf.MM:.3g} mm >= the cell's "
                f"{lz * gf.MM:.3g} mm along z), seen along z, nearer particles on top")
    return (f"slice |z - {st.center * gf.MM:.3g} mm| <= {0.5 * st.thickness * gf.MM:.3g} mm, "
            "seen along z (nearer particles on top)")


def figure(stages, suptitle):
    n = len(stages)
    cp = stages[0].cp
    aspect = (cp.plate_y[1] - cp.plate_y[0]) * 1.08 / cp.cell[0]
    w = 4.2
    fig, axes = plt.subplots(1, n, figsize=(w * n + 1.4, w * aspect + 1.6), sharey=True,
                             constrained_layout=True)
    axes[0].set_ylabel("y [mm]")
    fig.suptitle(suptitle, fontsize=11)
    fig.get_layout_engine().set(h_pad=0.08)
    return fig, axes


def rotation_figure(stages, titles, start, path, quiet):
    # Rotation about z since the injection start, matched by particle id.
    ref = dict(zip(start.id.tolist(), start.rotation[:, 2]))
    rot = []
    for st in stages:
        cp = st.cp
        r0 = np.array([ref.get(int(i), np.nan) for i in cp.id])
        rot.append(cp.rotation[:, 2] - r0)
    # The 98th percentile of |rotation| of free slice particles over all stages, so a few
    # spinning grains do not wash out the colours (gouge-post's choice); 0.01 rad if all still.
    vals = np.concatenate([np.abs(r[st.particles][st.cp.free()[st.particles]])
                           for r, st in zip(rot, stages)])
    vals = vals[np.isfinite(vals)]
    limit = np.percentile(vals, 98) if vals.size and np.percentile(vals, 98) > 0 else 0.01
    norm, cmap = Normalize(-limit, limit), plt.get_cmap("RdBu_r")
    fig, axes = figure(stages, "Particle rotation about z since the injection start "
                       "(counter-clockwise > 0; glued to a plate: grey)")
    for ax, st, r, title in zip(axes, stages, rot, titles):
        free = st.cp.free()
        colors = [cmap(norm(r[p])) if free[p] and np.isfinite(r[p]) else (0.6, 0.6, 0.6, 1)
                  for p in st.particles]
        draw_particles(ax, st, colors)
        frame(ax, st, title)
        if st.cp is start:
            ax.text(0.5, 0.5, "reference state:\nrotation 0 by definition", transform=ax.transAxes,
                    ha="center", va="center", fontsize=9, zorder=4,
                    bbox=dict(facecolor="white", alpha=0.8, edgecolor="none"))
    fig.colorbar(plt.cm.ScalarMappable(norm, cmap), ax=axes, shrink=0.8,
                 label="rotation about z since start [rad]")
    fig.supxlabel(slice_note(stages[0]), fontsize=8, color="0.3")
    gf.save(fig, path, quiet, SLICE_DPI)


def force_figure(stages, titles, path, quiet):
    # One scale for all stages: [min, max] of F_n over every particle-particle contact.
    # F_n / F_max with F_max the largest particle-particle normal force of the three stages.
    fn = np.concatenate([st.cp.normal_force[st.cp.cj >= 0] for st in stages])
    f_max = fn.max() if fn.size and fn.max() > 0 else 1.0
    norm, cmap = Normalize(0, 1), plt.get_cmap("inferno_r")
    fig, axes = figure(stages, "Normal-force network (particle-particle contacts; colour and "
                       "width on one scale for the three stages)")
    for ax, st, title in zip(axes, stages, titles):
        draw_particles(ax, st, [(0.94, 0.94, 0.94, 1)] * len(st.particles), edge=(0, 0, 0, 0.2))
        f = st.cp.normal_force[st.contacts] / f_max
        order = np.argsort(f, kind="stable")  # strong chains on top
        lx = st.cp.cell[0]
        segs, widths, cols = [], [], []
        for k in order:
            t = norm(f[k])
            for shift in (-lx, 0.0, lx):
                xa, xb = st.frm[k, 0] + shift, st.to[k, 0] + shift
                if max(xa, xb) < 0 or min(xa, xb) > lx:
                    continue
                segs.append([(xa * gf.MM, st.frm[k, 1] * gf.MM), (xb * gf.MM, st.to[k, 1] * gf.MM)])
                widths.append(0.3 + 3.2 * t)
                cols.append(cmap(t))
        ax.add_collection(LineCollection(segs, linewidths=widths, colors=cols, capstyle="round"))
        frame(ax, st, f"{title}\n{len(st.contacts)} contacts in the slice")
    fig.colorbar(plt.cm.ScalarMappable(norm, cmap), ax=axes, shrink=0.8, 
                 label=f"F_n / F_max [1]   (F_max = {f_max:.3g} N, all three stages)")
    fig.supxlabel(slice_note(stages[0]), fontsize=8, color="0.3")
    gf.save(fig, path, quiet, SLICE_DPI)


def sliding_figure(stages, titles, tan_phi, exclusion, path, quiet):
    fig, axes = figure(stages, f"Sliding contacts (|F_t| >= F_n tan phi, tan phi = {tan_phi:.3f}), "
                       "plate bands left out")
    for ax, st, title in zip(axes, stages, titles):
        cp = st.cp
        draw_particles(ax, st, [(0.92, 0.92, 0.92, 1)] * len(st.particles), edge=(0, 0, 0, 0.2))
        k = st.contacts
        ft = np.linalg.norm(cp.shear_force[k], axis=1)
        fn = cp.normal_force[k]
        mid = 0.5 * (st.frm + st.to)
        yb, yt = cp.plate_y
        free = cp.free()
        sliding = ((ft >= fn * tan_phi * (1 - 1e-9)) & (fn > 0) & free[cp.ci[k]] & free[cp.cj[k]]
                   & (np.minimum(mid[:, 1] - yb, yt - mid[:, 1]) >= exclusion))
        m = mid[sliding]
        x = np.mod(m[:, 0], cp.cell[0])
        for y0, y1 in ((yb, yb + exclusion), (yt - exclusion, yt)):
            ax.add_patch(Rectangle((0, y0 * gf.MM), cp.cell[0] * gf.MM, (y1 - y0) * gf.MM,
                                   color=(0.55, 0.7, 0.95), alpha=0.35, zorder=2, lw=0))
        ax.scatter(x * gf.MM, m[:, 1] * gf.MM, s=9, c=[(0.8, 0.05, 0.05)], zorder=4, lw=0)
        frame(ax, st, f"{title}\n{int(sliding.sum())} sliding of {len(k)} contacts in the slice")
    fig.supxlabel(slice_note(stages[0]) + f"; blue bands: {exclusion * gf.MM:.3g} mm next to the "
                  "plates, left out, as are contacts of glued particles", fontsize=8, color="0.3")
    gf.save(fig, path, quiet, SLICE_DPI)


def main():
    p = gf.parser(__doc__)
    p.add_argument("files", nargs="*", help="start, creep and rupture checkpoints")
    p.add_argument("--stem", help="gouge-inject's output stem: <stem>-start.h5, <stem>-creep-<kPa>kPa.h5, "
                   "<stem>-rupture.h5")
    p.add_argument("--creep-kpa", type=float, help="with --stem: the creep snapshot's pressure "
                   "(default: the lowest one present)")
    p.add_argument("--out", required=True, help="folder for the PNGs")
    p.add_argument("--thickness", type=float, help="slice thickness in mean diameters "
                   "(default: [post] slice_thickness_diameters, 15)")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    paths = stage_files(args)
    cps = [gf.Checkpoint(path, stage="inject") for path in paths]
    cfg = cps[0]
    d_mean = 2 * cfg.radius.mean()
    thickness = (args.thickness if args.thickness is not None
                 else cfg.setting("post", "slice_thickness_diameters", 15.0)) * d_mean
    center = cfg.setting("post", "slice_center_z", -1.0)
    exclusion = cfg.setting("post", "plate_exclusion", -1.0)
    exclusion = exclusion if exclusion >= 0 else 2 * d_mean
    tan_phi = np.tan(cfg.setting("material", "friction_angle_rad", 0.5236))
    stages = [SliceStage(cp, thickness, center) for cp in cps]
    titles = [f"{t}\n{cp.label(cps[0].time)}" for t, cp in zip(STAGE_TITLES, cps)]
    out = [gf.output_path(args.out, f) for f in ("slice-rotation.png", "slice-forces.png",
                                                  "slice-sliding.png")]
    rotation_figure(stages, titles, cps[0], out[0], args.quiet)
    force_figure(stages, titles, out[1], args.quiet)
    sliding_figure(stages, titles, tan_phi, exclusion, out[2], args.quiet)


if __name__ == "__main__":
    gf.run(main)
