"""Reference policies: simple controllers the tests (and examples) measure the envs with."""

from __future__ import annotations

import numpy as np

from rdrkit.envs.self_driving_car import ACCELERATE, DECELERATE, DO_NOTHING, TURN_LEFT, TURN_RIGHT

__all__ = ["push_with_motion", "avoid_obstacles"]


def push_with_motion(obs: np.ndarray) -> np.ndarray | int:
    """Mountain Car: accelerate in the direction the car moves (right when it stands still).

    Works on one observation (returns an int) or a batch (an array of actions).
    """
    velocity = np.asarray(obs)[..., 1]
    actions = np.where(velocity < 0, 0, 2)
    return int(actions) if actions.ndim == 0 else actions


def avoid_obstacles(obs: np.ndarray, cruise: float = 2.5) -> int:
    """The self-driving car: steer away from lit sensors, slow down near walls, else speed up.

    Sensor order as in ``rdrkit.envs.schemas.SENSOR_NAMES``. Not optimal (it never learns the
    map); it only has to survive far longer than a random policy does.
    """
    front, front_close, lf, lf_close, rf, rf_close, left, right = (bool(v >= 0.5) for v in obs[:8])
    velocity = float(obs[8])
    left_score = int(lf) + int(lf_close) + int(left)
    right_score = int(rf) + int(rf_close) + int(right)
    if (front_close or front) and velocity > 1.0:
        return DECELERATE
    if front_close or front or lf_close or rf_close or left_score or right_score:
        if left_score == right_score and not (front or front_close):
            return ACCELERATE if velocity < cruise else DO_NOTHING  # centred in a corridor
        return TURN_RIGHT if left_score > right_score else TURN_LEFT
    if velocity < cruise:
        return ACCELERATE
    return DO_NOTHING
