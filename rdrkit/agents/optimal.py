"""What the simulated users know: each environment's "optimal" action and the knowledge limits.

Both are written as conditions (data, like rules), so the one-run users evaluate them with
``rdrkit.conditions.evaluate`` and the compiled kernel as the one compiler's programs.

* Mountain Car: the optimal action pushes in the direction of motion: ``GO RIGHT`` when
  ``velocity > 0``, else ``GO LEFT`` (as the paper's MC-FULL knowledge base says; at rest,
  at the start of an episode, that is left). The ``zero_velocity`` knob's "right" advises
  ``GO RIGHT`` at rest instead (as the partial rule users' ``velocity >= 0`` does).
* Self-driving car: the paper's users only try to avoid collisions. ``TURN LEFT`` when an
  obstacle is on the right (``right OR right-front-close``) but none on the left, ``TURN
  RIGHT`` in the mirror case; with obstacles on both sides, or none, a user has no advice
  ("on the left side OR the right side, but not both", the state-based user table).
* Knowledge limits (the paper's state-based user table): where a user gives advice at all.
* Wrong advice (``wrong_actions``): the actions a user draws from, uniformly, when it is
  wrong: every non-optimal action (the default), or with the ``wrong_advice`` knob's
  "opposite" the optimal action's opposite alone (the other push, the other turn).
"""

from __future__ import annotations

from collections.abc import Mapping

from rdrkit.agents.spec import MOUNTAIN_CAR, SELF_DRIVING_CAR
from rdrkit.conditions import And, Compare, Condition, Feature, FeatureTest, Not, Number, Or, Truth, evaluate
from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import Value

__all__ = [
    "KNOWLEDGE_LIMITS",
    "OPTIMAL_RULES",
    "knowledge_limit",
    "optimal_action",
    "optimal_rules",
    "wrong_actions",
]


def _cmp(feature: str, op: str, value: float) -> Compare:
    return Compare(Feature(feature), op, Number(value))


_OBSTACLE_RIGHT = Or((FeatureTest("right"), FeatureTest("right-front-close")))
_OBSTACLE_LEFT = Or((FeatureTest("left"), FeatureTest("left-front-close")))

#: Per environment, (condition, action) pairs; the first that holds gives the optimal action.
OPTIMAL_RULES: dict[str, tuple[tuple[Condition, int], ...]] = {
    MOUNTAIN_CAR: ((_cmp("velocity", ">", 0), 2), (_cmp("velocity", "<=", 0), 0)),
    SELF_DRIVING_CAR: (
        (And((_OBSTACLE_RIGHT, Not(_OBSTACLE_LEFT))), 2),
        (And((_OBSTACLE_LEFT, Not(_OBSTACLE_RIGHT))), 3),
    ),
}

#: The state-based users' knowledge limits: name -> (environment, where the user advises).
KNOWLEDGE_LIMITS: dict[str, tuple[str, Condition]] = {
    "MC-FULL": (MOUNTAIN_CAR, Truth(True)),
    "MC-HALF": (MOUNTAIN_CAR, _cmp("position", "<", -0.53)),
    "MC-QUARTER": (MOUNTAIN_CAR, And((_cmp("position", "<", -0.53), _cmp("position", ">", -0.865)))),
    "MC-MIDDLE": (MOUNTAIN_CAR, And((_cmp("position", "<", -0.43), _cmp("position", ">", -0.63)))),
    "SC-AVOID": (SELF_DRIVING_CAR, Or((_OBSTACLE_RIGHT, _OBSTACLE_LEFT))),
}


#: Mountain Car's optimal rules when the user advises GO RIGHT at rest (``zero_velocity="right"``).
_MC_ZERO_RIGHT = ((_cmp("velocity", ">=", 0), 2), (_cmp("velocity", "<", 0), 0))
#: Each action's opposite, per environment (the ``wrong_advice`` knob's "opposite").
_OPPOSITE: dict[str, dict[int, int]] = {MOUNTAIN_CAR: {0: 2, 2: 0}, SELF_DRIVING_CAR: {2: 3, 3: 2}}


def optimal_rules(env_id: str, zero_velocity: str = "left") -> tuple[tuple[Condition, int], ...]:
    """``OPTIMAL_RULES[env_id]``, with Mountain Car's action at rest as ``zero_velocity`` says."""
    if env_id == MOUNTAIN_CAR and zero_velocity == "right":
        return _MC_ZERO_RIGHT
    return OPTIMAL_RULES[env_id]


def wrong_actions(env_id: str, optimal: int, n_actions: int, how: str = "uniform") -> list[int]:
    """The ``n_actions - 1`` actions a wrong user draws from uniformly when ``optimal`` is right
    (with "opposite", the opposite repeated, so the draw is the same uniform either way)."""
    others = [a for a in range(n_actions) if a != optimal]
    opposite = _OPPOSITE.get(env_id, {}).get(optimal)
    if how == "opposite" and opposite is not None:
        return [opposite] * len(others)
    return others


def optimal_action(env_id: str, case: Mapping[str, Value], zero_velocity: str = "left") -> int | None:
    """The action a fully knowledgeable user recommends for ``case``; None when it has none."""
    for condition, action in optimal_rules(env_id, zero_velocity):
        if evaluate(condition, case):
            return action
    return None


def knowledge_limit(name: str) -> tuple[str, Condition]:
    """(environment, condition) of a knowledge limit such as ``"MC-HALF"``."""
    try:
        return KNOWLEDGE_LIMITS[name]
    except KeyError:
        hint = did_you_mean(name, tuple(KNOWLEDGE_LIMITS))
        raise RdrValueError(
            f"unknown state-based user {name!r}"
            + (f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(KNOWLEDGE_LIMITS)})")
        ) from None
