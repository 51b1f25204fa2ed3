#!/usr/bin/python3
"""gouge-study's figures from its study.csv: for each knob, each error against the run's
wall time, points labelled with the knob value (the reference run in orange). With
replicate shears (gouge-study --shear A B ...) each point is the mean over the replicates,
and the reference's standard deviation between them (<observable>_seed_sd) is drawn as a
dashed line: the chaotic scatter an error has to stand out from. Writes <knob>.png into
--out (by default the CSV's folder, where study.md links them).

The errors are the observables named *_error, in the unit study.md shows them in
(column value_shown); AXIS_LABELS in this script gives each its label and unit.
"""
import csv
import os

import gouge_figures as gf
import matplotlib.pyplot as plt

AXIS_LABELS = {
    "friction_error": "friction error |mu - mu_ref| [1]",
    "porosity_error": "porosity error [1]",
    "critical_pressure_error": "trigger pressure error [kPa]",
    "onset_pore_pressure_error": "onset pore pressure error [kPa]",
    "pressure_history_error": "mean pore pressure error [kPa]",
}
COLUMNS = ("knob", "value", "reference", "wall_seconds", "observable", "value_shown")


def read_study(path):
    gf.require_file(path)
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise gf.FigureError(f"{path}: no data rows")
    for c in COLUMNS:
        if c not in rows[0]:
            raise gf.FigureError(f"{path}: no column '{c}'")
    knobs, scatter = {}, {}
    for r in rows:
        if r["observable"].endswith("_seed_sd") and r["reference"] == "1":
            try:
                sd = float(r["value_shown"])
            except ValueError:
                continue
            base = r["observable"][: -len("_seed_sd")]
            scatter.setdefault(r["knob"], {})[base + "_error"] = sd
        if not r["observable"].endswith("_error"):
            continue
        try:
            shown = float(r["value_shown"])
            wall = float(r["wall_seconds"])
        except ValueError:
            continue  # '—': not measured
        knobs.setdefault(r["knob"], {}).setdefault(r["observable"], []).append(
            (wall, shown, r["value"], r["reference"] == "1"))
    return knobs, scatter


def main():
    p = gf.parser(__doc__)
    p.add_argument("csv", help="gouge-study's study.csv")
    p.add_argument("--out", help="folder for the PNGs (default: the CSV's folder)")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    knobs, scatter = read_study(args.csv)
    out = args.out or os.path.dirname(os.path.abspath(args.csv))
    for knob, errors in knobs.items():
        path = gf.output_path(out, f"{knob}.png")
        fig, axes = plt.subplots(len(errors), 1, figsize=(7, 2.8 * len(errors) + 0.6),
                                 sharex=True, constrained_layout=True, squeeze=False)
        fig.suptitle(f"{knob}: error against wall time", fontsize=11)
        for ax, (key, points) in zip(axes[:, 0], errors.items()):
            for wall, shown, value, ref in points:
                ax.plot(wall, shown, "o", ms=7 if ref else 5,
                        color="tab:orange" if ref else "tab:blue", clip_on=False)
                ax.annotate(value + (" (ref)" if ref else ""), (wall, shown), xytext=(5, 4),
                            textcoords="offset points", fontsize=8)
            ax.set_ylabel(AXIS_LABELS.get(key, key), fontsize=9)
            top = max(shown for _, shown, _, _ in points)
            sd = scatter.get(knob, {}).get(key)
            if sd is not None:
                ax.axhline(sd, ls="--", color="tab:gray", lw=1)
                ax.annotate("sd of the reference between seeds", (0, sd), xytext=(4, 3),
                            textcoords="offset points", fontsize=8, color="tab:gray",
                            xycoords=("axes fraction", "data"))
                top = max(top, sd)
            ax.set_ylim(0, 1.25 * top if top > 0 else 1)
            ax.grid(alpha=0.3)
        wall_max = max(w for points in errors.values() for w, _, _, _ in points)
        axes[-1, 0].set_xlim(0, 1.2 * wall_max if wall_max > 0 else 1)
        axes[-1, 0].set_xlabel("wall time of one run [s]")
        gf.save(fig, path, args.quiet)


if __name__ == "__main__":
    gf.run(main)
