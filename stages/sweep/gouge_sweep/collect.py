"""collect: DIR/results.csv (one row per point: the axes, sample.seed, the collected root
attributes of the checkpoints, steps and wall time per stage), DIR/summary.csv (per axis
value: n, mean, sd of each collected attribute) and DIR/results.png."""
import csv
import json
import math
import os
import tomllib

from . import dag

RATIO = "inject.shear_stress_ratio"


def _attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        out = {}
        for k, v in f.attrs.items():
            if hasattr(v, "item"):
                v = v.item()
            if isinstance(v, bytes):
                v = v.decode()
            out[k] = v
        return out


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)  # the shortest text that reads back to the same double
    return str(v)


def rows(spec, out, chains):
    """The table: a header and one list of values per point (None where missing)."""
    header = list(spec.axes) + ["sample.seed"] + list(spec.collect)
    header += [f"{s}_steps" for s in spec.stages if s != "generate"]
    header += [f"{s}_wall_s" for s in spec.stages]
    table = []
    cache = {}
    missing = 0
    for p, chain in zip(spec.points, chains):
        attrs = {}
        for inst in chain:
            if inst.name not in cache:
                done = dag.state(out, inst) == "done"
                cache[inst.name] = (_attrs(inst.checkpoint(out)) if done else None,
                                    dag.read_status(out, inst).get("wall_s") if done else None)
            attrs[inst.stage] = cache[inst.name]
        if any(a is None for a, _ in attrs.values()):
            missing += 1
        row = [p.values[k] for k in spec.axes] + [p.seed]
        for name in spec.collect:
            stage, _, attr = name.rpartition(".")
            look = [stage] if stage else list(reversed(spec.stages))
            row.append(next((attrs[s][0][attr] for s in look
                             if attrs[s][0] is not None and attr in attrs[s][0]), None))
        for s, up in zip(spec.stages[1:], spec.stages):
            a, b = attrs[s][0], attrs[up][0]
            row.append(int(a["step"]) - int(b["step"]) if a is not None and b is not None
                       else None)
        row += [attrs[s][1] for s in spec.stages]
        table.append(row)
    return header, table, missing


def _stats(xs):
    xs = [x for x in xs if isinstance(x, (int, float)) and not isinstance(x, bool)]
    n = len(xs)
    if n == 0:
        return 0, None, None
    mean = math.fsum(xs) / n
    sd = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1)) if n > 1 else None
    return n, mean, sd


def summary(spec, header, table):
    """Long form: axis, value, quantity, n, mean, sd (sample sd, n - 1)."""
    out = []
    axes = list(spec.axes) or [None]
    for axis in axes:
        values = []
        for row in table:
            v = row[header.index(axis)] if axis else "all"
            if v not in values:
                values.append(v)
        for v in values:
            sel = [r for r in table if (r[header.index(axis)] if axis else "all") == v]
            for q in spec.collect:
                n, mean, sd = _stats([r[header.index(q)] for r in sel])
                out.append([axis or "", v, q, n, mean, sd])
    return ["axis", "value", "quantity", "n", "mean", "sd"], out


def _write_csv(path, header, table):
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in table:
            w.writerow([_cell(v) for v in r])
    os.replace(path + ".tmp", path)


def _normal_stress(out, chains):
    """sigma_n, the normal stress the plates hold: [compact] normal_stress of the scene."""
    for chain in chains:
        with open(os.path.join(chain[-1].dir(out), "config.toml"), "rb") as f:
            cfg = tomllib.load(f)
        return cfg.get("compact", {}).get("normal_stress", 5e6)  # its default in SceneConfig
    return None


def figure(spec, out, header, table, chains, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not spec.axes or not spec.collect:
        return None
    if RATIO in spec.axes and "critical_pressure" in spec.collect:
        x_key, quantities = RATIO, ["critical_pressure"]
    else:
        x_key, quantities = next(iter(spec.axes)), spec.collect[:6]
    others = [k for k in spec.axes if k != x_key]
    xi = header.index(x_key)
    fig, axs = plt.subplots(1, len(quantities), figsize=(5.2 * len(quantities), 4.2),
                            squeeze=False)
    for ax, q in zip(axs[0], quantities):
        qi = header.index(q)
        series = {}
        for r in table:
            series.setdefault(tuple(r[header.index(k)] for k in others), []).append(r)
        for key, rs in series.items():
            label = ", ".join(f"{k} = {v}" for k, v in zip(others, key)) or None
            xs = sorted({r[xi] for r in rs}, key=lambda v: (str(type(v)), v))
            pos = xs if all(isinstance(v, (int, float)) for v in xs) else list(range(len(xs)))
            stats = [_stats([r[qi] for r in rs if r[xi] == x]) for x in xs]
            ok = [(p, m, sd or 0.0) for p, (n, m, sd) in zip(pos, stats) if n]
            raw = [(pos[xs.index(r[xi])], r[qi]) for r in rs if isinstance(r[qi], (int, float))]
            if raw:
                ax.plot([a for a, _ in raw], [b for _, b in raw], ".", color="0.6", ms=4)
            if ok:
                ax.errorbar([a for a, _, _ in ok], [b for _, b, _ in ok],
                            yerr=[c for _, _, c in ok], fmt="o-", capsize=4,
                            label=(label or "mean ± sd") + f" (n = {stats[0][0]} per value)")
            if pos is not xs:
                ax.set_xticks(pos, [str(v) for v in xs])
        if x_key == RATIO and q == "critical_pressure":
            sn = _normal_stress(out, chains)
            lo = max(0.0, min(r[xi] for r in table) - 0.1)
            ax.plot([lo, 1.0], [sn * (1 - lo), 0.0], "k--", lw=1,
                    label=f"Coulomb: σ_n (1 − r), σ_n = {sn:.3g} Pa")
            ax.set_xlabel("r = τ / τ_ss ([inject] shear_stress_ratio)")
            ax.set_ylabel("critical pressure P_c (Pa, imposed at the bottom plate)")
            ax.set_ylim(bottom=0)
        else:
            ax.set_xlabel(x_key)
            ax.set_ylabel(q)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{os.path.basename(spec.path)}: {len(table)} points", fontsize=10)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)
    return path


def collect(spec, out, chains):
    header, table, missing = rows(spec, out, chains)
    _write_csv(os.path.join(out, "results.csv"), header, table)
    sh, st = summary(spec, header, table)
    _write_csv(os.path.join(out, "summary.csv"), sh, st)
    fig = figure(spec, out, header, table, chains, os.path.join(out, "results.png"))
    with open(os.path.join(out, ".sweep", "points.json"), "w") as f:
        json.dump([{"values": p.values, "seed": p.seed, "instances": [i.name for i in c]}
                   for p, c in zip(spec.points, chains)], f, indent=1)
    return header, table, missing, fig
