"""The published baseline returns and the registered reward_threshold: a cheap recomputation on the same
learners agrees with the table, and the threshold is the best baseline's mean."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import coachgym
from coachgym import scores


def test_the_registered_threshold_is_the_best_published_baseline(env_id):
    rows = scores.TABLE["returns"][env_id]["retention"]
    best = max(r["mean"] for r in rows)
    assert gym.spec(env_id).reward_threshold == best == scores.reward_threshold(env_id)
    prefix = "br" if "BallReturn" in env_id else "th"
    assert f"{prefix}-no-assist" in {r["name"] for r in rows}
    for mode in ["retention", "progress"]:
        assert all(r["episodes"] >= 100 and r["se"] > 0 for r in scores.TABLE["returns"][env_id][mode])


@pytest.mark.parametrize("reward", ["retention", "progress"])
def test_a_cheap_recomputation_agrees_with_the_published_table(env_id, reward):
    """Learners 0..k of the table's first seed are part of the table's sample: their best baseline's mean
    must lie within the sampling error of the published best (4 SE of the smaller sample), for each reward
    (the progress rows at the table's probe_settle)."""
    seed, k = scores.TABLE["seeds"][0], 6 if "BallReturn" in env_id else 16
    rows = scores.baseline_returns(env_id, seeds=[seed], learners=k, reward=reward,
                                   probe_settle=scores.TABLE["probe_settle"], threads=2)
    published = scores.TABLE["returns"][env_id][reward]
    assert [r["name"] for r in rows] == [r["name"] for r in published]
    best = max(rows, key=lambda r: r["mean"])
    se = np.hypot(best["se"], scores.best_baseline(env_id, reward)["se"])
    assert abs(best["mean"] - scores.reward_threshold(env_id, reward)) < 4 * se + 1e-9
    # The published best is also near the top of the recomputation.
    name = scores.best_baseline(env_id, reward)["name"]
    again = next(r for r in rows if r["name"] == name)
    assert again["mean"] > best["mean"] - 4 * np.hypot(best["se"], again["se"])


def test_unknown_env_ids_and_rewards_are_refused():
    import pytest

    with pytest.raises(coachgym.InvalidArgumentError, match="env_id"):
        scores.baseline_returns("coachgym/Pong-v0")
    with pytest.raises(coachgym.InvalidArgumentError, match="reward"):
        scores.reward_threshold("coachgym/BallReturn-v0", "sparse")
