"""Shared fixtures for the Python tests of coachgym (run by scripts/test-all after building the package)."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

# render_mode="human" opens its pygame window on SDL's dummy driver here (check_env makes every declared mode).
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import coachgym  # noqa: E402

#: A short session (5 unassisted, 5 coached, 5 test) so episode ends are reached in a few steps.
SHORT = [("unassisted", 5), ("coached", 5), ("test", 5)]
SHORT_LEN = 15

TASK_OF = {"coachgym/BallReturn-v0": "ball-return", "coachgym/TargetHitting-v0": "target-hitting"}


@pytest.fixture(params=coachgym.ENV_IDS)
def env_id(request) -> str:
    return request.param


def random_actions(space: gym.spaces.Box, n: int, seed: int) -> np.ndarray:
    """``n`` actions drawn from ``space`` (single-env Box) with their own RNG."""
    space = gym.spaces.Box(space.low, space.high, dtype=space.dtype, seed=seed)
    return np.stack([space.sample() for _ in range(n)])


#: The package's runnable examples.
EXAMPLES = Path(__file__).resolve().parents[2] / "bindings" / "examples"


def load_example(name: str) -> ModuleType:
    """``bindings/examples/<name>.py`` imported as module ``name``."""
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
