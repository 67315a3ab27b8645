"""An experiment as one frozen value, the paper's learning parameters, and its results."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from rdrkit.agents.kinds import AGENTS, agent_kind, user_kind
from rdrkit.agents.knobs import CAR_KNOBS, KNOB_FIELDS, KNOB_OPTIONS, MC_KNOBS, RETENTIONS, UNIT_KNOBS, Knobs
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MOUNTAIN_CAR
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as SELF_DRIVING_CAR
from rdrkit.envs.schemas import STEP_CAPS
from rdrkit.errors import RdrValueError, did_you_mean

#: The knobs' defaults live in ``Knobs`` alone; the spec's fields take theirs from it.
_DEFAULT = Knobs()

__all__ = [
    "AGENTS",
    "MOUNTAIN_CAR",
    "SELF_DRIVING_CAR",
    "ExperimentSpec",
    "LearningParams",
    "RETENTIONS",
    "RunResults",
    "paper_params",
]


# The knobs' options live in rdrkit.agents.knobs alone; these names are kept for importers.
PPR_SCHEDULES = KNOB_OPTIONS["ppr_schedule"]
EPSILON_SCHEDULES = KNOB_OPTIONS["epsilon_schedule"]
MC_STARTS = KNOB_OPTIONS["mc_start"]
CAR_START_VELOCITIES = KNOB_OPTIONS["car_start_velocity"]


@dataclass(frozen=True)
class LearningParams:
    """The Q-learning parameters of one environment (the paper's section 5) and its step cap."""

    alpha: float
    gamma: float
    epsilon: float
    max_steps: int


_PAPER = {
    MOUNTAIN_CAR: LearningParams(alpha=0.25, gamma=0.9, epsilon=0.1, max_steps=STEP_CAPS[MOUNTAIN_CAR]),
    SELF_DRIVING_CAR: LearningParams(
        alpha=0.1, gamma=0.999, epsilon=0.01, max_steps=STEP_CAPS[SELF_DRIVING_CAR]
    ),
}


def paper_params(env: str) -> LearningParams:
    """The paper's parameters for ``env``; an unknown id is an error naming the known ones."""
    try:
        return _PAPER[env]
    except KeyError:
        pass
    from rdrkit.envs.spaces import learning_params  # any other gymnasium env (docs/environments.md)

    generic = learning_params(env)
    if generic is not None:
        return LearningParams(generic.alpha, generic.gamma, generic.epsilon, generic.max_steps)
    hint = did_you_mean(env, tuple(_PAPER))
    raise RdrValueError(
        f"unknown environment {env!r}"
        + (f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(_PAPER)})")
    )


@dataclass(frozen=True)
class ExperimentSpec:
    """One experiment of the paper: environment, agent, simulated user, runs and parameters.

    ``None`` parameters mean the paper's value for the environment (see ``resolved``).
    The PPR probability of episode ``e`` (0-based) is ``ppr_initial * (1 - ppr_decay) ** e``
    ("multiplicative", the default) or ``max(0, ppr_initial - ppr_decay * e)`` ("linear");
    docs/agents.md says why.

    The engine's knobs (docs/agents.md, "Knobs"), whose defaults are today's engine:
    ``q_init`` (every Q-value's start), ``epsilon_schedule`` ("constant", or "decaying":
    ``epsilon * (1 - epsilon_decay) ** e``), ``goal_reward`` (Mountain Car's reward on the
    step that reaches the goal: gymnasium's -1, the paper's 0), ``mc_start`` ("gymnasium":
    positions in [-0.6, -0.4], "paper": the paper's literal [-0.6, 0.4]),
    ``car_start_velocity`` ("fixed": 1 m/s, "random": one of the nine), and ``retention``
    ("ppr", the paper's; "floor": PPR never below ``reuse_floor``; "q-init": Q-values raised
    from the advice model by ``retention_bonus``; "per-visit": PPR decays per visit of the
    state instead of per episode); and the readings of issue 22 (``rdrkit.agents.knobs``:
    ``goal_position``, ``zero_velocity``, ``unavailable``, ``wrong_advice``, ``bins``,
    ``ppr_clock``, ``advice_branch``, ``car_collision``).
    """

    name: str
    env: str
    agent: str
    user: str | None = None
    runs: int = 100
    episodes: int = 100
    seed: int = 0
    max_steps: int | None = None
    alpha: float | None = None
    gamma: float | None = None
    epsilon: float | None = None
    ppr_initial: float = _DEFAULT.ppr_initial
    ppr_decay: float = _DEFAULT.ppr_decay
    ppr_schedule: str = _DEFAULT.ppr_schedule
    q_init: float = _DEFAULT.q_init
    epsilon_schedule: str = _DEFAULT.epsilon_schedule
    epsilon_decay: float = _DEFAULT.epsilon_decay
    goal_reward: float = _DEFAULT.goal_reward
    mc_start: str = _DEFAULT.mc_start
    car_start_velocity: str = _DEFAULT.car_start_velocity
    retention: str = _DEFAULT.retention
    reuse_floor: float = _DEFAULT.reuse_floor
    retention_bonus: float = _DEFAULT.retention_bonus
    goal_position: str = _DEFAULT.goal_position
    zero_velocity: str = _DEFAULT.zero_velocity
    unavailable: str = _DEFAULT.unavailable
    wrong_advice: str = _DEFAULT.wrong_advice
    bins: str = _DEFAULT.bins
    ppr_clock: str = _DEFAULT.ppr_clock
    advice_branch: str = _DEFAULT.advice_branch
    car_collision: str = _DEFAULT.car_collision

    def __post_init__(self) -> None:
        paper_params(self.env)
        for field_name, known in KNOB_OPTIONS.items():
            value = getattr(self, field_name)
            if value not in known:
                hint = did_you_mean(str(value), known)
                options = (
                    " or ".join(map(repr, known))
                    if len(known) == 2
                    else "one of " + ", ".join(map(repr, known))
                )
                raise RdrValueError(
                    f"{self.name}: {field_name} must be {options}, not {value!r}"
                    + (f"; did you mean {hint!r}?" if hint else "")
                )
        if self.env != MOUNTAIN_CAR and any(getattr(self, k) != getattr(_DEFAULT, k) for k in MC_KNOBS):
            raise RdrValueError(f"{self.name}: {', '.join(MC_KNOBS)} are Mountain Car's knobs")
        if self.retention == "per-visit" and self.ppr_clock != _DEFAULT.ppr_clock:
            raise RdrValueError(
                f"{self.name}: the per-visit retention counts visits; ppr_clock must be 'episode'"
            )
        for field_name in CAR_KNOBS:
            if self.env != SELF_DRIVING_CAR and getattr(self, field_name) != getattr(_DEFAULT, field_name):
                raise RdrValueError(f"{self.name}: {field_name} is the self-driving car's knob")
        for field_name in UNIT_KNOBS:
            if not 0.0 <= getattr(self, field_name) <= 1.0:
                raise RdrValueError(f"{self.name}: {field_name} must lie in [0, 1]")
        if self.agent not in AGENTS:
            hint = did_you_mean(self.agent, AGENTS)
            raise RdrValueError(
                f"{self.name}: unknown agent {self.agent!r}"
                + (f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(AGENTS)})")
            )
        kind = agent_kind(self.agent)
        if (kind.advice is None) != (self.user is None):
            raise RdrValueError(
                f"{self.name}: agent {self.agent!r} "
                + ("takes no user" if kind.advice is None else "needs a user (e.g. 'informative-realistic')")
            )
        for field_name in ("runs", "episodes"):
            if getattr(self, field_name) < 1:
                raise RdrValueError(f"{self.name}: {field_name} must be at least 1")
        if self.max_steps is not None and self.max_steps < 1:
            raise RdrValueError(f"{self.name}: max_steps must be at least 1")

    def check_pairing(self) -> None:
        """That the batch engine pairs this agent with this user (the Trainer also lets a
        person advise an RDR agent with plain actions): the kind's first advisor kind."""
        if self.user is None:
            return
        wanted, got = agent_kind(self.agent).advisor_kinds[0], user_kind(self.user)
        if got != wanted:
            raise RdrValueError(f"{self.name}: agent {self.agent!r} needs a {wanted} user, not {self.user!r}")

    def resolved(self) -> LearningParams:
        """The learning parameters in force: the spec's, or the paper's where it has None."""
        paper = paper_params(self.env)
        return LearningParams(
            alpha=paper.alpha if self.alpha is None else self.alpha,
            gamma=paper.gamma if self.gamma is None else self.gamma,
            epsilon=paper.epsilon if self.epsilon is None else self.epsilon,
            max_steps=paper.max_steps if self.max_steps is None else self.max_steps,
        )

    def knobs(self) -> Knobs:
        """The engine's knobs of this spec, as the Trainer and the batch engine take them."""
        return Knobs(**{name: getattr(self, name) for name in KNOB_FIELDS})

    def with_(self, **changes: object) -> ExperimentSpec:
        """A copy with some fields changed (``spec.with_(runs=5, episodes=10)``)."""
        return replace(self, **changes)  # type: ignore[arg-type]  # any field by name; replace() checks the names


@dataclass(frozen=True, eq=False)
class RunResults:
    """Per-run, per-episode results: arrays of shape (runs, episodes).

    ``steps`` (int64) is the number of env steps of each episode, ``reward`` (float64) the
    environment's reward summed over it (no supplementary reward), ``interactions`` (int64)
    the number of steps on which the user gave advice. ``runs`` are the run indices, in row
    order.
    """

    runs: tuple[int, ...]
    steps: np.ndarray
    reward: np.ndarray
    interactions: np.ndarray

    def __post_init__(self) -> None:
        shape = (len(self.runs), self.steps.shape[1] if self.steps.ndim == 2 else 0)
        for name in ("steps", "reward", "interactions"):
            if getattr(self, name).shape != shape:
                raise RdrValueError(
                    f"RunResults.{name} has shape {getattr(self, name).shape}, expected {shape}"
                )

    @classmethod
    def concat(cls, parts: Sequence[RunResults]) -> RunResults:
        """The rows of several results, one after the other (e.g. the two halves run on two cores)."""
        if not parts:
            raise RdrValueError("RunResults.concat needs at least one part")
        return cls(
            tuple(r for p in parts for r in p.runs),
            np.concatenate([p.steps for p in parts]),
            np.concatenate([p.reward for p in parts]),
            np.concatenate([p.interactions for p in parts]),
        )

    def same_as(self, other: RunResults) -> bool:
        """Whether both hold the same runs and bit-for-bit the same arrays."""
        return (
            self.runs == other.runs
            and np.array_equal(self.steps, other.steps)
            and np.array_equal(self.reward, other.reward)
            and np.array_equal(self.interactions, other.interactions)
        )
