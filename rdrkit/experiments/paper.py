"""The paper's experiments, tables and figures as data: what ``rdrkit reproduce`` runs.

This module is the source of truth; ``experiments/*.toml`` in the repository mirror it (a
test checks that they agree) so that ``rdrkit experiment experiments/ppr.toml`` runs exactly
what ``rdrkit reproduce`` runs, and ``reproduce`` still works from a wheel without them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR

__all__ = [
    "Group",
    "FigureSpec",
    "TableRow",
    "GROUPS",
    "FIGURES",
    "TABLES",
    "PAPER_INTERACTIONS",
    "USER_AVAILABILITY",
    "paper_specs",
]


_LEVEL = {"O": "optimistic", "R": "realistic", "P": "pessimistic"}
_LIMIT = {"FULL": "FULL", "HALF": "HALF", "QUAR": "QUARTER", "MID": "MIDDLE"}


@dataclass(frozen=True)
class Group:
    """One config file's worth of experiments: a figure group of the paper."""

    key: str  # the config file's stem: experiments/<key>.toml
    title: str
    defaults: dict[str, Any]  # shared spec values ([defaults])
    experiments: dict[str, dict[str, Any]]  # name -> spec values ([experiments.NAME])
    quick_runs: int
    quick_episodes: int


@dataclass(frozen=True)
class FigureSpec:
    """A figure of the paper: panels of step (or reward) curves, one curve per experiment."""

    key: str  # file name stem under DIR/figures/
    caption: str
    panels: tuple[tuple[str, str, tuple[str, ...]], ...]  # (title, metric, experiment names)
    columns: int = 1
    width: float = 6.4  # inches per column


@dataclass(frozen=True)
class TableRow:
    """One row of a paper table: a label and the experiments whose numbers fill its cells."""

    label: str
    names: tuple[str, ...]


def _informative_and_evaluative() -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {"UQL": {"agent": "q"}}
    for agent, kind in (
        ("npe", "evaluative"),
        ("npi", "informative"),
        ("pe", "evaluative"),
        ("pi", "informative"),
    ):
        for short, level in _LEVEL.items():
            out[f"{agent.upper()}-{short}"] = {"agent": agent, "user": f"{kind}-{level}"}
    return out


_STATE_BASED = _informative_and_evaluative()
_MC_RULES = {
    "UQL": {"agent": "q"},
    **{f"MCP-{k}": {"agent": "state", "user": f"state:MC-{v}"} for k, v in _LIMIT.items()},
    **{f"MCRDR-{k}": {"agent": "rdr", "user": f"rules:mc_{v.lower()}"} for k, v in _LIMIT.items()},
}

GROUPS: tuple[Group, ...] = (
    Group(
        "ppr",
        "Probabilistic policy reuse against always following retained advice (Mountain Car)",
        {"env": MC, "runs": 100, "episodes": 100, "seed": 0},
        {
            "UQL": {"agent": "q"},
            "PI-R": _STATE_BASED["PI-R"],
            "PI-R-NOPPR": {"agent": "pi-noppr", "user": "informative-realistic"},
            # Not run in the paper: section 6.1's "PPR may lower the agent's performance when
            # advice is accurate" needs always-following with the 100%-accurate user
            # (the claim ppr-hurts-accurate-advice).
            "PI-O-NOPPR": {"agent": "pi-noppr", "user": "informative-optimistic"},
        },
        quick_runs=30,
        quick_episodes=20,
    ),
    Group(
        "state_based",
        "Non-persistent and state-based persistent advice (Mountain Car)",
        {"env": MC, "runs": 100, "episodes": 100, "seed": 0},
        _STATE_BASED,
        quick_runs=30,
        quick_episodes=20,
    ),
    Group(
        "mc_rules",
        "State-based against rule-based persistent advice (Mountain Car)",
        {"env": MC, "runs": 100, "episodes": 100, "seed": 0},
        _MC_RULES,
        quick_runs=30,
        quick_episodes=20,
    ),
    Group(
        "sc_rules",
        "State-based against rule-based persistent advice (self-driving car)",
        {"env": CAR, "runs": 100, "episodes": 100, "seed": 0},
        {
            "SC-UQL": {"agent": "q"},
            "SC-STATE": {"agent": "state", "user": "state:SC-AVOID"},
            "SC-RDR": {"agent": "rdr", "user": "rules:sc_avoid"},
        },
        quick_runs=20,
        quick_episodes=20,
    ),
)


def paper_specs(quick: bool = False) -> tuple[Any, ...]:
    """Every paper experiment once (shared ones such as UQL are run once), as ExperimentSpecs."""
    from rdrkit.agents import ExperimentSpec

    specs: dict[str, Any] = {}
    for group in GROUPS:
        for name, values in group.experiments.items():
            spec = ExperimentSpec(name=name, **{**group.defaults, **values})
            if quick:
                spec = replace(spec, runs=group.quick_runs, episodes=group.quick_episodes)
            if name in specs and specs[name] != spec:
                raise AssertionError(f"paper experiment {name} is defined twice, differently")
            specs[name] = spec
    return tuple(specs.values())


def _level_rows(agents: str) -> tuple[TableRow, ...]:
    kind = "Evaluative" if agents == "E" else "Informative"
    return tuple(
        TableRow(f"{kind} agent / {level.capitalize()} user", (f"NP{agents}-{s}", f"P{agents}-{s}"))
        for s, level in _LEVEL.items()
    )


# (title, columns, rows); a row's names fill the columns in order.
TABLES: tuple[tuple[str, tuple[str, ...], tuple[TableRow, ...]], ...] = (
    (
        "Table 5 (interactions, non-persistent and persistent agents, Mountain Car)",
        ("Non-persistent", "Persistent"),
        _level_rows("E") + _level_rows("I"),
    ),
    (
        "Table 6 (interactions, state- and rule-based agents, Mountain Car)",
        ("#Interaction (%)",),
        tuple(
            TableRow(f"{kind} / {lim.capitalize()} ({pre}-{k})", (f"{pre}-{k}",))
            for kind, pre in (("State-based", "MCP"), ("Rule-based", "MCRDR"))
            for k, lim in _LIMIT.items()
        ),
    ),
    (
        "Table 7 (interactions, self-driving car)",
        ("#Interaction (%)",),
        (
            TableRow("State-based advice agent (SC-STATE)", ("SC-STATE",)),
            TableRow("Rule-based advice agent (SC-RDR)", ("SC-RDR",)),
        ),
    ),
)

# The paper's reported mean interactions and interaction percentage, as printed.
PAPER_INTERACTIONS: dict[str, tuple[int, str]] = {
    "NPE-O": (58355, "100.00%"),
    "PE-O": (668, "0.91%"),
    "NPE-R": (486503, "26.86%"),
    "PE-R": (117, "0.01%"),
    "NPE-P": (500499, "13.43%"),
    "PE-P": (47, "<0.01%"),
    "NPI-O": (54083, "100.00%"),
    "PI-O": (253, "0.46%"),
    "NPI-R": (134590, "47.31%"),
    "PI-R": (255, "0.01%"),
    "NPI-P": (193170, "23.65%"),
    "PI-P": (63, "0.38%"),
    "MCP-FULL": (254, "<0.01%"),
    "MCP-HALF": (227, "<0.01%"),
    "MCP-QUAR": (139, "<0.01%"),
    "MCP-MID": (45, "<0.01%"),
    "MCRDR-FULL": (2, "<0.01%"),
    "MCRDR-HALF": (3, "<0.01%"),
    "MCRDR-QUAR": (3, "<0.01%"),
    "MCRDR-MID": (3, "<0.01%"),
    "SC-STATE": (232, "<0.01%"),
    "SC-RDR": (2, "<0.01%"),
}

# The simulated users' availability in percent (the paper's Table 2).
USER_AVAILABILITY: dict[str, float] = {
    "evaluative-optimistic": 100.0,
    "evaluative-realistic": 26.860,
    "evaluative-pessimistic": 13.43,
    "informative-optimistic": 100.0,
    "informative-realistic": 47.316,
    "informative-pessimistic": 23.658,
}


def _levels(prefix: str) -> tuple[str, ...]:
    return ("UQL",) + tuple(f"{prefix}-{s}" for s in _LEVEL)


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "ppr_compare",
        "Figure 4: PPR against direct use of retained informative advice (realistic user;\n"
        "PI-O-NOPPR, the 100%-accurate user followed always, is not in the paper)",
        (("", "steps", ("UQL", "PI-R", "PI-R-NOPPR", "PI-O-NOPPR")),),
    ),
    FigureSpec(
        "state_based",
        "Figure 5: steps per episode, non-persistent and persistent agents",
        (
            ("(a) Non-persistent evaluative", "steps", _levels("NPE")),
            ("(b) Persistent evaluative", "steps", _levels("PE")),
            ("(c) Non-persistent informative", "steps", _levels("NPI")),
            ("(d) Persistent informative", "steps", _levels("PI")),
        ),
        columns=2,
    ),
    FigureSpec(
        "mc_rules",
        "Figure 6: steps per episode, state-based and rule-based agents (Mountain Car)",
        (
            ("(a) State-based agent", "steps", ("UQL",) + tuple(f"MCP-{k}" for k in _LIMIT)),
            ("(b) Rule-based agent", "steps", ("UQL",) + tuple(f"MCRDR-{k}" for k in _LIMIT)),
        ),
        columns=2,
    ),
    FigureSpec(
        "sc_rules",
        "Figure 7: steps and reward per episode (self-driving car)",
        (
            ("(a) Steps per episode", "steps", ("SC-UQL", "SC-STATE", "SC-RDR")),
            ("(b) Reward per episode", "reward", ("SC-UQL", "SC-STATE", "SC-RDR")),
        ),
        width=8.5,
    ),
)
