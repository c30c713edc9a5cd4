"""Sweeps and tuning on a Ray cluster, with the same bytes as ``coachgym sweep`` and ``coachgym tune``.

Install with ``pip install coachgym[ray]`` on every node (the same coachgym version: a node that differs is
refused). The unit of work is the sweep's chunk (one schedule, one learner range): each Ray task computes one
chunk in Rust with the GIL released and returns its record; the driver saves records through the same Rust
results store as ``coachgym sweep --out``, once per chunk id, so either can ``--resume`` the other's out dir.
A tune sends each generation's candidates out as Ray tasks; CMA-ES, the sweeps and the report stay on the
driver. Python here only schedules: every number comes from Rust (``coachgym._core``).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Hashable, Iterable
from pathlib import Path
from typing import Any

from coachgym import _core
from coachgym._core import CoachgymError

__all__ = ["VersionMismatchError", "sweep", "tune"]

#: Testing hook, as ``coachgym sweep``'s: once this many chunks are saved the driver saves and starts no
#: more until it is interrupted (tests interrupt a sweep that is certainly still running).
HOLD_AFTER_ENV = "COACHGYM_SWEEP_HOLD_AFTER"
#: Testing hook: a path; the first task that creates this file kills its own worker process (SIGKILL) before
#: returning, so Ray retries the task on a new worker.
KILL_ONCE_ENV = "COACHGYM_RAY_KILL_ONCE"
#: Times a task lost with its worker or node is submitted again after Ray's own retries (``max_retries``).
RESUBMITS = 3


class VersionMismatchError(CoachgymError, RuntimeError):
    """A node of the cluster runs another coachgym version than the driver."""


def _ray() -> Any:
    try:
        import ray
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError("coachgym.distributed needs Ray: pip install 'coachgym[ray]'") from e
    return ray


def check_version(driver: str, node: str, where: str) -> None:
    """Raises :class:`VersionMismatchError` naming both versions if ``node`` (at ``where``) is not ``driver``."""
    if node != driver:
        raise VersionMismatchError(
            f"node {where} runs coachgym {node}, the driver runs coachgym {driver}: install coachgym {driver} "
            "on every node"
        )


def _here() -> str:
    import ray.util

    return str(ray.util.get_node_ip_address())


def _probe() -> tuple[str, str]:
    return _here(), _core.__version__


def _threads() -> int:
    import ray

    return max(1, int(ray.get_runtime_context().get_assigned_resources().get("CPU", 1)))


def _maybe_die(marker: str | None) -> None:
    if marker is None:
        return
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return
    os.write(fd, str(os.getpid()).encode())
    os.close(fd)
    import signal

    os.kill(os.getpid(), signal.SIGKILL)


def _chunk(config: str, schedule: int, chunk: int, driver: str, marker: str | None) -> bytes:
    check_version(driver, _core.__version__, _here())
    record = _core.sweep_compute_chunk(config, schedule, chunk, _threads())
    _maybe_die(marker)
    return record


def _candidate(config: str, search: int, x: list[float], driver: str, marker: str | None) -> float:
    check_version(driver, _core.__version__, _here())
    value = _core.tune_evaluate(config, search, x, _threads())
    _maybe_die(marker)
    return value


class _Cluster:
    """A connection to the cluster (made here unless Ray is already initialised) and its task functions."""

    def __init__(self, address: str | None, node_ip_address: str | None, driver: str) -> None:
        self.ray = ray = _ray()
        self.owned = not ray.is_initialized()
        if self.owned:
            kw: dict[str, Any] = {}
            if node_ip_address is not None:
                kw["_node_ip_address"] = node_ip_address
            ray.init(address=address, **kw)
        self.driver = driver
        self.marker = os.environ.get(KILL_ONCE_ENV)
        options = {"max_retries": 3, "retry_exceptions": False, "num_cpus": 1}
        self.chunk = ray.remote(**options)(_chunk)
        self.candidate = ray.remote(**options)(_candidate)
        self.lost = tuple(
            getattr(ray.exceptions, n)
            for n in ("WorkerCrashedError", "NodeDiedError", "ObjectLostError", "LocalRayletDiedError")
            if hasattr(ray.exceptions, n)
        )

    def check_nodes(self) -> int:
        """Checks every alive node's coachgym version (one probe task pinned to each); returns the CPUs."""
        ray = self.ray
        from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

        probe = ray.remote(num_cpus=0, max_retries=3)(_probe)
        nodes = [n for n in ray.nodes() if n.get("Alive")]
        refs = [
            probe.options(
                name=f"coachgym version on {n['NodeManagerAddress']}",
                scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False),
            ).remote()
            for n in nodes
        ]
        for where, version in ray.get(refs, timeout=120):
            check_version(self.driver, version, where)
        return max(1, int(sum(n.get("Resources", {}).get("CPU", 0) for n in nodes)))

    def run(
        self,
        keys: Iterable[Hashable],
        submit: Callable[[Any], Any],
        done: Callable[[Any, Any], bool],
        window: int,
    ) -> None:
        """Submits ``submit(key)`` for every key, at most ``window`` in flight, and hands each result to
        ``done(key, value)`` (which returns False to stop). A task lost with its worker or node after Ray's
        retries is submitted again, up to :data:`RESUBMITS` times. On any exception (KeyboardInterrupt too)
        the tasks in flight are cancelled and it propagates."""
        ray = self.ray
        todo = list(keys)
        todo.reverse()
        pending: dict[Any, Any] = {}
        tries: dict[Any, int] = {}
        try:
            while todo or pending:
                while todo and len(pending) < window:
                    key = todo.pop()
                    pending[submit(key)] = key
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
                for ref in ready:
                    key = pending.pop(ref)
                    try:
                        value = ray.get(ref)
                    except self.lost:
                        tries[key] = tries.get(key, 0) + 1
                        if tries[key] > RESUBMITS:
                            raise
                        todo.append(key)
                        continue
                    if not done(key, value):
                        while True:  # held by the testing hook until interrupted
                            time.sleep(0.05)
        finally:
            for ref in pending:
                ray.cancel(ref, force=False)

    def close(self) -> None:
        if self.owned:
            self.ray.shutdown()


def _source(config: Any) -> dict[str, Any]:
    if isinstance(config, os.PathLike) or (
        isinstance(config, str) and "\n" not in config and Path(config).is_file()
    ):
        return {"path": os.fspath(config)}
    return {"config": config}


def sweep(
    config: Any = None,
    out_dir: str | os.PathLike[str] = "out",
    address: str | None = "auto",
    resume: bool = False,
    *,
    node_ip_address: str | None = None,
    progress: bool | None = None,
    _driver_version: str | None = None,
) -> dict[str, Any]:
    """Runs the sweep ``config`` on the Ray cluster at ``address`` into ``out_dir``, as ``coachgym sweep
    --config FILE --out DIR`` does (``resume=True``: continue an interrupted one, whichever wrote it).

    ``config`` is a file path (TOML, or JSON when it ends in ``.json``), TOML or JSON text, a dict, or None for
    the embedded default. ``node_ip_address`` is the driver's address on the cluster's network (Ray's
    ``_node_ip_address``). ``progress`` draws a bar on stderr (default: when stderr is a terminal).
    Returns ``{"summary": ..., "table": text, "files": [...]}``; the summary, tables and plots in ``out_dir``
    are the same bytes as ``coachgym sweep``'s for any number of nodes or tasks. Ctrl-C keeps the saved
    chunks (KeyboardInterrupt); a node running another coachgym version raises
    :class:`VersionMismatchError`."""
    import sys

    wire = _core.sweep_wire_config(**_source(config))
    chunks = {(s, k): (name, a, b) for s, k, name, a, b in _core.sweep_chunks(wire)}
    cluster = _Cluster(address, node_ip_address, _driver_version or _core.__version__)
    try:
        cpus = cluster.check_nodes()
        show = sys.stderr.isatty() if progress is None else progress
        store = _core.SweepStore(out_dir, wire, resume, show)
        try:
            ref = cluster.ray.put(wire)
            hold = os.environ.get(HOLD_AFTER_ENV)
            hold_after = int(hold) if hold else None
            saved = [0]

            def submit(key: tuple[int, int]) -> Any:
                name, a, b = chunks[key]
                task = cluster.chunk.options(name=f"sweep {name} learners {a}-{b - 1}")
                return task.remote(ref, key[0], key[1], cluster.driver, cluster.marker)

            def done(key: tuple[int, int], record: bytes) -> bool:
                store.append(record)
                saved[0] += 1
                return hold_after is None or saved[0] < hold_after

            try:
                cluster.run(store.missing(), submit, done, window=2 * cpus)
            except KeyboardInterrupt:
                raise KeyboardInterrupt(
                    f"interrupted: {len(store.done())} of {len(chunks)} chunks are saved in {out_dir}; run the "
                    "same command with --resume to continue"
                ) from None
            return store.finish()
        finally:
            store.close()
    finally:
        cluster.close()


def tune(
    config: Any = None,
    out_dir: str | os.PathLike[str] = "out",
    address: str | None = "auto",
    resume: bool = False,
    *,
    task: str | None = None,
    seed: int | None = None,
    threads: int = 0,
    node_ip_address: str | None = None,
    progress: bool | None = None,
    _driver_version: str | None = None,
) -> dict[str, Any]:
    """Runs ``coachgym tune`` on ``config`` (a file path, TOML or JSON text, a dict) or ``task``'s default
    into ``out_dir``, every generation's candidates evaluated as Ray tasks (one per candidate) on the cluster
    at ``address``; the sweeps of the baselines and held-out learners run on the driver's ``threads`` (0: one
    per core). The report and policy file are the same bytes as ``coachgym tune``'s. ``resume=True``
    continues from the checkpoints. Returns the report (``coachgym tune --json``)."""
    import sys

    source = _source(config) if config is not None else {}
    wire = _core.tune_wire_config(**source, task=task, seed=seed)
    names = _core.tune_searches(wire)
    cluster = _Cluster(address, node_ip_address, _driver_version or _core.__version__)
    try:
        cpus = cluster.check_nodes()
        ref = cluster.ray.put(wire)

        def evaluate(search: int, xs: list[list[float]]) -> list[float]:
            values: dict[int, float] = {}

            def submit(i: int) -> Any:
                opts = cluster.candidate.options(name=f"tune {names[search]} candidate {i + 1}/{len(xs)}")
                return opts.remote(ref, search, xs[i], cluster.driver, cluster.marker)

            def done(i: int, value: float) -> bool:
                values[i] = value
                return True

            cluster.run(range(len(xs)), submit, done, window=max(2 * cpus, len(xs)))
            return [values[i] for i in range(len(xs))]

        show = sys.stderr.isatty() if progress is None else progress
        return _core.tune_with(wire, out_dir, evaluate, threads, resume, show)
    finally:
        cluster.close()
