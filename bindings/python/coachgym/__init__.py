"""coachgym: coaching robot-assisted motor training as gymnasium environments.

``import coachgym`` registers ``coachgym/TargetHitting-v0`` and ``coachgym/BallReturn-v0``; use them with
``gymnasium.make(...)`` or, natively vectorised in Rust, ``gymnasium.make_vec(..., vectorization_mode=
"vector_entry_point")``. Every error raised from Rust is a :class:`CoachgymError`; bad arguments are
:class:`InvalidArgumentError`, also a ``ValueError``.
"""

from coachgym._core import (
    DEFAULT_PROBE_SETTLE,
    OBS_DIM,
    OBS_NAMES,
    POLICY_FORMAT,
    POLICY_VERSION,
    PROTOCOL_NAMES,
    TRIAL_KINDS,
    CoachgymError,
    FileError,
    InvalidArgumentError,
    PolicyFile,
    SolverError,
    __version__,
    bench,
    paired,
)
from coachgym._registration import ENVS, register_envs
from coachgym.envs import BallReturnEnv, CoachEnv, TargetHittingEnv
from coachgym.policy import mlp_actions, mlp_policy, rollouts, sweep, tune
from coachgym.vector import BallReturnVectorEnv, CoachVectorEnv, TargetHittingVectorEnv

register_envs()

ENV_IDS = [env_id for env_id, *_ in ENVS]

__all__ = [
    "DEFAULT_PROBE_SETTLE",
    "ENV_IDS",
    "OBS_DIM",
    "OBS_NAMES",
    "POLICY_FORMAT",
    "POLICY_VERSION",
    "PROTOCOL_NAMES",
    "TRIAL_KINDS",
    "BallReturnEnv",
    "BallReturnVectorEnv",
    "CoachEnv",
    "CoachVectorEnv",
    "CoachgymError",
    "FileError",
    "InvalidArgumentError",
    "PolicyFile",
    "SolverError",
    "TargetHittingEnv",
    "TargetHittingVectorEnv",
    "__version__",
    "bench",
    "mlp_actions",
    "mlp_policy",
    "paired",
    "rollouts",
    "sweep",
    "tune",
]
