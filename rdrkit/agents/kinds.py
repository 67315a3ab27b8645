"""The agent kinds and the user kinds, as one table each: what advice is, what is kept and reused.

``Trainer`` (the reference loop), the kernel's batch layout and users' table, and
``ExperimentSpec`` all read these tables, so adding or changing a kind is one edit here.
docs/agents.md ("One step") has the same tables in prose.
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.errors import RdrValueError, did_you_mean

__all__ = ["AGENTS", "AgentKind", "KINDS", "USER_KINDS", "agent_kind", "user_kind"]

#: The kinds of advice a simulated user gives, each with the code the kernel knows it by
#: (``rdrkit.agents.user_table``; 0 is "no user"): a reward, an action, or a rule and its action.
USER_KINDS: dict[str, int] = {"evaluative": 1, "informative": 2, "rules": 3}


@dataclass(frozen=True)
class AgentKind:
    """One kind of learning agent.

    ``advice`` is what its advisor gives (a name in ``USER_KINDS``; None: no advisor). A ``persistent`` agent
    keeps advice, so its simulated user does not repeat itself; it keeps actions per state
    (``retains_action``), evaluations per state-action (``retains_evaluation``) or rules in
    its RDR model (``rdr_model``). Kept advice is reused with the PPR probability when
    ``uses_ppr``, always otherwise. ``advisor_kinds`` are the advisors the Trainer accepts,
    the first being the simulated user the kernel pairs it with.
    """

    name: str
    advice: str | None
    persistent: bool
    retains_action: bool = False
    retains_evaluation: bool = False
    rdr_model: bool = False
    uses_ppr: bool = True
    advisor_kinds: tuple[str, ...] = ()

    @property
    def keeps_advice(self) -> bool:
        """Whether the agent reuses advice it was given earlier (an action, or its RDR model)."""
        return self.retains_action or self.rdr_model


_INFORMATIVE = ("informative",)
_EVALUATIVE = ("evaluative",)

#: Every agent kind by name, in the order docs/agents.md lists them.
KINDS: dict[str, AgentKind] = {
    k.name: k
    for k in (
        AgentKind("q", None, persistent=False),
        AgentKind("npe", "evaluative", persistent=False, advisor_kinds=_EVALUATIVE),
        AgentKind("pe", "evaluative", persistent=True, retains_evaluation=True, advisor_kinds=_EVALUATIVE),
        AgentKind("npi", "informative", persistent=False, advisor_kinds=_INFORMATIVE),
        AgentKind("pi", "informative", persistent=True, retains_action=True, advisor_kinds=_INFORMATIVE),
        AgentKind(
            "pi-noppr",
            "informative",
            persistent=True,
            retains_action=True,
            uses_ppr=False,
            advisor_kinds=_INFORMATIVE,
        ),
        AgentKind("state", "informative", persistent=True, retains_action=True, advisor_kinds=_INFORMATIVE),
        AgentKind("rdr", "rules", persistent=True, rdr_model=True, advisor_kinds=("rules", "informative")),
    )
}
AGENTS: tuple[str, ...] = tuple(KINDS)


def agent_kind(name: str) -> AgentKind:
    """The kind called ``name``; an unknown name is an error naming the close or known ones."""
    try:
        return KINDS[name]
    except KeyError:
        hint = did_you_mean(name, AGENTS)
        raise RdrValueError(
            f"unknown agent {name!r}"
            + (f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(AGENTS)})")
        ) from None


def user_kind(user: str) -> str:
    """The advice a simulated user gives (a name in ``USER_KINDS``), from its name:
    ``rules:...`` rules, ``state:...`` actions, ``evaluative-...``/``informative-...`` as named."""
    if user.startswith("rules:"):
        return "rules"
    if user.startswith("state:"):
        return "informative"
    return user.split("-")[0]
