"""Type stubs of the native module ``coachgym._core`` (Rust, PyO3)."""

from os import PathLike
from typing import Any, Final, Self, TypeAlias, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "DEFAULT_PROBE_SETTLE",
    "OBS_DIM",
    "INFO_DOC",
    "OBS_DOC",
    "OBS_NAMES",
    "POLICY_FORMAT",
    "POLICY_VERSION",
    "PROTOCOL_NAMES",
    "TRIAL_KINDS",
    "CoachgymError",
    "Env",
    "FRAME_SHAPE",
    "FileError",
    "InvalidArgumentError",
    "Mlp",
    "PolicyFile",
    "SolverError",
    "SweepStore",
    "VecEnv",
    "action_bounds",
    "baseline_returns",
    "bench",
    "env_doc",
    "named_protocol",
    "paired",
    "paper_protocol",
    "rollouts",
    "sweep",
    "sweep_append",
    "sweep_chunk",
    "sweep_done",
    "sweep_summary",
    "sweep_chunks",
    "sweep_compute_chunk",
    "sweep_wire_config",
    "tune",
    "tune_evaluate",
    "tune_searches",
    "tune_with",
    "tune_wire_config",
    "__version__",
]

OBS_DIM: Final[int]
DEFAULT_PROBE_SETTLE: Final[int]
OBS_NAMES: Final[tuple[str, ...]]
OBS_DOC: Final[str]
INFO_DOC: Final[str]
TRIAL_KINDS: Final[tuple[str, ...]]
PROTOCOL_NAMES: Final[tuple[str, ...]]
FRAME_SHAPE: Final[tuple[int, int, int]]
POLICY_FORMAT: Final[str]
POLICY_VERSION: Final[int]
__version__: Final[str]

_Segments: TypeAlias = list[tuple[str, int]]

class CoachgymError(Exception):
    """Base class of every error coachgym raises."""

class InvalidArgumentError(CoachgymError, ValueError):
    """An argument (action, configuration, seed, policy file) is invalid; the message names it."""

class FileError(CoachgymError, OSError):
    """Reading or writing a file failed."""

class SolverError(CoachgymError, RuntimeError):
    """A numerical solver did not converge."""

def paper_protocol(task: str) -> list[tuple[str, int]]:
    """The paper protocol of ``task`` as ``(kind, trials)`` pairs."""

def named_protocol(name: str) -> list[tuple[str, int]]:
    """The paper protocol called ``name`` (one of ``PROTOCOL_NAMES``) as ``(kind, trials)`` pairs."""

def action_bounds(
    c_range: tuple[float, float], unit: bool = False
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]:
    """The float32 action box ``(low, high)``, shape ``(2,)`` each."""

@final
class Env:
    """One coaching session environment (Rust ``AnyEnv``)."""

    def __new__(
        cls,
        task: str,
        preset: str = "novice",
        protocol: _Segments | None = None,
        population: str | None = None,
        reward: str = "retention",
        assist_cost: float = 0.0,
        probe_settle: int = ...,
        render: bool = False,
    ) -> Self: ...
    @property
    def task(self) -> str: ...
    @property
    def preset(self) -> str: ...
    @property
    def c_range(self) -> tuple[float, float]: ...
    @property
    def reward(self) -> str: ...
    @property
    def assist_cost(self) -> float: ...
    @property
    def probe_settle(self) -> int: ...
    @property
    def protocol(self) -> list[tuple[str, int]]: ...
    @property
    def protocol_len(self) -> int: ...
    def save_state(self) -> str:
        """The session in progress as JSON text."""
    def restore_state(self, state: str) -> None:
        """Continues a session saved by ``save_state``, bit for bit."""
    def reset(self, seed: int, learner: int = 0) -> npt.NDArray[np.float32]:
        """Starts learner ``(seed, learner)``; returns the first observation, shape ``(12,)``."""
    def step(
        self, a0: float, a1: float, unit: bool = False
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Runs one trial with ``(alpha, c)`` (or a ``[-1, 1]^2`` action with ``unit=True``)."""
    def render(self) -> npt.NDArray[np.uint8]:
        """The frame now, uint8 ``FRAME_SHAPE`` (needs ``render=True``)."""
    def save_render_state(self) -> str | None:
        """The session log the frame's progress strip shows, as JSON text (``None`` without ``render=True``)."""
    def restore_render_state(self, state: str) -> None:
        """Restores a log saved by ``save_render_state``."""
    @staticmethod
    def observation_bounds() -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...

@final
class VecEnv:
    """``num_envs`` environments stepped in Rust on rayon with the GIL released."""

    def __new__(
        cls,
        num_envs: int,
        task: str,
        preset: str = "novice",
        protocol: _Segments | None = None,
        max_episode_steps: int | None = None,
        autoreset_mode: str = "next-step",
        unit_actions: bool = False,
        threads: int = 0,
        population: str | None = None,
        reward: str = "retention",
        assist_cost: float = 0.0,
        probe_settle: int = ...,
    ) -> Self: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def autoreset_mode(self) -> str: ...
    @property
    def threads(self) -> int: ...
    @property
    def c_range(self) -> tuple[float, float]: ...
    @property
    def protocol_len(self) -> int: ...
    def seeded(self) -> list[bool]: ...
    def learners(self) -> list[tuple[int, int] | None]: ...
    def save_state(self) -> str:
        """Every sub-environment's episode and bookkeeping as JSON text."""
    def restore_state(self, state: str) -> None:
        """Continues a vector env saved by ``save_state``, bit for bit."""
    def reset(
        self,
        seeds: list[int | None],
        mask: list[bool] | None = None,
        learners: list[int] | None = None,
    ) -> npt.NDArray[np.float32]:
        """Resets the masked (or all) sub-environments; returns every observation, ``(num_envs, 12)``."""
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        dict[str, Any],
    ]:
        """Steps every sub-environment with its row of ``actions`` (``(num_envs, 2)``)."""

@final
class PolicyFile:
    """A ``coachgym-policy`` v1 file: format, version, task, name and the policy."""

    def __new__(cls, task: str, name: str, policy: dict[str, Any] | str) -> Self: ...
    @staticmethod
    def from_json(text: str) -> PolicyFile: ...
    @staticmethod
    def load(path: str | PathLike[str]) -> PolicyFile: ...
    def save(self, path: str | PathLike[str]) -> None: ...
    def to_json(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def policy(self) -> dict[str, Any]: ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Mlp:
    """The Rust MLP policy (``PolicySpec::Mlp``), evaluated on batches of observations."""

    def __new__(cls, policy: dict[str, Any] | str) -> Self: ...
    def actions(
        self, obs: npt.NDArray[np.float64], c_range: tuple[float, float]
    ) -> npt.NDArray[np.float64]:
        """The native ``[alpha, c]`` actions, ``(n, 2)``, for observations ``(n, 12)``."""

def rollouts(
    policy: PolicyFile,
    learners: int,
    seed: int = 0,
    first_learner: int = 0,
    preset: str = "novice",
    protocol: _Segments | None = None,
    threads: int = 0,
) -> dict[str, Any]:
    """Whole sessions of ``policy`` for learners ``(seed, first_learner + k)``, as NumPy arrays."""

def baseline_returns(
    task: str,
    seeds: list[int],
    learners: int,
    reward: str = "retention",
    assist_cost: float = 0.0,
    probe_settle: int = ...,
    threads: int = 0,
) -> list[dict[str, Any]]:
    """Every default-sweep baseline's mean episode return on ``task`` (``coach::returns``)."""

def bench(task: str, sessions: int = 32, threads: int = 1) -> dict[str, Any]:
    """One ``coachgym bench`` measurement of ``task``: ``ticks``, ``seconds``, ``ticks_per_s``, ..."""

def sweep(
    config: str | dict[str, Any] | None,
    out: str | PathLike[str],
    threads: int = 0,
    resume: bool = False,
    arrays: bool = True,
) -> dict[str, Any]:
    """A whole sweep (``coach::sweep``): ``{"summary": ..., "schedules": [...], "out": ..., "dataset": ...}``."""

def sweep_chunk(
    config: str | dict[str, Any] | None,
    schedule: int,
    chunk: int,
    threads: int = 0,
) -> bytes:
    """One chunk of a sweep, computed: the bytes of its Parquet file."""

def sweep_append(config: str | dict[str, Any] | None, out: str | PathLike[str], data: bytes) -> bool:
    """Saves a chunk file's bytes into the dataset of ``out``; ``False`` if it was there already."""

def sweep_done(config: str | dict[str, Any] | None, out: str | PathLike[str]) -> list[tuple[int, int]]:
    """The ``(schedule, chunk)`` ids saved whole in ``out``, sorted."""

def sweep_summary(config: str | dict[str, Any] | None, out: str | PathLike[str]) -> dict[str, Any]:
    """The summary of the finished sweep in ``out``."""

def tune(
    config: str | dict[str, Any] | None,
    out: str | PathLike[str],
    task: str | None = None,
    seed: int | None = None,
    threads: int = 0,
    resume: bool = False,
) -> dict[str, Any]:
    """A whole ``coachgym tune``: the report ``coachgym tune --json`` prints."""

def paired(x: list[float], y: list[float], level: float = 0.95) -> dict[str, Any]:
    """Paired comparison of ``x`` against ``y`` (differences ``x - y``), Rust ``coachgym_stats::paired``."""

def env_doc(task: str) -> str:
    """The docs of ``task``'s environment (Markdown), as Rust's ``Task::env_doc``."""

# The seams ``coachgym.distributed`` schedules on Ray (Rust ``coach::sweep::chunk``, ``coach::tune::remote``).

def sweep_wire_config(
    config: str | dict[str, Any] | None = None, path: str | PathLike[str] | None = None
) -> str:
    """The sweep config as sent to workers (JSON), from ``path`` or ``config`` (None: the default)."""

def sweep_chunks(config: str) -> list[tuple[int, int, str, int, int]]:
    """Every chunk: ``(schedule, chunk, schedule name, first learner, end learner)``."""

def sweep_compute_chunk(config: str, schedule: int, chunk: int, threads: int = 1) -> bytes:
    """One chunk computed with the GIL released: its record for ``SweepStore.append``."""

@final
class SweepStore:
    """An out dir filled with chunk records computed elsewhere (the results file of ``coachgym sweep``)."""

    def __new__(
        cls, out: str | PathLike[str], config: str, resume: bool = False, progress: bool = False
    ) -> Self: ...
    def done(self) -> list[tuple[int, int]]: ...
    def missing(self) -> list[tuple[int, int]]: ...
    def sessions(self) -> int: ...
    def append(self, record: bytes) -> tuple[int, int, bool]: ...
    def finish(self) -> dict[str, Any]: ...
    def close(self) -> None: ...

def tune_wire_config(
    config: str | dict[str, Any] | None = None,
    path: str | PathLike[str] | None = None,
    task: str | None = None,
    seed: int | None = None,
) -> str:
    """The tune config as sent to workers (JSON), from ``path``, ``config`` or ``task``'s default."""

def tune_searches(config: str) -> list[str]:
    """The names of the tune config's searches, in order."""

def tune_evaluate(config: str, search: int, x: list[float], threads: int = 1) -> float:
    """The objective of search ``search`` at ``x`` (one candidate), GIL released."""

def tune_with(
    config: str,
    out: str | PathLike[str],
    evaluate: Any,
    threads: int = 0,
    resume: bool = False,
    progress: bool = False,
) -> dict[str, Any]:
    """A whole ``coachgym tune`` whose candidates ``evaluate(search, xs) -> list[float]`` computes."""
