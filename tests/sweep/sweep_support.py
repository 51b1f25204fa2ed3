"""What the sweep tests share: the programs (GOUGE_BIN_DIR, set by ctest), writing a spec
into a temporary folder, running gouge-sweep and reading its tables."""
import atexit
import csv
import os
import shutil
import subprocess
import tempfile

SOURCE = os.environ.get("GOUGE_SOURCE_DIR",
                        os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("GOUGE_BIN_DIR", os.path.join(SOURCE, "build", "bin"))
SWEEP = os.path.join(BIN, "gouge-sweep")
TEST_SPEC = os.path.join(SOURCE, "configs", "sweep-test.toml")
BASE = os.path.join(SOURCE, "configs", "test_small.toml")
ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")


def sweep(*args, env=None):
    """(exit code, stdout, stderr) of gouge-sweep ARGS."""
    r = subprocess.run([SWEEP, *args], capture_output=True, text=True, env=env or ENV)
    return r.returncode, r.stdout, r.stderr


def temp_dir(name):
    """A fresh temporary folder, removed when the test program exits."""
    d = tempfile.mkdtemp(prefix=f"gouge-test-{name}-")
    atexit.register(shutil.rmtree, d, True)
    return d


def test_spec_text():
    """configs/sweep-test.toml with its base as an absolute path (for specs written elsewhere)."""
    with open(TEST_SPEC) as f:
        return f.read().replace('base = "test_small.toml"', f'base = "{BASE}"')


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def read_table(path, drop_suffix="_wall_s"):
    """results.csv as a header and rows of strings, without the wall-time columns (they are
    measurements; every other cell is a checkpoint's value written as its shortest repr)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, h in enumerate(rows[0]) if not h.endswith(drop_suffix)]
    return [[r[i] for i in keep] for r in rows]


def compare(a, b, ignore=()):
    """gouge-compare A B: bit-exact (rtol = atol = 0), every dataset and attribute but
    those in `ignore`."""
    argv = [os.path.join(BIN, "gouge-compare"), a, b]
    for name in ignore:
        argv += ["--ignore", name]
    r = subprocess.run(argv, capture_output=True, text=True, env=ENV)
    return r.returncode, r.stdout + r.stderr


def failing_spec_text():
    """One seed, 2 ratios x [time] max_overlap_ratio 0.2 and 1e-9: the tiny value passes
    generate's loose packing into compact but makes shear refuse the compacted one (exit 1),
    so one shear fails and its two injections never run; the other branch runs to the end."""
    return test_spec_text().replace("seeds = [1, 2]", "seeds = [1]").replace(
        '"inject.shear_stress_ratio" = [0.6, 0.8]',
        '"inject.shear_stress_ratio" = [0.6, 0.8]\n"time.max_overlap_ratio" = [0.2, 1e-9]')


# The instance states failing_spec_text() leaves, by (stage, state).
FAILING_STATES = {("generate", "done"): 1, ("compact", "done"): 2, ("shear", "done"): 1,
                  ("shear", "failed"): 1, ("inject", "done"): 2, ("inject", "pending"): 2}


def state_counts(rows):
    """`status --json` rows counted by (stage, state)."""
    c = {}
    for r in rows:
        c[(r["stage"], r["state"])] = c.get((r["stage"], r["state"]), 0) + 1
    return c
