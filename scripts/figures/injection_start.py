#!/usr/bin/python3
"""The start of injections, side by side: how the shear stress is brought from the sheared
steady state down to the test's target, and how the top plate moves meanwhile. One or more
gouge-inject CSVs, each with its checkpoint beside it (same stem, .h5) for the targets:
  - the top plate's slip velocity (row means; symmetric log scale: it runs back while tau
    drops, then creeps);
  - tau / tau_target - 1 (tau_target the checkpoint's shear_stress_target);
  - sigma_n / sigma_n,target - 1 ([compact] normal_stress of the run's config);
against the time since the pressure steps began (the relaxation, when there is one, is at
negative times), up to --levels pressure levels after it.
"""
import gouge_figures as gf
import matplotlib.pyplot as plt
import numpy as np


def target(checkpoint_path, name):
    import h5py

    gf.require_file(checkpoint_path)
    with h5py.File(checkpoint_path, "r") as f:
        if name not in f.attrs:
            raise gf.FigureError(f"{checkpoint_path}: no root attribute '{name}'")
        return float(f.attrs[name])


def main():
    p = gf.parser(__doc__)
    p.add_argument("csv", nargs="+", help="gouge-inject time series (inject.csv), .h5 beside each")
    p.add_argument("--labels", nargs="*", help="a legend label per CSV (default: the file stems)")
    p.add_argument("--levels", type=float, default=3, help="pressure levels shown after the start")
    p.add_argument("--out", required=True, help="the PNG to write")
    p.add_argument("--title", default="The start of the injection", help="the figure's title")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    labels = args.labels or [gf.stem(c) for c in args.csv]
    if len(labels) != len(args.csv):
        raise gf.FigureError(f"--labels: {len(labels)} labels for {len(args.csv)} CSVs")

    fig, ax = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True, constrained_layout=True)
    fig.suptitle(args.title, fontsize=11)
    t_end = 0
    for path, label in zip(args.csv, labels):
        s = gf.Series(path)
        s.require("time", "imposed_pressure", "shear_stress", "normal_stress", "slip_velocity")
        h5 = path[: -len(".csv")] + ".h5" if path.endswith(".csv") else path + ".h5"
        ck = gf.Checkpoint(h5, stage="inject")
        tau_t = target(h5, "shear_stress_target")
        sigma_t = float(ck.setting("compact", "normal_stress", 5e6))
        start = s.pressure_start_row()
        t = (s["time"] - s["time"][start]) * 1e3  # ms
        steps = float(ck.setting("inject", "steps_per_pressure_step", 3000))
        level_ms = steps * (s["time"][-1] - s["time"][0]) / max(s["step"][-1] - s["step"][0], 1)
        t_end = max(t_end, args.levels * level_ms * 1e3)
        line = ax[0].plot(t, s["slip_velocity"], marker=".", ms=4, lw=1.0, label=label)[0]
        ax[1].plot(t, s["shear_stress"] / tau_t - 1, marker=".", ms=4, lw=1.0, color=line.get_color())
        ax[2].plot(t, s["normal_stress"] / sigma_t - 1, marker=".", ms=4, lw=1.0,
                   color=line.get_color())
    ax[0].set_yscale("symlog", linthresh=1e-4)
    ax[0].set_ylabel("top plate slip velocity [m/s]")
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel("tau / tau_target - 1")
    ax[2].set_ylabel("sigma_n / sigma_n,target - 1")
    ax[2].set_xlabel("time since the pressure steps began [ms]")
    for a in ax:
        a.axvline(0, color="0.4", lw=0.8, ls="--")
        a.grid(alpha=0.3)
    for a in ax[1:]:
        a.axhspan(-1e-3, 1e-3, color="tab:green", alpha=0.15, lw=0)
    ax[0].set_xlim(right=t_end)
    gf.save(fig, args.out, args.quiet)


if __name__ == "__main__":
    gf.run(main)
