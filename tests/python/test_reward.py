"""The reward= and assist_cost= options through gymnasium.make and the vector env: terms in info, the
progress reward's sum, the documented keys, bad values refused."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import data_equivalence
import pytest

import coachgym
from conftest import SHORT, SHORT_LEN


def episode(env_id: str, **kwargs) -> list[tuple[float, dict]]:
    env = gym.make(env_id, protocol=SHORT, **kwargs)
    env.reset(seed=3)
    out = []
    for _ in range(SHORT_LEN):
        _, r, term, _, info = env.step(env.action_space.high * 0.7)
        out.append((float(r), info))
    assert term
    return out


def test_the_default_reward_is_retention_and_records_its_terms(env_id):
    steps = episode(env_id)
    assert data_equivalence(steps, episode(env_id, reward="retention"), exact=True)
    for r, info in steps:
        assert info["reward"] == r == info["reward_retention"] + info["reward_assist"]
        assert info["reward_assist"] == 0.0
        assert "reward_progress" not in info and "probe_error_m" not in info


def test_progress_pays_coached_trials_and_sums_to_first_probe_less_retention(env_id):
    steps = episode(env_id, reward="progress", assist_cost=0.02)
    coached = [(r, i) for r, i in steps if i["kind"] == "coached"]
    assert any(i["reward_progress"] != 0.0 for _, i in coached)
    for r, info in steps:
        assert r == pytest.approx(info["reward_progress"] + info["reward_assist"])
        want = -0.02 * info["alpha"] if info["kind"] == "coached" else 0.0
        assert info["reward_assist"] == pytest.approx(want)
    miss = 0.5 if "BallReturn" in env_id else 1.0
    tests = [i.get("error_m", miss) for _, i in steps if i["kind"] == "test"]
    first = steps[0][1]
    p0 = first["probe_error_m"] + first["reward_progress"] * 0.3
    total = sum(i["reward_progress"] for _, i in steps)
    assert total == pytest.approx((p0 - np.mean(tests)) / 0.3, abs=1e-9)


def test_the_info_table_documents_every_reward_term(env_id):
    doc = gym.make(env_id).unwrapped.__doc__
    for key in ["reward", "reward_retention", "reward_progress", "reward_assist", "probe_error_m"]:
        assert f"`{key}`" in doc, key
    assert '"progress"' in doc and "assist_cost" in doc and "probe_settle" in doc


def test_the_vector_env_takes_the_same_reward_options(env_id):
    cls = coachgym.BallReturnVectorEnv if "BallReturn" in env_id else coachgym.TargetHittingVectorEnv
    envs = cls(2, protocol=SHORT, reward="progress", assist_cost=0.02)
    envs.reset(seed=3)
    single = episode(env_id, reward="progress", assist_cost=0.02)
    high = np.tile(envs.single_action_space.high * 0.7, (2, 1))
    for t in range(SHORT_LEN):
        _, r, _, _, info = envs.step(high)
        assert r[0] == pytest.approx(single[t][0], abs=0.0)
        assert info["_reward_progress"].all()


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"reward": "sparse"}, "reward"),
        ({"assist_cost": -1.0}, "assist_cost"),
        ({"probe_settle": -1}, "probe_settle"),
        ({"probe_settle": 101}, "probe_settle"),
    ],
)
def test_bad_reward_options_are_refused_by_name(env_id, kwargs, word):
    with pytest.raises(coachgym.InvalidArgumentError, match=word):
        gym.make(env_id, **kwargs)


def test_probe_settle_changes_the_probe_and_nothing_else(env_id):
    """The practice runs on a copy: the trials and every info key but the probe's are the same for any
    probe_settle; the probes themselves differ, and 10 is the default."""
    default, settled, now = (episode(env_id, reward="progress", **kw) for kw in ({}, {"probe_settle": 10},
                                                                                 {"probe_settle": 0}))
    assert data_equivalence(default, settled, exact=True)
    assert gym.make(env_id, reward="progress").unwrapped.core.probe_settle == 10
    drop = ("reward", "reward_progress", "probe_error_m")
    for (_, a), (_, b) in zip(settled, now):
        keep = [k for k in a if k not in drop]
        assert data_equivalence({k: a[k] for k in keep}, {k: b[k] for k in keep}, exact=True)
    assert any(a["probe_error_m"] != b["probe_error_m"] for (_, a), (_, b) in zip(settled, now))
