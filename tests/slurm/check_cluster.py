"""`make slurm-test`: a small study through profiles/slurm on a one-node SLURM cluster.

Brings up the cluster (tests/slurm/cluster.py) unless one answers, then checks that
1. the study runs locally (the reference),
2. it runs through `--profile profiles/slurm`, finishes (job states from squeue, no
   accounting), and its results.parquet equals the local one in every column but
   `wall_s` and `cached`,
3. its shards went out grouped, one sbatch for all of them, asking for no more CPUs
   than the node has,
4. `scancel` of a shard job mid-run fails that shard only, and a rerun of the same
   command runs that shard alone, takes its finished runs from the run cache and gives
   the local results again,
and tears down what it started. Prints the times it measured and, last, one line with
the number of checks passed and failed. Exit status 1 if any failed.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
from cluster import ClusterError, LocalCluster, run

REPO = Path(__file__).resolve().parents[2]
STUDY_CONFIG = Path(__file__).with_name("study.yaml")
STUDY = "slurm_test"
TARGET = f"results/{STUDY}/results.parquet"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
TIMING = ["wall_s", "cached"]
FAULT = "CORRUGATION_FAULT_INJECT"
SNAKEMAKE_LIMIT_S = 240
STARTED: list[subprocess.Popen] = []  # snakemake runs, stopped at the end if still running


def say(line: str) -> None:
    print(f"slurm-test: {line}", flush=True)


class Workdir:
    """A scratch directory with links to the workflow; its own results/ and cache."""

    def __init__(self, root: Path):
        self.root = root
        root.mkdir()
        for name in ("Snakefile", "workflow", "profiles"):
            (root / name).symlink_to(REPO / name)

    def command(self, *args: str) -> list[str]:
        limit = str(SNAKEMAKE_LIMIT_S)  # snakemake ignores SIGTERM while jobs are pending
        return ["timeout", "-k", "10", limit, SNAKEMAKE, TARGET, *args,
                "--configfile", str(STUDY_CONFIG)]  # fmt: skip

    def start(self, *args: str, env: dict | None = None, log: str) -> subprocess.Popen:
        out = open(self.root / log, "w")  # noqa: SIM115 (closed with the process)
        proc = subprocess.Popen(
            self.command(*args),
            cwd=self.root,
            env=clean_env() | (env or {}),
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        out.close()
        STARTED.append(proc)
        return proc

    def run(self, *args: str, env: dict | None = None, log: str) -> tuple[int, float, str]:
        """Run snakemake to the end: exit status, seconds, output."""
        start = time.monotonic()
        proc = self.start(*args, env=env, log=log)
        proc.wait()
        return proc.returncode, time.monotonic() - start, (self.root / log).read_text()

    def results(self) -> pd.DataFrame:
        return pd.read_parquet(self.root / TARGET)

    def shard_files(self) -> set[str]:
        return {p.name for p in (self.root / f"results/{STUDY}/runs").glob("shard-*.parquet")}

    def shard_log(self, shard: str) -> str:
        path = self.root / f"results/{STUDY}/logs/simulate/{shard}.log"
        return path.read_text() if path.exists() else ""

    def shard_seconds(self, shard: str) -> float:
        """The shard's own time (its Snakemake benchmark file)."""
        path = self.root / f"results/{STUDY}/benchmarks/simulate/{shard}.tsv"
        return float(pd.read_csv(path, sep="\t")["s"].iloc[0])

    def slurm_log(self, job_id: str) -> str:
        paths = list((self.root / ".snakemake" / "slurm_logs").rglob(f"{job_id}.log"))
        return paths[0].read_text(errors="replace") if paths else ""


def clean_env() -> dict:
    """This environment without a fault hook."""
    return {k: v for k, v in os.environ.items() if k != FAULT}


def shards_in(text: str) -> set[str]:
    """The shards a snakemake (or SLURM job) log says it is making."""
    return set(re.findall(r"output: results/\S+/runs/(shard-\d{5})\.parquet", text))


def slurm_args(cores: int, group: int, *more: str) -> list[str]:
    """profiles/slurm with this node's CPUs, `group` shards per sbatch, quick polling."""
    return ["--profile", "profiles/slurm", "--cores", str(cores),
            "--group-components", f"shards={group}",
            "--slurm-init-seconds-before-status-checks", "2", "--slurm-keep-successful-logs",
            *more]  # fmt: skip


def same_results(workdir: Workdir, reference: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(
        workdir.results().drop(columns=TIMING), reference.drop(columns=TIMING), check_exact=True
    )


def seconds(stamp: str) -> float:
    return dt.datetime.fromisoformat(stamp).timestamp()


def job_overheads(cluster: LocalCluster, workdir: Workdir, job_ids: list[str]) -> list[float]:
    """Per single-shard job: its time on the node less the shard's own time."""
    overheads = []
    for job_id in job_ids:
        try:
            info = cluster.job_info(job_id)
        except ClusterError:  # gone from slurmctld (MinJobAge): a measurement, not a check
            continue
        shards = shards_in(workdir.slurm_log(job_id))
        if info.get("JobState") != "COMPLETED" or len(shards) != 1:
            continue
        on_node = seconds(info["EndTime"]) - seconds(info["StartTime"])
        overheads.append(on_node - workdir.shard_seconds(shards.pop()))
    return overheads


class Checks:
    def __init__(self, cluster: LocalCluster, scratch: Path):
        self.cluster = cluster
        self.cpus = cluster.cpus
        self.local = Workdir(scratch / "local")
        self.slurm = Workdir(scratch / "slurm")
        self.killed = Workdir(scratch / "kill")
        self.reference: pd.DataFrame | None = None
        self.measured: dict[str, str] = {}
        self.overheads: list[float] = []

    def local_reference(self) -> str:
        rc, took, out = self.local.run("--cores", str(self.cpus), log="local.log")
        assert rc == 0, f"the local run failed ({rc}):\n{out[-3000:]}"
        self.reference = self.local.results()
        self.local_s = took
        shards = [p.removesuffix(".parquet") for p in self.local.shard_files()]
        n_shards = len(shards)
        own_s = sum(self.local.shard_seconds(s) for s in shards)
        self.local_start_s = (own_s - self.reference["wall_s"].sum()) / n_shards
        self.measured["local job start-up"] = (
            f"{self.local_start_s:.1f} s a shard (its own time less its runs')"
        )
        return f"{len(self.reference)} runs in {n_shards} shards, {took:.1f} s"

    def slurm_equals_local(self) -> str:
        before = self.cluster.job_ids()
        n_shards = len(self.local.shard_files())
        rc, took, out = self.slurm.run(*slurm_args(self.cpus, n_shards), log="slurm.log")
        assert rc == 0, f"the SLURM run failed ({rc}, 124: it hung):\n{out[-3000:]}"
        assert "Falling back to 'sacct'" not in out, "the plugin polled sacct"
        same_results(self.slurm, self.reference)
        self.slurm_jobs = sorted(self.cluster.job_ids() - before, key=int)
        self.slurm_s = took
        self.measured["study under SLURM"] = (
            f"{took:.1f} s vs {self.local_s:.1f} s locally ({took / self.local_s:.1f}x)"
        )
        return f"{took:.1f} s, results equal the local run's (all but {', '.join(TIMING)})"

    def shards_grouped(self) -> str:
        jobs = self.slurm_jobs
        assert len(jobs) == 1, f"expected one sbatch for all shards, got jobs {jobs}"
        info = self.cluster.job_info(jobs[0])
        carried = shards_in(self.slurm.slurm_log(jobs[0]))
        n_shards = len(self.local.shard_files())
        cpus = int(info["NumCPUs"])
        assert len(carried) == n_shards, f"job {jobs[0]} carried {sorted(carried)}"
        assert cpus == min(n_shards, self.cpus), f"job {jobs[0]} asked for {cpus} CPUs"
        on_node = seconds(info["EndTime"]) - seconds(info["StartTime"])
        self.measured["one group job"] = (
            f"{n_shards} shards on {cpus} CPUs: {on_node:.0f} s on the node, shards' own time "
            f"{sum(self.slurm.shard_seconds(s) for s in carried):.1f} s in all"
        )
        return f"job {jobs[0]} carried all {n_shards} shards on {cpus} of {self.cpus} CPUs"

    def kill_and_resume(self) -> str:
        start = time.monotonic()
        before = self.cluster.job_ids()
        slow = {FAULT: "delay=0.5@always"}  # each run sleeps 0.5 s: a shard is caught mid-way
        args = slurm_args(1, 1, "--retries", "0")  # one shard per job, on 1 CPU
        proc = self.killed.start(*args, env=slow, log="kill.log")
        victim, victim_shards = self._cancel_a_running_shard(proc, before)
        proc.wait()
        out = (self.killed.root / "kill.log").read_text()
        assert proc.returncode not in (0, 124, 137), (
            f"the run with job {victim} cancelled ended with {proc.returncode}:\n{out[-3000:]}"
        )
        made = self.killed.shard_files()
        all_shards = self.local.shard_files()
        missing = {f"{s}.parquet" for s in victim_shards}
        assert made == all_shards - missing, f"after scancel {victim}: made {sorted(made)}"
        first_jobs = sorted(self.cluster.job_ids() - before, key=int)
        self.overheads = job_overheads(self.cluster, self.killed, first_jobs)

        before = self.cluster.job_ids()
        rc, _, out = self.killed.run(*slurm_args(1, 1), log="rerun.log")
        assert rc == 0, f"the rerun failed ({rc}):\n{out[-3000:]}"
        rerun = shards_in(out)
        assert rerun == victim_shards, f"the rerun made {sorted(rerun)}, not {victim_shards}"
        (shard,) = victim_shards
        reused = re.search(r"(\d+) reused from the cache", self.killed.shard_log(shard))
        assert reused and int(reused.group(1)) >= 1, (
            f"{shard} reused nothing: {self.killed.shard_log(shard)}"
        )
        same_results(self.killed, self.reference)
        took = time.monotonic() - start
        rerun_jobs = sorted(self.cluster.job_ids() - before, key=int)
        self.overheads += job_overheads(self.cluster, self.killed, rerun_jobs)
        self.measured["kill-and-resume check"] = f"{took:.1f} s (both runs)"
        return (
            f"scancel {victim} ({shard}) failed that shard alone; the rerun ran it again, "
            f"{reused.group(1)} of its runs from the cache, and the results equal local"
        )

    def _cancel_a_running_shard(self, proc, before: set[str]) -> tuple[str, set[str]]:
        """scancel the first job whose shard has finished a run but not the shard."""
        deadline = time.monotonic() + SNAKEMAKE_LIMIT_S
        while time.monotonic() < deadline and proc.poll() is None:
            for job_id in sorted(self.cluster.job_ids() - before, key=int):
                shards = shards_in(self.killed.slurm_log(job_id))
                logs = [self.killed.shard_log(s) for s in shards]
                mid_way = any(" computed" in log and "shard " not in log for log in logs)
                if shards and mid_way:
                    run(["scancel", job_id], check=True)
                    return job_id, shards
            time.sleep(0.3)
        raise AssertionError("no shard job was caught mid-run to cancel")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", action="store_true", help="keep the scratch directory")
    options = parser.parse_args()
    for sig in (signal.SIGTERM, signal.SIGHUP):  # tear down on `timeout` or a closed shell
        signal.signal(sig, lambda signum, _: sys.exit(f"slurm-test: stopped by signal {signum}"))
    scratch = Path(tempfile.mkdtemp(prefix="corrugation-slurm-test-"))
    begin = time.monotonic()
    # two CPUs, whatever the machine: a group of the 4 shards then shows the cap
    cluster = LocalCluster(cpus=min(2, len(os.sched_getaffinity(0))))
    passed = failed = 0
    try:
        try:
            cluster.up()
        except ClusterError as error:
            say(f"FAIL cluster bring-up: {error}")
            say("0 passed, 1 failed")
            return 1
        if cluster.started:
            installed = f"; packages installed in {cluster.install_s:.0f} s" * (
                cluster.install_s > 0
            )
            say(
                f"cluster: munged, slurmctld, slurmd started on localhost ({cluster.cpus} CPUs) "
                f"in {cluster.bring_up_s:.1f} s{installed}"
            )
        else:
            say("cluster: using the SLURM cluster that is already running")
        load = os.getloadavg()[0]
        say(f"machine: load average {load:.1f} on {os.cpu_count()} CPUs (times scale with it)")
        checks = Checks(cluster, scratch)
        for name, check in [
            ("local reference run", checks.local_reference),
            ("SLURM run equals local", checks.slurm_equals_local),
            ("shards grouped, capped at the node's CPUs", checks.shards_grouped),
            ("scancel mid-run, rerun completes", checks.kill_and_resume),
        ]:
            try:
                say(f"PASS {name}: {check()}")
                passed += 1
            except Exception as error:  # a failed check is reported, the rest still run
                say(f"FAIL {name}: {type(error).__name__}: {error}")
                failed += 1
        if cluster.started:
            checks.measured["bring-up"] = f"{cluster.bring_up_s:.1f} s"
        if checks.overheads:
            mean = sum(checks.overheads) / len(checks.overheads)
            checks.measured["per-job overhead"] = (
                f"{mean:.1f} s mean on the node beyond the shard's own time "
                f"({len(checks.overheads)} jobs, {min(checks.overheads):.0f}-"
                f"{max(checks.overheads):.0f} s), {mean / checks.local_start_s:.1f}x a local "
                "job's start-up"
            )
        for what, value in checks.measured.items():
            say(f"measured {what}: {value}")
        if failed:
            say(cluster.logs() + f"\nscratch directory kept: {scratch}")
    finally:
        for proc in STARTED:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        cluster.down()
        if not failed and not options.keep:
            shutil.rmtree(scratch, ignore_errors=True)
    say(f"{passed} passed, {failed} failed, in {time.monotonic() - begin:.0f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
