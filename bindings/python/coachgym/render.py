"""Showing a session's frames: the frame is drawn in Rust (``coachgym_render::draw``, through ``_core.Env.render``);
this module only puts it in a pygame window for ``render_mode="human"``.

The frame (uint8 ``FRAME_SHAPE`` = ``(400, 600, 3)``) shows the task's scene — ball return (PV paper): the ball's
path from release to its apex, the racket's path and face, the four apex targets with the trial's highlighted, the
guidance force on the stylus as arrows; target hitting (VT paper): the court, wall and target, the racket about
its pivot at contact, the ball's path and the handle on its rail with the teaching force — beside labels (task,
trial ``k / N`` and kind, ``alpha`` and ``c`` with gauges, error in m, score, peak guidance force in N, the next
trial, a legend) and over a strip of the whole session (each trial's kind, each done trial's score). Before the
first trial it shows the stage and the next trial's target.
"""

from __future__ import annotations

import os
import sys
from typing import Any

import numpy as np
from gymnasium.error import DependencyNotInstalled

from coachgym import _core

FRAME_SHAPE: tuple[int, int, int] = _core.FRAME_SHAPE


def check_human() -> None:
    """Raises a one-line error if ``render_mode="human"`` cannot open a window here: pygame missing
    (``DependencyNotInstalled``) or, on Linux, no display (``InvalidArgumentError``)."""
    try:
        import pygame  # noqa: F401
    except ImportError as e:
        raise DependencyNotInstalled(
            'render_mode="human" needs pygame: pip install pygame (or use render_mode="rgb_array")'
        ) from e
    headless = os.environ.get("SDL_VIDEODRIVER") in ("dummy", "offscreen")
    has_display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if sys.platform.startswith("linux") and not (has_display or headless):
        raise _core.InvalidArgumentError(
            'render_mode: "human" needs a display (DISPLAY and WAYLAND_DISPLAY are unset); '
            'use render_mode="rgb_array"'
        )


class Window:
    """A pygame window showing frames at ``fps`` frames per second (opened at the first frame)."""

    def __init__(self, title: str, fps: float) -> None:
        self._title = title
        self._fps = fps
        self._screen: Any = None
        self._clock: Any = None

    def show(self, frame: np.ndarray) -> None:
        """Shows ``frame`` (uint8 ``(H, W, 3)``), waiting to hold the frame rate."""
        import pygame

        if self._screen is None:
            pygame.init()
            pygame.display.init()
            pygame.display.set_caption(self._title)
            self._screen = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
            self._clock = pygame.time.Clock()
        surface = pygame.surfarray.make_surface(np.transpose(frame, (1, 0, 2)))
        self._screen.blit(surface, (0, 0))
        pygame.event.pump()
        self._clock.tick(self._fps)
        pygame.display.flip()

    def close(self) -> None:
        """Closes the window, if open."""
        if self._screen is not None:
            import pygame

            pygame.display.quit()
            pygame.quit()
            self._screen = None
