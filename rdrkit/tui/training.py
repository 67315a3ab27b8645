"""The trainer the session drives, and what the UI reads from it between two steps."""

from __future__ import annotations

from typing import Any

from rdrkit.conditions import Condition
from rdrkit.kb import Case, KnowledgeBase

__all__ = ["make_trainer", "make_advice", "describe", "frame_of", "sensors_of", "make_demo_user"]


def make_trainer(env_id: str, *, agent: str, advisor: Any, seed: int, kb: KnowledgeBase) -> Any:
    """The agents package's ``Trainer`` for one run, advised by ``advisor``."""
    from rdrkit.agents.trainer import Trainer

    # The car draws its map as text only in "ansi" mode; Mountain Car is drawn by the UI;
    # any other env is drawn from its rgb_array frames where it has them (FrameView).
    render_mode = "ansi" if env_id != "rdrkit/MountainCar-v0" else None
    if env_id not in ("rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"):
        render_mode = _rgb_mode(env_id)
    return Trainer(env_id, agent=agent, advisor=advisor, seed=seed, kb=kb, render_mode=render_mode)


def _rgb_mode(env_id: str) -> str | None:
    """The render mode FrameView draws: rgb_array where the env has it and pygame is there."""
    import importlib.util

    import gymnasium
    from gymnasium.envs.registration import load_env_creator

    try:
        entry = gymnasium.spec(env_id).entry_point
        creator = load_env_creator(entry) if isinstance(entry, str) else entry
        modes = getattr(creator, "metadata", {}).get("render_modes", [])
    except Exception:
        return None
    return "rgb_array" if "rgb_array" in modes and importlib.util.find_spec("pygame") else None


def make_demo_user(name: str, env_id: str, seed: int) -> Any:
    """The simulated user of the demonstration mode, by its experiment name (``rules:mc_full``)."""
    import numpy as np

    from rdrkit.agents.users import make_user

    return make_user(name, env_id, persistent=True, rng=np.random.default_rng(seed))


def make_advice(action: int | None, condition: Condition | None = None, conclusion: str | None = None) -> Any:
    from rdrkit.agents.advice import Advice

    return Advice(action=action, condition=condition, conclusion=conclusion)


def describe(advisor: Any) -> tuple[Case | None, str | None, str | None, str | None]:
    """The case the agent last saw, the action it intended, how it chose it, and its model's say."""
    o = getattr(advisor, "last", None)
    if o is None:
        return None, None, None, None
    c = o.classification
    model = None
    if c is not None and c.conclusion is not None:
        node = c.classification_node
        model = c.conclusion + (f" (line {node.line})" if node is not None and node.line else " (new rule)")
    return o.case, o.intended_conclusion, o.chosen_by, model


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
