"""Registers the environments with gymnasium (called by ``import coachgym``)."""

from __future__ import annotations

import gymnasium as gym


#: (id, task, entry point, vector entry point).
ENVS = [
    (
        "coachgym/TargetHitting-v0",
        "target-hitting",
        "coachgym.envs:TargetHittingEnv",
        "coachgym.vector:TargetHittingVectorEnv",
    ),
    (
        "coachgym/BallReturn-v0",
        "ball-return",
        "coachgym.envs:BallReturnEnv",
        "coachgym.vector:BallReturnVectorEnv",
    ),
]


def register_envs() -> None:
    """Registers every environment once, without ``max_episode_steps``: an episode is the protocol in force
    (the paper's by default, or the ``protocol=`` given to ``make``) and ends with ``terminated=True`` after its
    last trial, so a custom protocol of any length reaches its test trials. A ``max_episode_steps`` passed to
    ``gymnasium.make`` still adds gymnasium's ``TimeLimit``. Each env's ``reward_threshold`` is the best
    baseline's published mean episode return under the default reward (:mod:`coachgym.scores`)."""
    from coachgym.scores import registered_threshold

    for env_id, task, entry_point, vector_entry_point in ENVS:
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=entry_point,
            vector_entry_point=vector_entry_point,
            reward_threshold=registered_threshold(env_id),
            kwargs={"preset": "novice", "protocol": None, "unit_actions": False, "population": None},
        )
