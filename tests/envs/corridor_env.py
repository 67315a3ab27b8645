"""A tiny environment of one's own for the tests: walk right along a corridor of 10 cells."""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces


class Corridor(gymnasium.Env):
    """Observation: the cell (0..9, a Box of one value); actions 0 back, 1 forward; goal: cell 9."""

    metadata = {"render_modes": []}

    def __init__(self, render_mode: str | None = None) -> None:
        self.render_mode = render_mode
        self.observation_space = spaces.Box(0.0, 9.0, (1,), np.float32)
        self.action_space = spaces.Discrete(2)
        self.x = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.x = 0
        return np.array([self.x], np.float32), {}

    def step(self, action):
        self.x = min(max(self.x + (1 if action == 1 else -1), 0), 9)
        return np.array([self.x], np.float32), (1.0 if self.x == 9 else -0.1), self.x == 9, False, {}


if "Corridor-v0" not in gymnasium.registry:
    gymnasium.register("Corridor-v0", entry_point=Corridor, max_episode_steps=50)
