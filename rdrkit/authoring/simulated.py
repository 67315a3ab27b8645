"""The paper's simulated users as ``Expert``s, through adapters (their own class is an Advisor).

* A rule-based user (``rules:mc_full``, or ``rules:PATH.rdr``) answers with the rule of its
  own tree that concludes for the case, when that conclusion is the expected one; if that
  rule also holds on the cornerstone, it is narrowed with the automatic expert's best
  separating condition (an RDR exception must exclude the cornerstone).
* Any rule-giving ``Advisor`` (kind ``"rules"``: the teaching session's ``HumanAdvisor``)
  is asked with an ``Opportunity`` built from the query, and its rule is the answer; the
  person sees the case in the step-in dialog, as during training.
* A state-based user (``informative-optimistic``, ``state:MC-HALF``, ...) can only say which
  action is right, with its accuracy, availability and knowledge limit; the automatic
  expert phrases the condition. A user who recommends another action than the label is
  reported as disagreeing with the case.
"""

from __future__ import annotations

from rdrkit.authoring.expert import Answer, AutoExpert, Expert, Query
from rdrkit.conditions import And, evaluate
from rdrkit.engine import classify
from rdrkit.errors import RdrValueError

__all__ = ["AdvisorExpert", "RuleUserExpert", "StateUserExpert", "expert_for"]


class RuleUserExpert:
    """An ``Expert`` over a ``rdrkit.agents.users.RuleUser``."""

    def __init__(self, user) -> None:
        self.user = user
        self.name = user.name
        self._auto = AutoExpert()

    def rule_for(self, query: Query) -> Answer | None:
        result = classify(self.user.kb, query.case)
        node = result.classification_node
        if node is None or node.conclusion != query.expected:
            return None
        condition = node.condition
        note = f"its rule at line {node.line}" if node.line else None
        if query.cornerstone is not None and _holds(condition, query.cornerstone):
            narrow = self._auto.rule_for(query)
            if narrow is None:
                return None
            condition = And((condition, narrow.condition))
        return Answer(condition, node.conclusion, note)


class StateUserExpert:
    """An ``Expert`` over a state-based ``rdrkit.agents.users.SimulatedUser``."""

    def __init__(self, user, env_id: str) -> None:
        from rdrkit.envs.schemas import schema_for

        self.user = user
        self.name = user.name
        self.schema = schema_for(env_id)
        self._auto = AutoExpert()

    def rule_for(self, query: Query) -> Answer | None:
        opportunity = _opportunity(self.schema, query, "greedy")
        advice = self.user.advise(opportunity)
        if advice is None or advice.action is None:
            return None
        conclusion = self.schema.conclusion_of(advice.action)
        phrased = self._auto.rule_for(query)
        if phrased is None:
            return None
        return Answer(phrased.condition, conclusion, "conclusion by the user, condition by auto")


class AdvisorExpert:
    """An ``Expert`` over any ``Advisor`` that answers with rules (``Advice.condition``)."""

    def __init__(self, advisor, env_id: str, name: str = "user") -> None:
        from rdrkit.envs.schemas import schema_for

        self.advisor = advisor
        self.name = getattr(advisor, "name", name)
        self.schema = schema_for(env_id)

    def rule_for(self, query: Query) -> Answer | None:
        opportunity = _opportunity(self.schema, query, "advice")
        if hasattr(self.advisor, "step_in"):
            self.advisor.step_in()  # the teaching session asks the person only when asked to
        advice = self.advisor.advise(opportunity)
        if advice is None or advice.condition is None or advice.conclusion is None:
            return None
        return Answer(advice.condition, advice.conclusion)


def _opportunity(schema, query: Query, chosen_by: str):
    """The ``Opportunity`` a simulated user or advisor is shown for ``query`` (no env step)."""
    from rdrkit.agents.advice import Opportunity

    intended = schema.action_of(query.got)
    return Opportunity(
        schema.env_id,
        query.case,
        0,
        -1 if intended is None else intended,
        query.got,
        chosen_by,
        query.classification,
        0,
        0,
    )


def _holds(condition, case) -> bool:
    try:
        return evaluate(condition, case)
    except KeyError:
        return False


def expert_for(spec: str, env_id: str | None, seed: int = 0) -> Expert:
    """The expert ``--expert`` names: ``auto``, ``rules:NAME``, or a simulated user's name."""
    if spec == "auto":
        return AutoExpert()
    if not env_id:
        raise RdrValueError(
            f"--expert {spec}: a simulated user needs an environment; give --env or an @env header line"
        )
    import numpy as np

    from rdrkit.agents.users import make_user

    user = make_user(spec, env_id, persistent=False, rng=np.random.default_rng(seed))
    if spec.startswith("rules:"):
        return RuleUserExpert(user)
    return StateUserExpert(user, env_id)
