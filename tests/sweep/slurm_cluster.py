#!/usr/bin/python3
"""A single-node Slurm on localhost for the sweep tests: munged, slurmctld -D and slurmd -D
started in a temporary folder with private ports and files, stopped by their process ids."""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class DaemonFailed(RuntimeError):
    pass


class SlurmCluster:
    """`with SlurmCluster() as c:` sets SLURM_CONF (and MUNGE socket) in c.env."""

    def __init__(self, cpus=None):
        self.cpus = cpus or os.cpu_count()
        self.procs = []
        self.dir = tempfile.mkdtemp(prefix="gouge-slurm-")

    def _path(self, *p):
        return os.path.join(self.dir, *p)

    def _log(self, name):
        try:
            with open(self._path(name)) as f:
                return f.read()[-4000:]
        except OSError:
            return "(no log)"

    def _start(self, name, argv, log, ready):
        with open(self._path(log + ".out"), "w") as out:
            p = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=self.env)
        self.procs.append((name, p))
        deadline = time.time() + 30
        while time.time() < deadline:
            if p.poll() is not None and name != "munged":
                break
            if ready():
                return
            time.sleep(0.2)
        raise DaemonFailed(f"{name} did not start (exit {p.poll()}):\n{self._log(log)}\n"
                           f"{self._log(log + '.out')}")

    def __enter__(self):
        try:
            self._setup()
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _setup(self):
        for d in ("state", "spool", "munge"):
            os.makedirs(self._path(d))
        os.chmod(self._path("munge"), 0o755)  # munged wants its socket's folder reachable
        key = self._path("munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o600)
        sock = self._path("munge", "munge.socket")
        self.env = dict(os.environ, SLURM_CONF=self._path("slurm.conf"))
        host = socket.gethostname()
        user = subprocess.run(["id", "-un"], capture_output=True, text=True).stdout.strip()
        conf = f"""ClusterName=gougetest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
SlurmUser={user}
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={sock}
CredType=cred/munge
StateSaveLocation={self._path('state')}
SlurmdSpoolDir={self._path('spool')}
SlurmctldPidFile={self._path('slurmctld.pid')}
SlurmdPidFile={self._path('slurmd.pid')}
SlurmctldLogFile={self._path('slurmctld.log')}
SlurmdLogFile={self._path('slurmd.log')}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=kill_invalid_depend
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/linux
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
KillWait=10
OverTimeLimit=0
MinJobAge=600
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName={host} NodeAddr=127.0.0.1 CPUs={self.cpus} State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""
        with open(self._path("slurm.conf"), "w") as f:
            f.write(conf)
        self._start("munged", ["munged", "-F", "--socket", sock, "--key-file", key,
                               "--pid-file", self._path("munge", "munged.pid"),
                               "--log-file", self._path("munged.log"), "--seed-file",
                               self._path("munge", "munge.seed"), "--force"],
                    "munged.log", lambda: os.path.exists(sock))
        self._start("slurmctld", ["slurmctld", "-D", "-f", self._path("slurm.conf")],
                    "slurmctld.log", lambda: self._ok(["scontrol", "ping"], "UP"))
        self._start("slurmd", ["slurmd", "-D", "-f", self._path("slurm.conf")], "slurmd.log",
                    lambda: self._ok(["sinfo", "-h", "-o", "%t"], "idle"))

    def _ok(self, argv, word):
        r = subprocess.run(argv, capture_output=True, text=True, env=self.env)
        return r.returncode == 0 and word in r.stdout

    def logs(self):
        return "\n".join(f"--- {n}\n{self._log(n)}" for n in
                         ("slurmctld.log", "slurmd.log", "munged.log"))

    def __exit__(self, *exc):
        # Jobs still queued or running (a test that failed half-way) are cancelled and
        # waited for first: stopping slurmd under a running job would orphan its slurmstepd.
        if any(n == "slurmd" and p.poll() is None for n, p in self.procs):
            subprocess.run(["scancel", "--full", "-u", str(os.getuid())], env=self.env,
                           capture_output=True)
            deadline = time.time() + 40
            while time.time() < deadline:
                r = subprocess.run(["squeue", "-h"], env=self.env, capture_output=True,
                                   text=True)
                if r.returncode != 0 or not r.stdout.strip():
                    break
                time.sleep(1)
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        self.procs = []
        shutil.rmtree(self.dir, ignore_errors=True)
        return False


if __name__ == "__main__":
    # slurm_cluster.py COMMAND...: run COMMAND with SLURM_CONF pointing at a temporary
    # single-node Slurm on localhost (as root), then stop it. For trying the Slurm engine:
    #   tests/sweep/slurm_cluster.py sh -c 'build/bin/gouge-sweep run SPEC --engine slurm --wait'
    import sys
    if len(sys.argv) < 2:
        sys.exit("usage: slurm_cluster.py COMMAND [ARGS...]")
    with SlurmCluster() as cluster:
        sys.exit(subprocess.run(sys.argv[1:], env=cluster.env).returncode)
