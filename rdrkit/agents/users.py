"""The paper's simulated users: plain objects behind the ``Advisor`` interface.

* ``SimulatedUser``: state-based advice, informative (a recommended action) or evaluative
  (a supplementary reward of +1 for the action it believes optimal, -1 for any other), with
  an accuracy, an availability and a knowledge limit. On each opportunity it draws three
  uniforms: available? accurate? which wrong action? Wrong advice is a non-optimal action
  chosen uniformly. Advising a persistent agent, it never advises the same state
  (informative) or state-action (evaluative) twice, unless it is a ``+repeat`` user
  (``informative-realistic+repeat``): then it may advise a state again, and the agent
  replaces what it retained with the new advice, so wrong retained actions can accumulate;
  or an ``+accumulate`` user (the "wrong advice accumulates" reading): it advises again
  as ``+repeat`` does, but only its wrong advice replaces what the agent kept (right
  advice is taken on its step and kept only where nothing is), so wrong kept actions do
  accumulate. The ``unavailable`` knob's "lost": an unavailable user loses the state
  (state-action) for good instead of being asked again on the next visit; ``zero_velocity``
  and ``wrong_advice`` choose the action at rest and how wrong advice is drawn
  (``rdrkit.agents.optimal``).
* ``RuleUser``: backed by an RDR tree (a ``.rdr`` file). It answers when its tree's
  classification for the case gives advice that differs from the agent's intended action
  and it still has a rule to hand over for the case; what it hands over is chosen by its
  handoff (``rdrkit.agents.handoff``: ``path`` by default, ``rules:NAME+scoped`` or
  ``+leaf`` otherwise). The step's recommendation is the tree's own conclusion.

User names carry their options after ``+`` (``rules:mc_half+leaf``); ``parse_user`` splits
them, so an option is part of ``ExperimentSpec.user`` and of the results' hash.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rdrkit.agents.advice import Advice, Opportunity
from rdrkit.agents.handoff import HANDOFFS, handed_rules, held_chain
from rdrkit.agents.knobs import Knobs
from rdrkit.agents.optimal import knowledge_limit, optimal_action, wrong_actions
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
    "parse_user",
    "rule_user_name",
    "user_profile",
]

#: Options of a state-based user: ``repeat`` (advise a state again; the advice replaces),
#: ``accumulate`` (advise again; only wrong advice replaces what was kept).
STATE_OPTIONS = ("repeat", "accumulate")


def parse_user(name: str) -> tuple[str, tuple[str, ...]]:
    """(the user's base name, its options): ``"rules:mc_half+leaf"`` -> ``("rules:mc_half", ("leaf",))``.

    Unknown or misplaced options are an error with a did-you-mean.
    """
    base, *options = name.split("+")
    known = HANDOFFS if base.startswith("rules:") else STATE_OPTIONS
    for option in options:
        if option not in known:
            hint = did_you_mean(option, known)
            raise RdrValueError(
                f"user {name!r}: unknown option {option!r}"
                + (f"; did you mean {hint!r}?" if hint else f" (known for this user: {', '.join(known)})")
            )
    if base.startswith("rules:") and len(options) > 1:
        raise RdrValueError(f"user {name!r}: give at most one handoff ({', '.join(HANDOFFS)})")
    return base, tuple(options)


def handoff_of(name: str) -> str:
    """The handoff of a rule-based user name (``path`` unless it says otherwise)."""
    _, options = parse_user(name)
    return options[0] if options else "path"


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
    limit: Condition = Truth(True)  # noqa: RUF009 (a frozen value, safe to share)
    repeats: bool = False  # may advise a state (state-action) it advised before
    accumulates: bool = False  # repeats, and only its wrong advice replaces kept advice


def user_profile(name: str, env_id: str) -> UserProfile:
    """The profile of a state-based user name: ``"informative-realistic"``, ``"state:MC-HALF"``."""
    base, options = parse_user(name)
    if options:
        accumulates = "accumulate" in options
        return replace(
            user_profile(base, env_id), repeats="repeat" in options or accumulates, accumulates=accumulates
        )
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
        self,
        profile: UserProfile,
        env_id: str,
        *,
        persistent: bool,
        rng: np.random.Generator,
        knobs: Knobs | None = None,
    ) -> None:
        self.profile = profile
        self.kind = profile.kind
        self.name = f"sim:{profile.name}"
        self.env_id = env_id
        self.persistent = persistent
        self.n_actions = schema_for(env_id).n_actions
        self._rng = rng
        self._advised: set[int | tuple[int, int]] = set()
        knobs = Knobs() if knobs is None else knobs
        self.zero_velocity, self.wrong_advice = knobs.zero_velocity, knobs.wrong_advice
        # an unavailable user loses the key for good (a user that remembers what it advised)
        self.loses = knobs.unavailable == "lost" and persistent and not profile.repeats

    def advise(self, opportunity: Opportunity) -> Advice | None:
        u = self._rng.random(USER_DRAWS)
        optimal = optimal_action(self.env_id, opportunity.case, self.zero_velocity)
        if optimal is None or not evaluate(self.profile.limit, opportunity.case):
            return None
        key = (
            opportunity.state
            if self.kind == "informative"
            else (opportunity.state, opportunity.intended_action)
        )
        if self.persistent and key in self._advised and not self.profile.repeats:
            return None
        if not u[0] < self.profile.availability:
            if self.loses:
                self._advised.add(key)
            return None
        if u[1] < self.profile.accuracy:
            target = optimal
        else:
            wrong = wrong_actions(self.env_id, optimal, self.n_actions, self.wrong_advice)
            target = wrong[min(int(u[2] * len(wrong)), len(wrong) - 1)]
        if self.persistent:
            self._advised.add(key)
        replaces = not self.profile.accumulates or target != optimal
        if self.kind == "informative":
            return Advice(action=target, replaces=replaces)
        evaluation = EVALUATION if opportunity.intended_action == target else -EVALUATION
        return Advice(evaluation=evaluation, replaces=replaces)


class RuleUser:
    """A rule-based simulated user backed by its own RDR tree; see the module docstring."""

    kind = "rules"

    def __init__(self, kb: KnowledgeBase, env_id: str, name: str = "rules", *, handoff: str = "path") -> None:
        self.kb = kb
        self.env_id = env_id
        self.name = f"sim:{name}"
        self.handoff = handoff
        self._schema = schema_for(env_id)
        self._handed = handed_rules(kb, handoff)
        self.given: set[str] = set()  # paths of the rules handed over

    def advise(self, opportunity: Opportunity) -> Advice | None:
        result = classify(self.kb, opportunity.case)
        if result.advice is None or not result.classification_path:
            return None
        action = self._schema.action_of(result.advice)
        if action == opportunity.intended_action:
            return None
        path = result.classification_path
        chain = held_chain(path) if self.handoff == "path" else [path]
        todo = [p for p in chain if p not in self.given]
        if not todo:
            return None
        rule = self._handed[todo[0]]
        self.given.add(rule.path)
        return Advice(action=action, condition=rule.condition, conclusion=rule.conclusion)


def load_user_kb(name: str) -> KnowledgeBase:
    """The knowledge base of ``"rules:NAME"``: a bundled one (``mc_full``) or a ``.rdr`` path."""
    from rdrkit.multiple import require_single
    from rdrkit.syntax import bundled_kb, parse_file

    kb = parse_file(name) if name.endswith(".rdr") else bundled_kb(name)
    require_single(kb, "a rule-based simulated user (rules:NAME)")
    return kb


def rule_user_name(kb_name: str) -> str:
    """The name a rule-based user goes by (``mc_full`` -> ``MC-FULL``), for provenance."""
    from pathlib import PurePath

    typeset = kb_name.startswith("typeset/")
    return PurePath(kb_name).stem.upper().replace("_", "-") + ("-TYPESET" if typeset else "")


def make_user(
    name: str, env_id: str, *, persistent: bool, rng: np.random.Generator, knobs: Knobs | None = None
) -> SimulatedUser | RuleUser:
    """A simulated user by its spec name (``ExperimentSpec.user``)."""
    if name.startswith("rules:"):
        base, _ = parse_user(name)
        kb_name = base[len("rules:") :]
        return RuleUser(load_user_kb(kb_name), env_id, rule_user_name(kb_name), handoff=handoff_of(name))
    return SimulatedUser(user_profile(name, env_id), env_id, persistent=persistent, rng=rng, knobs=knobs)
