"""The Slurm engine: job arrays per stage level, each task one instance, chained so that a
task waits for its own upstream instance only.

A level's instances whose upstream is queued or running are grouped by the upstream's
array; the k-th child of each upstream task goes into array k of that group, with the
upstream's task ids as its own, and --dependency=aftercorr:<upstream array> makes each
task wait for its corresponding task (afterok on that task alone). With
--kill-on-invalid-dep=yes a failed instance cancels its dependents only. Instances whose
upstream is done go into one array without a dependency.
"""
import json
import os
import shlex
import subprocess
import sys
import time

from . import dag


def _run(argv):
    try:
        return subprocess.run(argv, capture_output=True, text=True)
    except OSError as e:
        return subprocess.CompletedProcess(argv, 127, "", f"{argv[0]}: {e.strerror}")


def queue():
    """Our jobs in the queue: "<array>_<task>" (or "<job>") -> squeue state (PD, R, CG...)."""
    r = _run(["squeue", "-h", "-r", "-u", os.environ.get("USER") or _whoami(), "-o", "%i %t"])
    if r.returncode != 0:
        raise RuntimeError(f"squeue: {(r.stderr.strip().splitlines() or ['failed'])[-1]}")
    out = {}
    for line in r.stdout.split("\n"):
        parts = line.split()
        if len(parts) == 2:
            out[parts[0]] = parts[1]
    return out


def _whoami():
    import pwd
    return pwd.getpwuid(os.getuid()).pw_name


def accounting(jobs):
    """sacct's State and ExitCode by job, or {} when accounting is off (then the status
    files the jobs write are all there is)."""
    if not jobs:
        return {}
    r = _run(["sacct", "-n", "-P", "-X", "-o", "JobID,State,ExitCode", "-j",
              ",".join(sorted({j.split("_")[0] for j in jobs}))])
    if r.returncode != 0:
        return {}
    out = {}
    for line in r.stdout.splitlines():
        f = line.split("|")
        if len(f) == 3:
            out[f[0]] = (f[1], f[2])
    return out


def _script(work, name, stage, tasks, engine, launcher):
    lines = ["#!/bin/bash", f"#SBATCH --job-name=gouge-{stage}",
             f"#SBATCH --cpus-per-task={engine.cpus_per_task}", "#SBATCH --ntasks=1",
             f"#SBATCH --output={os.path.join(work, name)}-%A_%a.out"]
    for k in ("partition", "account", "qos"):
        if getattr(engine, k):
            lines.append(f"#SBATCH --{k}={getattr(engine, k)}")
    limit = engine.time.get(stage, engine.time.get("*"))
    if limit:
        lines.append(f"#SBATCH --time={limit}")
    lines += [f"#SBATCH {x}" if not x.startswith("#SBATCH") else x for x in engine.sbatch]
    lines += engine.setup
    table = os.path.join(work, name + ".tasks")
    with open(table, "w") as f:
        f.write("".join(f"{k} {d}\n" for k, d in tasks))
    lines += [f"dir=$(awk -v i=\"$SLURM_ARRAY_TASK_ID\" '$1 == i {{print $2}}' "
              f"{shlex.quote(table)})",
              f"exec {shlex.quote(sys.executable)} {shlex.quote(launcher)} exec \"$dir\""]
    path = os.path.join(work, name + ".sh")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def _mark_submitted(out, inst, job):
    d = inst.dir(out)
    with open(os.path.join(d, "slurm.json"), "w") as f:
        json.dump({"job": job, "submitted": time.time()}, f)
    st = dag.read_status(out, inst)
    st["state"] = "submitted"
    st.pop("exit_code", None)
    with open(os.path.join(d, dag.STATUS + ".tmp"), "w") as f:
        json.dump(st, f, indent=1)
    os.replace(os.path.join(d, dag.STATUS + ".tmp"), os.path.join(d, dag.STATUS))


def submit(out, levels, todo, launcher, engine, q):
    """Submits the instances in `todo`; returns the sbatch job ids it made."""
    work = os.path.abspath(os.path.join(out, ".sweep", "slurm"))
    os.makedirs(work, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S")
    job_of = {}  # instance name -> "<array>_<task>" of its queued or submitted job
    for insts in levels.values():
        for i in insts:
            j = dag.read_submitted(out, i)
            if j in q:
                job_of[i.name] = j
    made = []
    for stage, insts in levels.items():
        run = [i for i in insts if i.name in todo]
        free = [i for i in run if not (i.upstream and i.upstream.name in job_of)]
        groups = {}  # upstream array -> upstream task -> [children]
        for i in run:
            if i not in free:
                array, task = job_of[i.upstream.name].split("_")
                groups.setdefault(array, {}).setdefault(int(task), []).append(i)
        batches = []
        if free:
            batches.append((None, list(enumerate(free))))
        for array, by_task in groups.items():
            for k in range(max(len(c) for c in by_task.values())):
                batches.append((array, [(t, c[k]) for t, c in sorted(by_task.items())
                                        if len(c) > k]))
        for n, (after, tasks) in enumerate(batches):
            name = f"{stamp}-{stage}-{n}"
            script = _script(work, name, stage,
                             [(t, os.path.abspath(i.dir(out))) for t, i in tasks], engine,
                             launcher)
            argv = ["sbatch", "--parsable", "--array=" + ",".join(str(t) for t, _ in tasks)]
            if after:
                argv += [f"--dependency=aftercorr:{after}", "--kill-on-invalid-dep=yes"]
            r = _run(argv + [script])
            if r.returncode != 0:
                raise RuntimeError(f"sbatch {script}: "
                                   f"{(r.stderr.strip().splitlines() or ['failed'])[-1]}")
            array = r.stdout.strip().split(";")[0]
            made.append(array)
            print(f"[sweep] slurm: {stage}: array {array} of {len(tasks)} "
                  f"{'after ' + after if after else '(no dependency)'}", flush=True)
            for t, i in tasks:
                job_of[i.name] = f"{array}_{t}"
                _mark_submitted(out, i, f"{array}_{t}")
    return made
