"""The sweep spec: a TOML file with a [sweep] table (docs/sweeps.md lists every key).

Everything is checked before anything is written: an unknown key or a wrong value is a
SweepError naming the spec file and the key, which the command line prints on one line.
"""
import itertools
import math
import os
import re
import tomllib
from dataclasses import dataclass, field

# The chain of stage programs a sweep can run, each reading its predecessor's checkpoint.
CHAIN = ["generate", "compact", "shear", "inject"]
RESUMABLE = {"compact", "shear", "inject"}

# The attributes collect reads when the spec does not say, by the last stage run.
DEFAULT_COLLECT = {
    "generate": [],
    "compact": ["porosity_gap", "coordination", "normal_stress"],
    "shear": ["mu_ss", "porosity_ss", "tau_ss", "mu_ss_std", "steady"],
    "inject": ["critical_pressure", "slip", "mu_ss", "porosity_ss", "tau_ss"],
}

SWEEP_KEYS = {"base", "stages", "seeds", "axes", "zip", "set", "collect", "engine"}
ENGINE_KEYS = {"kind", "cpus_per_task", "jobs", "partition", "account", "qos", "time",
               "sbatch", "setup"}
ENGINES = {"local", "slurm"}


class SweepError(Exception):
    """A user error: one line naming the file and the key."""


@dataclass
class Engine:
    kind: str = "local"
    cpus_per_task: int = 1
    jobs: int = 0  # local: parallel jobs; 0 = cores / cpus_per_task
    partition: str = ""
    account: str = ""
    qos: str = ""
    time: dict = field(default_factory=dict)  # stage (or "*") -> Slurm time limit
    sbatch: list = field(default_factory=list)  # extra "#SBATCH" option lines
    setup: list = field(default_factory=list)  # shell lines run before each job


@dataclass
class Point:
    """One run point: its axis values (in axis order) and its seed."""
    values: dict  # axis key -> value
    seed: int

    def sets(self, common):
        """The --set overrides of this point: the spec's [sweep.set], its axes, its seed."""
        out = [f"{k}={toml_value(v)}" for k, v in common.items()]
        out += [f"{k}={toml_value(v)}" for k, v in self.values.items()]
        return out + [f"sample.seed={self.seed}"]


@dataclass
class Spec:
    path: str
    base: str
    stages: list
    seeds: list
    axes: dict  # key -> list of values, in file order
    zip_groups: list  # lists of axis keys zipped together
    common: dict  # [sweep.set]: key -> value for every point
    collect: list
    engine: Engine
    points: list = field(default_factory=list)


def toml_value(v):
    """A TOML literal for --set (gouge-config parses the right-hand side as TOML)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(type(v))


def _quoted(key):
    return f'"{key}"' if "." in key else key


def _resolve(path, spec_path):
    """A relative path: from the spec's folder, else from the current folder."""
    beside = os.path.join(os.path.dirname(spec_path), path)
    return path if os.path.isabs(path) or not os.path.exists(beside) else beside


def _check_keys(table, allowed, where, path):
    for k in table:
        if k not in allowed:
            raise SweepError(f"{path}: {where}.{_quoted(k)}: unknown key")


def _int_list(v, where, path):
    if not isinstance(v, list) or not v or not all(
            isinstance(x, int) and not isinstance(x, bool) for x in v):
        raise SweepError(f"{path}: {where}: must be a non-empty list of integers")
    if len(set(v)) != len(v):
        raise SweepError(f"{path}: {where}: repeated value")
    return v


def _config_key(key, where, path):
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*", key):
        raise SweepError(f"{path}: {where}.{_quoted(key)}: must be a config key section.key")
    if key == "sample.seed":
        raise SweepError(f"{path}: {where}.{_quoted(key)}: the seeds go in sweep.seeds")


def _engine(t, path, cores):
    if not isinstance(t, dict):
        raise SweepError(f"{path}: sweep.engine: must be a table")
    _check_keys(t, ENGINE_KEYS, "sweep.engine", path)
    e = Engine()
    e.kind = t.get("kind", "local")
    if e.kind not in ENGINES:
        raise SweepError(f"{path}: sweep.engine.kind: must be \"local\" or \"slurm\", not {e.kind!r}")
    for k in ("cpus_per_task", "jobs"):
        v = t.get(k, getattr(e, k))
        if not isinstance(v, int) or isinstance(v, bool) or v < (1 if k == "cpus_per_task" else 0):
            raise SweepError(f"{path}: sweep.engine.{k}: must be an integer >= "
                             f"{1 if k == 'cpus_per_task' else 0}")
        setattr(e, k, v)
    if e.kind == "local" and e.cpus_per_task > cores:
        raise SweepError(f"{path}: sweep.engine.cpus_per_task: {e.cpus_per_task} is more than "
                         f"the {cores} cores of this machine")
    for k in ("partition", "account", "qos"):
        v = t.get(k, "")
        if not isinstance(v, str):
            raise SweepError(f"{path}: sweep.engine.{k}: must be a string")
        setattr(e, k, v)
    tl = t.get("time", {})
    if isinstance(tl, str):
        tl = {"*": tl}
    if not isinstance(tl, dict):
        raise SweepError(f"{path}: sweep.engine.time: must be a string or a table by stage")
    for k, v in tl.items():
        if k != "*" and k not in CHAIN:
            raise SweepError(f"{path}: sweep.engine.time.{k}: unknown stage")
        if not isinstance(v, str) or not re.fullmatch(r"(\d+-)?\d+(:\d+){0,2}", v):
            raise SweepError(f"{path}: sweep.engine.time.{k}: must be a Slurm time like "
                             f"\"30\", \"1:30:00\" or \"2-00:00:00\"")
    e.time = tl
    for k in ("sbatch", "setup"):
        v = t.get(k, [])
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise SweepError(f"{path}: sweep.engine.{k}: must be a list of strings")
        setattr(e, k, v)
    return e


def _combine(spec):
    """The run points: zip groups and single axes crossed with each other, then the seeds."""
    first = {g[0]: g for g in spec.zip_groups}
    grouped = {k for g in spec.zip_groups for k in g}
    factors = []  # each factor: a list of {key: value} dicts
    for key in spec.axes:
        if key in first:
            g = first[key]
            factors.append([dict(zip(g, vs)) for vs in zip(*(spec.axes[k] for k in g))])
        elif key not in grouped:
            factors.append([{key: v} for v in spec.axes[key]])
    points = []
    for combo in itertools.product(*factors):
        values = {}
        for d in combo:
            values.update(d)
        for seed in spec.seeds:
            points.append(Point({k: values[k] for k in spec.axes}, seed))
    return points


def load_spec(path, sections, cores, engine_kind=None):
    """Reads and checks a spec. `sections` maps stage -> list of config sections it reads."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as e:
        raise SweepError(f"{path}: cannot read ({e.strerror})")
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{path}: {e}")
    for k in doc:
        if k != "sweep":
            raise SweepError(f"{path}: {k}: unknown table (a sweep spec has only [sweep])")
    t = doc.get("sweep")
    if not isinstance(t, dict):
        raise SweepError(f"{path}: sweep: missing table [sweep]")
    _check_keys(t, SWEEP_KEYS, "sweep", path)

    base = t.get("base")
    if not isinstance(base, str):
        raise SweepError(f"{path}: sweep.base: required, the scene config every point starts from")
    base = _resolve(base, path)
    if not os.path.isfile(base):
        raise SweepError(f"{path}: sweep.base: {t['base']}: no such file")

    stages = t.get("stages", CHAIN)
    if (not isinstance(stages, list) or not stages or any(s not in CHAIN for s in stages)
            or stages != CHAIN[:len(stages)]):
        raise SweepError(f"{path}: sweep.stages: must be the chain {CHAIN} or a start of it")

    seeds = _int_list(t["seeds"], "sweep.seeds", path) if "seeds" in t else None

    axes = t.get("axes", {})
    if not isinstance(axes, dict):
        raise SweepError(f"{path}: sweep.axes: must be a table of config key = [values]")
    read = {s for st in stages for s in sections[st]}
    for key, values in axes.items():
        _config_key(key, "sweep.axes", path)
        if not isinstance(values, list) or not values:
            raise SweepError(f"{path}: sweep.axes.\"{key}\": must be a non-empty list of values")
        if any(isinstance(v, dict) for v in values):
            raise SweepError(f"{path}: sweep.axes.\"{key}\": values must be numbers, strings, "
                             f"booleans or lists")
        if len({toml_value(v) for v in values}) != len(values):
            raise SweepError(f"{path}: sweep.axes.\"{key}\": repeated value")
        if key.split(".")[0] not in read:
            raise SweepError(f"{path}: sweep.axes.\"{key}\": section [{key.split('.')[0]}] is "
                             f"read by none of sweep.stages")

    zip_groups = t.get("zip", [])
    if not isinstance(zip_groups, list) or not all(
            isinstance(g, list) and len(g) >= 2 and all(isinstance(k, str) for k in g)
            for g in zip_groups):
        raise SweepError(f"{path}: sweep.zip: must be a list of lists of two or more axis keys")
    seen = set()
    for g in zip_groups:
        for k in g:
            if k not in axes:
                raise SweepError(f"{path}: sweep.zip: \"{k}\" is not in sweep.axes")
            if k in seen:
                raise SweepError(f"{path}: sweep.zip: \"{k}\" is in two groups")
            seen.add(k)
        if len({len(axes[k]) for k in g}) != 1:
            counts = ", ".join(f"\"{k}\" has {len(axes[k])}" for k in g)
            raise SweepError(f"{path}: sweep.zip: zipped axes need as many values each ({counts})")
    # A group is crossed with the rest in the place of its first key in sweep.axes.
    order = list(axes)
    zip_groups = [sorted(g, key=order.index) for g in zip_groups]

    common = t.get("set", {})
    if not isinstance(common, dict):
        raise SweepError(f"{path}: sweep.set: must be a table of config key = value")
    for key, v in common.items():
        _config_key(key, "sweep.set", path)
        if key in axes:
            raise SweepError(f"{path}: sweep.set.\"{key}\": is also an axis")
        if isinstance(v, dict):
            raise SweepError(f"{path}: sweep.set.\"{key}\": must be a value, not a table")

    collect = t.get("collect", DEFAULT_COLLECT[stages[-1]])
    if not isinstance(collect, list) or not all(
            isinstance(c, str) and re.fullmatch(r"([a-z]+\.)?[A-Za-z_][A-Za-z0-9_]*", c)
            for c in collect):
        raise SweepError(f"{path}: sweep.collect: must be a list of attribute names "
                         f"(\"mu_ss\" or \"shear.mu_ss\")")
    for c in collect:
        if "." in c and c.split(".")[0] not in stages:
            raise SweepError(f"{path}: sweep.collect: \"{c}\": stage {c.split('.')[0]} is not "
                             f"in sweep.stages")

    engine = _engine(t.get("engine", {}), path, cores)
    if engine_kind:
        engine.kind = engine_kind
    spec = Spec(path, base, stages, seeds, dict(axes), zip_groups, dict(common), collect, engine)
    return spec


def finish_points(spec, base_seed):
    """Seeds default to the base config's [sample] seed."""
    if spec.seeds is None:
        spec.seeds = [base_seed]
    spec.points = _combine(spec)
    return spec
