#!/usr/bin/python3
"""Bad input and faults (issue 28): every case runs a stage program as a user would, under a
timeout (a hang fails), and asserts

  - the exit code (1 bad input, 2 numerical failure / compare could not compare, 130 interrupted);
  - for a refusal, a one-line error naming the file and the dataset or key;
  - that no file in the case's folder was created or changed (sha256 of every file before and
    after, the outputs' siblings included), unless the case expects an output.

Fault cases send SIGKILL, one SIGTERM or two SIGTERMs (as `timeout` and Slurm do) to running
stages, and fill the disk half way through a write (ulimit -f): the previous files stay intact,
a resumable checkpoint exists where one is promised, and --resume agrees with an uninterrupted
run to the bit, as gouge-compare reports it.

usage: robustness_test.py --bin BUILD/bin --source SOURCE [--only bad|faults] [--keep]
"""
import argparse
import hashlib
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HANG_TIMEOUT = 60  # s; a bad input is refused in well under a second
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")


class Failure(Exception):
    pass


def check(condition, what):
    if not condition:
        raise Failure(what)


def sha_of_folder(folder):
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = hashlib.sha256(fh.read()).hexdigest()
    return out


class Harness:
    def __init__(self, bin_dir, source, work):
        self.bin = bin_dir
        self.source = source
        self.work = work
        self.config = os.path.join(work, "base", "small.toml")
        self.results = []

    def program(self, name):
        return os.path.join(self.bin, "gouge-" + name)

    def run(self, args, cwd, timeout=HANG_TIMEOUT, preexec=None):
        """Runs a program; returns (exit code, stderr+stdout). A timeout is a hang: SIGKILL, fail."""
        p = subprocess.Popen(args, cwd=cwd, env=ENV, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, preexec_fn=preexec)
        try:
            out, _ = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            raise Failure(f"hang: {' '.join(args)} still running after {timeout} s")
        check(p.returncode >= 0, f"killed by signal {-p.returncode}: {' '.join(args)}")
        return p.returncode, out

    def stage(self, name, *args):
        return [self.program(name), "--threads", "1", *args]

    # ---- the fixture: generate -> compact -> a short fast shear of the 300-sphere test scene

    def build_fixture(self):
        base = os.path.join(self.work, "base")
        os.makedirs(base)
        shutil.copy(os.path.join(self.source, "configs", "test_small.toml"), self.config)
        cfg = ["--config", self.config, "--quiet"]
        for stage, args in [
            ("generate", ["--out", "generate.h5"]),
            ("compact", ["--in", "generate.h5", "--out", "compact.h5"]),
            ("shear", ["--in", "compact.h5", "--out", "shear.h5", "--set", "shear.velocity=0.2",
                       "--set", "plate_servo.gain=10", "--set", "shear.min_strain=0.1",
                       "--set", "shear.steady_band=0.2"]),
        ]:
            rc, out = self.run(self.stage(stage, *cfg, *args), base, timeout=300)
            check(rc == 0, f"fixture {stage}: exit {rc}\n{out}")
        return base

    def fixture(self, name):
        return os.path.join(self.work, "base", name)

    # ---- cases

    def case(self, name, fn):
        folder = os.path.join(self.work, name)
        os.makedirs(folder)
        t0 = time.monotonic()
        try:
            detail = fn(folder) or ""
            self.results.append((name, True, detail, time.monotonic() - t0))
            print(f"ok    {name:44s} {time.monotonic() - t0:5.1f} s  {detail}", flush=True)
        except Failure as e:
            self.results.append((name, False, str(e), time.monotonic() - t0))
            print(f"FAIL  {name:44s} {e}", flush=True)

    def refused(self, folder, args, code, *names, preexec=None):
        """Runs args in folder: exit `code`, one error line naming each of `names`, no file
        created or changed."""
        before = sha_of_folder(folder)
        rc, out = self.run(args, folder, preexec=preexec)
        after = sha_of_folder(folder)
        check(rc == code, f"exit {rc}, expected {code}: {out.strip()[-400:]}")
        lines = [l for l in out.splitlines() if l.strip()]
        errors = [l for l in lines if ": error: " in l or "numerical failure" in l
                  or (code == 2 and l.startswith("gouge-compare: error"))]
        check(len(errors) == 1 and len(lines) == 1,
              f"expected one error line, got {len(lines)} lines: {out.strip()[-400:]}")
        for n in names:
            check(n in errors[0], f"the message does not name {n!r}: {errors[0]}")
        check(before == after, f"files changed: {sorted(set(before.items()) ^ set(after.items()))}")
        return errors[0].split(": error: ")[-1][:110]


def edit(src, dst, path, index=None, value=None, attr=None):
    """Copy of checkpoint src with one dataset element (or root attribute) changed."""
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as f:
        if attr is not None and isinstance(value, str):
            f.attrs[attr] = value
        elif attr is not None:
            old = f.attrs[attr]
            f.attrs[attr] = np.array(value, dtype=np.asarray(old).dtype)
        elif callable(value):
            d = f[path]
            d[...] = value(d[...])
        else:
            d = f[path]
            a = d[...]
            a[index] = value
            d[...] = a


def glued(path, group):
    with h5py.File(path, "r") as f:
        return [int(k) for k in np.nonzero(f["particles/group"][...] == group)[0]]


def bad_input_cases(h):
    cfg = ["--config", h.config, "--quiet"]
    gen, comp, shear = h.fixture("generate.h5"), h.fixture("compact.h5"), h.fixture("shear.h5")
    inject_short = ["--set", "inject.max_steps=50"]

    def checkpoint_case(name, stage, src, path, index, value, expect, attr=None, extra=()):
        def fn(folder):
            x = os.path.join(folder, "x.h5")
            edit(src, x, path, index, value, attr)
            if stage == "permeability":
                args = h.stage(stage, "--quiet", "--in", x, *extra)
            else:
                args = h.stage(stage, *cfg, "--in", x, "--out", os.path.join(folder, "out.h5"),
                               *extra)
            return h.refused(folder, args, 1, "x.h5", *expect)
        h.case(name, fn)

    nan, inf = float("nan"), float("inf")
    # B1: a NaN position hung CGAL (inject, permeability) and ignored signals.
    checkpoint_case("B1-inject-nan-position", "inject", shear, "particles/position", (4, 1), nan,
                    ["/particles/position[4]"], extra=inject_short)
    checkpoint_case("B1-permeability-nan-position", "permeability", comp, "particles/position",
                    (4, 1), nan, ["/particles/position[4]"])
    # B2: a zero mass gave dt = 0.
    checkpoint_case("B2-shear-zero-mass", "shear", comp, "particles/mass", 5, 0.0,
                    ["/particles/mass[5]"])
    checkpoint_case("B2-inject-zero-mass", "inject", shear, "particles/mass", 5, 0.0,
                    ["/particles/mass[5]"], extra=inject_short)
    # B3: values accepted that should be refused.
    checkpoint_case("B3-compact-zero-radius", "compact", gen, "particles/radius", 5, 0.0,
                    ["/particles/radius[5]"])
    checkpoint_case("B3-inject-zero-radius", "inject", shear, "particles/radius", 5, 0.0,
                    ["/particles/radius[5]"], extra=inject_short)
    checkpoint_case("B3-permeability-zero-radius", "permeability", comp, "particles/radius", 5,
                    0.0, ["/particles/radius[5]"])
    checkpoint_case("B3-permeability-negative-radius", "permeability", comp, "particles/radius",
                    5, -1e-5, ["/particles/radius[5]"])
    for label, v in [("negative", -1e-3), ("zero", 0.0), ("nan", nan)]:
        checkpoint_case(f"B3-compact-{label}-cell", "compact", gen, "cell/size", 0, v,
                        ["/cell/size[0]"])
        checkpoint_case(f"B3-inject-{label}-cell", "inject", shear, "cell/size", 2, v,
                        ["/cell/size[2]"], extra=inject_short)
    checkpoint_case("B3-shear-group-7", "shear", comp, "particles/group", 3, 7,
                    ["/particles/group[3]"])
    checkpoint_case("B3-shear-step-negative", "shear", comp, None, None, -5, ["step"],
                    attr="step")
    checkpoint_case("B3-inject-tau-negative", "inject", shear, None, None, -2e6, ["tau_ss"],
                    attr="tau_ss", extra=inject_short)
    with h5py.File(comp, "r") as f:
        has_contacts = f["contacts/shear_force"].shape[0] > 0
    if has_contacts:
        checkpoint_case("B3-shear-contact-force-inf", "shear", comp, "contacts/shear_force",
                        (0, 0), inf, ["/contacts/shear_force[0]"])
    checkpoint_case("B3-shear-orientation-not-unit", "shear", comp, "particles/orientation",
                    (2, 0), 0.5, ["/particles/orientation[2]"])
    checkpoint_case("B3-shear-inertia-zero", "shear", comp, "particles/inertia", 2, 0.0,
                    ["/particles/inertia[2]"])
    checkpoint_case("B3-shear-velocity-inf", "shear", comp, "particles/velocity", (2, 0), inf,
                    ["/particles/velocity[2]"])
    checkpoint_case("B3-inject-plate-nan", "inject", shear, "plates/position", (1, 1), nan,
                    ["/plates/position[1]"], extra=inject_short)
    # Found by bench-fuzz_checkpoints: a negative id ran the whole compaction, then the
    # writer refused it (ids < 0 are the plates' codes in /contacts/pairs).
    checkpoint_case("fuzz-compact-negative-id", "compact", gen, "particles/id", 3, -1,
                    ["/particles/id[3]"])
    # Found by bench-fuzz_checkpoints: /cell/size x 1e6 had shear bin an empty box for
    # minutes (a hang under the fuzz's 60 s timeout).
    checkpoint_case("fuzz-shear-huge-cell", "shear", comp, "cell/size", 2, 660.0,
                    ["/cell/size", "fill"])
    # B4: the overlap check skipped glued particles; a particle outside the gap ran.
    g = glued(shear, 1)
    check(len(g) >= 2, "the fixture's shear has fewer than two particles glued to the bottom")
    a, b = g[0], g[1]
    checkpoint_case("B4-inject-glued-on-glued", "inject", shear, "particles/position",
                    None, lambda p: np.vstack([p[:b], p[a:a + 1], p[b + 1:]]),
                    ["overlaps"], extra=inject_short)
    checkpoint_case("B4-inject-below-bottom-plate", "inject", shear, "particles/position",
                    (a, 1), -0.01, [f"/particles/position[{a}]", "outside the gap"],
                    extra=inject_short)

    # Already good before issue 28: kept so.
    def truncated(folder):
        x = os.path.join(folder, "x.h5")
        with open(comp, "rb") as s, open(x, "wb") as d:
            d.write(s.read()[:3000])
        return h.refused(folder, h.stage("shear", *cfg, "--in", x, "--out", "out.h5"), 1, "x.h5")
    h.case("good-truncated-checkpoint", truncated)

    def empty(folder):
        open(os.path.join(folder, "x.h5"), "wb").close()
        return h.refused(folder, h.stage("shear", *cfg, "--in", "x.h5", "--out", "out.h5"), 1,
                         "x.h5")
    h.case("good-empty-checkpoint", empty)

    def copy_case(name, stage, src, inp, out, names, extra=()):
        """A copy of checkpoint src named inp, fed to stage with --out out: refused."""
        def fn(folder):
            shutil.copy(src, os.path.join(folder, inp))
            return h.refused(folder, h.stage(stage, *cfg, "--in", inp, "--out", out, *extra), 1,
                             *names)
        h.case(name, fn)

    copy_case("good-wrong-stage", "inject", gen, "x.h5", "out.h5", ["x.h5", "stage"])

    def missing_dataset(folder):
        x = os.path.join(folder, "x.h5")
        shutil.copy(comp, x)
        with h5py.File(x, "r+") as f:
            del f["particles/mass"]
        return h.refused(folder, h.stage("shear", *cfg, "--in", "x.h5", "--out", "out.h5"), 1,
                         "x.h5", "/particles/mass")
    h.case("good-missing-dataset", missing_dataset)
    copy_case("good-bad-set-value", "shear", comp, "c.h5", "out.h5", ["velocity"],
              ["--set", "shear.velocity=fast"])

    # B7: the output path, checked before the first step.
    for label, out, names in [("folder", ".", ["--out"]), ("empty", "", ["--out"]),
                              ("trailing-slash", "newdir/", ["newdir/", "--out"]),
                              ("unwritable", "/proc/gouge-out.h5", ["/proc"])]:
        copy_case(f"B7-out-{label}", "shear", comp, "c.h5", out, names)

    def new_folder_refused(folder):
        # A refusal after the output folder was made leaves no folder behind.
        x = os.path.join(folder, "x.h5")
        edit(comp, x, "particles/mass", 1, 0.0)
        msg = h.refused(folder, h.stage("shear", *cfg, "--in", "x.h5", "--out", "new/out.h5"), 1,
                        "/particles/mass[1]")
        check(not os.path.exists(os.path.join(folder, "new")), "left the folder new/ behind")
        return msg
    h.case("B7-refused-run-leaves-no-folder", new_folder_refused)

    # B8: --out c.csv replaced the time series with the checkpoint.
    copy_case("B8-out-csv", "shear", comp, "c.h5", "c.csv", ["c.csv", ".h5"])

    # B9: every file the stage writes is guarded against being the input.
    for label, stage, src, inp, out in [
        ("shear-in-resume", "shear", comp, "x-resume.h5", "x.h5"),
        ("inject-in-start", "inject", shear, "run-start.h5", "run.h5"),
        ("inject-in-creep", "inject", shear, "run-creep-400kPa.h5", "run.h5"),
        ("compact-in-failed", "compact", gen, "y-failed.h5", "y.h5"),
        ("shear-in-same", "shear", comp, "z.h5", "z.h5"),
    ]:
        copy_case(f"B9-{label}", stage, src, inp, out, [inp])

    def perm_out_is_input(folder):
        shutil.copy(comp, os.path.join(folder, "c.h5"))
        return h.refused(folder, h.stage("permeability", "--quiet", "--in", "c.h5", "--out",
                                         "c.h5"), 1, "c.h5")
    h.case("B9-permeability-out-is-input", perm_out_is_input)

    # B12: compare tells "could not compare" (2) from "differ" (1), and checks its flags.
    def compare_missing(folder):
        shutil.copy(comp, os.path.join(folder, "a.h5"))
        return h.refused(folder, [h.program("compare"), "a.h5", "missing.h5"], 2, "missing.h5")
    h.case("B12-compare-missing-file", compare_missing)

    def compare_config(folder):
        shutil.copy(comp, os.path.join(folder, "a.h5"))
        return h.refused(folder, [h.program("compare"), "a.h5", "a.h5", "--config", "nope.toml"],
                         2, "nope.toml")
    h.case("B12-compare-missing-config", compare_config)

    def compare_set(folder):
        shutil.copy(comp, os.path.join(folder, "a.h5"))
        return h.refused(folder, [h.program("compare"), "a.h5", "a.h5", "--config", h.config,
                                  "--set", "bogus"], 2, "bogus")
    h.case("B12-compare-bad-set", compare_set)

    def compare_differ(folder):
        shutil.copy(comp, os.path.join(folder, "a.h5"))
        edit(comp, os.path.join(folder, "b.h5"), "particles/velocity", (0, 0), 1.0)
        rc, out = h.run([h.program("compare"), "a.h5", "b.h5"], folder)
        check(rc == 1, f"differ: exit {rc}, expected 1")
        check("/particles/velocity" in out, "does not name the dataset")
        return "exit 1, names /particles/velocity"
    h.case("B12-compare-differ-is-1", compare_differ)

    # B13: gouge-config and the effects lists.
    def sections(folder):
        return h.refused(folder, [h.program("config"), "--config", h.config, "--sections",
                                  "bogus"], 1, "bogus", "--sections")
    h.case("B13-config-unknown-section", sections)
    for prog in ["config", "generate"]:
        def fn(folder, prog=prog):
            args = [h.program(prog), "--config", h.config, "--set", 'compact.effects=["bogus"]']
            if prog == "generate":
                args += ["--out", "g.h5"]
            return h.refused(folder, args, 1, "small.toml", "[compact] effects", "bogus")
        h.case(f"B13-{prog}-unknown-effect", fn)

    def config_folder(folder):
        return h.refused(folder, [h.program("config"), "--config", folder], 1, "folder")
    h.case("B13-config-is-a-folder", config_folder)

    # B14.
    def no_effects(folder):
        shutil.copy(gen, os.path.join(folder, "g.h5"))
        return h.refused(folder, h.stage("compact", *cfg, "--in", "g.h5", "--out", "c.h5",
                                         "--set", "compact.effects=[]"), 1, "[compact] effects")
    h.case("B14-compact-no-effects", no_effects)

    def two_spheres(folder):
        return h.refused(folder, h.stage("generate", *cfg, "--out", "g.h5", "--set",
                                         "sample.count=2"), 1, "[sample] count")
    h.case("B14-generate-two-spheres", two_spheres)

    # B6: a sample beyond the memory is refused before it is allocated: 10^7 spheres need
    # about 4 GB, here under a 3 GB address-space limit (ulimit -v, as a batch job's).
    def huge(folder):
        def limit():
            resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
        return h.refused(folder, h.stage("generate", *cfg, "--out", "g.h5", "--set",
                                         "sample.count=10000000", "--set", "sample.cell_x=0.02",
                                         "--set", "sample.cell_z=0.02"), 1,
                         "[sample] count", "memory", preexec=limit)
    h.case("B6-generate-beyond-memory", huge)


def fault_cases(h):
    cfg = ["--config", h.config, "--quiet"]
    comp, shear = h.fixture("compact.h5"), h.fixture("shear.h5")
    # Short runs with a resumable checkpoint every few steps, so that a signal often lands
    # during a checkpoint write; inject remeshes every 20 steps.
    shear_args = ["--set", "shear.max_steps=6000", "--set", "shear.checkpoint_every=7"]
    inject_args = ["--set", "inject.max_steps=1000", "--set", "inject.checkpoint_every=7",
                   "--set", "inject.steps_per_pressure_step=100", "--set",
                   "inject.pressure_step=1e5", "--set", "inject.snapshot_pressures=[1e5]",
                   "--set", "fluid.remesh_interval=20", "--set", "output.csv_interval=50"]

    # compact writes its resumable checkpoint on a signal only (it has no checkpoint_every).
    compact_args = ["--set", "compact.max_steps=40000"]
    gen = h.fixture("generate.h5")

    def args_of(stage):
        return {"compact": (compact_args, gen), "shear": (shear_args, comp),
                "inject": (inject_args, shear)}[stage]

    def whole_run(stage):
        """An uninterrupted run in its own folder, run.h5 (once per stage)."""
        folder = os.path.join(h.work, f"whole-{stage}")
        if not os.path.exists(folder):
            os.makedirs(folder)
            extra, src = args_of(stage)
            shutil.copy(src, os.path.join(folder, "in.h5"))
            rc, out = h.run(h.stage(stage, *cfg, "--in", "in.h5", "--out", "run.h5", *extra),
                            folder, timeout=300)
            check(rc == 0, f"uninterrupted {stage}: exit {rc}: {out[-300:]}")
        return folder

    def same_as_whole(folder, stage, names):
        whole = whole_run(stage)
        for n in names:
            rc, out = h.run([h.program("compare"), os.path.join(folder, n),
                             os.path.join(whole, n)], folder)
            check(rc == 0, f"--resume differs from the uninterrupted run in {n}:\n" +
                  "\n".join(l for l in out.splitlines() if "DIFFERS" in l))

    def signal_case(stage, sig, count, delay):
        def fn(folder):
            extra, src = args_of(stage)
            shutil.copy(src, os.path.join(folder, "in.h5"))
            # A previous finished run's outputs must survive an interrupted one.
            old = {}
            if stage == "inject":
                whole = whole_run(stage)
                for f in os.listdir(whole):
                    if f.startswith("run") and not f.endswith(".tmp"):
                        shutil.copy(os.path.join(whole, f), folder)
                old = {k: v for k, v in sha_of_folder(folder).items() if k != "in.h5"}
            args = h.stage(stage, *cfg, "--in", "in.h5", "--out", "run.h5", *extra)
            p = subprocess.Popen(args, cwd=folder, env=ENV, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, text=True)
            time.sleep(delay)
            for k in range(count):
                if p.poll() is None:
                    p.send_signal(sig)
                time.sleep(0.02)
            try:
                out, _ = p.communicate(timeout=HANG_TIMEOUT)
            except subprocess.TimeoutExpired:
                p.kill()
                raise Failure("hang after the signal")
            leftovers = [f for f in os.listdir(folder) if ".tmp." in f]
            rc = p.returncode
            if rc == 0:
                return f"finished before the signal (delay {delay} s)"
            if sig == signal.SIGKILL:
                check(rc == -signal.SIGKILL, f"exit {rc} after SIGKILL")
            else:
                check(rc == 130, f"exit {rc} after {count} SIGTERM, expected 130: {out[-300:]}")
                check(not leftovers, f"temporary files left: {leftovers}")
                check(os.path.exists(os.path.join(folder, "run-resume.h5")),
                      "no resumable checkpoint")
            now = sha_of_folder(folder)
            for k, v in old.items():
                check(now.get(k) == v, f"the previous run's {k} was replaced")
            if not os.path.exists(os.path.join(folder, "run-resume.h5")):
                return "killed before the first resumable checkpoint"
            rc, out = h.run(args + ["--resume"], folder, timeout=300)
            check(rc == 0, f"--resume: exit {rc}: {out[-300:]}")
            names = ["run.h5"]
            if stage == "inject":
                names += sorted(f for f in os.listdir(folder)
                                if f.startswith("run-") and f.endswith(".h5")
                                and "resume" not in f)
            same_as_whole(folder, stage, names)
            return f"exit {'SIGKILL' if sig == signal.SIGKILL else 130}, resumed: " \
                   f"{', '.join(names)} identical"
        return fn

    for stage in ["compact", "shear", "inject"]:
        for sig, count, label in [(signal.SIGKILL, 1, "sigkill"), (signal.SIGTERM, 1, "sigterm"),
                                  (signal.SIGTERM, 2, "double-sigterm")]:
            for delay in [0.3, 1.0]:
                h.case(f"B5-{stage}-{label}-at-{delay}s", signal_case(stage, sig, count, delay))

    def sigint_resume_compare(folder):
        # B11: SIGINT (a deterministic one, before step 120) and --resume: gouge-compare agrees
        # on every inject output, snapshots included.
        shutil.copy(shear, os.path.join(folder, "in.h5"))
        args = h.stage("inject", *cfg, "--in", "in.h5", "--out", "run.h5", *inject_args)
        env = dict(ENV, GOUGE_TEST_INTERRUPT_STEP="120")
        p = subprocess.run(args, cwd=folder, env=env, capture_output=True, text=True,
                           timeout=HANG_TIMEOUT)
        check(p.returncode == 130, f"exit {p.returncode}, expected 130")
        rc, out = h.run(args + ["--resume"], folder, timeout=300)
        check(rc == 0, f"--resume: exit {rc}")
        names = sorted(f for f in os.listdir(folder)
                       if f.startswith("run") and f.endswith(".h5"))
        same_as_whole(folder, "inject", names)
        return f"{', '.join(names)} identical"
    h.case("B11-inject-sigint-resume-compare", sigint_resume_compare)

    def generate_interrupt(folder):
        # B6: generation polls the interrupt flag (2 10^6 spheres take a minute or more).
        args = h.stage("generate", *cfg, "--out", "g.h5", "--set", "sample.count=2000000",
                       "--set", "sample.cell_x=0.01", "--set", "sample.cell_z=0.01")
        p = subprocess.Popen(args, cwd=folder, env=ENV, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
        time.sleep(1.5)
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        try:
            out, _ = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            raise Failure("generate ignored SIGTERM for 20 s")
        check(p.returncode in (130, 1), f"exit {p.returncode}: {out[-200:]}")
        check(not os.listdir(folder), f"files written: {os.listdir(folder)}")
        return f"exit {p.returncode} {time.monotonic() - t0:.2f} s after SIGTERM"
    h.case("B6-generate-interruptible", generate_interrupt)

    def disk_full(folder):
        # A write that fails half way (file size limit 64 KiB): the previous output stays.
        shutil.copy(comp, os.path.join(folder, "in.h5"))
        with open(os.path.join(folder, "run.h5"), "wb") as f:
            f.write(b"previous output")
        before = sha_of_folder(folder)

        def limit():
            resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))
        rc, out = h.run(h.stage("shear", *cfg, "--in", "in.h5", "--out", "run.h5",
                                "--set", "shear.max_steps=20"), folder, preexec=limit)
        check(rc == 1, f"exit {rc}, expected 1: {out[-300:]}")
        check("run.h5" in out and "cannot write" in out, f"unclear message: {out[-300:]}")
        after = sha_of_folder(folder)
        check(after.get("run.h5") == before["run.h5"], "the previous run.h5 was replaced")
        check(not [f for f in after if ".tmp." in f], "temporary file left")
        return out.strip().splitlines()[-1][:110]
    h.case("disk-full-write-fails", disk_full)

    def post_mixed_runs(folder):
        # B10: gouge-post refuses snapshots from two runs.
        whole = whole_run("inject")
        for f in os.listdir(whole):
            if f.startswith("run-") and f.endswith(".h5") and "resume" not in f:
                shutil.copy(os.path.join(whole, f), folder)
        edit(os.path.join(whole, "run-start.h5"), os.path.join(folder, "run-start.h5"), None,
             None, "0" * 64, attr="config_sha256")
        return h.refused(folder, [h.program("post"), "--quiet", "--in", folder, "--out",
                                  os.path.join(h.work, "post-out")], 1, "config_sha256")
    h.case("B10-post-mixed-runs", post_mixed_runs)

    def resume_other_input(folder):
        # B14: --resume from a different --in is refused.
        shutil.copy(comp, os.path.join(folder, "in.h5"))
        edit(comp, os.path.join(folder, "other.h5"), "particles/velocity", (0, 0), 1e-3)
        args = h.stage("shear", *cfg, "--in", "in.h5", "--out", "run.h5", *shear_args)
        p = subprocess.run(args, cwd=folder, env=dict(ENV, GOUGE_TEST_INTERRUPT_STEP="30"),
                           capture_output=True, text=True, timeout=HANG_TIMEOUT)
        check(p.returncode == 130, f"exit {p.returncode}")
        other = h.stage("shear", *cfg, "--in", "other.h5", "--out", "run.h5", *shear_args,
                        "--resume")
        return h.refused(folder, other, 1, "run-resume.h5", "input_sha256")
    h.case("B14-resume-other-input", resume_other_input)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--only", choices=["bad", "faults"])
    ap.add_argument("--keep", action="store_true")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="gouge-robustness-")
    h = Harness(os.path.abspath(a.bin), os.path.abspath(a.source), work)
    t0 = time.monotonic()
    try:
        h.build_fixture()
        print(f"fixture: generate, compact, shear in {time.monotonic() - t0:.1f} s", flush=True)
        if a.only in (None, "bad"):
            bad_input_cases(h)
        if a.only in (None, "faults"):
            fault_cases(h)
    except Failure as e:
        print(f"FAIL  fixture: {e}")
        return 1
    finally:
        if a.keep:
            print(f"kept {work} (the fixture is in base/)")
        else:
            shutil.rmtree(work, ignore_errors=True)
    failed = [r for r in h.results if not r[1]]
    print(f"{len(h.results)} cases, {len(failed)} failed, {time.monotonic() - t0:.0f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
