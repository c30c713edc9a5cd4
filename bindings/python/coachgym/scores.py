"""Reference scores: every baseline's mean episode return per environment and reward, and the thresholds.

The published table (``coachgym._baseline_returns``, written by ``bindings/examples/baseline_returns.py``)
holds, per env id and reward mode, each default-sweep baseline's mean episode return on a fixed set of
learners. Each env's registered ``reward_threshold`` is the best baseline's mean under the default reward
(``"retention"``); :func:`reward_threshold` gives it for any reward mode.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from coachgym import _core
from coachgym._baseline_returns import TABLE

__all__ = ["TABLE", "baseline_returns", "best_baseline", "registered_threshold", "reward_threshold"]

#: The env ids' tasks.
_TASKS = {"coachgym/TargetHitting-v0": "target-hitting", "coachgym/BallReturn-v0": "ball-return"}


def baseline_returns(
    env_id: str,
    *,
    seeds: Sequence[int] = (1, 2, 3),
    learners: int = 100,
    reward: str = "retention",
    assist_cost: float = 0.0,
    probe_settle: int = _core.DEFAULT_PROBE_SETTLE,
    threads: int = 0,
) -> list[dict[str, Any]]:
    """Runs every default-sweep baseline of ``env_id``'s task (novice learners, paper protocol) on learners
    ``0..learners`` of each seed with the given reward, in Rust; one dict per baseline: ``name``, ``mean`` and
    ``se`` (mean episode return and its standard error), ``episodes``."""
    if env_id not in _TASKS:
        raise _core.InvalidArgumentError(f"env_id: {env_id!r} is not one of {sorted(_TASKS)}")
    return _core.baseline_returns(
        _TASKS[env_id],
        [int(s) for s in seeds],
        int(learners),
        reward,
        float(assist_cost),
        probe_settle,
        int(threads),
    )


def best_baseline(env_id: str, reward: str = "retention") -> dict[str, Any]:
    """The published row of the baseline with the highest mean return on ``env_id`` under ``reward`` (the
    ``"progress"`` rows at the table's ``TABLE["probe_settle"]``)."""
    try:
        rows = TABLE["returns"][env_id][reward]
    except KeyError:
        raise _core.InvalidArgumentError(
            f"no published baseline returns for {env_id!r} with reward={reward!r}"
        ) from None
    return max(rows, key=lambda r: r["mean"])


def reward_threshold(env_id: str, reward: str = "retention") -> float:
    """The best baseline's published mean episode return on ``env_id`` under ``reward`` (for ``"progress"``, at
    ``probe_settle=TABLE["probe_settle"]``)."""
    return float(best_baseline(env_id, reward)["mean"])


def registered_threshold(env_id: str) -> float | None:
    """The ``reward_threshold`` registered for ``env_id``: :func:`reward_threshold` under the default reward,
    ``None`` while the table has no entry for it (before the script first ran)."""
    rows = TABLE.get("returns", {}).get(env_id, {}).get("retention")
    return reward_threshold(env_id) if rows else None
