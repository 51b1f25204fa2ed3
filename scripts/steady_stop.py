#!/usr/bin/python3
"""Where gouge-shear's steady-state stop landed, for several shears, as a Markdown table:
the check that a stop does not select a phase of the friction's swings.

  scripts/steady_stop.py [LABEL=]SHEAR.h5 ... [--csv OUT.csv]

Each SHEAR.h5 is a gouge-shear output with its CSV beside it (same stem, .csv). Per run:
  - mu_ss and its standard deviation over the steady window (root attributes);
  - the friction of the last CSV row, the stop's row, and its deviation from mu_ss in
    window standard deviations (the root attribute stop_friction_deviation when the run
    has it, else computed from the row);
  - the window's friction trend (least-squares slope x window, the steady test's
    measure) at the last row and at the row before it: a stop on the first steady row
    is the row where |trend| first fell under [shear] steady_trend_tolerance;
  - the [shear] stop_band the run used ("-" for a run made before the key existed,
    which stopped on the first steady row).
The last lines count the stops above mu_ss and give the mean deviation.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import gouge_figures as gf  # noqa: E402


def window_trend(strain, friction, last, window):
    """The steady test's friction trend over the window that ends at row `last`."""
    start = strain[last] - window
    first = int(np.searchsorted(strain[: last + 1], start))
    g, mu = strain[first : last + 1], friction[first : last + 1]
    return float(np.polyfit(g, mu, 1)[0] * window) if len(g) > 1 else float("nan")


def stop_of(label, path):
    a = gf.root_attributes(path, stage="shear")
    for key in ("mu_ss", "mu_ss_std"):
        if key not in a:
            raise gf.FigureError(f"{path}: no root attribute '{key}'")
    s = gf.Series(os.path.splitext(path)[0] + ".csv")
    strain, friction = s["shear_strain"], s["friction"]
    shear = gf.run_config(path, str(a.get("config_toml", "")),
                          str(a.get("config_overrides", ""))).get("shear", {})
    window = shear.get("steady_window", 0.3)  # the key's default when the config omits it
    mu_ss, sd = float(a["mu_ss"]), float(a["mu_ss_std"])
    deviation = a.get("stop_friction_deviation")
    deviation = float(deviation) if deviation is not None else (friction[-1] - mu_ss) / sd
    # 0.25 is the key's default; a run without the attribute predates the key.
    band = shear.get("stop_band", 0.25) if "stop_friction_deviation" in a else None
    last = len(strain) - 1
    return {
        "run": label,
        "mu_ss": mu_ss,
        "mu_ss_std": sd,
        "mu_last": float(friction[-1]),
        "deviation_sd": deviation,
        "trend_before": window_trend(strain, friction, last - 1, window),
        "trend_at_stop": window_trend(strain, friction, last, window),
        "stop_strain": float(strain[-1]),
        "stop_band": band,
    }


def main():
    p = gf.parser(__doc__.split("\n\n")[0])
    p.add_argument("shears", nargs="+", help="[LABEL=]SHEAR.h5")
    p.add_argument("--csv", help="also write the table as CSV")
    args = p.parse_args()
    folder = lambda path: gf.stem(os.path.dirname(os.path.abspath(path)))  # noqa: E731
    rows = [stop_of(label, path) for label, path in gf.labelled_paths(args.shears, folder)]
    print("| run | mu_ss (std) | last row's mu | deviation [sd] | trend before / at the stop "
          "| stop strain | stop_band |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        band = "-" if r["stop_band"] is None else f"{r['stop_band']:g}"
        print(f"| {r['run']} | {r['mu_ss']:.3f} ({r['mu_ss_std']:.3f}) | {r['mu_last']:.3f} | "
              f"{r['deviation_sd']:+.2f} | {r['trend_before']:+.4f} / {r['trend_at_stop']:+.4f} | "
              f"{r['stop_strain']:.3f} | {band} |")
    d = np.array([r["deviation_sd"] for r in rows])
    print(f"\n{int((d > 0).sum())} of {len(d)} stops above mu_ss; mean deviation {d.mean():+.2f} sd "
          f"(standard error {d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else float('nan'):.2f})")
    gf.write_table_csv(args.csv, rows)


if __name__ == "__main__":
    gf.run(main)
