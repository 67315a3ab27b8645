"""How each environment is drawn on the main screen: the one place that maps an env id to a view.

A view is a widget with ``show_snapshot(snapshot)``; ``frame_for`` is what the training
thread computes for it between two steps (a text picture), or None when the view draws
from the case alone. A new view (a generic frame view for any gymnasium env) is added here.
"""

from __future__ import annotations

from typing import Any

from textual.widget import Widget

from rdrkit.kb import Case

__all__ = ["MOUNTAIN_CAR", "SELF_DRIVING_CAR", "env_title", "frame_of", "make_view", "sensors_of"]

MOUNTAIN_CAR = "rdrkit/MountainCar-v0"
SELF_DRIVING_CAR = "rdrkit/SelfDrivingCar-v0"


def env_title(env_id: str) -> str:
    return {MOUNTAIN_CAR: "Mountain Car", SELF_DRIVING_CAR: "Self-driving car"}.get(env_id, env_id)


def make_view(env_id: str) -> Widget:
    """The widget that draws ``env_id`` (id ``env``)."""
    from rdrkit.tui.widgets.car_view import CarView
    from rdrkit.tui.widgets.hill_view import HillView

    if env_id == MOUNTAIN_CAR:
        return HillView(id="env")
    if env_id == SELF_DRIVING_CAR:
        return CarView(id="env")
    from rdrkit.tui.widgets.frame_view import FrameView

    return FrameView(id="env")  # any other gymnasium env: its rgb_array frames, else its features


def render_mode_for(env_id: str) -> str | None:
    """The gymnasium render mode the view needs (the car draws its map as text in "ansi")."""
    if env_id == MOUNTAIN_CAR:
        return None
    if env_id == SELF_DRIVING_CAR:
        return "ansi"
    from rdrkit.tui.widgets.frame_view import frame_render_mode

    return frame_render_mode(env_id)


def frame_of(trainer: Any, size: tuple[int, int] = (60, 20)) -> str | None:
    """A ``size`` (columns, rows) text picture of the environment (the car's map), else None."""
    env = getattr(trainer, "env", None)
    if env is not None and getattr(env, "render_mode", None) == "rgb_array":
        try:
            return env.render()  # an (H, W, 3) image, drawn by FrameView
        except Exception:
            return None
    if env is None or getattr(env, "render_mode", None) != "ansi":
        return None
    try:
        from rdrkit.envs.car_render import render_ansi

        return render_ansi(env.unwrapped, *size)
    except Exception:
        return None


def sensors_of(case: Case | None) -> tuple[tuple[str, bool], ...]:
    """The Boolean features of a case (the car's sensors), for lighting them up."""
    if case is None:
        return ()
    return tuple((k, v) for k, v in case.items() if isinstance(v, bool))
