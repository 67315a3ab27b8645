"""The paper's simulated users: plain objects behind the ``Advisor`` interface.

* ``SimulatedUser``: state-based advice, informative (a recommended action) or evaluative
  (a supplementary reward of +1 for the action it believes optimal, -1 for any other), with
  an accuracy, an availability and a knowledge limit. On each opportunity it draws three
  uniforms: available? accurate? which wrong action? Wrong advice is a non-optimal action
  chosen uniformly. Advising a persistent agent, it never advises the same state
  (informative) or state-action (evaluative) twice.
* ``RuleUser``: backed by an RDR tree (a ``.rdr`` file). It answers when its tree's
  classification node for the case gives advice that differs from the agent's intended
  action and it has not handed over that rule before; it hands over that node's condition
  and conclusion with the recommendation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rdrkit.agents.advice import Advice, Opportunity
from rdrkit.agents.optimal import knowledge_limit, optimal_action
from rdrkit.agents.streams import USER_DRAWS
from rdrkit.conditions import Condition, Truth, evaluate
from rdrkit.engine import classify
from rdrkit.envs.schemas import schema_for
from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import KnowledgeBase

__all__ = [
    "EVALUATION",
    "USER_LEVELS",
    "RuleUser",
    "SimulatedUser",
    "UserProfile",
    "load_user_kb",
    "make_user",
    "rule_user_name",
    "user_profile",
]

#: The supplementary reward an evaluative user gives (its sign says right or wrong).
EVALUATION = 1.0

#: (accuracy, availability) of the paper's six state-based users (its user table).
USER_LEVELS: dict[str, tuple[float, float]] = {
    "evaluative-optimistic": (1.0, 1.0),
    "evaluative-realistic": (0.48470, 0.26860),
    "evaluative-pessimistic": (0.24235, 0.1343),
    "informative-optimistic": (1.0, 1.0),
    "informative-realistic": (0.94870, 0.47316),
    "informative-pessimistic": (0.47435, 0.23658),
}


@dataclass(frozen=True)
class UserProfile:
    """What a state-based simulated user is: kind, accuracy, availability, where it advises."""

    name: str
    kind: str  # "informative" | "evaluative"
    accuracy: float
    availability: float
    limit: Condition = Truth(True)


def user_profile(name: str, env_id: str) -> UserProfile:
    """The profile of a state-based user name: ``"informative-realistic"``, ``"state:MC-HALF"``."""
    if name.startswith("state:"):
        limit_env, limit = knowledge_limit(name[len("state:") :])
        if limit_env != env_id:
            raise RdrValueError(f"user {name!r} is for {limit_env}, not {env_id}")
        # The rule study's state-based users are as available and accurate as its rule-based
        # ones (which answer whenever a rule applies): the paper compares the two on equal terms.
        return UserProfile(name[len("state:") :], "informative", 1.0, 1.0, limit)
    if name in USER_LEVELS:
        accuracy, availability = USER_LEVELS[name]
        return UserProfile(name, name.split("-")[0], accuracy, availability)
    known = tuple(USER_LEVELS) + ("state:MC-FULL", "rules:mc_full")
    hint = did_you_mean(name, known)
    raise RdrValueError(f"unknown simulated user {name!r}" + (f"; did you mean {hint!r}?" if hint else ""))


class SimulatedUser:
    """A state-based simulated user (informative or evaluative); see the module docstring."""

    def __init__(
        self, profile: UserProfile, env_id: str, *, persistent: bool, rng: np.random.Generator
    ) -> None:
        self.profile = profile
        self.kind = profile.kind
        self.name = f"sim:{profile.name}"
        self.env_id = env_id
        self.persistent = persistent
        self.n_actions = schema_for(env_id).n_actions
        self._rng = rng
        self._advised: set[int | tuple[int, int]] = set()

    def advise(self, opportunity: Opportunity) -> Advice | None:
        u = self._rng.random(USER_DRAWS)
        optimal = optimal_action(self.env_id, opportunity.case)
        if optimal is None or not evaluate(self.profile.limit, opportunity.case):
            return None
        key = (
            opportunity.state
            if self.kind == "informative"
            else (opportunity.state, opportunity.intended_action)
        )
        if self.persistent and key in self._advised:
            return None
        if not u[0] < self.profile.availability:
            return None
        if u[1] < self.profile.accuracy:
            target = optimal
        else:
            wrong = [a for a in range(self.n_actions) if a != optimal]
            target = wrong[min(int(u[2] * len(wrong)), len(wrong) - 1)]
        if self.persistent:
            self._advised.add(key)
        if self.kind == "informative":
            return Advice(action=target)
        return Advice(evaluation=EVALUATION if opportunity.intended_action == target else -EVALUATION)


class RuleUser:
    """A rule-based simulated user backed by its own RDR tree; see the module docstring."""

    kind = "rules"

    def __init__(self, kb: KnowledgeBase, env_id: str, name: str = "rules") -> None:
        self.kb = kb
        self.env_id = env_id
        self.name = f"sim:{name}"
        self._schema = schema_for(env_id)
        self.given: set[str] = set()  # paths of the rules handed over

    def advise(self, opportunity: Opportunity) -> Advice | None:
        result = classify(self.kb, opportunity.case)
        if result.advice is None or result.classification_path in self.given:
            return None
        action = self._schema.action_of(result.advice)
        if action == opportunity.intended_action:
            return None
        node = result.classification_node
        assert node is not None and result.classification_path is not None
        self.given.add(result.classification_path)
        return Advice(action=action, condition=node.condition, conclusion=node.conclusion)


def load_user_kb(name: str) -> KnowledgeBase:
    """The knowledge base of ``"rules:NAME"``: a bundled one (``mc_full``) or a ``.rdr`` path."""
    from rdrkit.syntax import bundled_kb, parse_file

    return parse_file(name) if name.endswith(".rdr") else bundled_kb(name)


def rule_user_name(kb_name: str) -> str:
    """The name a rule-based user goes by (``mc_full`` -> ``MC-FULL``), for provenance."""
    from pathlib import PurePath

    return PurePath(kb_name).stem.upper().replace("_", "-")


def make_user(
    name: str, env_id: str, *, persistent: bool, rng: np.random.Generator
) -> SimulatedUser | RuleUser:
    """A simulated user by its spec name (``ExperimentSpec.user``)."""
    if name.startswith("rules:"):
        kb_name = name[len("rules:") :]
        return RuleUser(load_user_kb(kb_name), env_id, rule_user_name(kb_name))
    return SimulatedUser(user_profile(name, env_id), env_id, persistent=persistent, rng=rng)
