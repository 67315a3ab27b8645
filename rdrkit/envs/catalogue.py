"""Names, working ranges, bins and learning parameters for gymnasium's own small environments.

Gymnasium's spaces say how many observation components and actions an environment has, and
the finite bounds; they do not name anything. This table names the components and actions of
the classic-control and toy-text environments after their documentation, gives a working
range where a bound is infinite, the bins the tabular agents use, and the Q-learning
parameters. Pure Python (no gymnasium): ``rdrkit lint`` reads these schemas on its fast path.
``rdrkit.envs.spaces`` builds the same schemas from the live spaces, and a test holds the two
equal.
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.kb import ConclusionSpec, FeatureSpec

__all__ = ["CATALOGUE", "GYM_IDS", "GymEntry", "GymParams", "TAXI_ALIASES", "gym_params"]


@dataclass(frozen=True)
class GymEntry:
    """One environment's names (``rdrkit.envs.schemas`` turns it into an ``EnvSchema``)."""

    env_id: str
    features: tuple[FeatureSpec, ...]
    conclusions: tuple[ConclusionSpec, ...]
    description: str | None = None


@dataclass(frozen=True)
class GymParams:
    """The tabular agents' learning parameters and step cap for one environment."""

    alpha: float
    gamma: float
    epsilon: float
    max_steps: int


#: Parameters for a gymnasium environment the table does not list (its own cap, else 1000).
DEFAULT_PARAMS = GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=1000)


def _number(name: str, low: float, high: float, bins: int | None, text: str) -> FeatureSpec:
    return FeatureSpec(name, "number", low, high, None, text, None, bins)


def _grid(name: str, size: int, text: str) -> FeatureSpec:
    return FeatureSpec(name, "number", 0.0, float(size - 1), tuple(float(i) for i in range(size)), text)


def _category(name: str, values: tuple[str, ...], text: str) -> FeatureSpec:
    """A Discrete component whose values are named: value ``i`` of the space is ``values[i]``."""
    return FeatureSpec(name, "category", description=text, categories=values)


def _actions(*pairs: tuple[str, str]) -> tuple[ConclusionSpec, ...]:
    return tuple(ConclusionSpec(name, i, text) for i, (name, text) in enumerate(pairs))


_CARTPOLE = GymEntry(
    "CartPole-v1",
    (
        _number("cart-position", -4.8, 4.8, 1, "the cart's position (the episode ends beyond +-2.4)"),
        _number("cart-velocity", -3.0, 3.0, 1, "the cart's velocity (working range: unbounded)"),
        _number("pole-angle", -0.41887903, 0.41887903, 12, "radians (the episode ends beyond +-0.2095)"),
        _number(
            "pole-angular-velocity", -3.5, 3.5, 28, "the pole's angular velocity (working range: unbounded)"
        ),
    ),
    _actions(("PUSH LEFT", "push the cart to the left"), ("PUSH RIGHT", "push the cart to the right")),
    description="gymnasium's CartPole: keep the pole up (500-step cap)",
)

_ACROBOT = GymEntry(
    "Acrobot-v1",
    (
        _number("cos-theta1", -1.0, 1.0, 4, "cosine of the first joint's angle (1: hanging down)"),
        _number("sin-theta1", -1.0, 1.0, 4, "sine of the first joint's angle"),
        _number("cos-theta2", -1.0, 1.0, 4, "cosine of the second joint's angle, relative to the first"),
        _number("sin-theta2", -1.0, 1.0, 4, "sine of the second joint's angle"),
        _number("angular-velocity1", -12.566371, 12.566371, 4, "the first joint's angular velocity"),
        _number("angular-velocity2", -28.274334, 28.274334, 4, "the second joint's angular velocity"),
    ),
    _actions(
        ("NEGATIVE TORQUE", "apply -1 torque to the actuated joint"),
        ("NO TORQUE", "apply no torque"),
        ("POSITIVE TORQUE", "apply +1 torque to the actuated joint"),
    ),
    description="gymnasium's Acrobot: swing the tip above the bar (500-step cap)",
)

_MOUNTAIN_CAR = GymEntry(
    "MountainCar-v0",
    (
        _number("position", -1.2, 0.6, 20, "the car's x position (the goal is at 0.5)"),
        _number("velocity", -0.07, 0.07, 20, "the car's velocity"),
    ),
    _actions(
        ("GO LEFT", "accelerate to the left"),
        ("DO NOTHING", "do not accelerate"),
        ("GO RIGHT", "accelerate to the right"),
    ),
    description="gymnasium's own Mountain Car (200-step cap)",
)

_GRID_MOVES = _actions(
    ("LEFT", "move left"), ("DOWN", "move down"), ("RIGHT", "move right"), ("UP", "move up")
)


def _frozen_lake(env_id: str, size: int, cap: str) -> GymEntry:
    return GymEntry(
        env_id,
        (
            _grid("row", size, "the player's row (0: top)"),
            _grid("col", size, "the player's column (0: left)"),
        ),
        _GRID_MOVES,
        description=f"gymnasium's FrozenLake {size}x{size}, slippery: reach the goal (cell row * {size} + col; {cap})",
    )


def _taxi(env_id: str) -> GymEntry:
    return GymEntry(
        env_id,
        (
            _grid("taxi-row", 5, "the taxi's row (0: top)"),
            _grid("taxi-col", 5, "the taxi's column (0: left)"),
            _category(
                "passenger",
                ("red", "green", "yellow", "blue", "in-taxi"),
                "where the passenger is: at a stand (red (0,0), green (0,4), yellow (4,0), blue (4,3)) or in the taxi",
            ),
            _category(
                "destination",
                ("red", "green", "yellow", "blue"),
                "where the passenger goes: red (0,0), green (0,4), yellow (4,0), blue (4,3)",
            ),
        ),
        _actions(
            ("SOUTH", "move south (down)"),
            ("NORTH", "move north (up)"),
            ("EAST", "move east (right)"),
            ("WEST", "move west (left)"),
            ("PICKUP", "pick the passenger up"),
            ("DROPOFF", "drop the passenger off"),
        ),
        description="gymnasium's Taxi: pick the passenger up and drop them at the destination (200-step cap)",
    )


_CLIFF = GymEntry(
    "CliffWalking-v1",
    (
        _grid("row", 4, "the player's row (0: top; the cliff is row 3)"),
        _grid("col", 12, "the player's column"),
    ),
    _actions(("UP", "move up"), ("RIGHT", "move right"), ("DOWN", "move down"), ("LEFT", "move left")),
    description="gymnasium's CliffWalking: walk from (3, 0) to (3, 11) without falling",
)

_BLACKJACK = GymEntry(
    "Blackjack-v1",
    (
        _grid("player-sum", 32, "the sum of the player's cards"),
        _grid("dealer-card", 11, "the dealer's showing card (1: ace)"),
        FeatureSpec("usable-ace", "bool", description="the player holds an ace that counts 11"),
    ),
    _actions(("STICK", "take no more cards"), ("HIT", "take another card")),
    description="gymnasium's Blackjack: beat the dealer without going over 21",
)

#: Taxi-v3 is Taxi-v4 with the same defaults (v4 fixed only the rainy and fickle options);
#: gymnasium 1.3 and later refuse to make v3, so rdrkit registers it as this (see ``register_envs``).
TAXI_ALIASES = {"Taxi-v3": "Taxi-v4"}

_SCHEMAS = (
    _CARTPOLE,
    _ACROBOT,
    _MOUNTAIN_CAR,
    _frozen_lake("FrozenLake-v1", 4, "100-step cap"),
    _frozen_lake("FrozenLake8x8-v1", 8, "200-step cap"),
    _taxi("Taxi-v3"),
    _taxi("Taxi-v4"),
    _CLIFF,
    _BLACKJACK,
)

#: The built-in schema of each gymnasium id the table covers.
CATALOGUE: dict[str, GymEntry] = {s.env_id: s for s in _SCHEMAS}
GYM_IDS: tuple[str, ...] = tuple(CATALOGUE)

_PARAMS = {
    "CartPole-v1": GymParams(alpha=0.1, gamma=0.99, epsilon=0.05, max_steps=500),
    "Acrobot-v1": GymParams(alpha=0.1, gamma=0.99, epsilon=0.05, max_steps=500),
    "MountainCar-v0": GymParams(alpha=0.25, gamma=0.99, epsilon=0.1, max_steps=200),
    "FrozenLake-v1": GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=100),
    "FrozenLake8x8-v1": GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=200),
    "Taxi-v3": GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=200),
    "Taxi-v4": GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=200),
    "CliffWalking-v1": GymParams(alpha=0.1, gamma=0.99, epsilon=0.1, max_steps=500),
    "Blackjack-v1": GymParams(alpha=0.1, gamma=1.0, epsilon=0.1, max_steps=100),
}


def gym_params(env_id: str, max_episode_steps: int | None = None) -> GymParams:
    """The learning parameters for ``env_id``: the table's, else defaults with the env's own cap."""
    if env_id in _PARAMS:
        return _PARAMS[env_id]
    cap = max_episode_steps or DEFAULT_PARAMS.max_steps
    return GymParams(DEFAULT_PARAMS.alpha, DEFAULT_PARAMS.gamma, DEFAULT_PARAMS.epsilon, cap)
