"""The kernel's records built from a batch's jobs: parameters, users, conditions, the env.

Everything a run draws is drawn as the reference ``Trainer`` draws it: the env's starts are
drawn ahead here, one per episode, from the env's own generator and in the env's order
(position, then velocity; the car's start heading by the env's own rule), so the kernel
never needs the env's generator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_layout import RunParams, Schedules
from rdrkit.agents.kernel import CAR, MC
from rdrkit.agents.kernel_records import Bins, Conditions, Params, Users, World
from rdrkit.agents.knobs import Knobs, goal_position_of
from rdrkit.agents.spec import MOUNTAIN_CAR
from rdrkit.agents.user_table import UserMemory, UserTable
from rdrkit.classifier.programs import compile_programs
from rdrkit.envs import discretiser
from rdrkit.envs.car_physics import CarGeometry, car_geometry
from rdrkit.envs.compiled import car_sense_all, start_headings
from rdrkit.envs.mountain_car_physics import mountain_car_physics
from rdrkit.errors import RdrValueError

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
) -> World:
    """Each run's env: every episode's start, drawn ahead from the env's own generator;
    ``knobs``' ``WORLD_KNOBS`` (the car's start velocity, the goal, the bins) are the batch's."""
    from gymnasium.utils import seeding

    car_start_velocity = knobs.car_start_velocity
    rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
    n, longest = len(rngs), int(episodes.max())
    disc = discretiser(env_id, offset=knobs.bins == "offset")
    bins = Bins(*disc._arrays)
    none = CarGeometry(
        np.zeros(1), np.zeros(1), np.zeros((0, 4)), np.zeros((0, 3)), np.zeros(2), 0.0, 0.0, 0.0
    )
    if env_id == MOUNTAIN_CAR:
        starts = np.zeros((n, longest, 2))
        for i, (rng, (low, high)) in enumerate(zip(rngs, mc_starts, strict=True)):
            starts[i, : episodes[i], 0] = [rng.uniform(low=low, high=high) for _ in range(episodes[i])]
        lit = np.zeros((n, 1), dtype=np.bool_)
        physics = mountain_car_physics(0.0, goal_position_of(knobs))
        return World(MC, starts[:, 0, :].copy(), lit, starts, physics, none, bins)
    from rdrkit.envs.self_driving_car import SelfDrivingCarEnv

    env = SelfDrivingCarEnv(start_velocity=None) if car_start_velocity == "random" else SelfDrivingCarEnv()
    if not env.terminate_on_collision:  # pragma: no cover - the registered env terminates
        raise RdrValueError("the compiled engine needs terminate_on_collision=True")
    starts = np.zeros((n, longest, 4))
    for i, rng in enumerate(rngs):
        for e in range(episodes[i]):  # the order the env draws in: position, then velocity
            starts[i, e, 0], starts[i, e, 1] = env.draw_position(rng)
            starts[i, e, 3] = env.draw_velocity(rng)
    flat = starts.reshape(-1, 4)
    bounds, limit = env.track._bounds, math.hypot(*env.size)  # the env's start rule, compiled
    flat[:, 2] = start_headings(
        flat[:, 0].copy(), flat[:, 1].copy(), env._cos_array, env._sin_array, bounds, limit
    )
    g = car_geometry(env)
    state = starts[:, 0, :].copy()
    lit = np.zeros((n, len(env.track.sensors)), dtype=np.bool_)
    crashed = np.zeros(n, dtype=np.bool_)
    car_sense_all(
        g,
        state[:, 0].copy(),
        state[:, 1].copy(),
        state[:, 2].astype(np.int64),
        np.ones(n, np.bool_),
        crashed,
        lit,
    )
    return World(CAR, state, lit, starts, mountain_car_physics(), g, bins)
