#!/usr/bin/python3
"""The critical pressure of a study against the Coulomb prediction, with error bars.

Reads one or more gouge-sweep output folders (every DIR/inject-*/ instance that finished: its
config.toml, inject.h5, inject.csv, and the upstream shear.h5 its job.json names) and
groups the injections by shear-stress ratio r, by whether they relaxed before the pressure
steps ([inject] relax_max_steps > 0) and by [inject] fluid_model ("pfv" or "drained"). Per group, over the seeds, mean ± sd of:
  - P_c, the rupture trigger's imposed pressure (slip velocity > rupture_slip_velocity);
  - the imposed pressure where the slip velocity first passes 0.05 and 0.2 m/s;
  - P_onset, the interpolated mean pore pressure where the slip velocity leaves the creep
    trend by 10x (the onset_pore_pressure attribute);
  - the Coulomb prediction sigma_n (1 - r), with sigma_n the servo's target, and the same
    with the measured values: <sigma_n> - r tau_ss / mu_ss, <sigma_n> the mean total
    normal stress over the pressure phase, mu_ss and tau_ss the shear's;
  - tau / sigma'_n at the onset row against mu_ss (the friction the layer slips at);
  - the start: the largest undershoot of tau below its target and the fastest backward
    plate velocity in the first pressure level (a servo running the plate back while the
    pressure steps begin).
Writes --table (CSV), prints it as a Markdown table, and draws --out (P_c and P_onset
against r, the Coulomb line).
"""
import csv
import glob
import json
import math
import os
import tomllib

import gouge_figures as gf
import matplotlib.pyplot as plt
import numpy as np


def stats(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    if not xs:
        return len(xs), math.nan, math.nan
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else math.nan
    return len(xs), m, sd


def instance(folder):
    """One finished injection: its settings and measures, or None when not finished."""
    h5, csvp = os.path.join(folder, "inject.h5"), os.path.join(folder, "inject.csv")
    if not os.path.exists(h5):
        return None
    with open(os.path.join(folder, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    with open(os.path.join(folder, "job.json")) as f:
        shear = gf.root_attributes(os.path.normpath(os.path.join(folder, json.load(f)["input"])))
    a = gf.root_attributes(h5)
    with open(os.path.join(folder, "status.json")) as f:
        status = json.load(f)
    s = gf.Series(csvp)
    inj = cfg.get("inject", {})
    r = float(inj.get("shear_stress_ratio", 0.8))
    sigma_t = float(cfg.get("compact", {}).get("normal_stress", 5e6))
    start = s.pressure_start_row()
    ph = slice(start + 1, None)  # the pressure phase's rows
    sigma = s["normal_stress"][ph]
    tau_t = float(a["shear_stress_target"])
    level_steps = int(inj.get("steps_per_pressure_step", 3000))
    first_level = s["step"][ph] - s["step"][start] <= level_steps
    onset = a.get("onset_time")
    friction_at_onset = None
    if onset is not None:
        t_on = float(a["pressure_start_time"]) + onset if "pressure_start_time" in a else None
        if t_on is not None:
            k = int(np.searchsorted(s["time"], t_on))
            if k < len(s["time"]):
                friction_at_onset = float(s["friction"][k])
    mu, tau_ss = float(shear["mu_ss"]), float(shear["tau_ss"])
    return {
        "ratio": r,
        "relax_max_steps": int(inj.get("relax_max_steps", 100000)),
        "fluid_model": str(inj.get("fluid_model", "pfv")),
        "seed": int(cfg.get("sample", {}).get("seed", 0)),
        "P_c": a.get("critical_pressure"),
        "P_onset": a.get("onset_pore_pressure"),
        "P_v005": a.get("critical_pressure_at_v0.05"),
        "P_v02": a.get("critical_pressure_at_v0.2"),
        "coulomb": sigma_t * (1 - r),
        "coulomb_measured": float(np.mean(sigma)) - r * tau_ss / mu,
        "sigma_n_bias": float(np.mean(sigma)) / sigma_t - 1,
        "mu_ss": mu,
        "friction_at_onset": friction_at_onset,
        "start_tau_undershoot": float(np.min(s["shear_stress"][ph][first_level])) / tau_t - 1,
        "start_min_velocity": float(np.min(s["slip_velocity"][ph][first_level])),
        "relaxation_steps": a.get("relaxation_steps", 0),
        "pressure_spread": float(np.mean(s["max_pore_pressure"][ph] - s["min_pore_pressure"][ph])),
        "wall_s": status.get("wall_s"),
    }


COLUMNS = [("P_c", 1e-6), ("P_v005", 1e-6), ("P_v02", 1e-6), ("P_onset", 1e-6), ("coulomb", 1e-6), ("coulomb_measured", 1e-6),
           ("mu_ss", 1), ("friction_at_onset", 1), ("sigma_n_bias", 1),
           ("start_tau_undershoot", 1), ("start_min_velocity", 1), ("relaxation_steps", 1),
           ("pressure_spread", 1e-6), ("wall_s", 1)]


def main():
    p = gf.parser(__doc__)
    p.add_argument("folder", nargs="+",
                   help="gouge-sweep output folders (DIR of 'gouge-sweep run SPEC --out DIR')")
    p.add_argument("--out", required=True, help="the PNG to write")
    p.add_argument("--table", help="the CSV of per-group means and sds to write")
    p.add_argument("--title", help="the figure's title (default: the folder's name)")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    folders = []
    for top in args.folder:
        found = sorted(f for f in glob.glob(os.path.join(top, "inject-*")) if os.path.isdir(f))
        if not found:
            raise gf.FigureError(f"{top}: no inject-* instance folders (not a sweep's output?)")
        folders += found
    runs = [x for x in (instance(f) for f in folders) if x is not None]
    if not runs:
        raise gf.FigureError(f"{args.folder[0]}: no finished injection (no inject-*/inject.h5)")
    groups = {}
    for x in runs:
        groups.setdefault((x["fluid_model"], x["relax_max_steps"] > 0, x["ratio"]), []).append(x)

    header = ["fluid_model", "relaxation", "ratio", "n"] + [f"{c}_{w}" for c, _ in COLUMNS for w in ("mean", "sd")]
    table = []
    for (model, relax, r), xs in sorted(groups.items()):
        row = [model, int(relax), r, len(xs)]
        for c, _ in COLUMNS:
            _, m, sd = stats([x[c] for x in xs])
            row += [m, sd]
        table.append(row)
    if args.table:
        with open(args.table + ".tmp", "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(header)
            w.writerows(table)
        os.replace(args.table + ".tmp", args.table)
        if not args.quiet:
            print(f"critical_pressure.py: wrote {args.table}")

    def cell(row, c, scale, fmt):
        m, sd = row[header.index(c + "_mean")], row[header.index(c + "_sd")]
        if math.isnan(m):
            return "–"
        return (fmt % (m * scale)) + ("" if math.isnan(sd) else
                                      " ± " + fmt.replace("+", "") % (sd * scale))

    print("| fluid | relaxation | r | n | P_c trigger (MPa) | at 0.05 m/s | at 0.2 m/s | P onset (MPa) | Coulomb σ_n(1−r) | "
          "Coulomb, measured σ_n, μ_ss | onset vs Coulomb | μ_ss | τ/σ'_n at onset | "
          "σ_n bias | τ undershoot at start | min plate v at start (m/s) | "
          "pore-pressure spread (MPa) | wall (s) |")
    print("|" + "---|" * 18)
    for row in table:
        model, relax, r = row[0], row[1], row[2]
        on, co = row[header.index("P_onset_mean")], row[header.index("coulomb_mean")]
        print(f"| {model} | {'on' if relax else 'off'} | {r:g} | {row[3]} | {cell(row, 'P_c', 1e-6, '%.3f')} | "
              f"{cell(row, 'P_v005', 1e-6, '%.2f')} | {cell(row, 'P_v02', 1e-6, '%.2f')} | "
              f"{cell(row, 'P_onset', 1e-6, '%.3f')} | {co * 1e-6:.3f} | "
              f"{cell(row, 'coulomb_measured', 1e-6, '%.3f')} | {100 * (on / co - 1):+.1f}% | "
              f"{cell(row, 'mu_ss', 1, '%.3f')} | {cell(row, 'friction_at_onset', 1, '%.3f')} | "
              f"{cell(row, 'sigma_n_bias', 100, '%+.2f')}% | "
              f"{cell(row, 'start_tau_undershoot', 100, '%+.1f')}% | "
              f"{cell(row, 'start_min_velocity', 1, '%.3f')} | "
              f"{cell(row, 'pressure_spread', 1e-6, '%.3f')} | {cell(row, 'wall_s', 1, '%.0f')} |")

    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    kinds = sorted({k[:2] for k in groups})
    shift = {v: 0.008 * (i - (len(kinds) - 1) / 2) for i, v in enumerate(kinds)}
    colours = {("pfv", True): "tab:blue", ("pfv", False): "tab:red",
               ("drained", True): "tab:green", ("drained", False): "tab:olive"}
    for kind in kinds:
        model, relax = kind
        name = ("DEM-PFV" if model == "pfv" else "drained limit") + (
            "" if relax else ", no relaxation")
        for q, marker, fill in (("P_c", "s", "none"), ("P_onset", "o", None)):
            pts = [(r, *stats([x[q] for x in xs])[1:]) for (m, rl, r), xs in sorted(groups.items())
                   if (m, rl) == kind]
            xs_ = [r + shift[kind] + (0.002 if q == "P_c" else -0.002) for r, _, _ in pts]
            label = f"{name}: {'P_c (trigger, 0.1 m/s)' if q == 'P_c' else 'P onset (10 x creep)'}"
            ax.errorbar(xs_, [m * 1e-6 for _, m, _ in pts],
                        yerr=[0 if math.isnan(sd) else sd * 1e-6 for _, _, sd in pts],
                        fmt=marker + ("-" if q == "P_onset" else ":"), capsize=3,
                        mfc=fill, label=label,
                        color=colours.get(kind, "k"), alpha=1 if q == "P_onset" else 0.7)
    rs = np.linspace(min(k[2] for k in groups) - 0.05, 1.0, 20)
    sigma_t = runs[0]["coulomb"] / (1 - runs[0]["ratio"])
    ax.plot(rs, sigma_t * (1 - rs) * 1e-6, "k--", lw=1, label=f"Coulomb σ_n (1 − r), σ_n = {sigma_t * 1e-6:g} MPa")
    ax.set_xlabel("r = τ / τ_ss ([inject] shear_stress_ratio)")
    ax.set_ylabel("pore pressure at slip [MPa]")
    n_seeds = len({x["seed"] for x in runs})
    ax.set_title(args.title or f"{', '.join(os.path.basename(os.path.normpath(f)) for f in args.folder)}: "
                 f"{len(runs)} injections, {n_seeds} seeds, mean ± sd", fontsize=10)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    gf.save(fig, args.out, args.quiet)


if __name__ == "__main__":
    gf.run(main)
