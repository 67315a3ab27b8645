"""``run_reference``: one run of an experiment through the per-run ``Trainer``."""

from __future__ import annotations

import numpy as np

from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.spec import ExperimentSpec, RunResults
from rdrkit.agents.streams import run_streams
from rdrkit.agents.trainer import Trainer
from rdrkit.agents.users import make_user

__all__ = ["make_trainer", "run_reference"]


def make_trainer(spec: ExperimentSpec, run: int) -> Trainer:
    """The ``Trainer`` of run ``run`` of ``spec``, with its simulated user."""
    advisor = None
    if spec.user is not None:
        advisor = make_user(
            spec.user,
            spec.env,
            persistent=agent_kind(spec.agent).persistent,
            rng=run_streams(spec.seed, run).user,
            knobs=spec.knobs(),
        )
    return Trainer(
        spec.env,
        spec.agent,
        advisor,
        spec.seed,
        run=run,
        alpha=spec.alpha,
        gamma=spec.gamma,
        epsilon=spec.epsilon,
        max_steps=spec.max_steps,
        knobs=spec.knobs(),
    )


def run_reference(spec: ExperimentSpec, run: int) -> RunResults:
    """Run ``run`` of ``spec`` step by step; the arrays ``run_batch`` must reproduce."""
    trainer = make_trainer(spec, run)
    for _ in range(spec.episodes):
        trainer.run_episode()
    trainer.env.close()
    return RunResults(
        (run,),
        np.array([trainer.episode_steps], dtype=np.int64),
        np.array([trainer.episode_rewards], dtype=np.float64),
        np.array([trainer.episode_interactions], dtype=np.int64),
    )
