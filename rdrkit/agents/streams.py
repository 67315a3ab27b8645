"""The random numbers of one run, drawn so that a batch of runs sees exactly the same ones.

Every run owns three independent streams derived from ``(seed, run)``: the agent's, the
simulated user's, and the seed its environment is reset with. The agent draws exactly
``AGENT_DRAWS`` uniforms on every step and a simulated user ``USER_DRAWS`` on every
opportunity, whatever happens, so a run's numbers depend only on how many steps it has taken.
PCG64 produces doubles one after another however many are asked for at once, so the batch
engine can draw a block of steps per run (``UniformBlocks``) and still get the same numbers
as the reference loop's one-step draws.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["AGENT_DRAWS", "USER_DRAWS", "RunStreams", "UniformBlocks", "run_streams"]

#: Per step: [0] explore?  [1] which random action  [2] which of tied greedy actions
#: [3] reuse advice (PPR)?
AGENT_DRAWS = 4
#: Per opportunity: [0] available?  [1] accurate?  [2] which wrong action.
USER_DRAWS = 3


@dataclass(frozen=True)
class RunStreams:
    """The generators and the env seed of one run."""

    agent: np.random.Generator
    user: np.random.Generator
    env_seed: int


def run_streams(seed: int, run: int) -> RunStreams:
    """The streams of run ``run`` of an experiment seeded ``seed`` (independent across runs)."""
    agent, user, env = np.random.SeedSequence(entropy=seed, spawn_key=(run,)).spawn(3)
    return RunStreams(
        agent=np.random.Generator(np.random.PCG64(agent)),
        user=np.random.Generator(np.random.PCG64(user)),
        env_seed=int(env.generate_state(1, np.uint32)[0]),
    )


class UniformBlocks:
    """Row ``t`` of every run's stream at once: ``next()`` gives an array (runs, width).

    Draws ``block`` rows per generator at a time; every call consumes one row of every run,
    which is what each run's reference loop would have drawn on that step.
    """

    def __init__(self, generators: Sequence[np.random.Generator], width: int, block: int = 512) -> None:
        self._generators = list(generators)
        self._buffer = np.empty((len(self._generators), block, width))
        self._row = block

    def compact(self, keep: np.ndarray) -> None:
        """Keep only the runs in ``keep`` (their unread rows stay where they were)."""
        self._generators = [g for g, k in zip(self._generators, keep, strict=False) if k]
        self._buffer = self._buffer[keep]

    def next(self) -> np.ndarray:
        if self._row == self._buffer.shape[1]:
            for g, rows in zip(self._generators, self._buffer, strict=False):
                g.random(out=rows)
            self._row = 0
        row = self._buffer[:, self._row, :]
        self._row += 1
        return row
