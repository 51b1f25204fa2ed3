"""The local engine: a Makefile of the instances to run, one rule each depending on its
upstream instance, run with `make -k -j J`, J = cores / cpus_per_task job slots. Each job
takes a free slot (a lock file) and runs pinned to that slot's cores, so jobs x threads
never exceed the cores and no two jobs share one. make -k runs every branch it can: a
failed instance stops only its dependents.

make runs in a process group of its own, and a SIGINT, SIGTERM or SIGHUP to gouge-sweep
is passed on to that whole group: each stage program writes its resumable checkpoint and
exits 130, and no job outlives the sweep (a `kill` of gouge-sweep alone once left make
starting job after job)."""
import os
import shlex
import signal
import subprocess
import sys

SLOTS = "slots"


def cores():
    return len(os.sched_getaffinity(0))


def slot_count(engine):
    per_job = engine.cpus_per_task
    fit = max(1, cores() // per_job)
    return min(engine.jobs, fit) if engine.jobs else fit


def write_makefile(out, levels, todo, launcher, slots):
    work = os.path.join(out, ".sweep")
    os.makedirs(os.path.join(work, SLOTS), exist_ok=True)
    names = [i.name for insts in levels.values() for i in insts if i.name in todo]
    exec_cmd = " ".join(shlex.quote(a) for a in [sys.executable, launcher, "exec", "--slot-dir",
                                                 os.path.abspath(os.path.join(work, SLOTS)),
                                                 "--slots", str(slots)])
    lines = ["# Written by gouge-sweep run (local engine): one rule per instance to run.",
             f"EXEC := {exec_cmd}", f".PHONY: all {' '.join(names)}", f"all: {' '.join(names)}"]
    for insts in levels.values():
        for i in insts:
            if i.name not in todo:
                continue
            dep = i.upstream.name if i.upstream and i.upstream.name in todo else ""
            lines += [f"{i.name}: {dep}".rstrip(),
                      f"\t@$(EXEC) {shlex.quote(os.path.abspath(i.dir(out)))}"]
    path = os.path.join(work, "Makefile")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    return path


def run(out, levels, todo, launcher, engine):
    slots = slot_count(engine)
    makefile = write_makefile(out, levels, todo, launcher, slots)
    print(f"[sweep] local: {len(todo)} instances, {slots} jobs at a time x "
          f"{engine.cpus_per_task} threads on {cores()} cores", flush=True)
    # Not a sub-make of a calling make (make -C pipeline sweep): its own -j, no jobserver.
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    proc = subprocess.Popen(["make", "--no-print-directory", "-k", "-j", str(slots), "-f",
                             makefile, "all"], env=env, start_new_session=True)

    def forward(signum, _frame):
        try:
            os.killpg(proc.pid, signum)
        except ProcessLookupError:
            pass

    caught = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
    before = {s: signal.signal(s, forward) for s in caught}
    try:
        return proc.wait()
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)
