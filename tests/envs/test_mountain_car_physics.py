"""The one Mountain Car kernel equals gymnasium's step, state by state, bit for bit."""

from __future__ import annotations

import numpy as np
from gymnasium.envs.classic_control.mountain_car import MountainCarEnv

from rdrkit.envs.mountain_car_physics import mountain_car_physics, mountain_car_step


def test_kernel_equals_gymnasium_on_random_states_and_the_walls() -> None:
    rng = np.random.default_rng(5)
    position = np.concatenate([rng.uniform(-1.2, 0.6, 2000), [-1.2, -1.2, 0.6, 0.5]])
    velocity = np.concatenate([rng.uniform(-0.07, 0.07, 2000), [-0.07, 0.0, 0.07, 0.0]])
    actions = rng.integers(0, 3, position.size)
    p2, v2, done = mountain_car_step(mountain_car_physics(), position, velocity, actions)
    env = MountainCarEnv()
    env.reset(seed=0)
    for i in range(position.size):
        env.state = np.array([position[i], velocity[i]])
        _, _, terminated, _, _ = env.step(int(actions[i]))
        assert (env.state[0], env.state[1], terminated) == (p2[i], v2[i], done[i])
    assert done.any() and not done.all()
