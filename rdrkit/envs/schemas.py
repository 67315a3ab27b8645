"""The named feature spaces of rdrkit's environments: what rules may read and conclude.

Pure Python on purpose (no numpy, no gymnasium): ``rdrkit lint`` and ``rdrkit validate``
read these schemas on their fast path. The environments themselves import them, so the
names here are the single source of the feature names, conclusions and action indices.

``schema_for`` knows, in this order: the paper's two environments (built in, fixed), a schema
a knowledge base's header registered (``register_schema``), gymnasium's classic-control and
toy-text environments (``rdrkit.envs.catalogue``), and any other registered gymnasium id
(its spaces, read by ``rdrkit.envs.spaces``: only this last one imports gymnasium).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from rdrkit.envs.catalogue import CATALOGUE, GYM_IDS
from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import DEFAULT_NO_ADVICE, Case, ConclusionSpec, FeatureSpec, Header, Value

__all__ = [
    "EnvSchema",
    "ENV_IDS",
    "KNOWN_ENV_IDS",
    "PAPER_ENV_IDS",
    "register_schema",
    "register_header_schema",
    "registered_schema",
    "schema_from_header",
    "MOUNTAIN_CAR_ID",
    "SELF_DRIVING_CAR_ID",
    "STEP_CAPS",
    "SENSOR_NAMES",
    "CAR_VELOCITIES",
    "schema_for",
]

MOUNTAIN_CAR_ID = "rdrkit/MountainCar-v0"
SELF_DRIVING_CAR_ID = "rdrkit/SelfDrivingCar-v0"
#: The paper's episode caps (steps), the one home of the 1000 and the 3000.
STEP_CAPS: dict[str, int] = {MOUNTAIN_CAR_ID: 1000, SELF_DRIVING_CAR_ID: 3000}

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
    def categories(self) -> dict[str, tuple[str, ...]]:
        """The category features and their values: value ``i`` is code ``i`` in an observation."""
        return {f.name: f.categories for f in self.features if f.categories is not None}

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

    def observation_values(self, obs: Iterable[float] | int) -> list[float]:
        """Feature ``i``'s value for each ``i``: a Box observation as it is, a Discrete one decoded.

        A single integer (a ``Discrete`` space) with several features is their mixed-radix
        number, the first feature most significant, each digit the rank of its value in the
        feature's ``values`` (Taxi: ``((row * 5 + col) * 5 + passenger) * 4 + destination``).
        """
        try:
            return [float(v) for v in obs]  # type: ignore[union-attr]  # an int raises TypeError, handled below
        except TypeError:
            pass
        index = int(obs)  # type: ignore[arg-type]  # not iterable: a Discrete observation, an int
        if len(self.features) == 1:
            return [float(index)]
        digits: list[float] = []
        for spec in reversed(self.features):
            if spec.categories is not None:  # a category's digit is its value's code
                index, rank = divmod(index, len(spec.categories))
                digits.append(float(rank))
                continue
            if not spec.values:
                raise RdrValueError(
                    f"{self.env_id}: an integer observation is decoded only when every feature "
                    f"has a {{...}} set of values or categories; {spec.name!r} has none"
                )
            index, rank = divmod(index, len(spec.values))
            digits.append(spec.values[rank])
        return digits[::-1]

    def case_from_observation(self, obs: Iterable[float] | int) -> Case:
        """The case rules see for one observation: Booleans for sensors, floats for numbers, a
        category's value by name (its code in the observation is the value's position)."""
        values = self.observation_values(obs)
        if len(values) != len(self.features):
            raise RdrValueError(
                f"{self.env_id}: expected an observation of {len(self.features)} values "
                f"({', '.join(self.feature_names)}), got {len(values)}"
            )
        items: list[tuple[str, Value]] = []
        for spec, value in zip(self.features, values, strict=False):
            if spec.categories is not None:
                items.append((spec.name, _category_value(self.env_id, spec, value)))
            else:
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


def _category_value(env_id: str, spec: FeatureSpec, code: float) -> str:
    names = spec.categories or ()
    k = int(code)
    if k != code or not 0 <= k < len(names):
        raise RdrValueError(
            f"{env_id}: {spec.name} = {code!r} is not a code 0..{len(names) - 1} of its categories"
        )
    return names[k]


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
#: The paper's environments: their schemas are built in and cannot be replaced.
PAPER_ENV_IDS = ENV_IDS
#: Every id with a schema that needs no gymnasium: rdrkit's own, then the catalogue's.
KNOWN_ENV_IDS: tuple[str, ...] = ENV_IDS + GYM_IDS

# Schemas registered from knowledge-base headers (``register_schema``), by env id.
_REGISTERED: dict[str, EnvSchema] = {}


def schema_from_header(header: Header, env_id: str | None = None) -> EnvSchema:
    """The schema a header declares: its features in order, its conclusions with actions.

    A conclusion without an action other than the no-advice one is left out (it advises
    nothing the environment can do). ``env_id`` defaults to the header's ``@env``.
    """
    env = env_id or header.env
    if env is None:
        raise RdrValueError("the header names no environment (@env ID) and none was given")
    if not header.features:
        raise RdrValueError(f"the header declares no @feature lines, so it gives no schema for {env}")
    conclusions = tuple(c for c in header.conclusions if c.action is not None)
    if not conclusions:
        raise RdrValueError(f"the header maps no @conclusion to an action (NAME -> N), so {env} has none")
    actions = sorted(c.action for c in conclusions)  # type: ignore[type-var]  # only conclusions with an action are kept above
    if actions != list(range(len(actions))):
        raise RdrValueError(
            f"the header's actions are {', '.join(map(str, actions))}; they must be 0, 1, ..., n-1, each once"
        )
    ordered = tuple(sorted(conclusions, key=lambda c: c.action))  # type: ignore[arg-type, return-value]  # only conclusions with an action are kept above
    plain = tuple(
        FeatureSpec(f.name, f.type, f.low, f.high, f.values, f.description, None, f.bins, f.categories)
        for f in header.features
    )
    plain_conclusions = tuple(ConclusionSpec(c.name, c.action, c.description) for c in ordered)
    return EnvSchema(env, plain, plain_conclusions, header.no_advice_conclusion, header.description)


def register_schema(schema: EnvSchema) -> None:
    """Make ``schema_for(schema.env_id)`` give ``schema`` (a header's own names for an env).

    The paper's environments keep their built-in schemas: registering one is an error.
    """
    if schema.env_id in PAPER_ENV_IDS:
        if schema_for(schema.env_id) != schema:
            raise RdrValueError(f"{schema.env_id} has a built-in schema; it cannot be replaced")
        return
    _REGISTERED[schema.env_id] = schema


def register_header_schema(header: Header, env_id: str | None = None) -> None:
    """For an env other than the paper's, make a header that declares features its schema.

    What ``rdrkit teach`` and ``validate`` do with a file's own names for an env (and the
    teaching session's training process, which starts with nothing registered).
    """
    env = env_id or header.env
    if env is not None and env not in PAPER_ENV_IDS and header.features:
        register_schema(schema_from_header(header, env))


def registered_schema(env_id: str) -> EnvSchema | None:
    """The schema a header registered for ``env_id``, if one did."""
    return _REGISTERED.get(env_id)


def _catalogue_schema(env_id: str) -> EnvSchema:
    entry = CATALOGUE[env_id]
    return EnvSchema(env_id, entry.features, entry.conclusions, description=entry.description)


def schema_for(env_id: str) -> EnvSchema:
    """The schema of an environment, by id (see the module docstring for where it comes from)."""
    for table in (_SCHEMAS, _REGISTERED):
        if env_id in table:
            return table[env_id]
    if env_id in CATALOGUE:
        return _catalogue_schema(env_id)
    from rdrkit.envs.spaces import gym_schema

    found = gym_schema(env_id)
    if found is not None:
        return found
    hint = did_you_mean(env_id, KNOWN_ENV_IDS + tuple(_REGISTERED))
    msg = f"unknown environment {env_id!r}"
    msg += (
        f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(KNOWN_ENV_IDS)}, or any gymnasium id)"
    )
    raise RdrValueError(msg) from None
