"""How each environment is drawn on the main screen: the one place that maps an env id to a view.

A view is a widget with ``show_snapshot(snapshot)``; ``frame_for`` is what the training
thread computes for it between two steps (a text picture), or None when the view draws
from the case alone. A new view (a generic frame view for any gymnasium env) is added here.
"""

from __future__ import annotations

from typing import Any

from textual.widget import Widget

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MOUNTAIN_CAR
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as SELF_DRIVING_CAR
from rdrkit.kb import Case

__all__ = [
    "MOUNTAIN_CAR",
    "SELF_DRIVING_CAR",
    "env_title",
    "frame_of",
    "make_view",
    "render_mode_for",
    "sensors_of",
    "show_on",
]


def env_title(env_id: str) -> str:
    return {MOUNTAIN_CAR: "Mountain Car", SELF_DRIVING_CAR: "Self-driving car"}.get(env_id, env_id)


def make_view(env_id: str) -> Widget:
    """The widget that draws ``env_id`` (id ``env``): bespoke for the two bundled envs, else
    the environment's ``rgb_array`` frame as half-block cells."""
    from rdrkit.tui.widgets.car_view import CarView
    from rdrkit.tui.widgets.frame_view import FrameView
    from rdrkit.tui.widgets.hill_view import HillView

    if env_id == MOUNTAIN_CAR:
        return HillView(id="env")
    if env_id == SELF_DRIVING_CAR:
        return CarView(id="env")

    return FrameView(id="env")  # any other gymnasium env: its rgb_array frames, else its features


def render_mode_for(env_id: str) -> str | None:
    """The gymnasium render mode the view needs (the car draws its map as text in "ansi")."""
    if env_id == MOUNTAIN_CAR:
        return None
    if env_id == SELF_DRIVING_CAR:
        return "ansi"
    from rdrkit.tui.widgets.frame_view import frame_render_mode

    return frame_render_mode(env_id)


def frame_of(trainer: Any, size: tuple[int, int] = (60, 20)) -> Any:
    """What the view draws besides the case, computed in the training thread: the car's map
    as ``size`` (columns, rows) of text, another env's ``rgb_array`` frame, else None."""
    env = getattr(trainer, "env", None)
    mode = getattr(env, "render_mode", None)
    try:
        if mode == "ansi":
            from rdrkit.envs.car_render import render_ansi

            return render_ansi(env.unwrapped, *size)  # type: ignore[union-attr]  # mode is not None, so env is not None
        if mode == "rgb_array":
            image = env.render()  # type: ignore[union-attr]  # mode is not None, so env is not None
            # Thinned to about 240 x 160 pixels: more than a terminal shows, and cheap to send
            # from the training process at ten snapshots a second.
            step = max(1, image.shape[1] // 240, image.shape[0] // 160)
            return image[::step, ::step]
    except Exception:
        return None  # a picture is a nicety: training goes on without it
    return None


def show_on(view: Widget, snapshot: Any) -> None:
    """Hand one training snapshot to the view that ``make_view`` made."""
    from rdrkit.tui.widgets.car_view import CarView
    from rdrkit.tui.widgets.frame_view import FrameView
    from rdrkit.tui.widgets.hill_view import HillView

    case = snapshot.case
    if isinstance(view, HillView):
        if case is not None:
            view.position = float(case.get("position", 0.0))
            view.velocity = float(case.get("velocity", 0.0))
    elif isinstance(view, CarView):
        view.frame = snapshot.frame
        view.sensors = sensors_of(case)
    elif isinstance(view, FrameView):
        view.frame = snapshot.frame
        view.case = case


def sensors_of(case: Case | None) -> tuple[tuple[str, bool], ...]:
    """The Boolean features of a case (the car's sensors), for lighting them up."""
    if case is None:
        return ()
    return tuple((k, v) for k, v in case.items() if isinstance(v, bool))
