"""The named feature spaces of rdrkit's environments: what rules may read and conclude.

Pure Python on purpose (no numpy, no gymnasium): ``rdrkit lint`` and ``rdrkit validate``
read these schemas on their fast path. The environments themselves import them, so the
names here are the single source of the feature names, conclusions and action indices.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import DEFAULT_NO_ADVICE, Case, ConclusionSpec, FeatureSpec, Header, Value

__all__ = [
    "EnvSchema",
    "ENV_IDS",
    "MOUNTAIN_CAR_ID",
    "SELF_DRIVING_CAR_ID",
    "SENSOR_NAMES",
    "CAR_VELOCITIES",
    "schema_for",
]

MOUNTAIN_CAR_ID = "rdrkit/MountainCar-v0"
SELF_DRIVING_CAR_ID = "rdrkit/SelfDrivingCar-v0"

#: The car's eight collision sensors, in observation order.
SENSOR_NAMES: tuple[str, ...] = (
    "front",
    "front-close",
    "left-front",
    "left-front-close",
    "right-front",
    "right-front-close",
    "left",
    "right",
)

#: The car's nine possible velocities (m/s): 1, 1.5, ..., 5.
CAR_VELOCITIES: tuple[float, ...] = tuple(1.0 + 0.5 * i for i in range(9))


@dataclass(frozen=True)
class EnvSchema:
    """An environment's feature space and the conclusion <-> action mapping rules use.

    ``features`` are in observation order: ``case_from_observation`` reads observation
    element ``i`` as feature ``i``. ``conclusions`` are the conclusions that mean an action;
    ``no_advice`` is the one that means "no advice" (it has no action).
    """

    env_id: str
    features: tuple[FeatureSpec, ...]
    conclusions: tuple[ConclusionSpec, ...]
    no_advice: str = DEFAULT_NO_ADVICE
    description: str | None = None

    @property
    def feature_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.features)

    @property
    def conclusion_names(self) -> tuple[str, ...]:
        """Every conclusion a rule may give, the no-advice one last."""
        return tuple(c.name for c in self.conclusions) + (self.no_advice,)

    @property
    def n_actions(self) -> int:
        return len(self.conclusions)

    def header(self) -> Header:
        """The ``.rdr`` header that declares this environment's schema."""
        no_advice = ConclusionSpec(self.no_advice, None, "no advice: the agent decides")
        return Header(
            description=self.description,
            env=self.env_id,
            features=self.features,
            conclusions=self.conclusions + (no_advice,),
            no_advice=self.no_advice,
        )

    def case_from_observation(self, obs: Sequence[float]) -> Case:
        """The case rules see for one observation: Booleans for sensors, floats for numbers."""
        values = list(obs)
        if len(values) != len(self.features):
            raise RdrValueError(
                f"{self.env_id}: expected an observation of {len(self.features)} values "
                f"({', '.join(self.feature_names)}), got {len(values)}"
            )
        items: list[tuple[str, Value]] = []
        for spec, value in zip(self.features, values, strict=False):
            items.append((spec.name, bool(value >= 0.5) if spec.type == "bool" else float(value)))
        return Case(tuple(items))

    def action_of(self, conclusion: str) -> int | None:
        """The action a conclusion means; None for the no-advice conclusion."""
        if conclusion == self.no_advice:
            return None
        for spec in self.conclusions:
            if spec.name == conclusion:
                return spec.action
        known = self.conclusion_names
        hint = did_you_mean(conclusion, known)
        msg = f"{self.env_id} has no conclusion {conclusion!r}"
        msg += f"; did you mean {hint!r}?" if hint else f" (it has: {', '.join(known)})"
        raise RdrValueError(msg)

    def conclusion_of(self, action: int) -> str:
        """The conclusion that names an action index."""
        for spec in self.conclusions:
            if spec.action == action:
                return spec.name
        raise RdrValueError(f"{self.env_id}: action {action!r} is not one of 0..{len(self.conclusions) - 1}")


_MOUNTAIN_CAR = EnvSchema(
    env_id=MOUNTAIN_CAR_ID,
    features=(
        FeatureSpec("position", "number", -1.2, 0.6, description="the car's x position"),
        FeatureSpec("velocity", "number", -0.07, 0.07, description="the car's velocity"),
    ),
    conclusions=(
        ConclusionSpec("GO LEFT", 0, "accelerate to the left"),
        ConclusionSpec("DO NOTHING", 1, "do not accelerate"),
        ConclusionSpec("GO RIGHT", 2, "accelerate to the right"),
    ),
    description="Mountain Car (gymnasium's dynamics, 1000-step cap)",
)

_SELF_DRIVING_CAR = EnvSchema(
    env_id=SELF_DRIVING_CAR_ID,
    features=tuple(
        FeatureSpec(name, "bool", description=f"an obstacle at the {name} sensor") for name in SENSOR_NAMES
    )
    + (FeatureSpec("velocity", "number", 1.0, 5.0, CAR_VELOCITIES, description="speed in m/s"),),
    conclusions=(
        ConclusionSpec("ACCELERATE", 0, "velocity + 0.5 m/s (at most 5)"),
        ConclusionSpec("DECELERATE", 1, "velocity - 0.5 m/s (at least 1)"),
        ConclusionSpec("TURN LEFT", 2, "turn 5 degrees to the left"),
        ConclusionSpec("TURN RIGHT", 3, "turn 5 degrees to the right"),
        ConclusionSpec("DO NOTHING", 4, "keep velocity and heading"),
    ),
    description="the self-driving car (pymunk, 8 collision sensors, 3000-step cap)",
)

_SCHEMAS = {s.env_id: s for s in (_MOUNTAIN_CAR, _SELF_DRIVING_CAR)}

#: Every environment id rdrkit registers, in a fixed order.
ENV_IDS: tuple[str, ...] = tuple(_SCHEMAS)


def schema_for(env_id: str) -> EnvSchema:
    """The schema of a registered rdrkit environment, by id."""
    try:
        return _SCHEMAS[env_id]
    except KeyError:
        pass
    hint = did_you_mean(env_id, ENV_IDS)
    msg = f"unknown environment {env_id!r}"
    msg += f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(ENV_IDS)})"
    raise RdrValueError(msg) from None
