"""Ray's overhead against local rayon on the same cores, at the config's own chunk size (not a timed test).

    python bindings/benches/ray_overhead.py [--config FILE] [--cpus 2] [--coachgym target/release/coachgym]
        [--repeat 5] [--kill]

Runs the sweep (default: the embedded default config, 15 schedules x 100 learners, chunk 50) on the same
machine, locally with ``coachgym sweep --threads CPUS`` (rayon) and with ``coachgym.distributed.sweep`` on a
Ray cluster it starts of CPUS nodes with one CPU each, on loopback addresses 127.0.0.2, 127.0.0.3, ... (the
driver in this process, connected before the clock starts, workers warmed up by a small sweep), ``--repeat``
times each, alternating (the CLI, then the cluster), so that a slow spell of the machine falls on both; the
cluster is started once. Build both from the same tree: ``cargo build --release -p coachgym-coach`` for the
CLI and ``maturin build --release -m bindings/Cargo.toml`` installed in this Python for the workers.

Measured for each run: wall time and CPU seconds. The CPU seconds are what a loaded machine does not distort
much: for the local run the CLI's (``RUSAGE_CHILDREN``), for Ray the driver's (this process,
``RUSAGE_SELF``) plus every process of the cluster (its GCS, raylets, workers and their reaped children, from
``/proc``). Overhead = Ray / local - 1, for both. It checks that both give the same summary, tables and plots
byte for byte; with ``--kill`` it runs Ray once more with one worker killed mid-sweep and checks that too.
Prints one JSON object: every pair, and the median and largest overheads.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TICK = os.sysconf("SC_CLK_TCK")


def tree_cpu(tag: str) -> dict[int, float]:
    """CPU seconds (own and reaped children's) of every process whose command line holds ``tag``, and of
    their descendants, by pid."""
    stat: dict[int, tuple[int, float]] = {}
    roots = set()
    for p in Path("/proc").iterdir():
        if not p.name.isdigit():
            continue
        try:
            fields = (p / "stat").read_text().rsplit(")", 1)[1].split()
            if tag.encode() in (p / "cmdline").read_bytes():
                roots.add(int(p.name))
        except OSError:
            continue
        ppid = int(fields[1])
        cpu = sum(int(f) for f in fields[11:15]) / TICK  # utime, stime, cutime, cstime
        stat[int(p.name)] = (ppid, cpu)
    keep = set(roots)
    grown = True
    while grown:
        grown = False
        for pid, (ppid, _) in stat.items():
            if ppid in keep and pid not in keep:
                keep.add(pid)
                grown = True
    return {pid: stat[pid][1] for pid in keep}


def by_process(before: dict[int, float], after: dict[int, float]) -> dict[str, float]:
    """CPU seconds spent between two :func:`tree_cpu` snapshots, summed by process name (``/proc/PID/comm``:
    ``gcs_server``, ``raylet``, ``ray::_chunk`` for the workers, ...)."""
    out: dict[str, float] = {}
    for pid, v in after.items():
        try:
            name = Path(f"/proc/{pid}/comm").read_text().strip()
        except OSError:
            name = "exited"
        out[name] = out.get(name, 0.0) + v - before.get(pid, 0.0)
    return {k: round(v, 2) for k, v in sorted(out.items(), key=lambda kv: -kv[1])}


def self_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def same_outputs(a: Path, b: Path) -> list[str]:
    """Paths (relative to the out dir) of the files that differ or exist in only one of the two, every file
    of the Parquet dataset included; the JSON-lines results file (lines in finishing order) and the lock are
    left out."""
    def files(root: Path) -> set[str]:
        return {
            str(p.relative_to(root))
            for p in root.rglob("*")
            if p.is_file() and p.name not in ("results.jsonl", ".lock")
        }

    fa, fb = files(a), files(b)
    return sorted((fa ^ fb) | {n for n in fa & fb if a.joinpath(n).read_bytes() != b.joinpath(n).read_bytes()})


def local_run(cli: str, config: list[str], cpus: int, out: Path) -> dict:
    """One sweep on the CLI's rayon pool: wall and CPU seconds (``RUSAGE_CHILDREN``)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.monotonic()
    subprocess.run([cli, "sweep", *config, "--threads", str(cpus), "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL, timeout=3600)
    wall = time.monotonic() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"wall_s": wall, "cpu_s": after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime}


def ray_run(dist, config: str | None, temp: str, out: Path) -> dict:
    """One sweep on the cluster: wall, and CPU seconds of the driver and of every cluster process."""
    cluster0, driver0 = tree_cpu(temp), self_cpu()
    t = time.monotonic()
    dist.sweep(config, out, progress=False)
    wall = time.monotonic() - t
    cluster1, driver1 = tree_cpu(temp), self_cpu()
    cluster = sum(v - cluster0.get(pid, 0.0) for pid, v in cluster1.items())
    return {"wall_s": wall, "cpu_s": cluster + driver1 - driver0, "driver_cpu_s": driver1 - driver0,
            "cluster_cpu_s_by_process": by_process(cluster0, cluster1)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", help="sweep config (default: the embedded default)")
    ap.add_argument("--cpus", type=int, default=2, help="cores: local threads, and Ray nodes of one CPU")
    ap.add_argument("--coachgym", default=str(ROOT / "target/release/coachgym"), help="the coachgym CLI")
    ap.add_argument("--repeat", type=int, default=5, help="pairs of runs (local, then Ray), alternating")
    ap.add_argument("--kill", action="store_true", help="one more Ray run with a worker killed mid-sweep")
    a = ap.parse_args()
    if a.repeat < 1:
        ap.error(f"--repeat must be at least 1, got {a.repeat}")
    import ray

    import coachgym
    import coachgym.distributed as dist

    work = Path(tempfile.mkdtemp(prefix="cgbench-"))
    env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0")
    ray_bin = str(Path(sys.executable).with_name("ray"))
    config = ["--config", a.config] if a.config else []
    result: dict = {"coachgym": coachgym.__version__, "wheel": coachgym.__file__, "cli": a.coachgym}
    result["load_average_before"] = os.getloadavg()
    try:
        # Ray: CPUS nodes of one CPU on loopback.
        with socket.socket() as s:
            s.bind(("127.0.0.2", 0))
            port = s.getsockname()[1]
        temp = tempfile.mkdtemp(prefix="cgray-")
        start = [ray_bin, "start", "--num-cpus=1", "--disable-usage-stats"]
        subprocess.run([*start, "--head", "--node-ip-address=127.0.0.2", f"--port={port}",
                        "--include-dashboard=false", f"--temp-dir={temp}"], env=env, check=True, timeout=120,
                       capture_output=True)
        for i in range(1, a.cpus):
            subprocess.run([*start, f"--address=127.0.0.2:{port}", f"--node-ip-address=127.0.0.{2 + i}"],
                           env=env, check=True, timeout=120, capture_output=True)
        try:
            ray.init(address=f"127.0.0.2:{port}", _node_ip_address="127.0.0.2", log_to_driver=False)
            small = ROOT / "coach/tests/sweep_small.toml"
            dist.sweep(str(small), work / "warm-up", progress=False)  # workers started, modules imported
            runs = []
            for r in range(a.repeat):
                local = local_run(a.coachgym, config, a.cpus, work / f"local-{r}")
                remote = ray_run(dist, a.config, temp, work / f"ray-{r}")
                runs.append({"local": local, "ray": remote,
                             "overhead_wall": remote["wall_s"] / local["wall_s"] - 1,
                             "overhead_cpu": remote["cpu_s"] / local["cpu_s"] - 1,
                             "differ": same_outputs(work / f"local-{r}", work / f"ray-{r}")})
                shutil.rmtree(work / f"ray-{r}")
                if r:
                    shutil.rmtree(work / f"local-{r}")
            summary = json.loads((work / "local-0/summary.json").read_text())
            result["learners"] = summary["learners"] * len(summary["schedules"])
            result["runs"] = runs
            if a.kill:
                os.environ[dist.KILL_ONCE_ENV] = str(work / "killed")
                dist.sweep(a.config, work / "ray-killed", progress=False)
                del os.environ[dist.KILL_ONCE_ENV]
                result["killed_worker_pid"] = int((work / "killed").read_text())
                result["differ_after_kill"] = same_outputs(work / "local-0", work / "ray-killed")
        finally:
            ray.shutdown()
            subprocess.run([ray_bin, "stop", "--force"], env=env, timeout=120, capture_output=True)
            for pid in tree_cpu(temp):
                os.kill(pid, signal.SIGKILL)
            shutil.rmtree(temp, ignore_errors=True)
        for k in ("overhead_wall", "overhead_cpu"):
            result[f"median_{k}"] = statistics.median(r[k] for r in runs)
            result[f"max_{k}"] = max(r[k] for r in runs)
        result["differ"] = sorted({f for r in runs for f in r["differ"]})
        result["load_average_after"] = os.getloadavg()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(json.dumps(result, indent=1))
    return 0 if not result.get("differ") and not result.get("differ_after_kill") else 1


if __name__ == "__main__":
    sys.exit(main())
