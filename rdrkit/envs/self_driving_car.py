"""``rdrkit/SelfDrivingCar-v0``: the paper's simulated self-driving car, on pymunk."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from rdrkit.envs.car_physics import ACCELERATE, DECELERATE, DO_NOTHING, TURN_LEFT, TURN_RIGHT, car_move
from rdrkit.envs.car_track import DEFAULT_OBSTACLES, DEFAULT_SENSORS, DEFAULT_SIZE, Rect, Sensor, Track
from rdrkit.envs.schemas import CAR_VELOCITIES, SELF_DRIVING_CAR_ID, SENSOR_NAMES, EnvSchema, schema_for
from rdrkit.errors import RdrValueError

__all__ = ["SelfDrivingCarEnv", "ACCELERATE", "DECELERATE", "TURN_LEFT", "TURN_RIGHT", "DO_NOTHING"]


class SelfDrivingCarEnv(gym.Env):
    """A car that must drive as fast as it can around a closed map without hitting anything.

    The car sees only eight Boolean collision sensors fixed around it (they turn with it and
    say whether an obstacle is at their position, not how far it is) and its own velocity;
    never its position. The map (``docs/img/self_driving_car.png``) has 5 m corridors
    along the top, the right and the bottom, too narrow to turn in at high speed, and two
    open areas of 27 x 21 m on the left where the car can drive a circle, but only at
    2.5 m/s or less (the turning radius is ``v * dt / 5 degrees`` = 3.44 v metres).

    ## Observation space

    ``Box(9,)`` of float32; features as named in ``rdrkit.envs.schemas``:

    | num | feature             | values   | sensor position (forward, left) m |
    |-----|---------------------|----------|-----------------------------------|
    | 0   | `front`             | 0 or 1   | (6, 0)                            |
    | 1   | `front-close`       | 0 or 1   | (3, 0)                            |
    | 2   | `left-front`        | 0 or 1   | (5, 2)                            |
    | 3   | `left-front-close`  | 0 or 1   | (2.5, 1.25)                       |
    | 4   | `right-front`       | 0 or 1   | (5, -2)                           |
    | 5   | `right-front-close` | 0 or 1   | (2.5, -1.25)                      |
    | 6   | `left`              | 0 or 1   | (0, 1.25)                         |
    | 7   | `right`             | 0 or 1   | (0, -1.25)                        |
    | 8   | `velocity`          | 1, 1.5, ..., 5 m/s | -                       |

    A sensor is a disc of radius 0.3 m; it reads 1 when it overlaps an obstacle (a pymunk
    shape query, never pixels). The car is a 2 x 1 m box.

    ## Action space

    | num | conclusion   | effect                                   |
    |-----|--------------|------------------------------------------|
    | 0   | `ACCELERATE` | velocity + 0.5 m/s, at most 5             |
    | 1   | `DECELERATE` | velocity - 0.5 m/s, at least 1            |
    | 2   | `TURN LEFT`  | heading + 5 degrees (counter-clockwise)   |
    | 3   | `TURN RIGHT` | heading - 5 degrees                       |
    | 4   | `DO NOTHING` | neither changes                           |

    ## Dynamics

    Each step applies the action, then moves the car ``velocity * dt`` metres along its
    heading (``rdrkit.envs.car_physics.car_move``, the one definition every car steps by) (``dt`` = 0.3 s: the paper gives no time step; 0.3 s makes a safe circle exist
    in the open areas only up to 2.5 m/s while a 5 m/s car covers 1.5 m a step, so the
    front sensor at 6 m gives four steps of warning). The heading is kept as a whole number
    of 5-degree steps, so it never drifts.

    ## Reward

    The velocity after the action, every step; ``collision_reward`` (-100) when the car's
    box overlaps an obstacle after the move.

    ## Starting state

    A uniformly random position at least ``safe_distance`` (3 m) from every obstacle,
    facing whichever of the 72 headings has the longest free ray (ties: the smallest
    angle), at ``start_velocity`` (1 m/s, the paper's lower limit; ``None`` draws one of
    the nine velocities). With the default map (5 m corridors) every start lies in one of
    the two open areas.

    ## Episode end

    A collision terminates the episode (``terminate_on_collision=True``, rdrkit's
    experiments' default). With ``False`` the car instead restarts at a new safe start and
    the episode goes on, as the paper describes its environment (section 4.2; the
    experiments' knob ``car_collision = "resets"``). The registration truncates at 3000
    steps.

    ## Arguments

    ``gymnasium.make("rdrkit/SelfDrivingCar-v0", render_mode=None, dt=0.3,
    turn_degrees=5.0, size=(80, 50), obstacles=DEFAULT_OBSTACLES, sensors=DEFAULT_SENSORS,
    car_size=(2, 1), start_velocity=1.0, safe_distance=3.0, collision_reward=-100.0,
    terminate_on_collision=True)``. ``render_mode`` is ``"rgb_array"`` (a NumPy image,
    no pygame) or ``"ansi"`` (a text map; ``render_ansi(width, height)`` for other sizes).

    The compiled batch ``rdrkit.envs.SelfDrivingCarBatch`` (and ``gymnasium.make_vec``) gives
    the same episodes for the same seeds and actions; ``docs/environments.md`` explains
    the choices made where the paper is silent.

    ## Version history

    * v0: initial version (rdrkit 0.1).
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 10}
    schema: EnvSchema = schema_for(SELF_DRIVING_CAR_ID)

    def __init__(
        self,
        render_mode: str | None = None,
        dt: float = 0.3,
        turn_degrees: float = 5.0,
        size: tuple[float, float] = DEFAULT_SIZE,
        obstacles: tuple[Rect, ...] = DEFAULT_OBSTACLES,
        sensors: tuple[Sensor, ...] = DEFAULT_SENSORS,
        car_size: tuple[float, float] = (2.0, 1.0),
        start_velocity: float | None = 1.0,
        safe_distance: float = 3.0,
        collision_reward: float = -100.0,
        terminate_on_collision: bool = True,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise RdrValueError(f"render_mode must be 'rgb_array' or 'ansi', not {render_mode!r}")
        n_headings = 360.0 / turn_degrees
        if n_headings != int(n_headings):
            raise RdrValueError(f"turn_degrees must divide 360, got {turn_degrees}")
        if tuple(s.name for s in sensors) != SENSOR_NAMES:
            # the schema, the discretiser and the rules name these eight, in this order
            raise RdrValueError(f"sensors must be named {', '.join(SENSOR_NAMES)} in that order")
        if start_velocity is not None and start_velocity not in CAR_VELOCITIES:
            raise RdrValueError(f"start_velocity must be one of {CAR_VELOCITIES} or None")
        self.render_mode = render_mode
        self.dt, self.size = dt, size
        self.start_velocity, self.safe_distance = start_velocity, safe_distance
        self.collision_reward = collision_reward
        self.terminate_on_collision = terminate_on_collision
        self.track = Track(obstacles, sensors, car_size)
        self.n_headings = int(n_headings)
        self.angles = [math.radians(k * turn_degrees) for k in range(self.n_headings)]
        self._cos = [math.cos(a) for a in self.angles]
        self._sin = [math.sin(a) for a in self.angles]
        self._cos_array, self._sin_array = np.array(self._cos), np.array(self._sin)
        self.action_space = spaces.Discrete(5)
        low = np.array([0.0] * len(sensors) + [CAR_VELOCITIES[0]], dtype=np.float32)
        high = np.array([1.0] * len(sensors) + [CAR_VELOCITIES[-1]], dtype=np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.x = self.y = 0.0
        self.heading = 0
        self.velocity = CAR_VELOCITIES[0]
        self.lit: list[bool] = [False] * len(sensors)
        self.crashed = False

    @property
    def angle(self) -> float:
        """The car's heading in radians (0: along +x)."""
        return self.angles[self.heading]

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._restart()
        return self._observe(), {}

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = int(action)
        if not 0 <= a <= DO_NOTHING:
            raise RdrValueError(f"action must be 0..4, got {action!r}")
        self.x, self.y, self.heading, self.velocity = car_move(
            self.x, self.y, self.heading, self.velocity, a, self.dt, self._cos, self._sin
        )
        k, v = self.heading, self.velocity
        cos, sin = self._cos[k], self._sin[k]
        self.crashed, self.lit = self.track.probe(self.x, self.y, self.angles[k], cos, sin)
        if not self.crashed:
            return self._observe(), v, False, False, {}
        if not self.terminate_on_collision:
            self._restart()
        return self._observe(), self.collision_reward, self.terminate_on_collision, False, {}

    def render(self) -> Any:
        from rdrkit.envs import car_render

        if self.render_mode == "rgb_array":
            return car_render.render_rgb(self)
        if self.render_mode == "ansi":
            return car_render.render_ansi(self)
        gym.logger.warn('call render with render_mode="rgb_array" or "ansi"')
        return None

    def render_ansi(self, width: int = 60, height: int = 20) -> str:
        """The map as ``height`` lines of ``width`` characters, whatever the render mode."""
        from rdrkit.envs import car_render

        return car_render.render_ansi(self, width, height)

    def _restart(self) -> None:
        """Put the car at a random safe start facing its longest free direction."""
        self.x, self.y, self.heading, self.velocity = self.draw_start(self.np_random)
        self.crashed = False
        self.lit = self.track.read_sensors(self.x, self.y, self._cos[self.heading], self._sin[self.heading])

    def draw_start(self, rng: np.random.Generator) -> tuple[float, float, int, float]:
        """A start ``(x, y, heading, velocity)`` drawn from ``rng``."""
        x, y = self.draw_position(rng)
        heading = int(self.start_headings(np.array([x]), np.array([y]))[0])
        return x, y, heading, self.draw_velocity(rng)

    def draw_position(self, rng: np.random.Generator) -> tuple[float, float]:
        """A uniformly random point at least ``safe_distance`` from every obstacle."""
        width, height = float(self.size[0]), float(self.size[1])
        for _ in range(10_000):
            # rng.uniform(0.0, w) is 0.0 + w * rng.random(), the same double from the same draw
            # (NumPy's random_uniform), at a quarter of the cost: the batches draw every start ahead
            x, y = width * rng.random(), height * rng.random()
            if self.track.clearance(x, y, self.safe_distance) >= self.safe_distance:
                return x, y
        raise RdrValueError(f"no point {self.safe_distance} m from every obstacle found")

    def start_headings(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """For each start point, the heading step whose ray runs furthest (ties: the smallest)."""
        limit = math.hypot(*self.size)
        free = self.track.free_distances(xs, ys, self._cos_array, self._sin_array, limit)
        return np.argmax(free, axis=0)

    def draw_velocity(self, rng: np.random.Generator) -> float:
        """``start_velocity``, or one of the nine velocities drawn from ``rng`` when it is None."""
        if self.start_velocity is None:
            return CAR_VELOCITIES[int(rng.integers(len(CAR_VELOCITIES)))]
        return self.start_velocity

    def _observe(self) -> np.ndarray:
        return np.array([*self.lit, self.velocity], dtype=np.float32)
