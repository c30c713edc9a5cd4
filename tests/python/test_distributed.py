"""coachgym.distributed on a real two-node Ray cluster on this machine (loopback only): the same bytes as
``coachgym sweep`` and ``coachgym tune``, after a killed worker, across Ctrl-C and resume either way, and a
driver of another version refused.

The cluster (two nodes of one CPU each, on 127.0.0.2 and 127.0.0.3) is started once for the session and
stopped at its end with ``ray stop --force``; no process of it may be left. Every driver runs in a
subprocess with a timeout, so a hang fails the test instead of the session.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

import coachgym

ROOT = Path(__file__).resolve().parents[2]
SWEEP = ROOT / "coach/tests/sweep_small.toml"
TUNE = ROOT / "coach/tests/tune_small.toml"
HEAD, WORKER = "127.0.0.2", "127.0.0.3"
TIMEOUT = 300


def coachgym_bin() -> str:
    """The ``coachgym`` CLI of this tree (built by ``cargo test`` in scripts/test-all), or ``$COACHGYM_BIN``."""
    path = os.environ.get("COACHGYM_BIN") or str(ROOT / "target/debug/coachgym")
    assert Path(path).is_file(), f"{path} is missing: build it with `cargo build -p coachgym-coach`"
    return path


def ray_bin() -> str:
    return str(Path(sys.executable).with_name("ray"))


def ours(tag: str) -> list[int]:
    """Pids of live processes whose command line holds ``tag``."""
    pids = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit() and int(p.name) != os.getpid():
            try:
                if tag.encode() in (p / "cmdline").read_bytes():
                    pids.append(int(p.name))
            except OSError:
                pass
    return pids


@pytest.fixture(scope="session")
def cluster():
    """``(address, env)`` of a two-node cluster for the session."""
    env = dict(os.environ, RAY_USAGE_STATS_ENABLED="0")
    with socket.socket() as s:
        s.bind((HEAD, 0))
        port = s.getsockname()[1]
    temp = tempfile.mkdtemp(prefix="cgray-")  # short: Ray's socket paths must fit 107 bytes
    address = f"{HEAD}:{port}"
    start = [ray_bin(), "start", "--num-cpus=1", "--disable-usage-stats"]
    try:
        subprocess.run(
            [*start, "--head", f"--node-ip-address={HEAD}", f"--port={port}", "--include-dashboard=false",
             f"--temp-dir={temp}"],
            env=env, check=True, timeout=120, capture_output=True,
        )
        subprocess.run(
            [*start, f"--address={address}", f"--node-ip-address={WORKER}"],
            env=env, check=True, timeout=120, capture_output=True,
        )
        yield address, env
    finally:
        subprocess.run([ray_bin(), "stop", "--force"], env=env, timeout=120, capture_output=True)
        deadline = time.monotonic() + 30
        while ours(temp) and time.monotonic() < deadline:
            time.sleep(0.2)
        left = ours(temp)
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        subprocess.run(["rm", "-rf", temp], timeout=60)
        assert not left, f"Ray processes left after ray stop --force: {left}"


def driver(cluster, *args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    address, base = cluster
    cmd = [sys.executable, "-m", "coachgym.distributed", *args, "--address", address, "--node-ip-address", HEAD]
    return subprocess.run(cmd, env={**base, **(env or {})}, timeout=TIMEOUT, capture_output=True, text=True)


def local(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [coachgym_bin(), *args], env={**os.environ, **(env or {})}, timeout=TIMEOUT, capture_output=True, text=True
    )


@pytest.fixture(scope="session")
def local_sweep(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("local-sweep")
    r = local("sweep", "--config", str(SWEEP), "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out


def assert_same_sweep(a: Path, b: Path) -> None:
    """Every table, plot, the summary and every chunk file of the results dataset the same bytes."""
    def files(d: Path) -> list[str]:
        return sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file() and p.name != ".lock")

    names = files(a)
    assert "summary.json" in names and "retention.csv" in names
    assert sum(n.startswith("results/") for n in names) == 15
    assert names == files(b)
    for name in names:
        assert a.joinpath(name).read_bytes() == b.joinpath(name).read_bytes(), f"{name} differs"


def chunks_in(out: Path) -> int:
    """Chunk files saved whole in the out dir's results dataset."""
    return len(list(out.glob("results/*.parquet")))


def test_ray_sweep_is_the_local_sweep_byte_for_byte(cluster, local_sweep, tmp_path):
    out = tmp_path / "ray"
    r = driver(cluster, "sweep", "--config", str(SWEEP), "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert_same_sweep(local_sweep, out)
    # The table printed is the CLI's, up to its last line (the timing).
    want = local("sweep", "--config", str(SWEEP), "--out", str(tmp_path / "again")).stdout.splitlines()[:-1]
    assert r.stdout.splitlines()[:-1] == want
    assert "on Ray" in r.stdout.splitlines()[-1]


def test_a_worker_killed_mid_sweep_leaves_the_results_unchanged(cluster, local_sweep, tmp_path):
    marker = tmp_path / "killed"
    out = tmp_path / "ray"
    r = driver(cluster, "sweep", "--config", str(SWEEP), "--out", str(out), env={"COACHGYM_RAY_KILL_ONCE": str(marker)})
    assert r.returncode == 0, r.stderr
    pid = int(marker.read_text())
    assert not Path(f"/proc/{pid}").exists(), "the killed worker is still alive"
    assert_same_sweep(local_sweep, out)


# `python -m coachgym.distributed` with Python's own Ctrl-C handler, as a terminal starts it. A background job of
# a non-interactive shell (as CI may run this suite) starts with SIGINT ignored, and Python keeps an inherited
# SIG_IGN, so without this the driver would never see the test's Ctrl-C.
DRIVER_WITH_CTRL_C = (
    "import runpy, signal; signal.signal(signal.SIGINT, signal.default_int_handler); "
    "runpy.run_module('coachgym.distributed', run_name='__main__', alter_sys=True)"
)


def interrupt_after(proc: subprocess.Popen[str], out: Path, chunks: int) -> tuple[int, str]:
    """Waits until ``chunks`` chunks are saved in ``out``, sends Ctrl-C, returns (exit code, stderr)."""
    deadline = time.monotonic() + TIMEOUT
    while chunks_in(out) < chunks:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the sweep saved no chunks in time"
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err


def test_ctrl_c_keeps_the_saved_chunks_and_coachgym_sweep_resumes_them(cluster, local_sweep, tmp_path):
    address, env = cluster
    out = tmp_path / "ray"
    proc = subprocess.Popen(
        [sys.executable, "-c", DRIVER_WITH_CTRL_C, "sweep", "--config", str(SWEEP), "--out", str(out),
         "--address", address, "--node-ip-address", HEAD],
        env={**env, "COACHGYM_SWEEP_HOLD_AFTER": "3"}, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        code, err = interrupt_after(proc, out, 3)
    finally:
        proc.kill()
    assert code == 130, err
    assert "3 of 15 chunks are saved" in err and "--resume" in err, err
    assert chunks_in(out) == 3
    r = local("sweep", "--config", str(SWEEP), "--out", str(out), "--resume")
    assert r.returncode == 0, r.stderr
    assert_same_sweep(local_sweep, out)


def test_the_ray_sweep_resumes_an_interrupted_coachgym_sweep(cluster, local_sweep, tmp_path):
    out = tmp_path / "cli"
    proc = subprocess.Popen(
        [coachgym_bin(), "sweep", "--config", str(SWEEP), "--out", str(out)],
        env={**os.environ, "COACHGYM_SWEEP_HOLD_AFTER": "4"}, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True,
    )
    try:
        code, err = interrupt_after(proc, out, 4)
    finally:
        proc.kill()
    assert code == 130, err
    assert 4 <= chunks_in(out) < 15
    r = driver(cluster, "sweep", "--config", str(SWEEP), "--out", str(out), "--resume")
    assert r.returncode == 0, r.stderr
    assert_same_sweep(local_sweep, out)


def test_a_node_of_another_version_is_refused_naming_both(cluster, tmp_path):
    address, env = cluster
    out = tmp_path / "refused"
    code = (
        "import coachgym.distributed as d\n"
        f"d.sweep({str(SWEEP)!r}, {str(out)!r}, address={address!r}, node_ip_address={HEAD!r},"
        " _driver_version='0.0.0-other')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], env=env, timeout=TIMEOUT, capture_output=True, text=True)
    assert r.returncode != 0
    assert "VersionMismatchError" in r.stderr, r.stderr
    assert f"runs coachgym {coachgym.__version__}, the driver runs coachgym 0.0.0-other" in r.stderr, r.stderr
    assert not out.joinpath("results").exists(), "nothing is written before the versions are checked"


def test_a_ray_tune_with_a_killed_worker_writes_the_local_report_and_policy(cluster, tmp_path):
    a, b = tmp_path / "local", tmp_path / "ray"
    r = local("tune", "--config", str(TUNE), "--out", str(a))
    assert r.returncode == 0, r.stderr
    marker = tmp_path / "killed"
    r = driver(cluster, "tune", "--config", str(TUNE), "--out", str(b), "--json",
               env={"COACHGYM_RAY_KILL_ONCE": str(marker)})
    assert r.returncode == 0, r.stderr
    assert marker.exists(), "no worker was killed"
    for name in ["report.json", "tuned-ball-return.policy.json", "test/summary.json", "test/retention.csv"]:
        assert a.joinpath(name).read_bytes() == b.joinpath(name).read_bytes(), f"{name} differs"
    assert json.loads(r.stdout) == json.loads(a.joinpath("report.json").read_text())
    # Every candidate of the two searches (3 generations of 4) was checkpointed.
    checkpoint = json.loads(b.joinpath("search-fading.json").read_text())
    assert [len(g["candidates"]) for g in checkpoint["generations"]] == [4, 4, 4]
