"""Native vector environments: every sub-environment stepped in Rust on rayon, the GIL released.

``reset(seed=s)`` gives sub-environment ``i`` the seed ``s + i`` (as gymnasium's ``SyncVectorEnv``), so it
runs learner ``(s + i, 0)`` and, after each autoreset or unseeded reset, ``(s + i, 1), (s + i, 2), ...``:
exactly what a single environment reset with seed ``s + i`` runs, whatever ``num_envs`` or the thread count.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from coachgym import _core
from coachgym._state import rng_from, rng_state
from coachgym._spaces import (
    PopulationArg,
    ProtocolArg,
    action_space,
    check_seed,
    observation_space,
    population_arg,
    protocol_arg,
)


class CoachVectorEnv(VectorEnv):
    """``num_envs`` coaching sessions of ``task`` stepped together in Rust.

    Args:
        num_envs: number of sub-environments.
        preset, protocol, unit_actions, population, reward, assist_cost, probe_settle: as
            :class:`coachgym.envs.CoachEnv`.
        max_episode_steps: truncate after this many steps, as gymnasium's ``TimeLimit`` (``make_vec`` passes the
            registered value, the paper protocol's length).
        autoreset_mode: ``AutoresetMode.NEXT_STEP`` (default), ``SAME_STEP`` or ``DISABLED`` (or their values).
        threads: rayon threads (0: one per core, at most one per sub-environment).

    ``step`` returns new arrays every call: observations float32 ``(num_envs, 12)``, rewards float64, and
    terminations and truncations bool ``(num_envs,)``; infos are stacked as gymnasium stacks them (arrays with
    ``_key`` masks; ``final_obs`` and ``final_info`` in same-step mode).
    """

    metadata: ClassVar[dict[str, Any]] = {
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": [],
    }
    task: ClassVar[str]

    def __init__(
        self,
        num_envs: int = 1,
        *,
        preset: str = "novice",
        protocol: ProtocolArg = None,
        unit_actions: bool = False,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        threads: int = 0,
        render_mode: str | None = None,
        population: PopulationArg = None,
        reward: str = "retention",
        assist_cost: float = 0.0,
        probe_settle: int = _core.DEFAULT_PROBE_SETTLE,
    ) -> None:
        if render_mode is not None:
            raise _core.InvalidArgumentError(
                f"render_mode: the vector environments do not render, got {render_mode!r}"
            )
        try:
            mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise _core.InvalidArgumentError(
                f"autoreset_mode: {autoreset_mode!r} is not one of {[m.value for m in AutoresetMode]}"
            ) from None
        self._core = _core.VecEnv(
            int(num_envs),
            self.task,
            preset,
            protocol_arg(protocol),
            max_episode_steps,
            mode.value,
            bool(unit_actions),
            int(threads),
            population_arg(population),
            reward,
            float(assist_cost),
            probe_settle,
        )
        self._init_kwargs: dict[str, Any] = {
            "num_envs": num_envs,
            "preset": preset,
            "protocol": protocol,
            "unit_actions": unit_actions,
            "max_episode_steps": max_episode_steps,
            "autoreset_mode": mode,
            "threads": threads,
            "population": population,
            "reward": reward,
            "assist_cost": assist_cost,
            "probe_settle": probe_settle,
        }
        self.num_envs = int(num_envs)
        self.render_mode = None
        self.metadata = {**type(self).metadata, "autoreset_mode": mode}
        self.single_observation_space = observation_space()
        self.single_action_space = action_space(self._core.c_range, bool(unit_actions))
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    @property
    def core(self) -> _core.VecEnv:
        """The native vector environment."""
        return self._core

    @property
    def autoreset_mode(self) -> AutoresetMode:
        """How finished sub-environments are reset."""
        return self.metadata["autoreset_mode"]

    def get_state(self) -> dict[str, Any]:
        """Everything needed to continue: every sub-environment's Rust episode and bookkeeping (JSON text)
        and the seeding RNG. ``set_state`` on a vector env made with the same arguments continues it bit for
        bit; a vector env that needs a reset after an error cannot be saved."""
        return {
            "core": self._core.save_state(),
            "np_random": rng_state(self._np_random),
            "np_random_seed": self._np_random_seed,
        }

    def set_state(self, state: dict[str, Any]) -> None:
        """Continues the vector env ``get_state`` saved; on error nothing changes."""
        self._core.restore_state(state["core"])
        self._np_random = rng_from(state["np_random"])
        self._np_random_seed = state["np_random_seed"]

    def __getstate__(self) -> dict[str, Any]:
        return {"init": self._init_kwargs, "state": self.get_state()}

    def __setstate__(self, saved: dict[str, Any]) -> None:
        self.__init__(**saved["init"])  # type: ignore[misc]
        self.set_state(saved["state"])

    def learners(self) -> list[tuple[int, int] | None]:
        """The Rust learner ``(seed, learner)`` each sub-environment is running."""
        return self._core.learners()

    def _seeds(self, seed: int | Sequence[int | None] | None) -> list[int | None]:
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            base = check_seed("seed", seed)
            seeds = [check_seed(f"seed + {i}", base + i) for i in range(n)]
        else:
            seeds = [None if s is None else check_seed(f"seed[{i}]", s) for i, s in enumerate(seed)]
            if len(seeds) != n:
                raise _core.InvalidArgumentError(
                    f"seed: a list of seeds must have num_envs = {n} entries, got {len(seeds)}"
                )
        # A sub-environment never seeded gets a seed from np_random (seeded from entropy unless reset
        # was given an int seed), as gymnasium's sub-environments seed themselves.
        seeded = self._core.seeded()
        for i in range(n):
            if seeds[i] is None and not seeded[i]:
                seeds[i] = int(self.np_random.integers(0, 2**63))
        return seeds

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets every sub-environment, or those where ``options["reset_mask"]`` is true.

        ``options["learner"]`` (an int, or one per sub-environment) picks the Rust learner index: with
        ``seed=[s] * n`` and ``options={"learner": list(range(n))}`` the sub-environments run learners
        ``(s, 0) .. (s, n - 1)``, the sessions of ``coachgym.rollouts(policy, n, seed=s)``.
        """
        super().reset(seed=seed if isinstance(seed, (int, np.integer)) else None)
        mask = None
        if options is not None and "reset_mask" in options:
            m = options["reset_mask"]
            if not isinstance(m, np.ndarray):
                raise TypeError(f"`options['reset_mask']` must be a numpy array, got {type(m)}")
            if m.shape != (self.num_envs,):
                raise _core.InvalidArgumentError(
                    f"reset_mask: must have shape ({self.num_envs},), got {m.shape}"
                )
            if m.dtype != np.bool_:
                raise TypeError(f"`options['reset_mask']` must have dtype np.bool_, got {m.dtype}")
            if not m.any():
                raise _core.InvalidArgumentError("reset_mask: must contain at least one True value")
            mask = [bool(x) for x in m]
        learners = None
        if options is not None and "learner" in options:
            k = options["learner"]
            if isinstance(k, (int, np.integer)) and not isinstance(k, bool):
                learners = [check_seed("options['learner']", k)] * self.num_envs
            else:
                learners = [check_seed(f"options['learner'][{i}]", x) for i, x in enumerate(k)]
                if len(learners) != self.num_envs:
                    raise _core.InvalidArgumentError(
                        f"options['learner']: expected num_envs = {self.num_envs} indices, got {len(learners)}"
                    )
        obs = self._core.reset(self._seeds(seed), mask, learners)
        return obs, {}

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every sub-environment with its row of ``actions`` (shape ``(num_envs, 2)``)."""
        a = np.asarray(actions, dtype=np.float64)
        if a.ndim != 2:
            raise _core.InvalidArgumentError(
                f"actions: expected shape ({self.num_envs}, 2), got {a.shape}"
            )
        return self._core.step(a)

    def render(self) -> None:
        """The vector environments do not render."""
        return None


class BallReturnVectorEnv(CoachVectorEnv):
    """Native vector env of ``coachgym/BallReturn-v0``."""

    task = "ball-return"


class TargetHittingVectorEnv(CoachVectorEnv):
    """Native vector env of ``coachgym/TargetHitting-v0``."""

    task = "target-hitting"
