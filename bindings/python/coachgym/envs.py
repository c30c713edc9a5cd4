"""The gymnasium environments: one coaching session per episode, one trial per step, simulated in Rust.

Seeding: ``reset(seed=s)`` starts learner ``(s, 0)`` of the Rust population, each later unseeded ``reset()``
the next learner ``(s, 1), (s, 2), ...``; ``reset(options={"learner": k})`` picks learner ``(s, k)``. These are
the ``(seed, learner)`` pairs of Rust's ``Env::reset_learner`` and ``rollouts``. Before any seed is given, ``s``
is drawn from ``self.np_random`` (seeded from entropy by gymnasium).
"""

from __future__ import annotations

import inspect
from typing import Any, ClassVar, SupportsFloat

import gymnasium as gym
import numpy as np

from coachgym import _core
from coachgym._spaces import (
    PopulationArg,
    ProtocolArg,
    action_space,
    check_seed,
    observation_space,
    population_arg,
    protocol_arg,
)
from coachgym._state import rng_from, rng_state
from coachgym.render import Window, check_human


class CoachEnv(gym.Env[np.ndarray, np.ndarray]):
    """A coaching session of ``task`` as a gymnasium environment.

    Args:
        render_mode: ``None`` (default), ``"rgb_array"`` (``render()`` returns the frame, uint8 ``(400, 600, 3)``:
            the task's scene with ball, racket or handle, target and guidance force, labelled ``alpha``, ``c``,
            error, score and force, and the session's progress; see :mod:`coachgym.render`) or ``"human"`` (the
            same frame in a pygame window after every ``reset`` and ``step``, at ``metadata["render_fps"]``;
            needs pygame and a display).
        preset: learner population, ``"novice"`` (default) or ``"skilled"``.
        protocol: the session; default the task's paper protocol (see :func:`coachgym._spaces.protocol_arg`).
            The episode is the protocol: it ends with ``terminated=True`` after its last trial, whatever
            its length (no time limit is registered; ``max_episode_steps`` given to ``gymnasium.make`` adds one).
        population: learners from a population file (its path, or the file's contents as a dict) instead of
            the preset's; default ``None``.
        unit_actions: ``False`` (default): the action is ``[alpha, c]`` in ``[0, 1] x [c_min, c_max]``;
            ``True``: a ``[-1, 1]^2`` float32 action mapped linearly onto that box (for stable-baselines3).
        reward: ``"retention"`` (default, the v0 reward) or ``"progress"`` (dense: every trial pays the drop
            of the learner's probe error; the episode's sum is the first probe error less the retention,
            over ``error_ref``). See the class docs' reward rows.
        assist_cost: cost per unit of ``alpha`` on each coached trial (>= 0, default 0): the reward adds
            ``-assist_cost * alpha``.
        probe_settle: ``"progress"`` only: practice trials (0-100, default ``DEFAULT_PROBE_SETTLE``, 10) that the copy of the learner
            runs unassisted and learns from before each probe, so that what help changes only while it is
            given (a slacking learner's effort, its fast process) settles as it would once help stops and the
            probe measures what the learner keeps. 0 probes the learner as it is. Each step then runs
            ``probe_settle + 1`` extra trials.

    Each task's class (``BallReturnEnv``, ``TargetHittingEnv``) documents its action, observation fields,
    reward, starting state, episode end, info keys and version history.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["human", "rgb_array"], "render_fps": 4}
    task: ClassVar[str]

    def __init__(
        self,
        render_mode: str | None = None,
        preset: str = "novice",
        protocol: ProtocolArg = None,
        unit_actions: bool = False,
        population: PopulationArg = None,
        reward: str = "retention",
        assist_cost: float = 0.0,
        probe_settle: int = _core.DEFAULT_PROBE_SETTLE,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _core.InvalidArgumentError(
                f"render_mode: {render_mode!r} is not one of {self.metadata['render_modes']}"
            )
        if render_mode == "human":
            check_human()
        self.render_mode = render_mode
        self._core = _core.Env(
            self.task,
            preset,
            protocol_arg(protocol),
            population_arg(population),
            reward,
            float(assist_cost),
            probe_settle,
            render=render_mode is not None,
        )
        self._window: Window | None = None
        if render_mode == "human":
            self._window = Window(f"coachgym {self.task}", self.metadata["render_fps"])
        self._unit = bool(unit_actions)
        self.observation_space = observation_space()
        self.action_space = action_space(self._core.c_range, self._unit)
        self._seed: int | None = None
        self._learner = 0
        self._init_kwargs = {
            "render_mode": render_mode,
            "preset": preset,
            "protocol": protocol,
            "unit_actions": unit_actions,
            "population": population,
            "reward": reward,
            "assist_cost": assist_cost,
            "probe_settle": probe_settle,
        }

    @property
    def core(self) -> _core.Env:
        """The native environment."""
        return self._core

    @property
    def learner(self) -> tuple[int, int] | None:
        """The Rust learner ``(seed, learner)`` of the current episode, ``None`` before the first reset."""
        return None if self._seed is None else (self._seed, self._learner)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts a session on a fresh synthetic learner; returns ``(observation, {})``.

        ``seed=s`` starts learner ``(s, 0)`` of the population; a later unseeded ``reset()`` the next learner
        ``(s, 1), (s, 2), ...``; ``options={"learner": k}`` picks learner ``(s, k)``. Before any seed, ``s`` is
        drawn from ``self.np_random``. The same ``(seed, learner)`` always gives the same learner, bit for bit.
        """
        super().reset(seed=seed)
        options = options or {}
        if seed is not None:
            self._seed, self._learner = check_seed("seed", seed), 0
        elif self._seed is None:
            self._seed, self._learner = int(self.np_random.integers(0, 2**63)), 0
        else:
            self._learner += 1
        if "learner" in options:
            self._learner = check_seed("options['learner']", options["learner"])
        obs = self._core.reset(self._seed, self._learner)
        if self.render_mode == "human":
            self.render()
        return obs, {}

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Runs the protocol's next trial with ``action = [alpha, c]`` (applied if the trial is coached,
        validated always: outside the action space is an ``InvalidArgumentError``, never a clamp).

        Returns ``(observation, reward, terminated, truncated, info)``; ``terminated`` after the protocol's last
        trial; ``info`` holds the keys of the class docs' info table.
        """
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,):
            raise _core.InvalidArgumentError(f"action: expected shape (2,), got {a.shape}")
        obs, reward, terminated, truncated, info = self._core.step(float(a[0]), float(a[1]), self._unit)
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def get_state(self) -> dict[str, Any]:
        """Everything needed to continue this session: the Rust episode (learner, trial, observation and
        reward bookkeeping, as JSON text), the learner key, the seeding RNG and the rendered session's log.
        ``set_state`` on an env made with the same arguments continues it bit for bit (through
        ``gymnasium.make``: ``reset()`` it first, as its order-enforcing wrapper asks). ``pickle`` and
        ``copy.deepcopy`` use the same state."""
        return {
            "core": self._core.save_state(),
            "seed": self._seed,
            "learner": self._learner,
            "np_random": rng_state(self._np_random),
            "np_random_seed": self._np_random_seed,
            "render": self._core.save_render_state(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        """Continues the session ``get_state`` saved (an ``InvalidArgumentError`` if it belongs to an env with
        another task, preset, population, protocol or reward options)."""
        self._core.restore_state(state["core"])
        self._seed, self._learner = state["seed"], state["learner"]
        self._np_random = rng_from(state["np_random"])
        self._np_random_seed = state["np_random_seed"]
        if state.get("render") is not None:
            self._core.restore_render_state(state["render"])

    def __getstate__(self) -> dict[str, Any]:
        return {"init": self._init_kwargs, "state": self.get_state()}

    def __setstate__(self, saved: dict[str, Any]) -> None:
        self.__init__(**saved["init"])  # type: ignore[misc]
        self.set_state(saved["state"])

    def render(self) -> np.ndarray | None:
        """The frame now, drawn in Rust: uint8 ``(400, 600, 3)`` for ``render_mode="rgb_array"``; shown in the
        window (returning ``None``) for ``"human"``; ``None`` without a render mode."""
        if self.render_mode is None:
            return None
        frame = self._core.render()
        if self._window is not None:
            self._window.show(frame)
            return None
        return frame

    def close(self) -> None:
        """Closes the window of ``render_mode="human"``, if open."""
        if self._window is not None:
            self._window.close()
        super().close()


def _indent(text: str) -> str:
    return "\n".join("    " + line if line else "" for line in text.splitlines())


def _docstring(summary: str, task: str) -> str:
    """The class docs of ``task``'s env, from the Rust docs: the env table, the observation and info tables."""
    return "\n\n".join(
        [
            inspect.cleandoc(summary),
            _core.env_doc(task).strip(),
            "Observation, component ``i`` named ``coachgym.OBS_NAMES[i]``::\n\n" + _indent(_core.OBS_DOC),
            "Info keys per step::\n\n" + _indent(_core.INFO_DOC),
            inspect.cleandoc(CoachEnv.__doc__ or "").split("Each task's class")[0].strip(),
        ]
    )


class BallReturnEnv(CoachEnv):
    """``coachgym/BallReturn-v0``: the PV paper's ball return with predictive-vision haptic guidance (312 trials)."""

    task = "ball-return"


BallReturnEnv.__doc__ = _docstring(BallReturnEnv.__doc__ or "", "ball-return")


class TargetHittingEnv(CoachEnv):
    """``coachgym/TargetHitting-v0``: the VT paper's virtual-tennis target hitting with VRA (55 trials)."""

    task = "target-hitting"


TargetHittingEnv.__doc__ = _docstring(TargetHittingEnv.__doc__ or "", "target-hitting")
