"""The DAG of stage instances. A point needs a stage's output only through the config
sections that stage reads (pipeline/stage-sections.mk, the Makefile's list), so an instance
is named by its stage and the hash of those sections' normal form (gouge-config's) and of
its upstream instance: points that differ only in [inject] share generate, compact, shear.
"""
import hashlib
import json
import os
import re
import socket
import subprocess
from dataclasses import dataclass, field

from .spec import CHAIN, SweepError, toml_value


def read_sections(path):
    """stage -> [sections] from the Makefile fragment `SECTIONS_<stage> := a b c`."""
    out = {}
    try:
        with open(path) as f:
            for line in f:
                m = re.match(r"\s*SECTIONS_(\w+)\s*:?=\s*(.*)", line)
                if m:
                    out[m.group(1)] = m.group(2).split()
    except OSError as e:
        raise SweepError(f"{path}: cannot read ({e.strerror})")
    missing = [s for s in CHAIN if s not in out]
    if missing:
        raise SweepError(f"{path}: SECTIONS_{missing[0]}: missing")
    return out


class Config:
    """gouge-config, which validates a scene and prints sections in normal form."""

    def __init__(self, bin_dir, base):
        self.program = os.path.join(bin_dir, "gouge-config")
        self.base = base
        self.cache = {}

    def normal_form(self, sets, sections):
        """(ok, text): the sections in normal form, or gouge-config's one-line error."""
        key = (tuple(sets), tuple(sections))
        if key not in self.cache:
            argv = [self.program, "--config", self.base]
            for s in sets:
                argv += ["--set", s]
            if sections:
                argv += ["--sections", ",".join(sections)]
            try:
                r = subprocess.run(argv, capture_output=True, text=True)
            except OSError as e:
                raise SweepError(f"{self.program}: cannot run ({e.strerror}); build first")
            if r.returncode == 0:
                self.cache[key] = (True, r.stdout)
            else:
                msg = (r.stderr.strip().splitlines() or ["failed"])[-1]
                self.cache[key] = (False, msg.replace("gouge-config: error: ", ""))
        return self.cache[key]

    def sections(self, sets):
        """(ok, {section: its text}) from one call: gouge-config prints each top-level
        table (and its subtables) as one block under its [header], in sorted order."""
        ok, text = self.normal_form(sets, [])
        if not ok:
            return ok, text
        blocks, name = {}, None
        for line in text.splitlines(keepends=True):
            m = re.match(r"\[\[?\s*([A-Za-z0-9_-]+)", line)
            if m:
                name = m.group(1)
            if name is not None:
                blocks[name] = blocks.get(name, "") + line
        return True, {n: b.strip("\n") + "\n" for n, b in blocks.items()}

    def base_seed(self):
        import tomllib
        ok, text = self.normal_form([], ["sample"])
        if not ok:
            raise SweepError(text)
        return tomllib.loads(text).get("sample", {}).get("seed", 1)


@dataclass
class Instance:
    stage: str
    hash: str
    upstream: "Instance | None"
    sections_text: str  # the stage's own sections: what its hash covers
    config_text: str  # every section of the stage and its upstream: its config.toml
    points: list = field(default_factory=list)  # indices of the points that use it
    children: list = field(default_factory=list)

    @property
    def name(self):
        return f"{self.stage}-{self.hash}"

    def dir(self, out):
        return os.path.join(out, self.name)

    def checkpoint(self, out):
        return os.path.join(self.dir(out), f"{self.stage}.h5")


def validate_values(spec, cfg):
    """Each axis value and [sweep.set] entry alone, so an error names its key."""
    common = [f"{k}={toml_value(v)}" for k, v in spec.common.items()]
    ok, msg = cfg.normal_form(common, [])
    if not ok:
        for k, v in spec.common.items():
            ok1, msg1 = cfg.normal_form([f"{k}={toml_value(v)}"], [])
            if not ok1:
                raise SweepError(f"{spec.path}: sweep.set.\"{k}\": {_why(msg1)}")
        raise SweepError(f"{spec.path}: sweep.set: {msg}")
    for k, values in spec.axes.items():
        for v in values:
            ok, msg = cfg.normal_form(common + [f"{k}={toml_value(v)}"], [])
            if not ok:
                raise SweepError(f"{spec.path}: sweep.axes.\"{k}\": {_why(msg)}")


def _why(msg):
    """gouge-config's reason without its file and key prefix: "configs/x.toml: [inject] foo:
    unknown key" -> "unknown config key"."""
    m = re.match(r"^.*?: \[[^\]]+\](?: [^:]+)?: (.*)$", msg)
    why = m.group(1) if m else msg
    return {"unknown key": "unknown config key",
            "unknown section": "unknown config section"}.get(why, why)


def build(spec, sections, cfg):
    """Instances by stage (in first-use order) and, per point, its chain of instances."""
    validate_values(spec, cfg)
    by_name = {}
    levels = {s: [] for s in spec.stages}
    chains = []
    for i, p in enumerate(spec.points):
        sets = p.sets(spec.common)
        ok, blocks = cfg.sections(sets)
        if not ok:
            where = ", ".join(f"{k} = {v}" for k, v in p.values.items())
            raise SweepError(f"{spec.path}: the point ({where}{', ' if where else ''}"
                             f"sample.seed = {p.seed}): {blocks}")
        up = None
        chain = []
        read = set()
        for stage in spec.stages:
            read |= set(sections[stage])
            own = "\n".join(b for n, b in blocks.items() if n in sections[stage])
            full = "\n".join(b for n, b in blocks.items() if n in read)
            h = hashlib.sha256(f"{stage}\n{up.hash if up else ''}\n{own}".encode()).hexdigest()
            name = f"{stage}-{h[:12]}"
            inst = by_name.get(name)
            if inst is None:
                inst = Instance(stage, h[:12], up, own, full)
                by_name[name] = inst
                levels[stage].append(inst)
                if up:
                    up.children.append(inst)
            inst.points.append(i)
            chain.append(inst)
            up = inst
        chains.append(chain)
    return levels, chains


# --- what each instance's folder says about it -------------------------------------------

STATUS = "status.json"


def read_status(out, inst):
    try:
        with open(os.path.join(inst.dir(out), STATUS)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def read_submitted(out, inst):
    """The Slurm job (array task "123_4") an instance was last submitted as, or None."""
    try:
        with open(os.path.join(inst.dir(out), "slurm.json")) as f:
            return json.load(f).get("job")
    except (OSError, ValueError):
        return None


def _alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except (OSError, TypeError):
        return False


def state(out, inst, queue=None):
    """done, failed, interrupted, running, queued or pending, from the instance's status
    file and, for Slurm, `queue` (job -> squeue state) from squeue."""
    st = read_status(out, inst)
    code = st.get("exit_code")
    submitted = read_submitted(out, inst)
    if queue is not None and submitted in queue:
        return "running" if queue[submitted] in ("R", "CG") else "queued"
    if st.get("state") == "running":
        here = st.get("host") == socket.gethostname() and not st.get("slurm_job")
        if here and _alive(st.get("pid")):
            return "running"
        # The job died without recording its exit (SIGKILL, a lost node): what it left.
        resume = os.path.join(inst.dir(out), f"{inst.stage}-resume.h5")
        return "interrupted" if os.path.exists(resume) else "failed"
    if code == 0 and os.path.exists(inst.checkpoint(out)):
        return "done"
    if code == 130:
        return "interrupted"
    if code is not None:
        return "failed"
    return "pending"


def needs_run(out, levels, queue=None):
    """Instances to run: not done (nor queued or running), and those downstream of one
    that will run."""
    todo = set()
    for insts in levels.values():
        for inst in insts:
            st = state(out, inst, queue)
            if st in ("queued", "running"):
                continue
            if st != "done" or (inst.upstream and inst.upstream.name in todo):
                todo.add(inst.name)
    return todo


def write_instance(out, inst, threads):
    """The instance folder: config.toml (normal form), sections.toml (what its hash covers),
    job.json (what the job runs)."""
    d = inst.dir(out)
    os.makedirs(d, exist_ok=True)
    for name, text in (("config.toml", inst.config_text), ("sections.toml", inst.sections_text)):
        p = os.path.join(d, name)
        if not os.path.exists(p):
            with open(p + ".tmp", "w") as f:
                f.write(text)
            os.replace(p + ".tmp", p)
    job = {"stage": inst.stage, "threads": threads,
           "input": os.path.join("..", inst.upstream.name, f"{inst.upstream.stage}.h5")
           if inst.upstream else None}
    with open(os.path.join(d, "job.json.tmp"), "w") as f:
        json.dump(job, f, indent=1)
    os.replace(os.path.join(d, "job.json.tmp"), os.path.join(d, "job.json"))
