"""One instance's job, as both engines run it (`gouge-sweep exec DIR`): the stage program
with the instance's config, --threads from cpus_per_task, OMP_WAIT_POLICY=PASSIVE and one
BLAS thread; --resume when the stage left a resumable checkpoint (exit 130 at a time
limit); the log appended to DIR/log and the outcome in DIR/status.json."""
import fcntl
import json
import os
import signal
import socket
import subprocess
import time

from .spec import RESUMABLE

JOBS_LOG = "jobs.log"  # local engine: one line per job (start, end, slot, cpus)


def _write_json(path, obj):
    with open(path + ".tmp", "w") as f:
        json.dump(obj, f, indent=1)
    os.replace(path + ".tmp", path)


def _take_slot(slot_dir, slots):
    """A free job slot of the local engine: make runs at most `slots` jobs, so one of the
    lock files is free; the slot's cores are the job's and no other job's."""
    for k in range(slots):
        f = open(os.path.join(slot_dir, f"slot-{k}.lock"), "w")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return k, f
        except BlockingIOError:
            f.close()
    raise RuntimeError(f"{slot_dir}: no free job slot of {slots} (more jobs than slots?)")


def slot_cpus(k, per_job):
    cpus = sorted(os.sched_getaffinity(0))
    return cpus[k * per_job:(k + 1) * per_job]


def run_instance(inst_dir, bin_dir, slot_dir=None, slots=0):
    with open(os.path.join(inst_dir, "job.json")) as f:
        job = json.load(f)
    stage, threads = job["stage"], job["threads"]
    out = f"{stage}.h5"
    status_path = os.path.join(inst_dir, "status.json")
    try:
        with open(status_path) as f:
            before = json.load(f)
    except (OSError, ValueError):
        before = {}
    resume = stage in RESUMABLE and os.path.exists(os.path.join(inst_dir, f"{stage}-resume.h5"))
    argv = [os.path.join(bin_dir, f"gouge-{stage}"), "--config", "config.toml", "--out", out,
            "--threads", str(threads)]
    if job["input"]:
        argv += ["--in", job["input"]]
    if resume:
        argv.append("--resume")

    env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE", OPENBLAS_NUM_THREADS="1",
               OMP_NUM_THREADS=str(threads))
    slot, lock, cpus = None, None, sorted(os.sched_getaffinity(0))
    if slot_dir:
        slot, lock = _take_slot(slot_dir, slots)
        cpus = slot_cpus(slot, threads)
        env["OMP_PROC_BIND"] = "true"
    attempt = before.get("attempts", 0) + 1
    slurm = os.environ.get("SLURM_ARRAY_JOB_ID")
    slurm_job = (f"{slurm}_{os.environ.get('SLURM_ARRAY_TASK_ID')}" if slurm
                 else os.environ.get("SLURM_JOB_ID"))
    common = {"stage": stage, "attempts": attempt, "host": socket.gethostname(), "cpus": cpus,
              "slot": slot, "slurm_job": slurm_job, "log": "log", "resumed": resume}
    _write_json(status_path, dict(common, state="running", pid=os.getpid(), started=time.time()))

    # The scheduler's SIGTERM (time limit, scancel) reaches the stage itself, which writes
    # its resumable checkpoint and exits 130; this wrapper only waits to record that.
    got = []
    for s in (signal.SIGTERM, signal.SIGINT):
        signal.signal(s, lambda n, _f: got.append(n))
    t0 = time.time()
    with open(os.path.join(inst_dir, "log"), "a") as log:
        log.write(f"# gouge-sweep: attempt {attempt} on {common['host']}, cpus "
                  f"{','.join(map(str, cpus))}{', job ' + slurm_job if slurm_job else ''}: "
                  f"{' '.join(os.path.basename(a) if i == 0 else a for i, a in enumerate(argv))}\n")
        log.flush()
        p = subprocess.Popen(argv, cwd=inst_dir, stdout=log, stderr=subprocess.STDOUT, env=env,
                             preexec_fn=(lambda: os.sched_setaffinity(0, cpus)) if slot_dir
                             else None)
        while True:
            try:
                rc = p.wait()
                break
            except InterruptedError:
                continue
    t1 = time.time()
    rc = rc if rc >= 0 else 128 - rc
    wall = t1 - t0 + (before.get("wall_s", 0.0) if resume else 0.0)
    _write_json(status_path, dict(common, state="exited", exit_code=rc, wall_s=wall,
                                  finished=t1))
    name = os.path.basename(os.path.normpath(inst_dir))
    outcome = {0: "done", 130: "interrupted (resumable)"}.get(rc, "failed")
    print(f"[sweep] {name}: {outcome}, exit {rc}, {t1 - t0:.1f} s on cpus "
          f"{','.join(map(str, cpus))}" + ("" if rc == 0 else
                                          f"; log {os.path.join(inst_dir, 'log')}"), flush=True)
    if slot_dir:
        with open(os.path.join(slot_dir, JOBS_LOG), "a") as f:
            f.write(json.dumps({"instance": name,
                                "start": t0, "end": t1, "slot": slot, "cpus": cpus,
                                "threads": threads, "exit_code": rc}) + "\n")
        lock.close()
    return rc
