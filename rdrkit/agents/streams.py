"""The random numbers of one run, drawn so that a batch of runs sees exactly the same ones.

Every run owns three independent streams derived from ``(seed, run)``: the agent's, the
simulated user's, and the seed its environment is reset with. The agent draws exactly
``AGENT_DRAWS`` uniforms on every step and a simulated user ``USER_DRAWS`` on every
opportunity, whatever happens, so a run's numbers depend only on how many steps it has taken.
PCG64 produces doubles one after another however many are asked for at once, so the
compiled kernel can draw a block of steps per run (``rdrkit.agents.fast``) and still get
the same numbers as the reference loop's one-step draws.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["AGENT_DRAWS", "USER_DRAWS", "RunStreams", "run_streams"]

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
