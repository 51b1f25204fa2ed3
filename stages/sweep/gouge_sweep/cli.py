"""gouge-sweep plan|run|status|collect SPEC [--out DIR]. Exit codes as the stage programs:
0 ok, 1 a user error (one line naming the file and key; nothing written), and for run the
exit code of a failed instance (1 or 2), or 130 when one was interrupted."""
import argparse
import json
import os
import sys
import time

from . import dag, local, slurm
from .collect import collect
from .spec import SweepError, finish_points, load_spec

PROGRAM = "gouge-sweep"


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise SweepError(f"{message} (see --help)")


def _parser():
    p = _Parser(prog=PROGRAM, description="A study of the gouge pipeline: the points of a "
                "sweep spec as shared stage instances, run locally or on Slurm (docs/sweeps.md)")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, text in (("plan", "print the DAG of stage instances and what would run"),
                       ("run", "run what is missing, failed or changed"),
                       ("status", "each instance: done, running, queued, failed (exit code, "
                                  "log), pending"),
                       ("collect", "results.csv, summary.csv and results.png in DIR")):
        s = sub.add_parser(name, help=text, description=text)
        s.add_argument("spec", metavar="SPEC", help="the sweep spec (TOML)")
        s.add_argument("--out", metavar="DIR", help="the sweep's folder (default: runs/<spec "
                       "name>)")
        s.add_argument("--engine", choices=["local", "slurm"],
                       help="override [sweep.engine] kind")
        if name == "plan":
            s.add_argument("--json", action="store_true", help="the plan as JSON")
        if name == "run":
            s.add_argument("--wait", action="store_true",
                           help="slurm: wait for the jobs, printing status, then report")
        if name == "status":
            s.add_argument("--json", action="store_true", help="the states as JSON")
    e = sub.add_parser("exec", help="(internal) run one instance's job")
    e.add_argument("dir")
    e.add_argument("--slot-dir")
    e.add_argument("--slots", type=int, default=0)
    return p


def _load(args, bin_dir):
    sections = dag.read_sections(os.path.join(bin_dir, "..", "share", "gouge",
                                              "stage-sections.mk"))
    spec = load_spec(args.spec, sections, local.cores(), args.engine)
    cfg = dag.Config(bin_dir, spec.base)
    ok, msg = cfg.normal_form([], [])
    if not ok:
        raise SweepError(f"{args.spec}: sweep.base: {msg}")
    finish_points(spec, cfg.base_seed())
    levels, chains = dag.build(spec, sections, cfg)
    out = args.out or os.path.join("runs", os.path.splitext(os.path.basename(args.spec))[0])
    return spec, levels, chains, out


def _queue(spec):
    return slurm.queue() if spec.engine.kind == "slurm" else None


def _plan(spec, levels, chains, out, args):
    try:
        q = _queue(spec) if os.path.isdir(out) else None
    except RuntimeError as e:  # no cluster here: plan from the status files alone
        print(f"[sweep] {e}: queued and running jobs are not shown", file=sys.stderr)
        q = None
    todo = dag.needs_run(out, levels, q) if os.path.isdir(out) else {
        i.name for insts in levels.values() for i in insts}
    if args.json:
        print(json.dumps({"points": len(chains), "stages": {
            s: {"instances": len(insts), "run": sum(i.name in todo for i in insts),
                "names": [i.name for i in insts]} for s, insts in levels.items()}}, indent=1))
        return 0
    print(f"{spec.path}: {len(chains)} points ({len(spec.seeds)} seeds"
          + "".join(f" x {len(v)} {k}" for k, v in spec.axes.items()) + f"), engine "
          f"{spec.engine.kind}, {spec.engine.cpus_per_task} cpus per task, into {out}")
    for s, insts in levels.items():
        print(f"  {s:9s} {len(insts):4d} instances, {sum(i.name in todo for i in insts):4d} "
              f"to run")

    def tree(inst, depth):
        mark = "run " if inst.name in todo else dag.state(out, inst, q) + " "
        print(f"  {'  ' * depth}{inst.name}  [{mark.strip()}]  {len(inst.points)} point"
              f"{'s' if len(inst.points) != 1 else ''}")
        for c in inst.children:
            tree(c, depth + 1)
    for root in levels[spec.stages[0]]:
        tree(root, 0)
    return 0


def _states(spec, levels, out):
    q = _queue(spec)
    states = {i.name: dag.state(out, i, q) for insts in levels.values() for i in insts}
    return states, q


def _status(spec, levels, out, args, quiet_done=False):
    states, q = _states(spec, levels, out)
    acct = slurm.accounting([j for j in (dag.read_submitted(out, i) for insts in levels.values()
                                         for i in insts) if j]) if q is not None else {}
    rows = []
    for insts in levels.values():
        for i in insts:
            st = states[i.name]
            info = dag.read_status(out, i)
            job = dag.read_submitted(out, i)
            detail = ""
            if st in ("failed", "interrupted"):
                detail = (f"exit {info.get('exit_code', '?')}, log "
                          f"{os.path.join(i.dir(out), info.get('log', 'log'))}")
                if st == "interrupted":
                    detail += ", resumes from " + os.path.join(i.dir(out), f"{i.stage}-resume.h5")
            elif st == "pending" and i.upstream and states[i.upstream.name] in (
                    "failed", "interrupted"):
                detail = f"blocked: {i.upstream.name} {states[i.upstream.name]}"
            elif st == "done":
                detail = f"{info.get('wall_s', 0):.1f} s"
            elif st in ("running", "queued") and job:
                detail = f"job {job}"
            if job and job in acct:
                detail += f" (sacct: {acct[job][0]} {acct[job][1]})"
            rows.append({"instance": i.name, "stage": i.stage, "state": st, "detail": detail,
                         "job": job, "exit_code": info.get("exit_code")})
    if getattr(args, "json", False):
        print(json.dumps(rows, indent=1))
    else:
        counts = {}
        for r in rows:
            counts[r["state"]] = counts.get(r["state"], 0) + 1
        print(f"{out}: " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
              + ("" if q is not None or spec.engine.kind == "local" else ""))
        for r in rows:
            if not (quiet_done and r["state"] == "done"):
                print(f"  {r['instance']:22s} {r['state']:11s} {r['detail']}")
    return rows


def _run(spec, levels, chains, out, args, bin_dir):
    launcher = os.path.join(bin_dir, PROGRAM)
    q = _queue(spec)
    todo = dag.needs_run(out, levels, q) if os.path.isdir(out) else {
        i.name for insts in levels.values() for i in insts}
    os.makedirs(os.path.join(out, ".sweep"), exist_ok=True)
    for insts in levels.values():
        for i in insts:
            if i.name in todo:
                dag.write_instance(out, i, spec.engine.cpus_per_task)
    if not todo:
        print(f"[sweep] {out}: nothing to run")
    elif spec.engine.kind == "local":
        local.run(out, levels, todo, launcher, spec.engine)
    else:
        try:
            slurm.submit(out, levels, todo, launcher, spec.engine, q)
        except RuntimeError as e:
            raise SweepError(str(e))
        if not args.wait:
            print(f"[sweep] submitted {len(todo)} instances; `{PROGRAM} status {spec.path} "
                  f"--out {out}` follows them")
            return 0
    if spec.engine.kind == "slurm" and args.wait:
        _wait(spec, levels, out)
    rows = _status(spec, levels, out, args, quiet_done=True)
    codes = [r["exit_code"] for r in rows if r["state"] in ("failed", "interrupted")]
    hard = [c for c in codes if c not in (130, None)]
    return hard[0] if hard else (130 if codes else (0 if all(
        r["state"] == "done" for r in rows) else 1))


def _wait(spec, levels, out, poll=2.0):
    """Until no instance of the sweep is queued or running, printing the counts as they
    change."""
    last = None
    while True:
        states, _ = _states(spec, levels, out)
        counts = {}
        for st in states.values():
            counts[st] = counts.get(st, 0) + 1
        line = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
        if line != last:
            print(f"[sweep] {time.strftime('%H:%M:%S')} {line}", flush=True)
            last = line
        if not counts.get("queued") and not counts.get("running"):
            return
        time.sleep(poll)


def main(argv, bin_dir):
    try:
        args = _parser().parse_args(argv)
        if args.command == "exec":
            from .runner import run_instance
            return run_instance(args.dir, bin_dir, args.slot_dir, args.slots)
        spec, levels, chains, out = _load(args, bin_dir)
        if args.command == "plan":
            return _plan(spec, levels, chains, out, args)
        if args.command == "run":
            return _run(spec, levels, chains, out, args, bin_dir)
        if args.command == "status":
            if not os.path.isdir(out):
                raise SweepError(f"{out}: no such sweep folder (run it first)")
            _status(spec, levels, out, args)
            return 0
        if args.command == "collect":
            if not os.path.isdir(out):
                raise SweepError(f"{out}: no such sweep folder (run it first)")
            header, table, missing, fig = collect(spec, out, chains)
            print(",".join(header))
            for r in table:
                print(",".join("" if v is None else (repr(v) if isinstance(v, float) else str(v))
                               for v in r))
            print(f"[sweep] wrote {os.path.join(out, 'results.csv')} ({len(table)} rows), "
                  f"{os.path.join(out, 'summary.csv')}" + (f", {fig}" if fig else ""))
            if missing:
                print(f"[sweep] warning: {missing} points not done (their cells are empty)",
                      file=sys.stderr)
            return 0
    except SweepError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        return 1
    except RuntimeError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        return 1
    return 0
