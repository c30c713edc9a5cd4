"""Policy files and rollouts from Python: save/load, arrays, parity with the environment."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
from conftest import SHORT, SHORT_LEN

import coachgym


def test_policy_file_round_trips_through_disk(tmp_path):
    f = coachgym.PolicyFile("ball-return", "pv-paper", {"kind": "constant", "alpha": 0.5, "c": 1.0})
    assert (f.task, f.name, f.kind) == ("ball-return", "pv-paper", "constant")
    assert f.policy == {"kind": "constant", "alpha": 0.5, "c": 1.0}
    path = tmp_path / "p.json"
    f.save(path)
    text = json.loads(path.read_text())
    assert text["format"] == coachgym.POLICY_FORMAT and text["version"] == coachgym.POLICY_VERSION
    g = coachgym.PolicyFile.load(path)
    assert g == f
    assert coachgym.PolicyFile.from_json(f.to_json()) == f
    p = g.policy
    p["alpha"] = 0.9
    assert g.policy["alpha"] == 0.5, "the dict is a copy"


def test_rollouts_return_arrays_per_learner_and_trial():
    f = coachgym.PolicyFile("ball-return", "c", {"kind": "constant", "alpha": 0.5, "c": 1.0})
    r = coachgym.rollouts(f, 6, seed=3, protocol=SHORT, threads=2)
    assert r["kind"] == ["unassisted"] * 5 + ["coached"] * 5 + ["test"] * 5
    for k in ("error_m", "score", "alpha", "c", "hit", "timing_error_s", "max_force_n"):
        assert r[k].shape == (6, SHORT_LEN), k
    assert r["skill"].shape == (6, SHORT_LEN, 2) and r["hit"].dtype == bool
    assert r["learner"].tolist() == list(range(6)) and r["total_reward"].shape == (6,)
    kinds = np.array(r["kind"])
    assert (r["alpha"][:, kinds == "coached"] == 0.5).all() and (r["alpha"][:, kinds != "coached"] == 0).all()
    assert np.isnan(r["error_m"][~r["hit"]]).all() and not np.isnan(r["error_m"][r["hit"]]).any()
    one = coachgym.rollouts(f, 2, seed=3, first_learner=4, protocol=SHORT, threads=1)
    np.testing.assert_array_equal(one["error_m"], r["error_m"][4:6])


def test_rollouts_match_the_gym_env_learner_by_learner(env_id):
    task = {"coachgym/BallReturn-v0": "ball-return", "coachgym/TargetHitting-v0": "target-hitting"}[env_id]
    f = coachgym.PolicyFile(task, "c", {"kind": "constant", "alpha": 0.7, "c": 0.75})
    r = coachgym.rollouts(f, 3, seed=12, protocol=SHORT)
    env = gym.make(env_id, protocol=SHORT)
    for k in range(3):
        env.reset(seed=12, options={"learner": k})
        total = 0.0
        for t in range(SHORT_LEN):
            _, reward, _, _, info = env.step(np.array([0.7, 0.75]))  # float64: the policy's exact 0.7
            total += reward
            assert info.get("error_m", np.nan) == pytest.approx(r["error_m"][k, t], nan_ok=True, abs=0)
            assert info["score"] == r["score"][k, t]
        assert total == pytest.approx(r["total_reward"][k], rel=1e-12)


def test_an_mlp_trained_in_python_runs_the_same_in_rust(env_id):
    """The weight layout of mlp_policy / mlp_actions is the Rust Mlp's: 12 inputs, tanh hidden, logistic."""
    task = {"coachgym/BallReturn-v0": "ball-return", "coachgym/TargetHitting-v0": "target-hitting"}[env_id]
    rng = np.random.default_rng(0)
    layers = [(rng.normal(size=(3, 12)), rng.normal(size=3)), (rng.normal(size=(2, 3)), rng.normal(size=2))]
    f = coachgym.PolicyFile(task, "mlp", coachgym.mlp_policy(layers))
    r = coachgym.rollouts(f, 1, seed=21, protocol=SHORT)
    envs = gym.make_vec(env_id, num_envs=1, vectorization_mode="vector_entry_point", protocol=SHORT)
    obs, _ = envs.reset(seed=21)
    c_range = envs.unwrapped.core.c_range
    coached = np.array(r["kind"]) == "coached"
    for t in range(SHORT_LEN):
        a = coachgym.mlp_actions(layers, obs, c_range)
        if coached[t]:
            assert a[0, 0] == pytest.approx(r["alpha"][0, t], abs=1e-12)
            assert a[0, 1] == pytest.approx(r["c"][0, t], abs=1e-12)
        obs, *_ = envs.step(a)


def test_mlp_actions_are_the_rust_policys_bit_for_bit(env_id):
    """mlp_actions runs the Rust Mlp itself: the actions rollouts applied, exactly (no NumPy copy of it)."""
    task = {"coachgym/BallReturn-v0": "ball-return", "coachgym/TargetHitting-v0": "target-hitting"}[env_id]
    rng = np.random.default_rng(1)
    layers = [(rng.normal(size=(5, 12)), rng.normal(size=5)), (rng.normal(size=(2, 5)), rng.normal(size=2))]
    policy = coachgym.PolicyFile(task, "mlp", coachgym.mlp_policy(layers))
    r = coachgym.rollouts(policy, 2, seed=4, protocol=SHORT)
    envs = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", protocol=SHORT)
    obs, _ = envs.reset(seed=[4, 4], options={"learner": [0, 1]})
    coached = np.array(r["kind"]) == "coached"
    for t in range(SHORT_LEN):
        a = coachgym.mlp_actions(layers, obs, envs.unwrapped.core.c_range)
        if coached[t]:
            np.testing.assert_array_equal(a[:, 0], r["alpha"][:, t])
            np.testing.assert_array_equal(a[:, 1], r["c"][:, t])
        obs, *_ = envs.step(a)
    with pytest.raises(coachgym.InvalidArgumentError, match='policy.kind: expected "mlp", got "constant"'):
        coachgym._core.Mlp({"kind": "constant", "alpha": 0.5, "c": 1.0})
    with pytest.raises(coachgym.InvalidArgumentError, match=r"obs: expected shape \(n, 12\)"):
        coachgym.mlp_actions(layers, np.zeros((2, 3)), (0.5, 1.0))
    with pytest.raises(coachgym.InvalidArgumentError, match="c_range"):
        coachgym.mlp_actions(layers, np.zeros((2, 12)), (1.0, 0.5))


def test_vector_env_with_learner_indices_runs_the_rollouts_sessions(env_id):
    task = {"coachgym/BallReturn-v0": "ball-return", "coachgym/TargetHitting-v0": "target-hitting"}[env_id]
    f = coachgym.PolicyFile(task, "c", {"kind": "constant", "alpha": 0.25, "c": 0.5})
    r = coachgym.rollouts(f, 4, seed=8, protocol=SHORT)
    envs = gym.make_vec(env_id, num_envs=4, vectorization_mode="vector_entry_point", protocol=SHORT)
    envs.reset(seed=[8] * 4, options={"learner": [0, 1, 2, 3]})
    assert envs.unwrapped.learners() == [(8, k) for k in range(4)]
    total = np.zeros(4)
    for t in range(SHORT_LEN):
        _, reward, _, _, info = envs.step(np.tile([0.25, 0.5], (4, 1)))
        total += reward
        err = np.where(info.get("_error_m", np.zeros(4, bool)), info.get("error_m", np.nan), np.nan)
        np.testing.assert_array_equal(err, r["error_m"][:, t])
    np.testing.assert_allclose(total, r["total_reward"], rtol=1e-12)


SWEEP = {
    "seed": 3,
    "learners": 4,
    "chunk": 2,
    "schedules": [
        {"name": "none", "task": "ball-return", "protocol": {"segments": [{"kind": "unassisted", "trials": 5},
            {"kind": "coached", "trials": 5}, {"kind": "test", "trials": 5}]}, "policy": {"kind": "no-assist"}},
        {"name": "half", "task": "ball-return", "protocol": {"segments": [{"kind": "unassisted", "trials": 5},
            {"kind": "coached", "trials": 5}, {"kind": "test", "trials": 5}]},
         "policy": {"kind": "constant", "alpha": 0.5, "c": 1.0}},
    ],
}


def test_sweep_returns_arrays_matching_rollouts_and_a_summary(tmp_path):
    result = coachgym.sweep(SWEEP, out=tmp_path, threads=2)
    assert [s["name"] for s in result["schedules"]] == ["none", "half"]
    half = result["schedules"][1]
    assert half["error_m"].shape == (4, SHORT_LEN) and half["learner"].tolist() == [0, 1, 2, 3]
    f = coachgym.PolicyFile("ball-return", "half", {"kind": "constant", "alpha": 0.5, "c": 1.0})
    r = coachgym.rollouts(f, 4, seed=3, protocol=SHORT)
    # A sweep keeps measured values in single precision (coach/src/sweep/record.rs), the reward exactly.
    np.testing.assert_array_equal(half["error_m"], r["error_m"].astype(np.float32).astype(np.float64))
    assert not np.array_equal(half["error_m"], r["error_m"], equal_nan=True), "rounded, so not the doubles"
    np.testing.assert_array_equal(half["total_reward"], r["total_reward"])
    names = {row["name"] for row in result["summary"]["schedules"]}
    assert names == {"none", "half"}
    assert any(tmp_path.iterdir()), "the results file is saved"
    with pytest.raises(coachgym.InvalidArgumentError, match="learners"):
        coachgym.sweep({**SWEEP, "learners": 1}, out=tmp_path / "bad")
