"""A stable-baselines3 ``VecEnv`` over coachgym's native vector env (about 40 lines); used by ``sb3_train.py``.

stable-baselines3 steps its own ``VecEnv`` API, so ``NativeVecEnv`` adapts a ``coachgym.CoachVectorEnv``
(same-step autoreset, unit actions, ``final_obs`` as SB3's ``terminal_observation``): every sub-environment is
stepped in Rust in one call. Sub-env ``i`` runs population seed ``seeds[i % len(seeds)]``, learners from
``100000 * (i // len(seeds))`` on (one more each episode). ``sb3_train.py`` trains and evaluates PPO or SAC on it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

import coachgym


class NativeVecEnv(VecEnv):
    """A ``coachgym.CoachVectorEnv`` as a stable-baselines3 ``VecEnv``."""

    def __init__(self, env_id: str, num_envs: int, seeds: list[int], **kwargs: Any) -> None:
        cls = coachgym.BallReturnVectorEnv if "BallReturn" in env_id else coachgym.TargetHittingVectorEnv
        self.envs = cls(num_envs, unit_actions=True, autoreset_mode="SameStep", **kwargs)
        # Not ``_seeds``: SB3's ``VecEnv.__init__`` sets that to ``[None, ...]``, which would reset each sub-env
        # to a fresh random population instead of ``seeds``.
        self._population_seeds = [seeds[i % len(seeds)] for i in range(num_envs)]
        self._first_learners = [100_000 * (i // len(seeds)) for i in range(num_envs)]
        self._actions = np.zeros((num_envs, 2))
        super().__init__(num_envs, self.envs.single_observation_space, self.envs.single_action_space)

    def reset(self) -> np.ndarray:
        obs, _ = self.envs.reset(seed=self._population_seeds, options={"learner": self._first_learners})
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.clip(actions, -1.0, 1.0).astype(np.float64)

    def step_wait(self) -> Any:
        obs, rewards, term, trunc, info = self.envs.step(self._actions)
        done = term | trunc
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
        return obs, rewards.astype(np.float32), done, infos

    def close(self) -> None:
        self.envs.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self.envs, attr_name)] * self.num_envs

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.envs, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list[Any]:
        return [getattr(self.envs, method_name)(*args, **kwargs)]

    def env_is_wrapped(self, wrapper_class: Any, indices: Any = None) -> list[bool]:
        return [False] * self.num_envs

    def seed(self, seed: int | None = None) -> list[int | None]:
        return [None] * self.num_envs

