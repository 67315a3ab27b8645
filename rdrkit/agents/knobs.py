"""The engine's knobs, as one table: their fields, defaults and options, and their schedules.

``Knobs`` is the one definition of the knobs (what the study varies beyond the paper's
parameters): ``ExperimentSpec`` has a field for each (a test holds the two to the same names
and defaults; ``spec.knobs()`` collects them by ``KNOB_FIELDS``), and the option tables here
(``KNOB_OPTIONS``, ``RETENTIONS`` and their defaults, the teaching session's retention) are
what the spec, the sweep, the CLI and the teaching session check against. The reference
``Trainer`` and the kernel's batch layout read every schedule from the functions here, so
both compute the same float64 numbers. The defaults are the engine as it was before the
knobs existed. Pure Python: the CLI reads the tables without loading numpy.
docs/agents.md says what each does and why ("Knobs"), and how to add a retention strategy
("Adding a retention strategy").
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from rdrkit.agents.kinds import AgentKind
from rdrkit.agents.ppr import ppr_probability

__all__ = [
    "CAR_KNOBS",
    "DEFAULT_RETENTION",
    "KNOB_FIELDS",
    "KNOB_OPTIONS",
    "Knobs",
    "PAPER_MC_START",
    "RETENTIONS",
    "SESSION_RETENTION",
    "TRIAL_GROWTH",
    "TRIAL_MARGIN",
    "TRIAL_MARGINS",
    "TRIAL_STEP",
    "WORLD_KNOBS",
    "epsilon_at",
    "goal_position_of",
    "mc_start_bounds",
    "reuse_probability",
]

#: The paper's Mountain Car start range, read literally ("-0.6 < x < 0.4").
PAPER_MC_START = (-0.6, 0.4)
#: Gymnasium's start range (the default).
GYMNASIUM_MC_START = (-0.6, -0.4)

#: Advice-retention strategies (docs/agents.md, "Knobs"): the paper's PPR first (the default),
#: then those kept beside it. "always" reuses kept advice on every visit (No-PPR, for any
#: agent); "trial" follows each rule while following it has paid off (``rdrkit.agents.trial``);
#: "trial-recheck" is trial re-trying a rule whose lead is small (``TRIAL_MARGIN``).
RETENTIONS: tuple[str, ...] = ("ppr", "floor", "q-init", "per-visit", "always", "trial", "trial-recheck")
#: The teaching session's retention (``rdrkit teach``; its one home). By the rule fixed with
#: issue 21's bar, it was to leave "floor" for a strategy meeting every line of the bar: "trial"
#: met 42 of 44 (seed 2); "trial-recheck", frozen before its run, met all 44 on seed 3
#: (docs/agents.md, "The bar, measured"; docs/teaching.md, "Keeping what was taught").
SESSION_RETENTION = "trial-recheck"


@dataclass(frozen=True)
class Knobs:
    """Every knob with its default (docs/agents.md, "Knobs")."""

    ppr_initial: float = 0.8
    ppr_decay: float = 0.05
    ppr_schedule: str = "multiplicative"
    q_init: float = 0.0
    epsilon_schedule: str = "constant"
    epsilon_decay: float = 0.05
    goal_reward: float = -1.0
    mc_start: str = "gymnasium"
    car_start_velocity: str = "fixed"
    retention: str = RETENTIONS[0]
    reuse_floor: float = 0.2
    retention_bonus: float = 1.0
    goal_position: str = "gymnasium"
    zero_velocity: str = "left"
    unavailable: str = "asked-again"
    wrong_advice: str = "uniform"
    bins: str = "equal"
    ppr_clock: str = "episode"
    advice_branch: str = "any"
    car_collision: str = "ends"


#: The knobs' names, in ``Knobs``' order.
KNOB_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(Knobs))
#: The default retention (the paper's).
DEFAULT_RETENTION = Knobs().retention
#: The knobs that take one of a few names, and those names (the default first).
KNOB_OPTIONS: dict[str, tuple[str, ...]] = {
    "ppr_schedule": ("multiplicative", "linear"),
    "epsilon_schedule": ("constant", "decaying"),
    "mc_start": ("gymnasium", "paper"),
    "car_start_velocity": ("fixed", "random"),
    "retention": RETENTIONS,
    # Mountain Car's goal: gymnasium's x >= 0.5, or the paper's "x = 0.6" (the track's end)
    "goal_position": ("gymnasium", "paper"),
    # what Mountain Car's state-based users advise at velocity exactly 0 (each episode's start)
    "zero_velocity": ("left", "right"),
    # a persistent agent's state-based user, unavailable at a state (state-action) it has not
    # advised: asked again on the next visit, or the state is lost for good
    "unavailable": ("asked-again", "lost"),
    # wrong advice: uniform over the non-optimal actions (DO NOTHING included), or the
    # opposite of the optimal action (the other push; the car's other turn)
    "wrong_advice": ("uniform", "opposite"),
    # Mountain Car's 20 x 20 bins: equal over each feature's range, or offset by half a bin
    # (velocity 0 then lies inside a bin instead of on an edge)
    "bins": ("equal", "offset"),
    # what PPR's decay counts: episodes (the paper's "each episode"), or steps within the
    # episode (Fernandez and Veloso's pi-reuse, restarting each episode)
    "ppr_clock": ("episode", "step"),
    # when kept advice may replace the agent's choice: on any step, or only on exploring ones
    "advice_branch": ("any", "explore"),
    # a collision of the self-driving car: it ends the episode, or the car restarts at a new
    # safe start and the episode goes on to its step cap (the paper's section 4.2)
    "car_collision": ("ends", "resets"),
}
#: The knobs that change how a batch's env or users are built (the discretiser, the goal, the
#: users' optimal action and wrong advice): the kernel batches runs that differ in one apart.
WORLD_KNOBS: tuple[str, ...] = (
    "car_start_velocity",
    "goal_position",
    "zero_velocity",
    "wrong_advice",
    "bins",
)
#: The knobs of the self-driving car alone.
CAR_KNOBS: tuple[str, ...] = ("car_start_velocity", "car_collision")
#: The knobs of Mountain Car alone.
MC_KNOBS: tuple[str, ...] = ("goal_reward", "mc_start", "goal_position", "zero_velocity", "bins")
#: Mountain Car's goal position: gymnasium's, and the paper's "(x = 0.6)".
GOAL_POSITIONS = {"gymnasium": 0.5, "paper": 0.6}
#: The knobs that lie in [0, 1].
UNIT_KNOBS: tuple[str, ...] = ("ppr_initial", "ppr_decay", "epsilon_decay", "reuse_floor")
#: "trial"'s parameters (``rdrkit.agents.trial``): a unit's k-th trial comes ``TRIAL_GROWTH**k``
#: episodes after its last, and a running mean weighs episode n by ``max(1/n, TRIAL_STEP)``.
#: Constants, not knobs: a knob is an ExperimentSpec field, and a new field changes the
#: identity (and the summary) of every stored result, "trial" or not.
TRIAL_GROWTH = 5.0
TRIAL_STEP = 0.25
#: "trial-recheck"'s margin: a followed unit whose lead over not following is under this share
#: of the unfollowed arm's return (in Mountain Car: saves under half its steps) is re-tried after
#: every episode it applies in, not on the growing schedule (docs/agents.md, "Trial-recheck").
TRIAL_MARGIN = 0.25
#: The retentions that judge units of advice by trials (``rdrkit.agents.trial``), and their
#: margin ("trial" has none: its figures stay those published).
TRIAL_MARGINS: dict[str, float] = {"trial": 0.0, "trial-recheck": TRIAL_MARGIN}


def epsilon_at(epsilon: float, knobs: Knobs, episode: int) -> float:
    """The exploration rate in ``episode`` (0-based)."""
    if knobs.epsilon_schedule == "constant":
        return epsilon
    return epsilon * (1.0 - knobs.epsilon_decay) ** episode


def reuse_probability(kind: AgentKind, knobs: Knobs, episode: int, visits: int, step: int = 0) -> float:
    """The probability of reusing kept advice, in ``episode``, in a state visited ``visits``
    times before this step, at ``step`` of the episode (0-based).

    The paper's PPR counts episodes; "per-visit" counts the state's visits instead, so a
    state the agent rarely sees keeps its advice longer; "floor" never lets it fall below
    ``reuse_floor``. An agent without PPR (PI-R No-PPR), or with "always", always reuses.
    "trial" (and "trial-recheck") decides per unit of advice and per episode (``rdrkit.agents.trial``), not here:
    its table is all ones, and the engines read the unit's arm instead.
    """
    if not kind.uses_ppr or knobs.retention == "always" or knobs.retention in TRIAL_MARGINS:
        return 1.0
    count = visits if knobs.retention == "per-visit" else episode
    if knobs.ppr_clock == "step" and knobs.retention != "per-visit":
        count = step
    p = ppr_probability(count, knobs.ppr_initial, knobs.ppr_decay, knobs.ppr_schedule)
    return max(p, knobs.reuse_floor) if knobs.retention == "floor" else p


def mc_start_bounds(knobs: Knobs) -> tuple[float, float]:
    """Mountain Car's start-position range."""
    return PAPER_MC_START if knobs.mc_start == "paper" else GYMNASIUM_MC_START


def goal_position_of(knobs: Knobs) -> float:
    """Mountain Car's goal position."""
    return GOAL_POSITIONS[knobs.goal_position]
