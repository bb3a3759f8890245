"""A single-node SLURM cluster on localhost for `make slurm-test`, and its teardown.

`LocalCluster.up()` uses a cluster that already answers `scontrol ping`; otherwise it
installs Debian's packages if `slurmctld` is missing, writes a private slurm.conf and starts
munged, slurmctld and slurmd as children whose PIDs it records. `down()` cancels the jobs
submitted since `up()`, stops exactly those daemons by PID and removes the config, the pid
files and the state directory. Anything that keeps a daemon from starting raises
`ClusterError` with the reason and the end of the daemon's log.

The config goes to /etc/slurm/slurm.conf, SLURM's default path, not to a private path
named by SLURM_CONF: snakemake-executor-plugin-slurm-jobstep drops SLURM_* variables
before its nested `srun`, which then finds no config.
"""

from __future__ import annotations

import os
import pwd
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path

SLURM_CONF = Path("/etc/slurm/slurm.conf")
MARK = "# written by corrugation tests/slurm/cluster.py; removed when its test ends"
PACKAGES = ["munge", "slurmctld", "slurmd", "slurm-client"]


class ClusterError(RuntimeError):
    """The cluster cannot be brought up (or used); the message says why."""


def run(cmd: list[str], timeout: float = 30, check: bool = False) -> subprocess.CompletedProcess:
    """`cmd`, its output as text; ClusterError if `check` and it fails."""
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except (FileNotFoundError, subprocess.TimeoutExpired) as error:
        if check:
            raise ClusterError(f"{' '.join(cmd)}: {error}") from None
        return subprocess.CompletedProcess(cmd, 127, "", str(error))
    if check and proc.returncode != 0:
        raise ClusterError(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return proc


def cluster_answers() -> bool:
    """True when a slurmctld answers and a node is up."""
    ping = run(["scontrol", "ping"], timeout=10)
    return ping.returncode == 0 and "is UP" in ping.stdout


def install_packages() -> float:
    """apt-get install the SLURM and munge packages; the seconds it took."""
    if os.geteuid() != 0:
        raise ClusterError("slurmctld is not installed and only root can install it")
    if shutil.which("apt-get") is None:
        raise ClusterError("slurmctld is not installed and there is no apt-get to install it")
    start = time.monotonic()
    env = os.environ | {"DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (
        ["apt-get", "update"],
        ["apt-get", "install", "-y", "--no-install-recommends", *PACKAGES],
    ):
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
        if proc.returncode != 0:
            raise ClusterError(f"{' '.join(cmd)} failed: {proc.stderr.strip()[-2000:]}")
    return time.monotonic() - start


def node_memory_mb() -> int:
    """RealMemory as `slurmd -C` reports it."""
    match = re.search(r"RealMemory=(\d+)", run(["slurmd", "-C"], check=True).stdout)
    if match is None:
        raise ClusterError("slurmd -C did not report RealMemory")
    return int(match.group(1))


def slurm_conf(state: Path, cpus: int, memory_mb: int, munge_socket: Path) -> str:
    """One node, `localhost`, with `cpus` CPUs; no accounting, no cgroups."""
    host = socket.gethostname().split(".")[0]
    return f"""{MARK}
ClusterName=corrugation
SlurmctldHost={host}(127.0.0.1)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={munge_socket}
SlurmUser=root
SlurmdUser=root
StateSaveLocation={state}/ctld
SlurmdSpoolDir={state}/spool
SlurmctldPidFile={state}/slurmctld.pid
SlurmdPidFile={state}/slurmd.pid
SlurmctldLogFile={state}/slurmctld.log
SlurmdLogFile={state}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmdParameters=config_overrides
# the plugin reads job states from squeue only if finished jobs stay listed this long
MinJobAge=300
KillWait=5
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""


class LocalCluster:
    """A running cluster for the test: one it found, or one it started (and stops)."""

    def __init__(self, cpus: int | None = None):
        self.cpus = cpus or len(os.sched_getaffinity(0))  # the node's CPUs
        self.started = False
        self.state: Path | None = None
        self.daemons: dict[str, subprocess.Popen] = {}
        self.jobs_before: set[str] = set()
        self.install_s = 0.0
        self.bring_up_s = 0.0

    # -- bring-up ---------------------------------------------------------------------
    def up(self) -> LocalCluster:
        try:
            return self._up()
        except ClusterError:
            raise
        except Exception as error:  # a missing user, a busy port, a full disk: say which
            raise ClusterError(f"{type(error).__name__}: {error}") from error

    def _up(self) -> LocalCluster:
        for sbin in ("/usr/sbin", "/sbin"):  # the daemons live there; PATH may lack it
            if sbin not in os.environ["PATH"].split(":"):
                os.environ["PATH"] += f":{sbin}"
        if shutil.which("scontrol") and cluster_answers():
            cpus = run(["sinfo", "-h", "-o", "%c"], check=True).stdout.split()
            self.cpus = min([self.cpus, *(int(c.rstrip("+")) for c in cpus)])
            self.jobs_before = self.job_ids()
            return self
        if shutil.which("slurmctld") is None or shutil.which("munged") is None:
            self.install_s = install_packages()
        if os.geteuid() != 0:
            raise ClusterError("no SLURM cluster answers and only root can start one here")
        if SLURM_CONF.exists() and MARK not in SLURM_CONF.read_text():
            raise ClusterError(
                f"no SLURM cluster answers, but {SLURM_CONF} is not ours: start that "
                "cluster, or move its config away, and run again"
            )
        os.environ.pop("SLURM_CONF", None)  # ours is at the default path
        start = time.monotonic()
        self.started = True
        self.state = Path(tempfile.mkdtemp(prefix="corrugation-slurm-"))
        self.state.chmod(0o755)  # munged (user munge) must reach its socket
        try:
            self._start_daemons()
        except BaseException:
            self.down()
            raise
        self.bring_up_s = time.monotonic() - start
        self.jobs_before = self.job_ids()
        return self

    def _start_daemons(self) -> None:
        state = self.state
        munge_dir = state / "munge"
        munge_dir.mkdir()
        (state / "ctld").mkdir()
        (state / "spool").mkdir()
        munge = pwd.getpwnam("munge")
        key = munge_dir / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        for path in (munge_dir, key):
            os.chown(path, munge.pw_uid, munge.pw_gid)
        socket_path = munge_dir / "munge.socket"
        self._spawn(
            "munged",
            [
                "munged",
                "--foreground",
                f"--socket={socket_path}",
                f"--key-file={key}",
                f"--pid-file={munge_dir}/munged.pid",
                f"--log-file={munge_dir}/munged.log",
                f"--seed-file={munge_dir}/munged.seed",
            ],
            user=munge.pw_name,
        )
        self._wait("munged", socket_path.exists, 10, munge_dir / "munged.log")

        SLURM_CONF.parent.mkdir(parents=True, exist_ok=True)
        SLURM_CONF.write_text(slurm_conf(state, self.cpus, node_memory_mb(), socket_path))
        self._spawn("slurmctld", ["slurmctld", "-D"])
        self._wait("slurmctld", cluster_answers, 30, state / "slurmctld.log")
        self._spawn("slurmd", ["slurmd", "-D", "-N", "localhost"])
        self._wait("slurmd", self._node_idle, 30, state / "slurmd.log")

    def _spawn(self, name: str, cmd: list[str], user: str | None = None) -> None:
        log = open(self.state / f"{name}.out", "w")  # noqa: SIM115 (closed with the process)
        proc = subprocess.Popen(
            cmd, stdout=log, stderr=subprocess.STDOUT, user=user, start_new_session=True
        )
        log.close()
        self.daemons[name] = proc
        (self.state / f"{name}.started-pid").write_text(f"{proc.pid}\n")

    def _wait(self, name: str, ready, timeout_s: float, log: Path) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.daemons[name].poll() is not None:
                break
            if ready():
                return
            time.sleep(0.2)
        why = "exited" if self.daemons[name].poll() is not None else f"not ready in {timeout_s} s"
        tail = ""
        for path in (log, self.state / f"{name}.out"):  # its log file, else its output
            if path.exists() and path.stat().st_size:
                tail = "".join(path.read_text(errors="replace").splitlines(True)[-8:])
                break
        raise ClusterError(f"{name} {why}; the end of its log:\n{tail}")

    def _node_idle(self) -> bool:
        return "idle" in run(["sinfo", "-h", "-o", "%t"], timeout=10).stdout

    # -- use --------------------------------------------------------------------------
    @staticmethod
    def job_ids() -> set[str]:
        return set(run(["squeue", "--states=all", "-h", "-o", "%i"], check=True).stdout.split())

    @staticmethod
    def job_info(job_id: str) -> dict[str, str]:
        """`scontrol show job` as a dict (JobState, NumCPUs, SubmitTime, Comment, ...)."""
        text = run(["scontrol", "show", "job", "-o", job_id], check=True).stdout
        return dict(re.findall(r"(\S+?)=(\S*)", text))

    def new_jobs(self) -> list[str]:
        """The jobs submitted since up(), oldest first."""
        return sorted(self.job_ids() - self.jobs_before, key=int)

    # -- teardown ---------------------------------------------------------------------
    def down(self) -> None:
        """Cancel our jobs; stop the daemons we started; remove their files."""
        ours = self.new_jobs_quietly()
        if ours:
            run(["scancel", *ours], timeout=30)
            deadline = time.monotonic() + 15
            while time.monotonic() < deadline and self._running(ours):
                time.sleep(0.5)
        for name in ("slurmd", "slurmctld", "munged"):
            proc = self.daemons.pop(name, None)
            if proc is None:
                continue
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        if self.started:
            if SLURM_CONF.exists() and MARK in SLURM_CONF.read_text():
                SLURM_CONF.unlink()
            if self.state is not None:
                shutil.rmtree(self.state, ignore_errors=True)
            self.started = False

    def new_jobs_quietly(self) -> list[str]:
        """Our jobs still pending or running ([] when no controller answers)."""
        proc = run(["squeue", "-h", "-o", "%i"], timeout=10)
        return sorted(set(proc.stdout.split()) - self.jobs_before) if proc.returncode == 0 else []

    @staticmethod
    def _running(job_ids: list[str]) -> bool:
        proc = run(["squeue", "-h", "-o", "%i", "-j", ",".join(job_ids)], timeout=10)
        return proc.returncode == 0 and bool(proc.stdout.split())

    def logs(self) -> str:
        """The end of each daemon's log (for a failure message)."""
        if self.state is None:
            return ""
        out = []
        for path in sorted(self.state.glob("*.log")) + sorted(self.state.glob("munge/*.log")):
            lines = path.read_text(errors="replace").splitlines()[-10:]
            out.append(f"--- {path.name}\n" + "\n".join(lines))
        return "\n".join(out)
