"""The kernel's records built from a batch's jobs: parameters, users, conditions, the env.

Everything a run draws is drawn as the reference ``Trainer`` draws it: the env's starts are
drawn here, from the env's own generator and in the env's order (position, then velocity;
the car's start heading by the env's own rule), so the kernel never needs the env's
generator: Mountain Car's one per episode, ahead; the car's into a pool per run that Python
refills when a run whose car restarts after collisions has used it
(``rdrkit.agents.kernel_starts``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_layout import RunParams, Schedules
from rdrkit.agents.kernel import CAR, MC
from rdrkit.agents.kernel_records import Bins, Conditions, Params, Users, World
from rdrkit.agents.kernel_starts import CarStarts
from rdrkit.agents.knobs import Knobs, goal_position_of
from rdrkit.agents.spec import MOUNTAIN_CAR
from rdrkit.agents.user_table import UserMemory, UserTable
from rdrkit.classifier.programs import compile_programs
from rdrkit.envs import discretiser
from rdrkit.envs.car_physics import CarGeometry, car_geometry
from rdrkit.envs.compiled import car_sense_all
from rdrkit.envs.mountain_car_physics import mountain_car_physics

__all__ = ["conditions_record", "params_record", "users_record", "world_record"]


def params_record(par: RunParams, schedules: Schedules, rdr_model: np.ndarray) -> Params:
    """``RunParams`` with the types the kernel is compiled for, and the schedules."""
    return Params(
        par.alpha.astype(np.float64),
        par.gamma.astype(np.float64),
        par.max_steps.astype(np.int64),
        par.episodes.astype(np.int64),
        par.retains_action.astype(np.bool_),
        par.retains_evaluation.astype(np.bool_),
        rdr_model.astype(np.bool_),
        par.epsilon_at.astype(np.int64),
        par.reuse_at.astype(np.int64),
        par.per_visit.astype(np.bool_),
        par.per_step.astype(np.bool_),
        par.explore_only.astype(np.bool_),
        par.q_init_from_advice.astype(np.bool_),
        par.trial.astype(np.bool_),
        par.retention_bonus.astype(np.float64),
        par.goal_reward.astype(np.float64),
        schedules.epsilon.astype(np.float64),
        schedules.reuse.astype(np.float64),
    )


def conditions_record(t: UserTable, features: Sequence[str]) -> Conditions:
    """One program set for every condition the users test: each rule user's pattern
    conditions, then the optimal rules, then the knowledge limits."""
    patterns = [c for own in t.conditions for c in own.conditions]
    k = len(patterns)
    programs = compile_programs(patterns + [c for c, _ in t.optimal] + list(t.limits), features)
    # runs without a rule user read no bits (the last set is not evaluated)
    sizes = [len(own.conditions) for own in t.conditions[:-1]] + [0]
    return Conditions(
        programs.code,
        programs.consts,
        programs.start,
        np.empty(programs.depth, dtype=np.bool_),
        np.cumsum([0] + sizes).astype(np.int64),
        np.arange(k, k + len(t.optimal), dtype=np.int64),
        np.array([a for _, a in t.optimal], dtype=np.int64),
    )


def users_record(t: UserTable, memory: UserMemory) -> Users:
    """The table and memory, with each run's limit as its condition in ``conditions_record``."""
    first_limit = sum(len(own.conditions) for own in t.conditions) + len(t.optimal)
    return Users(
        t.kind.astype(np.int64),
        t.accuracy.astype(np.float64),
        t.availability.astype(np.float64),
        t.remembers.astype(np.bool_),
        t.loses.astype(np.bool_),
        t.accumulates.astype(np.bool_),
        np.zeros(len(t.kind), dtype=np.bool_),
        np.where(t.limit >= 0, first_limit + t.limit, -1).astype(np.int64),
        t.wrong.astype(np.int64),
        t.rule_user.astype(np.int64),
        t.node,
        t.action,
        t.chain,
        memory.advised_state,
        memory.advised_pair,
        memory.handed,
        memory.last,
    )


def world_record(
    env_id: str,
    knobs: Knobs,
    env_seeds: list[int],
    mc_starts: list[tuple[float, float]],
    episodes: np.ndarray,
    resets: np.ndarray,
) -> tuple[World, CarStarts | None]:
    """Each run's env, and for the car its pool of starts (``rdrkit.agents.kernel_starts``):
    Mountain Car's every episode's start, drawn ahead from the env's own generator; the car's
    first starts, from its own; ``resets``: which runs' cars restart after a collision
    (``car_collision``). ``knobs``' ``WORLD_KNOBS`` (the car's start velocity, the goal, the
    bins) are the batch's."""
    n = len(env_seeds)
    disc = discretiser(env_id, offset=knobs.bins == "offset")
    bins = Bins(*disc._arrays)
    taken = np.ones(n, dtype=np.int64)  # every run stands on its first start
    if env_id == MOUNTAIN_CAR:
        from gymnasium.utils import seeding

        rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
        starts = np.zeros((n, int(episodes.max()), 2))
        for i, (rng, (low, high)) in enumerate(zip(rngs, mc_starts, strict=True)):
            starts[i, : episodes[i], 0] = [rng.uniform(low=low, high=high) for _ in range(episodes[i])]
        lit = np.zeros((n, 1), dtype=np.bool_)
        physics = mountain_car_physics(0.0, goal_position_of(knobs))
        drawn, no_resets = episodes.astype(np.int64), np.zeros(n, dtype=np.bool_)
        state = starts[:, 0, :].copy()
        return World(MC, state, lit, starts, taken, drawn, no_resets, physics, _NO_CAR, bins), None
    from rdrkit.envs.self_driving_car import SelfDrivingCarEnv

    random = knobs.car_start_velocity == "random"
    env = SelfDrivingCarEnv(start_velocity=None) if random else SelfDrivingCarEnv()
    pool = CarStarts(env, env_seeds, episodes, resets)
    g = car_geometry(env)
    state = pool.starts[:, 0, :].copy()
    lit = np.zeros((n, len(env.track.sensors)), dtype=np.bool_)
    crashed = np.zeros(n, dtype=np.bool_)
    xs, ys, headings = state[:, 0].copy(), state[:, 1].copy(), state[:, 2].astype(np.int64)
    car_sense_all(g, xs, ys, headings, np.ones(n, np.bool_), crashed, lit)
    resets = np.asarray(resets, dtype=np.bool_)
    world = World(CAR, state, lit, pool.starts, taken, pool.drawn, resets, mountain_car_physics(), g, bins)
    return world, pool


#: The car's geometry in a Mountain Car batch (never read).
_NO_CAR = CarGeometry(
    np.zeros(1), np.zeros(1), np.zeros((0, 4)), np.zeros((0, 3)), np.zeros(2), 0.0, 0.0, 0.0
)
