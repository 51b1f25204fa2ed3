#!/usr/bin/python3
"""The observables of several gouge-inject runs side by side, as a Markdown table: the
check that a faster setting (sub-cycling, a background remesh, another seed) leaves an
injection's physics within the scatter between seeds.

  scripts/injection_observables.py [LABEL=]INJECT.h5 ... [--csv OUT.csv]

Each INJECT.h5 is a gouge-inject output with its CSV beside it (same stem, .csv), and,
when present, its log (same stem, .log: the remesh count and the wall time are read from
its last lines). Per run, over the pressure phase up to the onset (the rows after the
relaxation whose time is before the onset; all the pressure rows if there is no onset):
  - P_c, the rupture trigger's imposed pressure, and P_onset, the interpolated mean pore
    pressure where the slip velocity leaves 10 x the creep (root attributes);
  - the creep velocity, the median of the completed levels' mean slip velocities
    (onset_creep_velocity);
  - the widest pore-pressure spread between cells, max(max_pore - min_pore);
  - the mean kinetic energy of the particles;
  - the wall time and the remeshes, from the log.
"""
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
import gouge_figures as gf  # noqa: E402


def observables(label, path):
    a = gf.root_attributes(path, stage="inject")
    s = gf.Series(os.path.splitext(path)[0] + ".csv")
    s.require("time", "max_pore_pressure", "min_pore_pressure", "kinetic_energy")
    start = s.pressure_start_row()
    t = s["time"]
    rows = np.arange(len(t)) > start if start > 0 else np.ones(len(t), bool)
    if "onset_time" in a and "pressure_start_time" in a:
        rows &= t <= float(a["pressure_start_time"]) + float(a["onset_time"])
    spread = s["max_pore_pressure"] - s["min_pore_pressure"]
    r = {
        "run": label,
        "P_c_MPa": a.get("critical_pressure", float("nan")) * 1e-6,
        "P_onset_MPa": a.get("onset_pore_pressure", float("nan")) * 1e-6,
        "creep_velocity_m_s": a.get("onset_creep_velocity", float("nan")),
        "max_spread_kPa": float(spread[rows].max()) * 1e-3 if rows.any() else float("nan"),
        "mean_kinetic_energy_J": float(s["kinetic_energy"][rows].mean()) if rows.any()
        else float("nan"),
        "wall": "", "remeshes": "",
    }
    log = os.path.splitext(path)[0] + ".log"
    if os.path.isfile(log):
        text = open(log, encoding="utf-8", errors="replace").read()
        m = re.findall(r"wall (\d+m\d+s|\d+(?:\.\d+)?s)", text)
        r["wall"] = m[-1] if m else ""
        m = re.findall(r"fluid: (\d+) remeshes", text)
        r["remeshes"] = m[-1] if m else ""
    return r


def main():
    p = gf.parser(__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="[LABEL=]INJECT.h5")
    p.add_argument("--csv", help="also write the table as CSV")
    a = p.parse_args()
    table = [observables(label, path) for label, path in gf.labelled_paths(a.runs)]
    cols = list(table[0])
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for r in table:
        print("| " + " | ".join(("%.4g" % v) if isinstance(v, float) else str(v)
                                for v in r.values()) + " |")
    gf.write_table_csv(a.csv, table)


if __name__ == "__main__":
    gf.run(main)
