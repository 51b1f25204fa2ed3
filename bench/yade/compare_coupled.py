#!/usr/bin/python3
"""Coupled DEM-PFV steps side by side with YADE over windows that hold remeshes (issue 26,
item 5): gouge's bench-step_costs and YADE's PeriodicFlowEngine (yade_pfv_window.py) on
the same checkpoint, config, time step and bulk modulus, alternated, and the ratios.

  bench/yade/compare_coupled.py CHECKPOINT.h5 [--config configs/paper.toml]
      [--window 300] [--interval 100] [--threads 1,2] [--repeat 2] [--lag 50]
      [--bin build/bin] [--logs DIR]

Each round runs, one program at a time, for each thread count T:
  gouge  bench-step_costs, the same algorithm as YADE's default: a fluid solve every step,
         the remesh in the step (remesh_lag 0), a remesh every INTERVAL steps and none by
         deformation;
  gouge  the same with its fastest validated settings: solve_interval 2 (the paper-size
         study: docs/study-paper) and the remesh built in the background (remesh_lag LAG);
  YADE   multithread = False, meshUpdateInterval = INTERVAL (the remesh in the step);
  YADE   multithread = True (the mesh and factor built in a background thread) with the
         one-line workaround yade_pfv_window.py's MT = 2 describes: YADE 2023.02a's
         PeriodicFlowEngine never clears updateTriangulation in its multithread branch, so
         as shipped every step after the first due remesh waits for a whole background
         build. The workaround gives a switch every INTERVAL steps to a mesh built from the
         positions of the previous switch (a lag of INTERVAL, in gouge's terms).
  YADE   multithread = True as shipped, in the first round only, stopped after
         --shipped-seconds of window: the figure that shows the defect.
The window's wall time over its steps is the figure compared (it includes the remeshes
it holds, counted and printed for each run). The dry step is each program's own (gouge's
bench-step_costs dry line; YADE with the flow engine dead), and the fluid share is the
coupled step less the dry one. OMP_WAIT_POLICY and OPENBLAS_NUM_THREADS are left as the
caller's shell has them (gouge sets one BLAS thread itself; YADE gets
OPENBLAS_NUM_THREADS=1 unless set). Prints a table per round, the medians over the
rounds, and RATIOS lines (YADE's time over gouge's: above 1 gouge is faster).
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import compare  # noqa: E402  run, grab, fields, load

HERE, ROOT = compare.HERE, compare.ROOT


def derived_config(binary, config, sets, path):
    """CONFIG with the `sets` overrides, in normal form (gouge-config), written to path."""
    cmd = [os.path.join(binary, "gouge-config"), "--config", config, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("compare_coupled: %s" % p.stderr.strip())
    with open(path, "w") as f:
        f.write(p.stdout)
    return path


def gouge_run(a, env, cfg, t, label):
    out = compare.run([os.path.join(a.bin, "bench-step_costs"), a.checkpoint, cfg,
                       str(a.window), str(t)], env, label)
    return {
        "dry_ms": compare.grab(r"^dry \(shear effects\) step: ([\d.]+) ms/step", out, "dry"),
        "coupled_ms": compare.grab(r"^coupled \(inject effects\) step: ([\d.]+) ms/step", out,
                                   "coupled"),
        "meshes": compare.grab(r"(\d+) remeshes \(\d+ by deformation\) in \d+ steps", out,
                               "remeshes"),
        "steps": a.window,
    }


def yade_run(a, env, t, mode, label, max_seconds=None):
    cmd = [a.yade, "-n", "-x", "-j%d" % t, os.path.join(HERE, "yade_pfv_window.py"),
           a.checkpoint, a.config, str(a.window), str(a.interval), mode]
    if max_seconds:
        cmd.append(str(max_seconds))
    out = compare.run(cmd, dict(env, OMP_NUM_THREADS=str(t)), label)
    f = compare.fields("YADE_PFV_WINDOW", out)
    return {"dry_ms": f["dem_ms"], "coupled_ms": f["mean_ms"], "meshes": f["meshes"],
            "steps": f["steps"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--config", default=os.path.join(ROOT, "configs", "paper.toml"))
    ap.add_argument("--window", type=int, default=300, help="coupled steps timed per run")
    ap.add_argument("--interval", type=int, default=100, help="steps between remeshes")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--repeat", type=int, default=2, help="rounds, alternated")
    ap.add_argument("--lag", type=int, default=50, help="gouge's remesh_lag when fastest")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--yade", default="yade")
    ap.add_argument("--logs", default=None, help="folder for the raw outputs (kept)")
    ap.add_argument("--shipped-seconds", type=float, default=60,
                    help="window seconds of YADE's multithread as shipped (0: not run)")
    a = ap.parse_args()
    a.checkpoint, a.config = os.path.abspath(a.checkpoint), os.path.abspath(a.config)
    for f in (a.checkpoint, a.config):
        if not os.path.isfile(f):
            sys.exit("compare_coupled: %s: no such file" % f)
    if shutil.which(a.yade) is None:
        sys.exit("compare_coupled: %s not found (make -C pipeline bench-deps installs YADE)"
                 % a.yade)
    if a.window < 2 * a.interval:
        sys.exit("compare_coupled: --window %d holds fewer than two remeshes at --interval %d"
                 % (a.window, a.interval))
    if not 0 < a.lag < a.interval:
        sys.exit("compare_coupled: --lag: between 1 and the interval - 1 (got %d)" % a.lag)
    counts = [int(t) for t in a.threads.split(",")]
    if any(t not in (1, 2) for t in counts) or a.repeat < 1:
        sys.exit("compare_coupled: --threads: 1 and/or 2; --repeat: at least 1")
    scratch = tempfile.mkdtemp(prefix="gouge-yade-coupled-")
    compare.LOGDIR = os.path.abspath(a.logs) if a.logs else scratch
    os.makedirs(compare.LOGDIR, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("OPENBLAS_NUM_THREADS", "1")

    common = ["fluid.remesh_interval=%d" % a.interval, "fluid.remesh_strain_tolerance=1e9"]
    same = derived_config(a.bin, a.config, common + ["fluid.remesh_lag=0",
                                                     "fluid.solve_interval=1"],
                          os.path.join(scratch, "same.toml"))
    best = derived_config(a.bin, a.config, common + ["fluid.remesh_lag=%d" % a.lag,
                                                     "fluid.solve_interval=2"],
                          os.path.join(scratch, "best.toml"))
    variants = [("gouge, solve every step, remesh in the step", "g_same"),
                ("gouge, solve_interval 2, remesh_lag %d" % a.lag, "g_best"),
                ("YADE, multithread False", "y_mt0"),
                ("YADE, multithread True, updateTriangulation reset", "y_mt2"),
                ("YADE, multithread True as shipped (first round, stopped early)", "y_mt1")]
    print("coupled windows: %s, config %s, %d steps, a remesh every %d, threads %s, "
          "OMP_WAIT_POLICY=%s, load %s" % (a.checkpoint, a.config, a.window, a.interval,
                                           a.threads, env.get("OMP_WAIT_POLICY", "(unset)"),
                                           compare.load()), flush=True)
    res = {(k, t): [] for _, k in variants for t in counts}
    for r in range(a.repeat):
        for t in counts:
            tag = "-t%d-r%d" % (t, r + 1)
            res[("g_same", t)].append(gouge_run(a, env, same, t, "gouge-same" + tag))
            res[("y_mt0", t)].append(yade_run(a, env, t, "0", "yade-mt0" + tag))
            res[("g_best", t)].append(gouge_run(a, env, best, t, "gouge-best" + tag))
            res[("y_mt2", t)].append(yade_run(a, env, t, "2", "yade-mt2" + tag))
            if r == 0 and a.shipped_seconds > 0:
                res[("y_mt1", t)].append(yade_run(a, env, t, "1", "yade-mt1" + tag,
                                                  a.shipped_seconds))
        print("  round %d done, load %s" % (r + 1, compare.load()), flush=True)

    med = {}
    print("\n=== coupled steps over %d-step windows, a remesh every %d steps (load %s) ===" %
          (a.window, a.interval, compare.load()))
    print("| setting | threads | coupled step, ms (each round) | median | dry step, ms | "
          "fluid share, ms | new meshes in the window |")
    print("|---|---|---|---|---|---|---|")
    for name, k in variants:
        for t in counts:
            rows = res[(k, t)]
            if not rows:
                continue
            c = statistics.median(x["coupled_ms"] for x in rows)
            d = statistics.median(x["dry_ms"] for x in rows)
            med[(k, t)] = (c, d)
            print("| %s | %d | %s | %.1f | %.2f | %.1f | %s |" % (
                name, t, ", ".join("%.1f" % x["coupled_ms"] for x in rows), c, d, c - d,
                ", ".join("%d in %d steps" % (x["meshes"], x["steps"]) for x in rows)))
    for t in counts:
        g, y = med[("g_same", t)], med[("y_mt0", t)]
        print("RATIOS threads=%d same_algorithm=%.2f dem=%.2f fluid=%.2f" %
              (t, y[0] / g[0], y[1] / g[1], (y[0] - y[1]) / (g[0] - g[1])))
    g_best = min((med[(k, t)][0], k, t) for k in ("g_same", "g_best") for t in counts)
    y_best = min((med[(k, t)][0], k, t) for k in ("y_mt0", "y_mt1", "y_mt2") for t in counts
                 if (k, t) in med)
    print("RATIOS best: gouge %.1f ms (%s, %d threads), YADE %.1f ms (%s, %d threads): %.2f" %
          (g_best[0], g_best[1], g_best[2], y_best[0], y_best[1], y_best[2],
           y_best[0] / g_best[0]))
    if not a.logs:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
