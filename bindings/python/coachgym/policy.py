"""Policy files and rollouts from Python: load, save, build an MLP policy, run sessions in Rust.

A policy file is the Rust ``coachgym-policy`` v1 format (:class:`PolicyFile`); ``policy`` is its JSON object,
e.g. ``{"kind": "constant", "alpha": 0.5, "c": 1.0}``, ``{"kind": "no-assist"}`` or an MLP from
:func:`mlp_policy`.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from coachgym import _core
from coachgym._core import PolicyFile
from coachgym._spaces import OBS_DIM, ProtocolArg, protocol_arg

__all__ = ["PolicyFile", "mlp_policy", "mlp_actions", "rollouts", "sweep"]


def _mlp_object(layers: Sequence[tuple[np.ndarray, np.ndarray]]) -> dict[str, Any]:
    """The policy JSON object of ``(W, b)`` pairs, unchecked (Rust checks it)."""
    f64 = np.float64
    return {
        "kind": "mlp",
        "layers": [
            {"weights": np.asarray(w, dtype=f64).tolist(), "bias": np.asarray(b, dtype=f64).tolist()}
            for w, b in layers
        ],
    }


def mlp_policy(layers: Sequence[tuple[np.ndarray, np.ndarray]]) -> dict[str, Any]:
    """The policy JSON object of an MLP (``PolicySpec::Mlp``) from ``(W, b)`` pairs, input layer first.

    ``W`` has one row per output (``outputs x inputs``); the first layer takes the 12 observations, hidden
    layers apply ``tanh``, the last layer has 2 outputs ``(z_alpha, z_c)``, mapped by the logistic function
    to ``alpha = 1 / (1 + exp(-z_alpha))`` and ``c = c_min + (c_max - c_min) / (1 + exp(-z_c))``. Checked by
    the Rust ``MlpWeights``: a bad shape raises ``InvalidArgumentError`` naming the layer.
    """
    policy = _mlp_object(layers)
    _core.Mlp(policy)
    return policy


def mlp_actions(
    layers: Sequence[tuple[np.ndarray, np.ndarray]], obs: np.ndarray, c_range: tuple[float, float]
) -> np.ndarray:
    """The native ``[alpha, c]`` actions (float64, ``(n, 2)``) the MLP gives for a batch of observations
    ``(n, 12)``, computed by the Rust ``Mlp`` policy itself: the actions ``rollouts`` would take, bit for bit."""
    x = np.asarray(obs, dtype=np.float64)
    if x.ndim != 2:
        raise _core.InvalidArgumentError(f"obs: expected shape (n, {OBS_DIM}), got {x.shape}")
    return _core.Mlp(_mlp_object(layers)).actions(x, (float(c_range[0]), float(c_range[1])))


def rollouts(
    policy: PolicyFile,
    learners: int,
    *,
    seed: int = 0,
    first_learner: int = 0,
    preset: str = "novice",
    protocol: ProtocolArg = None,
    threads: int = 0,
) -> dict[str, Any]:
    """Runs whole sessions of ``policy`` (on its task) in Rust for learners ``(seed, first_learner + k)``,
    ``k < learners``, and returns NumPy arrays (one row per learner, one column per trial); see
    ``coachgym._core.rollouts``."""
    return _core.rollouts(
        policy,
        learners,
        seed=seed,
        first_learner=first_learner,
        preset=preset,
        protocol=protocol_arg(protocol),
        threads=threads,
    )


def sweep(
    config: str | Mapping[str, Any] | None = None,
    *,
    out: str | os.PathLike[str] | None = None,
    threads: int = 0,
    resume: bool = False,
    arrays: bool = True,
) -> dict[str, Any]:
    """Runs a sweep in Rust (the ``coachgym sweep`` CLI's engine) and returns its results.

    ``config``: ``None`` (the CLI's default: every baseline on both tasks), TOML or JSON text, or a dict in the
    sweep config format (``{"seed": 1, "learners": 64, "schedules": [{"name", "task", "policy", ...}]}``).
    ``out``: where the results go, a Parquet dataset ``out/results/`` with one file per chunk (default a new
    temporary directory); ``resume=True`` continues an interrupted sweep there. Ctrl-C stops it with finished
    chunks saved (``KeyboardInterrupt``).

    Returns ``{"summary": ..., "schedules": [...], "out": path, "dataset": path}``: the summary (ranking by
    retention, group tests, metrics) as plain dicts, and with ``arrays=True`` per schedule ``name``,
    ``task``, ``policy`` and NumPy arrays ``error_m`` (NaN for a miss), ``score``, ``alpha``, ``c`` (learners x
    trials), ``learner``, ``total_reward``, ``ticks``. Those hold the whole sweep in memory: for a large one
    pass ``arrays=False`` and read the dataset, ``polars.scan_parquet(result["dataset"])``.
    """
    if out is None:
        out = tempfile.mkdtemp(prefix="coachgym-sweep-")
    return _core.sweep(config, os.fspath(out), threads=threads, resume=resume, arrays=arrays)


def tune(
    config: str | Mapping[str, Any] | None = None,
    *,
    task: str | None = None,
    out: str | os.PathLike[str] | None = None,
    seed: int | None = None,
    threads: int = 0,
    resume: bool = False,
) -> dict[str, Any]:
    """Runs ``coachgym tune`` in Rust and returns its report, the object ``coachgym tune --json`` prints.

    ``config``: TOML or JSON text or a dict in the tune config format (search spaces, optimiser, baselines,
    held-out test population), or ``None`` with ``task`` (``"ball-return"`` or ``"target-hitting"``) for that
    task's embedded default. ``out``: where checkpoints, sweeps, plots, ``report.json`` and the tuned policy
    file go (default a new temporary directory); ``resume=True`` continues an interrupted tune there.
    ``seed`` overrides the training population's seed. The report is the same for any ``threads``.
    """
    if out is None:
        out = tempfile.mkdtemp(prefix="coachgym-tune-")
    return _core.tune(config, os.fspath(out), task=task, seed=seed, threads=threads, resume=resume)
