"""The one Mountain Car step equals gymnasium's, state by state, bit for bit: as plain
Python (what rdrkit's gymnasium env steps by) and compiled (the vector env and the kernel)."""

from __future__ import annotations

import numpy as np
from gymnasium.envs.classic_control.mountain_car import MountainCarEnv

from rdrkit.envs.compiled import mountain_car_move_c, mountain_car_step_all
from rdrkit.envs.mountain_car_physics import mountain_car_move, mountain_car_physics


def test_the_step_equals_gymnasium_on_random_states_and_the_walls() -> None:
    rng = np.random.default_rng(5)
    position = np.concatenate([rng.uniform(-1.2, 0.6, 2000), [-1.2, -1.2, 0.6, 0.5]])
    velocity = np.concatenate([rng.uniform(-0.07, 0.07, 2000), [-0.07, 0.0, 0.07, 0.0]])
    actions = rng.integers(0, 3, position.size)
    p2, v2, done = position.copy(), velocity.copy(), np.zeros(position.size, dtype=np.bool_)
    mountain_car_step_all(mountain_car_physics(), p2, v2, actions, done)
    env = MountainCarEnv()
    env.reset(seed=0)
    p = mountain_car_physics()
    for i in range(position.size):
        env.state = np.array([position[i], velocity[i]])
        _, _, terminated, _, _ = env.step(int(actions[i]))
        want = (env.state[0], env.state[1], terminated)
        assert want == (p2[i], v2[i], done[i])
        assert want == mountain_car_move(p, position[i], velocity[i], int(actions[i]))
        assert want == mountain_car_move_c(p, position[i], velocity[i], int(actions[i]))
    assert done.any() and not done.all()
