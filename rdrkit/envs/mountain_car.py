"""``rdrkit/MountainCar-v0``: gymnasium's Mountain Car, as the paper uses it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium.envs.classic_control.mountain_car import MountainCarEnv as _GymMountainCarEnv

from rdrkit.envs.mountain_car_physics import mountain_car_move, mountain_car_physics
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, EnvSchema, schema_for

__all__ = ["MountainCarEnv"]


class MountainCarEnv(_GymMountainCarEnv):
    """Gymnasium's ``MountainCar-v0`` unchanged, with the paper's 1000-step cap and named features.

    This class subclasses ``gymnasium.envs.classic_control.mountain_car.MountainCarEnv``
    (spaces, reset, rendering are gymnasium's); its step is rdrkit's one Mountain Car step,
    ``rdrkit.envs.mountain_car_physics.mountain_car_move``, which the vector env and the
    learning kernel call too and a test holds equal to gymnasium's step, bit for bit. The
    registration differs: ``max_episode_steps`` is 1000 (the paper's cap) instead of
    gymnasium's 200. The batch version is ``rdrkit.envs.MountainCarVectorEnv``, used by
    ``gymnasium.make_vec``.

    ## Observation space

    A ``Box(2,)`` of float32, named for rules by ``rdrkit.envs.schemas``:

    | num | feature    | min   | max  |
    |-----|------------|-------|------|
    | 0   | `position` | -1.2  | 0.6  |
    | 1   | `velocity` | -0.07 | 0.07 |

    ## Action space

    | num | conclusion   | action                  |
    |-----|--------------|-------------------------|
    | 0   | `GO LEFT`    | accelerate to the left  |
    | 1   | `DO NOTHING` | don't accelerate        |
    | 2   | `GO RIGHT`   | accelerate to the right |

    The no-advice conclusion is `EXPLORE` (no action).

    ## Dynamics (gymnasium's)

    ``velocity += (action - 1) * 0.001 - 0.0025 * cos(3 * position)``, clipped to
    [-0.07, 0.07]; ``position += velocity``, clipped to [-1.2, 0.6]; at the left wall
    (``position == -1.2``) a negative velocity becomes 0. Computed in float64; the
    observation is the state cast to float32.

    ## Reward, start and end

    -1 every step. The start position is uniform in [-0.6, -0.4] with velocity 0: gymnasium's
    range, kept so that runs compare with gymnasium's. (The paper writes -0.6 < x < 0.4,
    most likely a lost minus sign: x = 0.4 is high on the right hill, not "the bottom of the
    valley". ``reset(options={"low": ..., "high": ...})`` changes it, as in gymnasium.)
    The episode terminates when ``position >= 0.5`` (gymnasium's goal; the paper's "x = 0.6"
    is the track's end; ``goal_position=0.6`` takes the paper at its word) with ``velocity >=
    goal_velocity``, and is truncated after 1000 steps.

    ## Arguments

    ``gymnasium.make("rdrkit/MountainCar-v0", render_mode=None, goal_velocity=0, goal_position=0.5)``;
    ``max_episode_steps`` as for any gymnasium env. ``render_mode="rgb_array"`` is
    gymnasium's (it needs pygame); ``"ansi"`` draws the valley as text without pygame.

    ## Version history

    * v0: gymnasium 1.x ``MountainCar-v0`` dynamics, 1000-step cap, ``ansi`` rendering.
    """

    metadata = {
        **_GymMountainCarEnv.metadata,
        "render_modes": [*_GymMountainCarEnv.metadata["render_modes"], "ansi"],
    }
    schema: EnvSchema = schema_for(MOUNTAIN_CAR_ID)

    def __init__(
        self, render_mode: str | None = None, goal_velocity: float = 0, goal_position: float = 0.5
    ) -> None:
        super().__init__(render_mode=render_mode, goal_velocity=goal_velocity)
        self.goal_position = float(goal_position)
        self.physics = mountain_car_physics(float(goal_velocity), self.goal_position)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        assert self.action_space.contains(action), f"{action!r} ({type(action)}) invalid"
        position, velocity = float(self.state[0]), float(self.state[1])
        position, velocity, terminated = mountain_car_move(self.physics, position, velocity, int(action))
        self.state = (position, velocity)
        if self.render_mode == "human":
            self.render()
        return np.array(self.state, dtype=np.float32), -1.0, terminated, False, {}

    def render(self) -> Any:
        if self.render_mode == "ansi":
            return self.render_ansi()
        return super().render()

    def render_ansi(self, width: int = 60, height: int = 20) -> str:
        """The valley as text: the track, the flag at the goal and the car (``@``)."""
        width, height = max(width, 12), max(height, 4)
        rows = [[" "] * width for _ in range(height)]
        span = self.max_position - self.min_position

        def column(x: float) -> int:
            return min(width - 1, max(0, round((x - self.min_position) / span * (width - 1))))

        def row(x: float) -> int:
            # the track height sin(3x) lies in [-1, 1]; row 0 is the top
            return min(height - 2, max(0, round((1 - math.sin(3 * x)) / 2 * (height - 2))))

        for c in range(width):
            rows[row(self.min_position + span * c / (width - 1))][c] = "."
        goal = column(self.goal_position)
        rows[max(row(self.goal_position) - 1, 0)][goal] = "F"
        if self.state is not None:
            position, velocity = float(self.state[0]), float(self.state[1])
            rows[max(row(position) - 1, 0)][column(position)] = "@"
            rows[height - 1] = list(f"x={position:+.3f}  v={velocity:+.4f}".ljust(width)[:width])
        return "\n".join("".join(r).rstrip() for r in rows)
