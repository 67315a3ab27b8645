"""The trainer the session drives: what the app needs of it, and how it is made.

The app depends on ``SessionTrainer`` (a Protocol the agents' ``Trainer`` meets), not on a
concrete class, so tests and other learners can stand in for it.
"""

from __future__ import annotations

import os
from typing import Any, Protocol

from rdrkit.agents.knobs import SESSION_RETENTION as DEFAULT_RETENTION  # the session's retention
from rdrkit.conditions import Condition
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case, KnowledgeBase

__all__ = [
    "DEFAULT_RETENTION",
    "SessionTrainer",
    "TrainerFactory",
    "describe",
    "make_advice",
    "make_demo_user",
    "make_trainer",
]


class SessionTrainer(Protocol):
    """What the teaching session reads and calls on a trainer, between two steps."""

    kb: KnowledgeBase | None
    episode: int
    episode_step: int
    episode_steps: list[int]
    episode_rewards: list[float]
    interactions: int

    def step(self) -> Any: ...

    def ppr_probability(self) -> float: ...


class TrainerFactory(Protocol):
    def __call__(
        self, env_id: str, *, agent: str, advisor: Any, seed: int, kb: KnowledgeBase, retention: str = ...
    ) -> SessionTrainer: ...


def make_trainer(
    env_id: str,
    *,
    agent: str,
    advisor: Any,
    seed: int,
    kb: KnowledgeBase,
    retention: str = DEFAULT_RETENTION,
) -> SessionTrainer:
    """The agents package's ``Trainer`` for one run, advised by ``advisor``, keeping advice
    with ``retention`` (one of ``rdrkit.agents.spec.RETENTIONS``; the reuse floor and bonus
    are the engine's defaults)."""
    from rdrkit.agents.knobs import Knobs
    from rdrkit.agents.spec import RETENTIONS
    from rdrkit.agents.trainer import Trainer
    from rdrkit.envs.schemas import register_header_schema
    from rdrkit.tui.env_views import render_mode_for

    if retention not in RETENTIONS:
        raise RdrValueError(f"unknown retention {retention!r}: one of {', '.join(RETENTIONS)}")
    register_header_schema(kb.header, env_id)  # a generic env's own names (in the training process too)

    mode = render_mode_for(env_id)
    if mode == "rgb_array":
        # The session draws the frames in the terminal and opens no window: SDL, set up for
        # one, wrote "XDG_RUNTIME_DIR is invalid" on the terminal the session draws on. A
        # driver the user chose is kept.
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    return Trainer(
        env_id,
        agent=agent,
        advisor=advisor,
        seed=seed,
        kb=kb,
        knobs=Knobs(retention=retention),
        render_mode=mode,
    )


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
    kb = getattr(advisor, "model", lambda: None)()
    if c is None and kb is not None and kb.header.multiple:
        from rdrkit.multiple import classify_all

        result = classify_all(kb, o.case)  # a set of conclusions, each with its rules' lines
        by = result.by_conclusion()
        parts = [
            f"{conclusion} (line {', '.join(str(kb.node_at(p).line or '?') for p in paths)})"
            for conclusion, paths in by.items()
        ]
        model = "; ".join(parts) or "none (stopped)"
    elif c is not None and c.conclusion is not None:
        node = c.classification_node
        model = c.conclusion + (f" (line {node.line})" if node is not None and node.line else " (new rule)")
    return o.case, o.intended_conclusion, o.chosen_by, model
