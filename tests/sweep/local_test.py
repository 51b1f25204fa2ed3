#!/usr/bin/python3
"""The local engine on the tiny study (configs/sweep-test.toml: 2 seeds x 2 ratios): every
instance done, one row per point, the checkpoints bit-identical to running the stages by
hand with the same --set flags (the stages are deterministic, docs/design.md, so any
difference is the sweep's doing), no two jobs on one core, only the injections rerun after
an [inject] edit, a failing instance stops only its dependents, and a SIGTERM to
gouge-sweep stops its jobs resumably with none left running."""
import csv
import json
import os
import signal
import subprocess
import time
import tomllib
import unittest

import h5py

from sweep_support import BASE, BIN, ENV, FAILING_STATES, SWEEP, compare, failing_spec_text, \
    read_table, state_counts, sweep, temp_dir, test_spec_text, write

# The attributes that name the config a run read (base + --set by hand, the instance's
# normal form in the sweep), not what it computed.
# The attributes that name how a run was given its config and input, not what it computed:
# input_sha256 hashes the input file's bytes, and those hold the path the config was given
# by (config_file), which differs between the sweep's instance folders and the hand run.
CONFIG_ATTRS = ["config_toml", "config_sha256", "config_file", "config_overrides",
                "input_sha256"]
TIMING_COLUMNS = {"fluid_solve_time [s]"}


def csv_without_timings(checkpoint):
    """The stage's CSV beside its checkpoint, without wall-clock columns."""
    with open(checkpoint[:-3] + ".csv") as f:
        rows = list(csv.reader(f))
    keep = [i for i, h in enumerate(rows[0]) if h not in TIMING_COLUMNS]
    return [[r[i] for i in keep] for r in rows]


def literal(v):
    return repr(v) if isinstance(v, float) else str(v)


class LocalEngine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = temp_dir("sweep-local")
        cls.spec = write(os.path.join(cls.tmp, "sweep-test.toml"), test_spec_text())
        cls.out = os.path.join(cls.tmp, "out")
        cls.run_result = sweep("run", cls.spec, "--out", cls.out)

    def status(self):
        code, stdout, stderr = sweep("status", self.spec, "--out", self.out, "--json")
        self.assertEqual(code, 0, stderr)
        return json.loads(stdout)

    def jobs(self):
        with open(os.path.join(self.out, ".sweep", "slots", "jobs.log")) as f:
            return [json.loads(line) for line in f]

    def test_1_every_instance_done_and_one_row_per_point(self):
        code, stdout, stderr = self.run_result
        self.assertEqual(code, 0, stdout + stderr)
        st = self.status()
        self.assertEqual(len(st), 10)  # 2 generate, 2 compact, 2 shear, 4 inject
        self.assertEqual({r["state"] for r in st}, {"done"}, st)
        code, stdout, stderr = sweep("collect", self.spec, "--out", self.out)
        self.assertEqual(code, 0, stderr)
        table = read_table(os.path.join(self.out, "results.csv"))
        header, rows = table[0], table[1:]
        self.assertEqual(len(rows), 4)
        for col in ("inject.shear_stress_ratio", "sample.seed", "critical_pressure", "mu_ss",
                    "porosity_ss", "tau_ss", "shear_steps", "inject_steps"):
            self.assertIn(col, header)
        self.assertEqual(sorted((r[0], r[1]) for r in rows),
                         [("0.6", "1"), ("0.6", "2"), ("0.8", "1"), ("0.8", "2")])
        # Each seed's two points share one shear: the same mu_ss, bit for bit.
        mu = header.index("mu_ss")
        for seed in ("1", "2"):
            self.assertEqual(len({r[mu] for r in rows if r[1] == seed}), 1)
        for name in ("summary.csv", "results.png"):
            self.assertTrue(os.path.getsize(os.path.join(self.out, name)) > 0, name)

    def test_2_checkpoints_equal_the_stages_run_by_hand(self):
        with open(self.spec, "rb") as f:
            spec = tomllib.load(f)["sweep"]
        sets = [f"{k}={literal(v)}" for k, v in spec["set"].items()] + ["sample.seed=1"]
        with open(os.path.join(self.out, ".sweep", "points.json")) as f:
            points = json.load(f)
        hand = os.path.join(self.tmp, "hand")
        os.makedirs(hand)

        def stage(name, extra, inp=None, out=None):
            argv = [os.path.join(BIN, f"gouge-{name}"), "--config", BASE, "--threads", "1",
                    "--quiet", "--out", os.path.join(hand, out or f"{name}.h5")]
            for s in sets + extra:
                argv += ["--set", s]
            if inp:
                argv += ["--in", os.path.join(hand, inp)]
            r = subprocess.run(argv, capture_output=True, text=True, env=ENV)
            self.assertEqual(r.returncode, 0, r.stderr)

        stage("generate", [])
        stage("compact", [], "generate.h5")
        stage("shear", [], "compact.h5")
        for ratio in (0.6, 0.8):
            mine = os.path.join(hand, f"r{ratio}")
            os.makedirs(mine)  # inject names its snapshots after its output's stem
            stage("inject", [f"inject.shear_stress_ratio={ratio}"], "shear.h5",
                  os.path.join(mine, "inject.h5"))
            point = next(p for p in points
                         if p["seed"] == 1 and p["values"]["inject.shear_stress_ratio"] == ratio)
            for inst in point["instances"]:
                s = inst.split("-")[0]
                a = os.path.join(mine if s == "inject" else hand, f"{s}.h5")
                b = os.path.join(self.out, inst, f"{s}.h5")
                # The checkpoint keeps the fluid solve's wall time apart
                # (/time_series/wall_clock, which gouge-compare leaves out), so the simulated
                # rows compare bit for bit; the CSV is compared without that column.
                code, text = compare(a, b, CONFIG_ATTRS)
                self.assertEqual(code, 0, f"{inst}:\n{text}")
                if s != "generate":  # generate writes no time series
                    self.assertEqual(csv_without_timings(a), csv_without_timings(b), inst)
            with h5py.File(os.path.join(mine, "inject.h5")) as f:
                pc = float(f.attrs["critical_pressure"])
            table = read_table(os.path.join(self.out, "results.csv"))
            row = next(r for r in table[1:] if r[0] == repr(ratio) and r[1] == "1")
            self.assertEqual(row[table[0].index("critical_pressure")], repr(pc))

    def test_3_no_two_jobs_share_a_core(self):
        # Each job ran pinned to its slot's cores: jobs overlapping in time have disjoint
        # cores, and jobs x threads never exceed the cores.
        jobs = self.jobs()
        self.assertEqual(len(jobs), 10)
        cores = len(os.sched_getaffinity(0))
        for a in jobs:  # the jobs running when a started
            running = [b for b in jobs if b["start"] <= a["start"] < b["end"]]
            self.assertLessEqual(sum(b["threads"] for b in running), cores, running)
            used = [c for b in running for c in b["cpus"]]
            self.assertEqual(len(used), len(set(used)), running)

    def test_4_rerun_runs_nothing_then_only_the_changed_injections(self):
        code, stdout, stderr = sweep("run", self.spec, "--out", self.out)
        self.assertEqual(code, 0, stderr)
        self.assertIn("nothing to run", stdout)
        self.assertEqual(len(self.jobs()), 10)
        edited = write(os.path.join(self.tmp, "edited.toml"), test_spec_text().replace(
            '"inject.pressure_step" = 5e5', '"inject.pressure_step" = 4e5'))
        code, stdout, stderr = sweep("run", edited, "--out", self.out)
        self.assertEqual(code, 0, stdout + stderr)
        again = self.jobs()[10:]
        self.assertEqual(sorted(j["instance"].split("-")[0] for j in again), ["inject"] * 4)

    def test_5_a_failed_instance_stops_only_its_dependents(self):
        text = failing_spec_text()  # one shear fails (exit 1)
        spec = write(os.path.join(self.tmp, "failing.toml"), text)
        out = os.path.join(self.tmp, "failing")
        code, stdout, stderr = sweep("run", spec, "--out", out)
        self.assertEqual(code, 1, stdout + stderr)
        code, stdout, stderr = sweep("status", spec, "--out", out, "--json")
        self.assertEqual(state_counts(json.loads(stdout)), FAILING_STATES)
        code, text, _ = sweep("status", spec, "--out", out)
        self.assertIn("exit 1, log ", text)
        self.assertIn("blocked: shear-", text)
        # Run again: only the failed shear and its injections are planned.
        code, stdout, stderr = sweep("plan", spec, "--out", out, "--json")
        runs = {s: v["run"] for s, v in json.loads(stdout)["stages"].items()}
        self.assertEqual(runs, {"generate": 0, "compact": 0, "shear": 1, "inject": 2})

    def test_6_sigterm_stops_every_job_resumably(self):
        # A shear slow enough to be running when the signal comes (0.005 m/s to strain 0.6:
        # minutes, with the spec's 60,000-step cap lifted, which alone ended it in seconds,
        # before the signal, on an idle machine); its generate and compact take seconds.
        text = test_spec_text().replace("seeds = [1, 2]", "seeds = [1]").replace(
            '"inject.shear_stress_ratio" = [0.6, 0.8]', "").replace(
            'stages = ["generate", "compact", "shear", "inject"]',
            'stages = ["generate", "compact", "shear"]').replace(
            'collect = ["critical_pressure", "mu_ss", "porosity_ss", "tau_ss", "slip"]',
            'collect = ["mu_ss"]').replace(
            '"shear.velocity" = 0.2', '"shear.velocity" = 0.005').replace(
            '"shear.min_strain" = 0.1', '"shear.min_strain" = 0.6').replace(
            '"shear.max_steps" = 60000', '"shear.max_steps" = 100000000')
        spec = write(os.path.join(self.tmp, "signalled.toml"), text)
        out = os.path.join(self.tmp, "signalled")
        run = subprocess.Popen([SWEEP, "run", spec, "--out", out], env=ENV,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

        def shear_state():
            code, stdout, _ = sweep("status", spec, "--out", out, "--json")
            rows = json.loads(stdout) if code == 0 else []
            return next((r["state"] for r in rows if r["stage"] == "shear"), None)

        deadline = time.time() + 120
        while shear_state() != "running" and time.time() < deadline and run.poll() is None:
            time.sleep(0.5)
        self.assertEqual(shear_state(), "running")
        time.sleep(1.0)  # into its step loop
        run.send_signal(signal.SIGTERM)
        output = run.communicate(timeout=120)[0]
        self.assertEqual(run.returncode, 130, output)
        # Nothing the sweep started is left: no process has the study's folder in its
        # command line or working directory.
        time.sleep(0.5)
        left = []
        for pid in filter(str.isdigit, os.listdir("/proc")):
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
                cwd = os.readlink(f"/proc/{pid}/cwd")
            except OSError:
                continue
            if out in cmd or cwd.startswith(out):
                left.append(cmd)
        self.assertEqual(left, [])
        self.assertEqual(shear_state(), "interrupted")
        shears = [d for d in os.listdir(out) if d.startswith("shear-")]
        self.assertTrue(os.path.exists(os.path.join(out, shears[0], "shear-resume.h5")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
