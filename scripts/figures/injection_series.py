#!/usr/bin/python3
"""The injection time series from gouge-inject's CSV, against the time since the
injection start (the start of the pressure steps; the relaxation before it is shaded, at
negative times): imposed and mean pore pressure; friction
(tau / sigma_n and tau / sigma'_n); slip; and the slip velocity on a log scale (creep
at 1e-4 m/s is invisible on a linear axis next to 1 m/s of slip). Rows where the top
plate runs backwards (negative slip velocity) are drawn as |v| with open markers.

Columns are read by name (time, imposed_pressure, mean_pore_pressure, shear_stress,
normal_stress, effective_normal_stress, slip, slip_velocity), so CSVs with extra
columns work. --snapshots marks the times of checkpoints (the injection snapshots).
"""
import gouge_figures as gf
import matplotlib.pyplot as plt
import numpy as np

COLUMNS = ("time", "imposed_pressure", "mean_pore_pressure", "shear_stress", "normal_stress",
           "effective_normal_stress", "slip", "slip_velocity")


def main():
    p = gf.parser(__doc__)
    p.add_argument("csv", help="gouge-inject's time series (inject.csv)")
    p.add_argument("--out", required=True, help="the PNG to write")
    p.add_argument("--snapshots", nargs="*", default=[], help="checkpoints whose times to mark")
    p.add_argument("--title", help="the figure's title (default: 'Injection: <CSV file stem>')")
    p.add_argument("--quiet", action="store_true", help="no line per file written")
    args = p.parse_args()
    s = gf.Series(args.csv)
    s.require(*COLUMNS)
    marks = [gf.Checkpoint(path, stage="inject") for path in args.snapshots]
    # The pressure steps start at the relaxation's last row (a "relaxing" column, newer
    # CSVs) or at the first row; the relaxation is drawn at negative times, shaded.
    start = s.pressure_start_row()
    t0 = s["time"][start]
    t = (s["time"] - t0) * 1e3  # ms

    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True, constrained_layout=True)
    fig.suptitle(args.title or f"Injection: {gf.stem(args.csv)}", fontsize=11)
    # A row reports the pressure the steps before it imposed: a staircase drawn 'steps-pre'.
    ax[0].plot(t, s["imposed_pressure"] * gf.MPA, drawstyle="steps-pre", color="k", lw=1.2,
               label="imposed (inlet)")
    ax[0].plot(t, s["mean_pore_pressure"] * gf.MPA, color="tab:blue", lw=1.2, marker=".", ms=3,
               label="mean pore pressure")
    ax[0].set_ylabel("pore pressure [MPa]")
    ax[0].legend(loc="lower right", fontsize=8)

    tau = s["shear_stress"]
    ax[1].plot(t, tau / s["normal_stress"], color="tab:red", lw=1.2, label="tau / sigma_n")
    ax[1].plot(t, tau / s["effective_normal_stress"], color="tab:purple", lw=1.2,
               label="tau / sigma'_n (effective)")
    ax[1].set_ylabel("friction [1]")
    ax[1].legend(loc="upper center", ncol=2, fontsize=8)

    ax[2].plot(t, s["slip"] * 1e6, color="tab:green", lw=1.2)
    ax[2].set_ylabel("slip [µm]")

    v = s["slip_velocity"]
    pos, neg = v > 0, v < 0
    ax[3].semilogy(t[pos], v[pos], color="tab:orange", marker="o", ms=3, lw=0, label="v > 0")
    if neg.any():
        ax[3].semilogy(t[neg], -v[neg], color="tab:orange", marker="o", ms=3, lw=0, mfc="none",
                       label="|v|, v < 0 (plate running back)")
    ax[3].semilogy(t[v != 0], np.abs(v[v != 0]), color="tab:orange", lw=0.6, alpha=0.5)
    ax[3].set_ylabel("|slip velocity| [m/s]")
    ax[3].set_xlabel("time since injection start [ms]")
    ax[3].legend(loc="lower right", fontsize=8)

    for m in marks:
        tm = (m.time - t0) * 1e3
        for a in ax:
            a.axvline(tm, color="0.5", lw=0.8, ls="--")
        ax[0].annotate(m.snapshot or m.name, (tm, 1), xycoords=("data", "axes fraction"),
                       xytext=(2, -10), textcoords="offset points", fontsize=7, color="0.35")
    for a in ax:
        a.grid(alpha=0.3)
        if start > 0:
            a.axvspan(t[0], 0, color="0.85", alpha=0.6, lw=0)
    if start > 0:
        ax[0].annotate("relaxation", (0.5 * t[0], 0.5), xycoords=("data", "axes fraction"),
                       ha="center", fontsize=8, color="0.35")
    gf.save(fig, args.out, args.quiet)


if __name__ == "__main__":
    gf.run(main)
