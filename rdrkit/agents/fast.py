"""The compiled engine: ``run_batches`` for Mountain Car and the car, in numba, run by run.

The NumPy batch engine (``rdrkit.agents.batch``) is bounded by Python dispatch: ~150 NumPy
calls per lockstep step (docs/agents.md, "What one step costs"). Here each run is stepped
in compiled code (``rdrkit.agents.fast_kernel``) from its own blocks of random numbers, and
Python only refills the blocks, inserts the rules users hand over, and sets up. Everything
a run draws is drawn as the reference ``Trainer`` draws it (the env's starts are drawn
ahead, one per episode, from the env's own generator), so results equal the NumPy engine's
and the reference's bit for bit (``tests/agents/test_fast_equals_batch.py``).

The NumPy engine stays the reference and the fallback: without numba, or for any other
environment, ``run_batches`` here hands the jobs to it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_layout import Job, results_of, run_params
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import MOUNTAIN_CAR, SELF_DRIVING_CAR, ExperimentSpec, RunResults
from rdrkit.agents.streams import AGENT_DRAWS, USER_DRAWS, run_streams
from rdrkit.agents.user_table import EVALUATIVE, INFORMATIVE, UserMemory, user_table
from rdrkit.agents.vectorised import action_table
from rdrkit.classifier.programs import compile_programs
from rdrkit.envs import discretiser, schema_for
from rdrkit.envs.mountain_car_physics import mountain_car_physics
from rdrkit.errors import RdrValueError
from rdrkit.kb import Provenance

__all__ = ["available", "run_batch", "run_batches"]

_BLOCK = 1024  # random rows per run per refill


def available() -> bool:
    """Whether numba is installed (the extra ``rdrkit[fast]``)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def run_batch(spec: ExperimentSpec, runs: Sequence[int]) -> RunResults:
    """Runs ``runs`` of ``spec``, together; row ``i`` equals ``run_reference(spec, runs[i])``."""
    return run_batches([(spec, runs)])[0]


def run_batches(jobs: Sequence[Job]) -> list[RunResults]:
    """``rdrkit.agents.batch.run_batches``, compiled; the same results, bit for bit."""
    from rdrkit.agents import batch

    if not available():
        return batch.run_batches(jobs)
    out: list[RunResults | None] = [None] * len(jobs)
    groups = dict.fromkeys((spec.env, spec.car_start_velocity) for spec, _ in jobs)
    for key in groups:
        picked = [i for i, (spec, _) in enumerate(jobs) if (spec.env, spec.car_start_velocity) == key]
        group = [jobs[i] for i in picked]
        results = (
            _FastBatch(group).run()
            if key[0] in (MOUNTAIN_CAR, SELF_DRIVING_CAR)
            else batch.run_batches(group)
        )
        for i, result in zip(picked, results, strict=True):
            out[i] = result
    return out  # type: ignore[return-value]  # the loop above fills every slot


class _FastBatch:
    """The runs of one env: their arrays, built once, then stepped by the kernel."""

    def __init__(self, jobs: Sequence[Job]) -> None:
        from rdrkit.agents import fast_kernel as fk

        self.fk = fk
        self.jobs = [(spec, tuple(int(r) for r in runs)) for spec, runs in jobs]
        for spec, runs in self.jobs:
            spec.check_pairing()
            if len(set(runs)) != len(runs):
                raise RdrValueError(f"{spec.name}: run indices must be distinct within an experiment")
        env_id = self.jobs[0][0].env
        self.env_id, self.schema, disc = env_id, schema_for(env_id), discretiser(env_id)
        streams = [run_streams(spec.seed, r) for spec, runs in self.jobs for r in runs]
        self.agent_gen = [s.agent for s in streams]
        self.user_gen = [s.user for s in streams]
        n, n_states, n_actions = len(streams), disc.n_states, disc.n_actions
        self.par, self.schedules, mc_starts = run_params(self.jobs)
        kinds = [agent_kind(spec.agent) for spec, runs in self.jobs for _ in runs]
        users = [spec.user for spec, runs in self.jobs for _ in runs]
        lows, widths, top, places = disc._arrays
        self.disc = (lows, widths, top.astype(np.float64), places)
        self._users(users, n, n_states, n_actions)
        self.rdr = np.array([k.rdr_model for k in kinds])
        self.kbs = {int(i): initial_kb(env_id) for i in np.flatnonzero(self.rdr)}
        self.table = np.full((n, self.users.node.shape[1]), -1, dtype=np.int8)
        self._tables: dict[tuple, np.ndarray] = {}
        for i in self.kbs:
            self._set_table(i)
        q_init = np.array([spec.q_init for spec, runs in self.jobs for _ in runs])
        self.q = np.zeros((n, n_states, n_actions))  # untouched pages stay unallocated
        if q_init.any():
            self.q += q_init[:, None, None]
        self.retained = np.full((n, n_states), -1, dtype=np.int8)
        self.retained_eval = np.zeros((n, n_states, n_actions), dtype=np.int8)
        self.visits = np.zeros((n, n_states), dtype=np.int64)
        self.q_initialised = np.zeros((n, n_states), dtype=np.bool_)
        self.episode = np.zeros(n, dtype=np.int64)
        self.ep_step = np.zeros(n, dtype=np.int64)
        self.ep_reward = np.zeros(n)
        self.ep_inter = np.zeros(n, dtype=np.int64)
        longest = int(self.par.episodes.max())
        self.steps_out = np.zeros((n, longest), dtype=np.int64)
        self.reward_out = np.zeros((n, longest))
        self.inter_out = np.zeros((n, longest), dtype=np.int64)
        self._env([s.env_seed for s in streams], mc_starts, longest)
        self.agent_u = np.empty((n, _BLOCK, AGENT_DRAWS))
        self.agent_row = np.full(n, _BLOCK, dtype=np.int64)
        self.user_u = np.empty((n, _BLOCK, USER_DRAWS))
        self.user_row = np.full(n, _BLOCK, dtype=np.int64)
        self.status = np.zeros(n, dtype=np.int64)
        self.rule_obs = np.zeros((n, len(self.schema.features)))
        self.rule_when = np.zeros((n, 2), dtype=np.int64)

    def _users(self, users: list[str | None], n: int, n_states: int, n_actions: int) -> None:
        """The simulated users: ``user_table``'s table and memory, the NumPy engine's too, and
        the condition programs the kernel's reading of the table evaluates."""
        t = user_table(users, self.env_id, persistent=self.par.persistent)
        self.users, self.memory = t, UserMemory.fresh(t, n_states, n_actions)
        # one program set: each rule user's pattern conditions (bit j of its patterns is
        # program pattern_start[k] + j), then the optimal rules, then the limits
        patterns = [c for own in t.conditions for c in own.conditions]
        k = len(patterns)
        every = patterns + [c for c, _ in t.optimal] + list(t.limits)
        programs = compile_programs(every, self.schema.feature_names)
        self.code, self.consts, self.cstart = programs.code, programs.consts, programs.start
        self.stack = np.empty(programs.depth, dtype=np.bool_)
        # runs without a rule user read no bits (the last set is not evaluated)
        sizes = [len(own.conditions) for own in t.conditions[:-1]] + [0]
        self.pattern_start = np.cumsum([0] + sizes).astype(np.int64)
        self.optimal_ids = np.arange(k, k + len(t.optimal), dtype=np.int64)
        self.optimal_actions = np.array([a for _, a in t.optimal], dtype=np.int64)
        self.limit_id = np.where(t.limit >= 0, k + len(t.optimal) + t.limit, -1).astype(np.int64)

    def _env(self, env_seeds: list[int], mc_starts: list[tuple[float, float]], longest: int) -> None:
        """Each run's starts, one per episode, drawn ahead from its env's own generator."""
        from gymnasium.utils import seeding

        n = len(env_seeds)
        rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
        episodes = self.par.episodes
        self.lit = np.zeros((n, 8), dtype=np.bool_)
        self.cos_t = self.sin_t = np.zeros(1)
        self.boxes, self.sensors = np.zeros((0, 4)), np.zeros((0, 3))
        self.car_size, self.dt, self.collision_reward, self.reach = np.zeros(2), 0.0, 0.0, 0.0
        p = mountain_car_physics()
        self.mc = np.array(
            [
                p.force,
                p.gravity,
                p.max_speed,
                p.min_position,
                p.max_position,
                p.goal_position,
                p.goal_velocity,
            ]
        )
        if self.env_id == MOUNTAIN_CAR:
            self.env_kind = self.fk.MC
            self.starts = np.zeros((n, longest, 2))
            for i, (rng, (low, high)) in enumerate(zip(rngs, mc_starts, strict=True)):
                self.starts[i, : episodes[i], 0] = [
                    rng.uniform(low=low, high=high) for _ in range(episodes[i])
                ]
            self.env_state = self.starts[:, 0, :].copy()
            return
        from rdrkit.envs.self_driving_car import SelfDrivingCarEnv

        self.env_kind = self.fk.CAR
        velocity = self.jobs[0][0].car_start_velocity
        env = SelfDrivingCarEnv(start_velocity=None) if velocity == "random" else SelfDrivingCarEnv()
        if not env.terminate_on_collision:  # pragma: no cover - the registered env terminates
            raise RdrValueError("the compiled engine needs terminate_on_collision=True")
        self.starts = np.zeros((n, longest, 4))
        for i, rng in enumerate(rngs):
            for e in range(episodes[i]):  # the order the env draws in: position, then velocity
                x, y = env.draw_position(rng)
                self.starts[i, e, 0], self.starts[i, e, 1] = x, y
                self.starts[i, e, 3] = env.draw_velocity(rng)
        flat = self.starts.reshape(-1, 4)
        limit = math.hypot(*env.size)
        flat[:, 2] = self.fk.start_headings(
            flat[:, 0].copy(), flat[:, 1].copy(), env._cos_array, env._sin_array, env.track._bounds, limit
        )
        self.cos_t, self.sin_t = env._cos_array, env._sin_array
        self.boxes = np.array([(r.x0, r.y0, r.x1, r.y1) for r in env.track.obstacles], dtype=np.float64)
        self.sensors = np.array(
            [(q.forward, q.left, q.radius**2) for q in env.track.sensors], dtype=np.float64
        )
        self.car_size = np.array(env.track.car_size, dtype=np.float64)
        corner = math.hypot(*self.car_size) / 2
        self.reach = (
            max([math.hypot(q.forward, q.left) + q.radius for q in env.track.sensors] + [corner]) + 1.0
        )
        self.dt, self.collision_reward = float(env.dt), float(env.collision_reward)
        self.lit = np.zeros((n, len(env.track.sensors)), dtype=np.bool_)
        self.env_state = self.starts[:, 0, :].copy()
        for i in range(n):
            k = int(self.env_state[i, 2])
            self.fk._car_sense(
                self.env_state[i, 0], self.env_state[i, 1], k, self.cos_t, self.sin_t, self.boxes,
                self.sensors, self.car_size, self.reach, self.lit[i],
            )  # fmt: skip

    def run(self) -> list[RunResults]:
        todo = np.arange(len(self.agent_gen), dtype=np.int64)
        for i in todo:
            self._refill_agent(int(i))
            if self.users.kind[i] in (EVALUATIVE, INFORMATIVE):
                self._refill_user(int(i))
        fk, par, users, mem = self.fk, self.par, self.users, self.memory
        while todo.size:
            fk.advance(
                self.env_kind, todo, par.alpha.astype(np.float64), par.gamma.astype(np.float64),
                par.max_steps.astype(np.int64), par.episodes.astype(np.int64),
                par.retains_action, par.retains_evaluation, self.rdr, self.schedules.epsilon,
                par.epsilon_at.astype(np.int64), self.schedules.reuse, par.reuse_at.astype(np.int64),
                par.per_visit, par.q_init_from_advice, par.retention_bonus.astype(np.float64),
                par.goal_reward.astype(np.float64), *self.disc, self.q, self.retained,
                self.retained_eval, self.table, self.visits, self.q_initialised, self.episode,
                self.ep_step, self.ep_reward, self.ep_inter, self.env_state, self.lit, self.starts,
                self.agent_u, self.agent_row, self.user_u, self.user_row, users.kind,
                users.accuracy, users.availability, users.remembers, self.limit_id,
                mem.advised_state, mem.advised_pair, users.wrong, users.rule_user, users.node,
                users.action, users.chain, mem.handed, mem.last, self.code, self.consts,
                self.cstart, self.stack,
                self.optimal_ids, self.optimal_actions, self.pattern_start, self.mc, self.cos_t, self.sin_t,
                self.boxes, self.sensors, self.car_size, self.reach, self.dt, self.collision_reward,
                self.steps_out, self.reward_out, self.inter_out, self.status, self.rule_obs,
                self.rule_when,
            )  # fmt: skip
            status = self.status[todo]
            for i in todo[status == fk.NEED_AGENT_DRAWS]:
                self._refill_agent(int(i))
            for i in todo[status == fk.NEED_USER_DRAWS]:
                self._refill_user(int(i))
            for i in todo[status == fk.RULE_GIVEN]:
                self._insert_rule(int(i))
            todo = todo[status != fk.FINISHED]
        return self._results()

    def _refill_agent(self, i: int) -> None:
        self.agent_gen[i].random(out=self.agent_u[i])
        self.agent_row[i] = 0

    def _refill_user(self, i: int) -> None:
        self.user_gen[i].random(out=self.user_u[i])
        self.user_row[i] = 0

    def _insert_rule(self, i: int) -> None:
        """Run ``i``'s user handed over a rule on its last step: into its RDR model it goes."""
        name, condition, conclusion = self.users.rule_for(
            int(self.users.rule_user[i]), int(self.memory.last[i])
        )
        episode, step = (int(v) for v in self.rule_when[i])
        prov = Provenance(by=f"sim:{name}", episode=episode, step=step)
        case = self.schema.case_from_observation(self.rule_obs[i])
        self.kbs[i], _ = insert_rule(self.kbs[i], case, condition, conclusion, prov)
        self._set_table(i)

    def _set_table(self, i: int) -> None:
        """Run ``i``'s RDR model as its action per pattern of its user's conditions."""
        # the table depends on the tree's rules only (not on cornerstones or provenance), and
        # runs of one user mostly grow the same trees: build each distinct one once
        k = int(self.users.rule_user[i])
        shape = (k, *((path, node.condition, node.conclusion) for path, node in self.kbs[i].nodes()))
        if shape not in self._tables:
            self._tables[shape] = action_table(self.kbs[i], self.users.conditions[k], self.schema)
        table = self._tables[shape]
        self.table[i, : len(table)] = table

    def _results(self) -> list[RunResults]:
        return results_of(self.jobs, self.steps_out, self.reward_out, self.inter_out)
