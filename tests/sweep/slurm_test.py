#!/usr/bin/python3
"""The Slurm engine on a real single-node Slurm that the test starts itself (slurm_cluster.py:
munged, slurmctld -D, slurmd -D on localhost, private ports and files) and stops by pid.
The tiny study through Slurm gives the local engine's table bit for bit (wall times aside);
a failed instance stops only its dependents and `run` again resubmits only it and them;
a shear killed at its time limit (SIGTERM -> exit 130 and a resumable checkpoint) is
resumed by the next `run` and equals an uninterrupted run bit for bit. If a daemon cannot
start, the test fails with its log."""
import json
import os
import resource
import subprocess
import unittest

from slurm_cluster import SlurmCluster
from sweep_support import BIN, ENV, FAILING_STATES, compare, failing_spec_text, read_table, \
    state_counts, sweep, temp_dir, test_spec_text, write


class SlurmEngine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cluster = SlurmCluster().__enter__()  # raises with the daemon's log
        cls.env = dict(ENV, **{k: v for k, v in cls.cluster.env.items()
                               if k in ("SLURM_CONF",)})
        cls.tmp = temp_dir("sweep-slurm")
        cls.spec = write(os.path.join(cls.tmp, "sweep-test.toml"), test_spec_text())
        cls.local = os.path.join(cls.tmp, "local")
        cls.slurm = os.path.join(cls.tmp, "slurm")

    @classmethod
    def tearDownClass(cls):
        cls.cluster.__exit__(None, None, None)

    def sweep(self, *args):
        return sweep(*args, env=self.env)

    def states(self, spec, out):
        code, stdout, stderr = self.sweep("status", spec, "--out", out, "--engine", "slurm",
                                          "--json")
        self.assertEqual(code, 0, stderr)
        return json.loads(stdout)

    def test_1_the_same_table_as_the_local_engine(self):
        code, stdout, stderr = self.sweep("run", self.spec, "--out", self.local)
        self.assertEqual(code, 0, stdout + stderr)
        code, stdout, stderr = self.sweep("run", self.spec, "--out", self.slurm, "--engine",
                                          "slurm")
        self.assertEqual(code, 0, stdout + stderr)
        self.assertIn("array", stdout)
        # Just submitted: status names the queued jobs (squeue's view).
        queued = self.states(self.spec, self.slurm)
        self.assertTrue(any(r["state"] in ("queued", "running") and r["job"] for r in queued),
                        queued)
        code, stdout, stderr = self.sweep("run", self.spec, "--out", self.slurm, "--engine",
                                          "slurm", "--wait")
        self.assertEqual(code, 0, stdout + stderr + self.cluster.logs())
        self.assertEqual({r["state"] for r in self.states(self.spec, self.slurm)}, {"done"})
        for out in (self.local, self.slurm):
            code, _, stderr = self.sweep("collect", self.spec, "--out", out)
            self.assertEqual(code, 0, stderr)
        a = read_table(os.path.join(self.local, "results.csv"))
        b = read_table(os.path.join(self.slurm, "results.csv"))
        self.assertEqual(len(a), 5)
        self.assertEqual(a, b)
        # The stage's log is in its instance folder, with the Slurm job it ran as.
        shear = next(r for r in queued if r["stage"] == "shear")
        with open(os.path.join(self.slurm, shear["instance"], "log")) as f:
            self.assertIn(f"job {shear['job']}", f.read())

    def test_2_a_failed_instance_stops_only_its_dependents(self):
        text = failing_spec_text()  # one shear fails (exit 1)
        spec = write(os.path.join(self.tmp, "failing.toml"), text)
        out = os.path.join(self.tmp, "failing")
        code, stdout, stderr = self.sweep("run", spec, "--out", out, "--engine", "slurm",
                                          "--wait")
        self.assertEqual(code, 1, stdout + stderr)
        self.assertEqual(state_counts(self.states(spec, out)), FAILING_STATES)
        code, text, _ = self.sweep("status", spec, "--out", out, "--engine", "slurm")
        self.assertIn("exit 1, log ", text)
        self.assertIn("blocked: shear-", text)
        # Again: only the failed shear and its two injections are submitted (and fail the
        # same way, a second attempt).
        code, stdout, stderr = self.sweep("run", spec, "--out", out, "--engine", "slurm",
                                          "--wait")
        self.assertEqual(code, 1)
        self.assertIn("shear: array", stdout)
        self.assertNotIn("compact: array", stdout)
        self.assertNotIn("generate: array", stdout)
        self.assertEqual(state_counts(self.states(spec, out)), FAILING_STATES)
        failed = next(r for r in self.states(spec, out) if r["state"] == "failed")
        with open(os.path.join(out, failed["instance"], "status.json")) as f:
            self.assertEqual(json.load(f)["attempts"], 2)

    def test_3_a_shear_killed_at_its_time_limit_resumes_identically(self):
        # A slow shear of seed 1 (its generate and compact are the local run's, shared),
        # long enough to outlast a 1-minute limit: Slurm checks limits every 30 s, so the
        # SIGTERM comes 60-90 s in. The steps are set for 180 s of CPU at the rate of a probe
        # run just before, measured in CPU time: wall-clock rates moved 2.5x with what else
        # the machine ran (a probe slowed by a parallel test let the run finish before the
        # limit), while a one-thread run's CPU time is its wall time at best, so the run
        # takes at least about 180 s whatever else runs beside it, and is cut at least once.
        if not os.path.isdir(self.local):
            self.test_1_the_same_table_as_the_local_engine()
        def seed_1(d):
            with open(os.path.join(self.local, d, "config.toml")) as f:
                return "seed = 1\n" in f.read()
        compact = next(d for d in sorted(os.listdir(self.local))
                       if d.startswith("compact-") and seed_1(d))
        # Only the step count ends it: the scene's max_strain (0.6) ended this shear at 0.005
        # m/s after about 60 s whatever the step count, before the limit on an idle machine.
        slow = ['"shear.velocity" = 0.005',
                '"shear.min_strain" = 100.0\n"shear.max_strain" = 100.0']
        probe = os.path.join(self.tmp, "probe.h5")
        def cpu_of_children():
            usage = resource.getrusage(resource.RUSAGE_CHILDREN)
            return usage.ru_utime + usage.ru_stime
        def probe_cpu(max_steps):
            argv = [os.path.join(BIN, "gouge-shear"), "--config",
                    os.path.join(self.local, compact, "config.toml"), "--in",
                    os.path.join(self.local, compact, "compact.h5"), "--out", probe,
                    "--threads", "1", "--quiet", "--set", "shear.velocity=0.005", "--set",
                    "shear.min_strain=100", "--set", "shear.max_strain=100", "--set",
                    f"shear.max_steps={max_steps}"]
            cpu0 = cpu_of_children()
            subprocess.run(argv, env=ENV, capture_output=True, check=True)
            return cpu_of_children() - cpu0
        # The CPU per step from two probe lengths: the program's start and its writes are
        # in both and cancel (with one probe they counted as steps, and on an idle machine
        # the run came out short enough to end before the limit).
        per_step = max((probe_cpu(80000) - probe_cpu(20000)) / 60000, 1e-7)
        steps = int(180 / per_step)
        # The probes' rate is the rate beside whatever else ran then, and the run may go
        # faster alone: a run that ends before its limit is tried again with three times the
        # steps (a new spec, so a new instance), at most twice.
        for scale in (1, 3, 9):
            text = test_spec_text().replace("seeds = [1, 2]", "seeds = [1]").replace(
                '"inject.shear_stress_ratio" = [0.6, 0.8]', "").replace(
                'stages = ["generate", "compact", "shear", "inject"]',
                'stages = ["generate", "compact", "shear"]').replace(
                'collect = ["critical_pressure", "mu_ss", "porosity_ss", "tau_ss", "slip"]',
                'collect = ["mu_ss", "tau_ss"]').replace(
                '"shear.velocity" = 0.2', slow[0]).replace(
                '"shear.min_strain" = 0.1', slow[1]).replace(
                '"shear.max_steps" = 60000', f'"shear.max_steps" = {steps * scale}').replace(
                "cpus_per_task = 1", 'cpus_per_task = 1\ntime = { shear = "1" }')
            spec = write(os.path.join(self.tmp, f"time-limit-{scale}.toml"), text)
            # The uninterrupted run, on the other core meanwhile.
            reference = subprocess.Popen([os.path.join(BIN, "gouge-sweep"), "run", spec,
                                          "--out", self.local], env=self.env,
                                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                         text=True)
            code, stdout, stderr = self.sweep("run", spec, "--out", self.slurm, "--engine",
                                              "slurm", "--wait")
            if code != 0:
                break
            reference.communicate()
        self.assertEqual(code, 130, stdout + stderr)
        rows = self.states(spec, self.slurm)
        shear = next(r for r in rows if r["stage"] == "shear")
        self.assertEqual((shear["state"], shear["exit_code"]), ("interrupted", 130), rows)
        inst = os.path.join(self.slurm, shear["instance"])
        self.assertTrue(os.path.exists(os.path.join(inst, "shear-resume.h5")))
        self.assertFalse(os.path.exists(os.path.join(inst, "shear.h5")))
        # Resubmitted as a user would, until it is done: each attempt runs 60-90 s before its
        # limit, so the run's 180 s take two or three more (at most six are allowed).
        for attempt in range(6):
            code, stdout, stderr = self.sweep("run", spec, "--out", self.slurm, "--engine",
                                              "slurm", "--wait")
            if code != 130:
                break
        self.assertEqual(code, 0, stdout + stderr)
        self.assertEqual({r["state"] for r in self.states(spec, self.slurm)}, {"done"})
        with open(os.path.join(inst, "status.json")) as f:
            st = json.load(f)
        self.assertEqual(st["resumed"], True)
        self.assertEqual(st["attempts"], attempt + 2)
        with open(os.path.join(inst, "log")) as f:
            self.assertIn("--resume", f.read())
        ref_out = reference.communicate()[0]
        self.assertEqual(reference.returncode, 0, ref_out)
        # input_sha256 hashes each folder's own compact.h5, which names its config's path.
        code, text = compare(os.path.join(self.local, shear["instance"], "shear.h5"),
                             os.path.join(inst, "shear.h5"), ["input_sha256"])
        self.assertEqual(code, 0, text)
        with open(os.path.join(self.local, shear["instance"], "shear.csv")) as a, \
                open(os.path.join(inst, "shear.csv")) as b:
            self.assertEqual(a.read(), b.read())


if __name__ == "__main__":
    unittest.main(verbosity=2)
