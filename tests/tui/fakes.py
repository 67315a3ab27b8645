"""A small stand-in for ``rdrkit.agents.Trainer``: pure-Python Mountain Car, Q-learning, RDR advice.

Fast and deterministic, so the UI tests do not depend on the agents' speed. It keeps the
Trainer contract the session relies on: ``step()``, the counters, ``kb``, and an advisor
asked on every step with an ``Opportunity``.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from rdrkit.agents.advice import Opportunity
from rdrkit.engine import add_rule, classify
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case

NAMES = ("GO LEFT", "DO NOTHING", "GO RIGHT")


@dataclass(frozen=True)
class StepRecord:
    action: int
    reward: float
    done: bool


class FakeTrainer:
    def __init__(self, env_id, agent="rdr", advisor=None, seed=0, kb=None, max_steps=200):
        self.env_id = env_id
        self.advisor = advisor
        self.kb = kb
        self.rng = random.Random(seed)
        self.q: dict[tuple[int, int], list[float]] = {}
        self.max_steps = max_steps
        self.episode = 0
        self.episode_step = 0
        self.episode_steps: list[int] = []
        self.episode_rewards: list[float] = []
        self.interactions = 0
        self.env = None
        self._total = 0.0
        self._reset()

    def _reset(self):
        self.position = self.rng.uniform(-0.6, -0.4)
        self.velocity = 0.0

    def _state(self):
        p = min(int((self.position + 1.2) / 1.8 * 20), 19)
        v = min(int((self.velocity + 0.07) / 0.14 * 20), 19)
        return p, v

    def step(self) -> StepRecord:
        case = Case.of(position=self.position, velocity=self.velocity)
        s = self._state()
        q = self.q.setdefault(s, [0.0, 0.0, 0.0])
        result = classify(self.kb, case) if self.kb is not None else None
        if result is not None and result.advice in NAMES and self.rng.random() < 0.8:
            action, how = NAMES.index(result.advice), "advice"
        elif self.rng.random() < 0.1:
            action, how = self.rng.randrange(3), "explore"
        else:
            action, how = max(range(3), key=lambda a: q[a]), "greedy"
        if self.advisor is not None:
            advice = self.advisor.advise(
                Opportunity(
                    self.env_id,
                    case,
                    s[0] * 20 + s[1],
                    action,
                    NAMES[action],
                    how,
                    result,
                    self.episode,
                    self.episode_step,
                )
            )
            if advice is not None:
                self.interactions += 1
                if advice.action is not None:
                    action = advice.action
                if advice.condition is not None and self.kb is not None:
                    try:
                        self.kb = add_rule(
                            self.kb, case, advice.condition, advice.conclusion, accept_cornerstone_change=True
                        ).kb
                    except RdrkitError:
                        pass
        self.velocity += (action - 1) * 0.001 - 0.0025 * math.cos(3 * self.position)
        self.velocity = min(max(self.velocity, -0.07), 0.07)
        self.position = min(max(self.position + self.velocity, -1.2), 0.6)
        if self.position == -1.2 and self.velocity < 0:
            self.velocity = 0.0
        done = self.position >= 0.5
        reward = -1.0
        nq = self.q.setdefault(self._state(), [0.0, 0.0, 0.0])
        q[action] += 0.5 * (reward + (0 if done else 0.99 * max(nq)) - q[action])
        self.episode_step += 1
        self._total += reward
        if done or self.episode_step >= self.max_steps:
            self.episode_steps.append(self.episode_step)
            self.episode_rewards.append(self._total)
            self.episode += 1
            self.episode_step = 0
            self._total = 0.0
            self._reset()
        return StepRecord(action, reward, done)
