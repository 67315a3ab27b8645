"""``RuleAdvice``: a gymnasium wrapper that puts a knowledge base's advice into ``info``.

Every ``reset`` and ``step`` adds ``info["advice"]`` (the action the tree advises for the
observation just returned, or None for no advice) and ``info["rule"]`` (the line of the rule
that gave the conclusion, or None). Observations, rewards and actions pass through
unchanged, so any agent can read the advice, follow it, or ignore it. A ``@kind multiple``
knowledge base also adds ``info["actions"]``, every acceptable action (``info["advice"]`` is the
first of them): the agent chooses among them, by its Q-values for instance.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium

from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.policy import RulePolicy, load_kb, schema_of_kb

__all__ = ["RuleAdvice"]


class RuleAdvice(gymnasium.Wrapper, gymnasium.utils.RecordConstructorArgs):
    """``env`` with the advice of ``kb`` (a ``KnowledgeBase`` or a ``.rdr`` path) in ``info``.

    The schema is ``schema``, else the knowledge base's header, else the one rdrkit knows for
    the env's id; it must fit the env's spaces (as many features as observation components,
    as many actions as the action space has).
    """

    def __init__(
        self, env: gymnasium.Env, kb: KnowledgeBase | str | Path, schema: EnvSchema | None = None
    ) -> None:
        gymnasium.utils.RecordConstructorArgs.__init__(self, kb=kb, schema=schema)
        gymnasium.Wrapper.__init__(self, env)
        knowledge = load_kb(kb)
        env_id = env.spec.id if env.spec is not None else None
        self.policy = RulePolicy(knowledge, schema or schema_of_kb(knowledge, knowledge.header.env or env_id))
        _check_fits(self.policy.schema, env)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict]:
        obs, info = self.env.reset(seed=seed, options=options)
        return obs, self._advise(obs, info)

    def step(self, action: Any) -> tuple[Any, Any, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._advise(obs, info)

    def _advise(self, obs: Any, info: dict) -> dict:
        advice, line = self.policy.advise(obs)
        if self.policy.kb.header.multiple:  # every acceptable action, for the agent to choose by Q
            return {**info, "advice": advice, "rule": line, "actions": self.policy.actions(obs)}
        return {**info, "advice": advice, "rule": line}


def _check_fits(schema: EnvSchema, env: gymnasium.Env) -> None:
    from gymnasium import spaces

    obs, act = env.observation_space, env.action_space
    if not isinstance(act, spaces.Discrete) or int(act.n) != schema.n_actions:
        raise RdrValueError(
            f"{schema.env_id}: the schema has {schema.n_actions} actions, the env's space is {act}"
        )
    if isinstance(obs, spaces.Box):
        if obs.shape != (len(schema.features),):
            raise RdrValueError(
                f"{schema.env_id}: the schema has {len(schema.features)} features, the env observes {obs}"
            )
    elif _components(obs):  # a Tuple of Discrete spaces or a MultiDiscrete: one feature per component
        if _components(obs) != len(schema.features):
            n = len(schema.features)
            raise RdrValueError(
                f"{schema.env_id}: the schema has {n} feature{'' if n == 1 else 's'}, the env observes {obs}"
            )
    elif not isinstance(obs, spaces.Discrete):
        raise RdrValueError(
            f"{schema.env_id}: rules read a flat Box, a Discrete, a MultiDiscrete or a Tuple of "
            f"Discrete observations, not {obs}"
        )


def _components(space: gymnasium.Space) -> int:
    """How many components a Tuple of Discrete spaces or a one-dimensional MultiDiscrete has, else 0."""
    from gymnasium import spaces

    if isinstance(space, spaces.Tuple) and all(isinstance(p, spaces.Discrete) for p in space.spaces):
        return len(space.spaces)
    if isinstance(space, spaces.MultiDiscrete) and len(space.nvec.shape) == 1:
        return int(space.nvec.shape[0])
    return 0
