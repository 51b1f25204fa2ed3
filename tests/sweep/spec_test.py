#!/usr/bin/python3
"""gouge-sweep's spec and its DAG, without running a stage: each bad spec is one line naming
the file and the key, exit 1, nothing written; the instance counts of crossed and zipped
axes follow from which sections each stage reads (pipeline/stage-sections.mk)."""
import json
import os
import unittest

from sweep_support import BASE, sweep, temp_dir, write

GOOD = f'''[sweep]
base = "{BASE}"
seeds = [1, 2]
[sweep.axes]
"inject.shear_stress_ratio" = [0.6, 0.8]
[sweep.engine]
kind = "local"
cpus_per_task = 1
'''


class BadSpecs(unittest.TestCase):
    # (what is changed in GOOD, the text the error must contain after "<file>: ")
    CASES = [
        (("seeds = [1, 2]", "seeds = [1, 2]\nfoo = 3"), "sweep.foo: unknown key"),
        (('"inject.shear_stress_ratio" = [0.6, 0.8]', '"inject.foo" = [1, 2]'),
         'sweep.axes."inject.foo": unknown config key'),
        (("[0.6, 0.8]", "[0.6, -1.0]"), 'sweep.axes."inject.shear_stress_ratio": must be >= 0'),
        (("[0.6, 0.8]", "0.6"), 'sweep.axes."inject.shear_stress_ratio": must be a non-empty '
                                'list'),
        (("[0.6, 0.8]", "[0.6, 0.6]"), 'sweep.axes."inject.shear_stress_ratio": repeated value'),
        (('"inject.shear_stress_ratio" = [0.6, 0.8]',
          '"inject.shear_stress_ratio" = [0.6, 0.8]\n"shear.velocity" = [0.1, 0.2, 0.3]\n'
          '[sweep.zip]'), "sweep.zip: must be a list"),
        (("seeds = [1, 2]", 'seeds = [1, 2]\nzip = [["inject.shear_stress_ratio", '
                            '"shear.velocity"]]'), 'sweep.zip: "shear.velocity" is not in '
                                                   'sweep.axes'),
        (("seeds = [1, 2]", 'seeds = [1, 2]\nzip = [["inject.shear_stress_ratio", '
                            '"sample.count"]]'), 'sweep.zip: "sample.count" is not in'),
        (('kind = "local"', 'kind = "pbs"'), 'sweep.engine.kind: must be "local" or "slurm"'),
        (('kind = "local"', 'kind = "local"\nnodes = 2'), "sweep.engine.nodes: unknown key"),
        (("cpus_per_task = 1", "cpus_per_task = 4096"), "sweep.engine.cpus_per_task: 4096 is "
                                                        "more than"),
        (("cpus_per_task = 1", 'cpus_per_task = 1\ntime = "an hour"'),
         "sweep.engine.time.*: must be a Slurm time"),
        (("seeds = [1, 2]", "seeds = [1, 2.5]"), "sweep.seeds: must be a non-empty list of "
                                                 "integers"),
        (("seeds = [1, 2]", 'seeds = [1, 2]\nstages = ["generate", "shear"]'),
         "sweep.stages: must be the chain"),
        (("seeds = [1, 2]", 'seeds = [1, 2]\nstages = ["generate", "compact", "shear"]'),
         'sweep.axes."inject.shear_stress_ratio": section [inject] is read by none of '
         'sweep.stages'),
        ((f'base = "{BASE}"', 'base = "no-such-scene.toml"'), "sweep.base: no-such-scene.toml: "
                                                             "no such file"),
        (("[sweep.engine]", '[sweep.set]\n"shear.velocty" = 0.1\n[sweep.engine]'),
         'sweep.set."shear.velocty": unknown config key'),
        (("[sweep.engine]", '[sweep.set]\n"sample.seed" = 3\n[sweep.engine]'),
         'sweep.set."sample.seed": the seeds go in sweep.seeds'),
        (("[sweep.axes]", "[sweep.axes\n"), "Expected ']'"),
        (("[sweep]", "[sweep]\n[other]\n[sweep.more]"), "other: unknown table"),
    ]

    def test_each_bad_spec_is_one_line_naming_file_and_key_and_writes_nothing(self):
        tmp = temp_dir("sweep-spec")
        for n, (edit, expected) in enumerate(self.CASES):
            text = GOOD.replace(*edit)
            self.assertNotEqual(text, GOOD, edit)
            spec = write(os.path.join(tmp, f"bad-{n}.toml"), text)
            out = os.path.join(tmp, f"out-{n}")
            for command in ("plan", "run"):
                code, stdout, stderr = sweep(command, spec, "--out", out)
                with self.subTest(case=n, command=command, expected=expected):
                    self.assertEqual(code, 1, stderr)
                    self.assertEqual(len(stderr.strip().splitlines()), 1, stderr)
                    self.assertIn(f"{spec}: ", stderr)
                    self.assertIn(expected, stderr)
                    self.assertFalse(os.path.exists(out), "an output folder was written")

    def test_zipped_axes_of_unequal_length_are_refused(self):
        tmp = temp_dir("sweep-spec")
        text = GOOD.replace('"inject.shear_stress_ratio" = [0.6, 0.8]',
                            '"inject.shear_stress_ratio" = [0.6, 0.8]\n'
                            '"shear.velocity" = [0.1, 0.2, 0.3]').replace(
            "seeds = [1, 2]", 'seeds = [1, 2]\nzip = [["inject.shear_stress_ratio", '
                              '"shear.velocity"]]')
        spec = write(os.path.join(tmp, "zip.toml"), text)
        code, _, stderr = sweep("run", spec, "--out", os.path.join(tmp, "out"))
        self.assertEqual(code, 1)
        self.assertIn(f'{spec}: sweep.zip: zipped axes need as many values each '
                      f'("inject.shear_stress_ratio" has 2, "shear.velocity" has 3)', stderr)
        self.assertFalse(os.path.exists(os.path.join(tmp, "out")))


def plan(text, tmp, name):
    spec = write(os.path.join(tmp, name + ".toml"), text)
    code, stdout, stderr = sweep("plan", spec, "--out", os.path.join(tmp, name), "--json")
    assert code == 0, stderr
    return json.loads(stdout)


class Dag(unittest.TestCase):
    def counts(self, p):
        return {s: v["instances"] for s, v in p["stages"].items()}

    def test_crossed_ratios_share_the_upstream_stages(self):
        # 4 ratios x 5 seeds: [inject] is read by inject alone, so each seed's generate,
        # compact and shear serve its 4 injections: 5 shears, 20 injections.
        tmp = temp_dir("sweep-dag")
        p = plan(GOOD.replace("[0.6, 0.8]", "[0.6, 0.7, 0.8, 0.9]")
                 .replace("seeds = [1, 2]", "seeds = [1, 2, 3, 4, 5]"), tmp, "crossed")
        self.assertEqual(p["points"], 20)
        self.assertEqual(self.counts(p), {"generate": 5, "compact": 5, "shear": 5, "inject": 20})

    def test_zipped_and_crossed_axes(self):
        # A [shear] axis makes shears differ; zipped with the ratio it pairs values
        # (2 points a seed), crossed it multiplies them (4 a seed).
        tmp = temp_dir("sweep-dag")
        two = GOOD.replace('"inject.shear_stress_ratio" = [0.6, 0.8]',
                           '"inject.shear_stress_ratio" = [0.6, 0.8]\n'
                           '"shear.velocity" = [0.1, 0.2]')
        crossed = plan(two, tmp, "crossed")
        self.assertEqual(crossed["points"], 8)
        self.assertEqual(self.counts(crossed),
                         {"generate": 2, "compact": 2, "shear": 4, "inject": 8})
        zipped = plan(two.replace("seeds = [1, 2]", 'seeds = [1, 2]\nzip = [['
                                  '"inject.shear_stress_ratio", "shear.velocity"]]'), tmp, "zip")
        self.assertEqual(zipped["points"], 4)
        self.assertEqual(self.counts(zipped),
                         {"generate": 2, "compact": 2, "shear": 4, "inject": 4})

    def test_an_inject_key_changes_only_the_injections(self):
        # Instance names are the hashes of the sections each stage reads: an [inject] edit
        # renames the injections and nothing upstream; a [compact] edit renames compact,
        # shear and inject (shear reads [compact] and its input), not generate.
        tmp = temp_dir("sweep-dag")
        a = plan(GOOD, tmp, "a")
        b = plan(GOOD.replace("[sweep.engine]", '[sweep.set]\n"inject.pressure_step" = 3e5\n'
                                                '[sweep.engine]'), tmp, "b")
        c = plan(GOOD.replace("[sweep.engine]", '[sweep.set]\n"compact.damping" = 0.25\n'
                                                '[sweep.engine]'), tmp, "c")
        names = lambda p, s: set(p["stages"][s]["names"])  # noqa: E731
        for s in ("generate", "compact", "shear"):
            self.assertEqual(names(a, s), names(b, s), s)
        self.assertFalse(names(a, "inject") & names(b, "inject"))
        self.assertEqual(names(a, "generate"), names(c, "generate"))
        for s in ("compact", "shear", "inject"):
            self.assertFalse(names(a, s) & names(c, s), s)


if __name__ == "__main__":
    unittest.main(verbosity=2)
