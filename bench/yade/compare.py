#!/usr/bin/python3
"""YADE side-by-side benchmark (issues 3, 4, 5): runs gouge's benchmarks and the YADE
scripts of this folder on the same checkpoint, one after the other on this machine, and
prints the ratios.

  bench/yade/compare.py CHECKPOINT.h5 [--config configs/paper.toml]
      [--threads 1,2] [--bin build/bin] [--dem-steps 300] [--repeat 1] [--fluid-steps 100]
      [--skip-fluid] [--logs DIR]

What runs (in this order, one program at a time, for each thread count T):
  1. gouge  bench-dem_shear CKPT CONFIG N        -> steps/s (it times 1 and 2 threads)
  2. YADE   yade_dem_shear.py CKPT CONFIG N      -> steps/s (yade -jT)
  3. gouge  bench-pfv CKPT M                     -> in-loop remesh, fluid step (1 and 2)
  4. gouge  gouge-inject --threads T, 10 then 10+M coupled steps on a scratch copy of
            CKPT: the coupled step (DEM + PFV, a solve every step, no remesh) from the
            difference of the two walls
  5. YADE   yade_pfv.py CKPT CONFIG M            -> remesh, fluid step, coupled step
With --repeat R, steps 1 and 2 run R times, alternated, and the report gives every run
and the medians (on a shared machine either program's rate can move by a third within
minutes). Ratios are gouge's speed over YADE's (above 1: gouge is faster). YADE is not part of the
test suite or CI: this is run by hand or by `make -C pipeline bench-yade`.
Every figure is wall-clock time on a shared machine: the report says the load average.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))

# Published / measured YADE 2023.02a figures on this kind of 2-core machine (the issues).
YADE_REFERENCE = {"dem_steps_per_s": 33.0, "remesh_s": 4.9, "fluid_ms": 57.0,
                  "coupled_steps_per_s": 10.0}


def run(cmd, env, label):
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    out = p.stdout
    log = os.path.join(LOGDIR, label + ".log")
    with open(log, "w") as f:
        f.write(out)
    if p.returncode != 0:
        sys.stdout.write(out[-3000:])
        sys.exit("compare: %s failed (exit %d), log %s" % (label, p.returncode, log))
    print("  (%.0f s, log %s)" % (time.time() - t0, log), flush=True)
    return out


def grab(pattern, text, what, group=1):
    m = re.search(pattern, text, re.M)
    if not m:
        sys.exit("compare: cannot find %s in the output (pattern %r)" % (what, pattern))
    return float(m.group(group))


def fields(line_tag, text):
    m = re.search(r"^%s (.*)$" % line_tag, text, re.M)
    if not m:
        sys.exit("compare: no %s line in the YADE output" % line_tag)
    return {k: float(v) for k, v in re.findall(r"(\w+)=([-+.\deE]+)", m.group(1))}


def threads_block(text, threads, label=None):
    """The lines of bench-pfv / bench-dem_shear that belong to `threads N:` (or to
    `threads N, LABEL:`, bench-pfv's blocks per solve precision)."""
    head = "threads %d:" % threads if label is None else "threads %d, %s:" % (threads, label)
    m = re.search(r"^%s.*?(?=^threads \d+|\Z)" % re.escape(head), text, re.M | re.S)
    if not m:
        sys.exit("compare: no '%s' block in the output" % head)
    return m.group(0)


def load():
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "?"


def main():
    global LOGDIR
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--config", default=os.path.join(ROOT, "configs", "paper.toml"))
    ap.add_argument("--threads", default="1,2", help="thread counts, comma-separated (1 or 2)")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--yade", default="yade")
    ap.add_argument("--dem-steps", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=1,
                    help="dry shear runs of each program, alternated (medians reported)")
    # gouge's coupled step is the difference of two runs (10 and 10 + N steps), whose
    # first fluid step factorizes (1-1.5 s, +-0.3 s from run to run): with N = 20 that
    # noise alone moved the step by 15 ms; 100 keeps it near 3 ms.
    ap.add_argument("--fluid-steps", type=int, default=100)
    ap.add_argument("--skip-fluid", action="store_true")
    ap.add_argument("--logs", default=None, help="folder for the raw outputs (kept)")
    a = ap.parse_args()
    ckpt, config = os.path.abspath(a.checkpoint), os.path.abspath(a.config)
    for f in (ckpt, config):
        if not os.path.isfile(f):
            sys.exit("compare: %s: no such file" % f)
    if shutil.which(a.yade) is None:
        sys.exit("compare: %s not found (make -C pipeline bench-deps installs YADE)" % a.yade)
    if a.repeat < 1:
        sys.exit("compare: --repeat: at least 1 (got %d)" % a.repeat)
    counts = [int(t) for t in a.threads.split(",")]
    if any(t not in (1, 2) for t in counts):
        sys.exit("compare: --threads: gouge's benchmarks measure 1 and 2 threads only")
    scratch = tempfile.mkdtemp(prefix="gouge-yade-")
    LOGDIR = os.path.abspath(a.logs) if a.logs else scratch
    os.makedirs(LOGDIR, exist_ok=True)
    env = dict(os.environ)
    # The same environment for both programs: one BLAS thread (as the Makefile), and
    # OpenMP threads that sleep rather than spin while they wait: on a machine where
    # another job holds a core, spinning threads wait for a descheduled partner at every
    # barrier (measured here: gouge's 2-thread shear step 14x slower with the default).
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    env.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    print("YADE side-by-side: %s, config %s, threads %s, OPENBLAS_NUM_THREADS=%s, "
          "OMP_WAIT_POLICY=%s, load %s" % (ckpt, config, a.threads, env["OPENBLAS_NUM_THREADS"],
                                           env["OMP_WAIT_POLICY"], load()), flush=True)
    res = {t: {} for t in counts}

    def yade(t):
        e = dict(env, OMP_NUM_THREADS=str(t))
        return [a.yade, "-n", "-x", "-j%d" % t], e

    # --- 1-2: dry shear step rate (bench-dem_shear times 1 and 2 threads) ---------------
    runs = {t: {"g": [], "y": []} for t in counts}
    for k in range(a.repeat):
        tag = "" if a.repeat == 1 else "-%d" % (k + 1)
        out = run([os.path.join(a.bin, "bench-dem_shear"), ckpt, config, str(a.dem_steps)],
                  env, "gouge-dem_shear" + tag)
        for t in counts:
            runs[t]["g"].append(grab(r"([\d.]+) steps/s", threads_block(out, t),
                                     "gouge steps/s"))
        for t in counts:
            cmd, e = yade(t)
            out = run(cmd + [os.path.join(HERE, "yade_dem_shear.py"), ckpt, config,
                             str(a.dem_steps), "100"], e, "yade-dem_shear-j%d%s" % (t, tag))
            runs[t]["y"].append(fields("YADE_DEM", out)["steps_per_s"])
    for t in counts:
        res[t]["g_dem"] = statistics.median(runs[t]["g"])
        res[t]["y_dem"] = statistics.median(runs[t]["y"])
    print("  load after the dry runs: %s" % load(), flush=True)

    if not a.skip_fluid:
        # --- 3: gouge fluid costs (bench-pfv times 1 and 2 threads) ----------------------
        out = run([os.path.join(a.bin, "bench-pfv"), ckpt, str(max(a.fluid_steps, 5))], env,
                  "gouge-pfv")
        for t in counts:
            # The default pressure solve (the coupled runs below use it too).
            b = threads_block(out, t, "mixed-precision solve")
            res[t]["g_remesh"] = grab(r"in-loop remesh ([\d.]+) s", b, "gouge remesh")
            res[t]["g_fluid"] = grab(r"fluid step ([\d.]+) ms", b, "gouge fluid step")

        # --- 4: gouge coupled step (gouge-inject on a scratch copy) ----------------------
        stage = subprocess.run(["/usr/bin/python3", "-c",
                                "import h5py,sys; a=h5py.File(sys.argv[1],'r').attrs['stage'];"
                                "print(a.decode() if isinstance(a,bytes) else a)", ckpt],
                               stdout=subprocess.PIPE, text=True).stdout.strip()
        if stage == "shear":
            copy = os.path.join(scratch, "shear.h5")
            shutil.copyfile(ckpt, copy)
            # The inject stage holds tau at ratio x tau_ss: take tau_ss from the plate force.
            subprocess.run(["/usr/bin/python3", "-c",
                            "import h5py,sys\nwith h5py.File(sys.argv[1],'r+') as h:\n"
                            " f=h['plates/force'][()]; L=h['cell/size'][()]\n"
                            " h.attrs.setdefault('tau_ss', float(-f[1,0]/(L[0]*L[2])))",
                            copy], check=True)
            m1 = 10
            for t in counts:
                walls = []
                for n in (m1, m1 + a.fluid_steps):
                    out = run([os.path.join(a.bin, "gouge-inject"), "--config", config, "--in",
                               copy, "--out", os.path.join(scratch, "inject-%d.h5" % n),
                               "--threads", str(t), "--set", "inject.max_steps=%d" % n,
                               "--set", "inject.shear_stress_ratio=1.0"], env,
                              "gouge-inject-%d-t%d" % (n, t))
                    us = grab(r"after (\d+) steps:.*?; ([\d.]+) us/step", out, "us/step", 2)
                    walls.append(1e-6 * us * n)
                res[t]["g_coupled_s"] = (walls[1] - walls[0]) / a.fluid_steps
        else:
            print("  (stage %s: gouge-inject needs a shear checkpoint; the coupled step is "
                  "estimated from bench-dem_shear + bench-pfv)" % stage)

        # --- 5: YADE PeriodicFlowEngine --------------------------------------------------
        for t in counts:
            cmd, e = yade(t)
            out = run(cmd + [os.path.join(HERE, "yade_pfv.py"), ckpt, config,
                             str(a.fluid_steps), "50"], e, "yade-pfv-j%d" % t)
            yr, ys = fields("YADE_PFV_REMESH", out), fields("YADE_PFV_STEP", out)
            r = res[t]
            r["y_remesh"], r["y_fluid"] = yr["seconds"], ys["fluid_ms"]
            r["y_coupled_s"] = 1e-3 * ys["coupled_ms"]
            r["g_est_s"] = 1e-3 * r["g_fluid"] + 1 / r["g_dem"]
            r.setdefault("g_coupled_s", r["g_est_s"])
    if not a.logs:
        shutil.rmtree(scratch, ignore_errors=True)

    # --- report ---------------------------------------------------------------------------
    print()
    print("=== YADE side-by-side (load %s; YADE references: %s) ===" % (load(), YADE_REFERENCE))
    for t in counts:
        r = res[t]
        print("--- %d thread%s" % (t, "s" if t > 1 else ""))
        if a.repeat > 1:
            pairs = list(zip(runs[t]["g"], runs[t]["y"]))
            print("dry shear runs (gouge / YADE steps/s = ratio): " +
                  ", ".join("%.0f / %.1f = %.1fx" % (g, y, g / y) for g, y in pairs) +
                  "; median ratio %.1fx" % statistics.median(g / y for g, y in pairs))
        print("dry shear step rate:  gouge %8.1f steps/s  YADE %7.2f steps/s  gouge/YADE %6.1fx%s"
              % (r["g_dem"], r["y_dem"], r["g_dem"] / r["y_dem"],
                 "  (medians of %d runs)" % a.repeat if a.repeat > 1 else ""))
        line = "RATIOS threads=%d dem_steps=%.3f" % (t, r["g_dem"] / r["y_dem"])
        if "y_remesh" in r:
            g_amort = 1 / (r["g_coupled_s"] + r["g_remesh"] / 1000)
            y_amort = 1 / (r["y_coupled_s"] + r["y_remesh"] / 1000)
            print("remesh:               gouge %8.3f s        YADE %7.3f s        YADE/gouge %6.1fx"
                  % (r["g_remesh"], r["y_remesh"], r["y_remesh"] / r["g_remesh"]))
            print("fluid work per step:  gouge %8.2f ms       YADE %7.2f ms       YADE/gouge %6.1fx"
                  % (r["g_fluid"], r["y_fluid"], r["y_fluid"] / r["g_fluid"]))
            print("coupled step rate:    gouge %8.2f steps/s  YADE %7.2f steps/s  gouge/YADE %6.1fx"
                  "  (gouge from DEM + fluid benches: %.2f)"
                  % (1 / r["g_coupled_s"], 1 / r["y_coupled_s"],
                     r["y_coupled_s"] / r["g_coupled_s"], 1 / r["g_est_s"]))
            print("  + a remesh every 1000 steps: gouge %.2f, YADE %.2f steps/s, gouge/YADE %.1fx"
                  % (g_amort, y_amort, g_amort / y_amort))
            line += " remesh=%.3f fluid_step=%.3f coupled_steps=%.3f coupled_amortized=%.3f" % (
                r["y_remesh"] / r["g_remesh"], r["y_fluid"] / r["g_fluid"],
                r["y_coupled_s"] / r["g_coupled_s"], g_amort / y_amort)
        print(line, flush=True)


LOGDIR = None
if __name__ == "__main__":
    main()
