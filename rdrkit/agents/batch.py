"""``run_batch``/``run_batches``: every run of one or more experiments stepped together.

Runs advance in lockstep, one env step each per iteration; a run whose episode ends starts
its next one at once, and a run that has done all its episodes is dropped from the arrays
once enough have finished, so stragglers do not pay for finished runs.
Q-tables are one array (runs, states, actions). Each run draws from its own streams exactly
what ``Trainer`` draws (``rdrkit.agents.streams``), and every decision below is
``Trainer.step``'s, element-wise, so the arrays equal ``run_reference``'s bit for bit.
Runs of different experiments on the same environment share one batch, each with its own
agent, user, parameters and knobs: per-step costs are a fixed number of array operations,
so a large batch is what makes this fast. Rule insertions are rare (a user gives each rule
once) and go through the same ``insert_rule`` as the reference, one run at a time.

One iteration is four phases of ``_Batch``, each a method read top to bottom: ``select``
(the intended action), ``advise`` (the users answer; advice is taken and kept), ``learn``
(the env steps, Q-learning updates) and ``end_episodes``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rdrkit.agents.batch_env import make_batch_env
from rdrkit.agents.batch_layout import Job, kinds_of, results_of, run_params, sort_key, take
from rdrkit.agents.batch_users import BatchUsers, Responses
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.qlearning import epsilon_greedy_batch, q_update_batch, row_max
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import MOUNTAIN_CAR, ExperimentSpec, RunResults
from rdrkit.agents.streams import AGENT_DRAWS, USER_DRAWS, UniformBlocks, run_streams
from rdrkit.agents.users import EVALUATION
from rdrkit.agents.vectorised import feature_columns
from rdrkit.envs import discretiser, schema_for
from rdrkit.envs.schemas import PAPER_ENV_IDS
from rdrkit.errors import RdrValueError
from rdrkit.kb import Provenance

__all__ = ["run_batch", "run_batches"]

# Drop finished runs from the arrays once they are this fraction of the batch.
_COMPACT_AT = 0.3


def run_batch(spec: ExperimentSpec, runs: Sequence[int]) -> RunResults:
    """Runs ``runs`` of ``spec``, together; row ``i`` equals ``run_reference(spec, runs[i])``."""
    return run_batches([(spec, runs)])[0]


def run_batches(jobs: Sequence[Job]) -> list[RunResults]:
    """Several experiments' runs in shared batches (one per environment); results in job order.

    Runs whose env is built differently (the car's start velocity) get batches of their own.
    """
    out: list[RunResults | None] = [None] * len(jobs)
    for env in dict.fromkeys((spec.env, spec.car_start_velocity) for spec, _ in jobs):
        picked = [i for i, (spec, _) in enumerate(jobs) if (spec.env, spec.car_start_velocity) == env]
        # Other gymnasium envs run on the reference Trainer, run by run (docs/environments.md).
        run = _run_env if env[0] in PAPER_ENV_IDS else _run_reference_jobs
        for i, result in zip(picked, run([jobs[i] for i in picked]), strict=True):
            out[i] = result
    return out  # type: ignore[return-value]  # the loop above fills every slot


def _run_reference_jobs(jobs: Sequence[Job]) -> list[RunResults]:
    from rdrkit.agents.reference import run_reference

    return [RunResults.concat([run_reference(spec, int(r)) for r in runs]) for spec, runs in jobs]


def _run_env(jobs: Sequence[Job]) -> list[RunResults]:
    """The jobs of one env in one batch; runs sorted by kind so that each kind's rows are contiguous."""
    for spec, runs in jobs:
        spec.check_pairing()
        if len(set(runs)) != len(runs):
            raise RdrValueError(f"{spec.name}: run indices must be distinct within an experiment")
    order = sorted(range(len(jobs)), key=lambda i: sort_key(jobs[i][0]))
    batch = _Batch([jobs[i] for i in order])
    batch.run()
    results = batch.results()
    out: list[RunResults] = [results[0]] * len(jobs)
    for position, i in enumerate(order):
        out[i] = results[position]
    return out


@dataclass(frozen=True)
class RunState:
    """What each run has learnt and where it is, one row per run (compacted with the batch).

    ``retained`` is the action kept per state (-1: none; int8, as it is gathered at random);
    ``retained_eval`` the sign of each kept evaluation (0: none; simulated users give
    +-EVALUATION only), ``table`` the RDR model's action per condition pattern, ``visits``
    the visits per state and ``q_initialised`` the states whose Q-values the advice model has
    set; each is None when no run of the batch needs it.
    """

    q: np.ndarray
    retained: np.ndarray
    retained_eval: np.ndarray | None
    table: np.ndarray | None
    visits: np.ndarray | None
    q_initialised: np.ndarray | None
    episode: np.ndarray
    ep_step: np.ndarray
    ep_reward: np.ndarray
    ep_inter: np.ndarray
    active: np.ndarray


@dataclass
class Choice:
    """This step's intended actions and what they were chosen from (one row per run)."""

    u: np.ndarray  # the agent's draws
    p: np.ndarray  # the reuse probability
    base: np.ndarray  # row of each run's state in the flattened Q-tables
    q_rows: np.ndarray  # each run's Q-values in its state
    action: np.ndarray
    cols: dict[str, np.ndarray] | None  # the features, for the users and the RDR model
    rule_patterns: np.ndarray | None  # the rule-advised rows' condition patterns


class _Batch:
    """The runs of one env, sorted by kind; ``run()`` steps them all to the end."""

    def __init__(self, jobs: Sequence[Job]) -> None:
        self.jobs = [(spec, tuple(int(r) for r in runs)) for spec, runs in jobs]
        env_id = jobs[0][0].env
        self.env_id, self.schema, self.disc = env_id, schema_for(env_id), discretiser(env_id)
        streams = [run_streams(spec.seed, r) for spec, runs in self.jobs for r in runs]
        n, n_states, n_actions = len(streams), self.disc.n_states, self.disc.n_actions
        self.par, self.schedules, starts = run_params(self.jobs)
        users_of = [spec.user for spec, runs in self.jobs for _ in runs]
        self.users = None
        if any(u is not None for u in users_of):
            self.users = BatchUsers(
                users_of,
                env_id,
                persistent=self.par.persistent,
                n_states=n_states,
                blocks=UniformBlocks([s.user for s in streams], USER_DRAWS),
            )
        rdr = [agent_kind(spec.agent).rdr_model for spec, runs in self.jobs for _ in runs]
        self.kbs = {
            row: initial_kb(env_id) for row, has_model in enumerate(rdr) if has_model
        }  # by output row
        table = None
        if self.kbs:  # each run's untaught tree over its user's patterns (the same per user)
            assert self.users is not None
            users = self.users
            table = np.full((n, users.table.node.shape[1]), -1, dtype=np.int8)
            first: dict[int, np.ndarray] = {}
            for row in self.kbs:
                k = int(users.table.rule_user[row])
                if k not in first:
                    first[k] = users.action_table(initial_kb(env_id), row)
                table[row] = first[k]
        q_init = np.array([spec.q_init for spec, runs in self.jobs for _ in runs])
        self.state = RunState(
            q=np.broadcast_to(q_init[:, None, None], (n, n_states, n_actions)).copy(),
            retained=np.full((n, n_states), -1, dtype=np.int8),
            retained_eval=np.zeros((n, n_states, n_actions), dtype=np.int8)
            if self.par.retains_evaluation.any()
            else None,
            table=table,
            visits=np.zeros((n, n_states), dtype=np.int64) if self.par.per_visit.any() else None,
            q_initialised=np.zeros((n, n_states), dtype=bool) if self.par.q_init_from_advice.any() else None,
            episode=np.zeros(n, dtype=np.int64),
            ep_step=np.zeros(n, dtype=np.int64),
            ep_reward=np.zeros(n),
            ep_inter=np.zeros(n, dtype=np.int64),
            active=np.ones(n, dtype=bool),
        )
        self.agent_draws = UniformBlocks([s.agent for s in streams], AGENT_DRAWS)
        self.env = make_batch_env(
            env_id,
            [s.env_seed for s in streams],
            self.par.max_steps,
            mc_starts=starts,
            car_start_velocity=self.jobs[0][0].car_start_velocity,
        )
        longest = int(self.par.episodes.max())
        self.steps_out = np.zeros((n, longest), dtype=np.int64)
        self.reward_out = np.zeros((n, longest))
        self.inter_out = np.zeros((n, longest), dtype=np.int64)
        self.kinds = kinds_of(self.par.rank)
        self.obs = self.env.reset().astype(np.float64)  # exact: what the reference's Case holds
        self.s = self.disc.index(self.obs)

    def run(self) -> None:
        while True:
            choice = self.select()
            supplementary = self.advise(choice)
            done = self.learn(choice, supplementary)
            if done.any():
                self.end_episodes(done)
            n_active = int(self.state.active.sum())
            if n_active == 0:
                break
            if len(self.s) - n_active >= _COMPACT_AT * len(self.s):
                self.compact()
        self.env.close()

    def select(self) -> Choice:
        """The intended actions: kept advice with the reuse probability, else epsilon-greedy."""
        st, par, kinds = self.state, self.par, self.kinds
        n_states, n_actions = self.disc.n_states, self.disc.n_actions
        idx = np.arange(len(self.s))
        base = idx * n_states + self.s
        u = self.agent_draws.next()
        count = st.episode
        if st.visits is not None:  # per-visit retention counts the state's earlier visits
            flat_visits = st.visits.ravel()
            count = np.where(par.per_visit, flat_visits[base], st.episode)
            flat_visits[base[st.active]] += 1
        p = self.schedules.reuse[par.reuse_at + count]
        q = st.q.reshape(-1, n_actions)  # row run * n_states + state
        q_rows = q[base]
        inf, rules = kinds.informative, kinds.rules
        advice = np.full(len(idx), -1, dtype=np.int64)
        if inf.start != inf.stop:  # retained actions
            advice[inf] = st.retained.ravel()[base[inf]]
        cols = feature_columns(self.schema, self.obs) if self.users is not None else None
        rule_patterns = None
        if rules.start != rules.stop:  # the RDR model's advice
            assert cols is not None and st.table is not None
            assert self.users is not None
            rule_patterns = self.users.patterns(cols, rules)
            advice[rules] = st.table[rules].ravel()[
                np.arange(rules.stop - rules.start) * st.table.shape[1] + rule_patterns
            ]
        if st.q_initialised is not None:  # "q-init": a covered state's first visit makes its advice greedy
            flat_init = st.q_initialised.ravel()
            first = np.flatnonzero(par.q_init_from_advice & (advice >= 0) & ~flat_init[base])
            if first.size:
                raised = row_max(q_rows[first]) + par.retention_bonus[first]
                q_rows[first, advice[first]] = raised
                q[base[first], advice[first]] = raised
                flat_init[base[first]] = True
        eps = self.schedules.epsilon[par.epsilon_at + st.episode]
        action, _ = epsilon_greedy_batch(q_rows, u, eps)
        for rows in (inf, rules):  # kept advice, reused with the PPR probability
            if rows.start != rows.stop:
                action[rows] = np.where(
                    (advice[rows] >= 0) & (u[rows, 3] < p[rows]), advice[rows], action[rows]
                )
        return Choice(u, p, base, q_rows, action, cols, rule_patterns)

    def advise(self, c: Choice) -> np.ndarray | float:
        """The users answer; advice is taken, kept, or inserted. The supplementary rewards."""
        if self.users is None:
            return 0.0
        st, kinds, n_actions = self.state, self.kinds, self.disc.n_actions
        assert c.cols is not None  # choose() makes the columns whenever there are users
        resp: Responses = self.users.respond(c.cols, c.rule_patterns, c.base, c.action, st.active, kinds)
        given = resp.given
        st.ep_inter[...] += given
        for r in np.flatnonzero(resp.rule):
            self._insert_rule(int(r))
        inf, rules, ev, pe = kinds.informative, kinds.rules, kinds.evaluative, kinds.persistent_evaluative
        for rows in (inf, rules):  # a recommendation is taken on the step it is given
            told = given[rows] & (resp.action[rows] >= 0)
            c.action[rows] = np.where(told, resp.action[rows], c.action[rows])
        if inf.start != inf.stop:
            keep = given[inf] & self.par.retains_action[inf] & (resp.action[inf] >= 0)
            st.retained.ravel()[c.base[inf][keep]] = resp.action[inf][keep]
        supplementary: np.ndarray | float = 0.0
        if ev.start != ev.stop:
            supplementary = np.zeros(len(self.s))
            supplementary[ev] = np.where(given[ev], resp.evaluation[ev], 0.0)
        if pe.start != pe.stop:  # retain evaluations; replay them with the PPR probability
            assert st.retained_eval is not None and isinstance(supplementary, np.ndarray)
            flat = c.base[pe] * n_actions + c.action[pe]
            now = given[pe]
            signs = st.retained_eval.ravel()
            signs[flat[now]] = np.sign(resp.evaluation[pe][now])
            stored = signs[flat]
            replay = ~now & (stored != 0) & (c.u[pe, 3] < c.p[pe])
            supplementary[pe] = np.where(replay, stored * EVALUATION, supplementary[pe])
        return supplementary

    def learn(self, c: Choice, supplementary: np.ndarray | float) -> np.ndarray:
        """The env steps; Q-learning updates. Which runs' episodes end."""
        st, par, n_states = self.state, self.par, self.disc.n_states
        obs2, reward, terminated, truncated = self.env.step(c.action)
        if self.env_id == MOUNTAIN_CAR:
            reward = np.where(terminated, par.goal_reward, reward)  # the goal step's reward
        self.obs = obs2.astype(np.float64)
        s2 = self.disc.index(self.obs)
        q = st.q.reshape(-1, self.disc.n_actions)
        idx = np.arange(len(s2))
        q_update_batch(
            q,
            c.base,
            c.action,
            reward + supplementary,
            idx * n_states + s2,
            terminated,
            par.alpha,
            par.gamma,
            c.q_rows[idx, c.action],
        )
        self.s = s2
        st.ep_step[...] += 1
        st.ep_reward[...] += reward
        return terminated | truncated | (st.ep_step >= par.max_steps)

    def end_episodes(self, done: np.ndarray) -> None:
        """Record the episodes that ended, and start the next ones."""
        st, par = self.state, self.par
        finished = done & st.active
        rows, eps = par.row[finished], st.episode[finished]
        self.steps_out[rows, eps] = st.ep_step[finished]
        self.reward_out[rows, eps] = st.ep_reward[finished]
        self.inter_out[rows, eps] = st.ep_inter[finished]
        st.episode[finished] += 1
        st.active[...] &= st.episode < par.episodes
        st.ep_step[done] = 0
        st.ep_reward[done] = 0.0
        st.ep_inter[done] = 0
        self.obs = self.env.reset_done(self.obs, done).astype(np.float64)
        self.s = self.disc.index(self.obs)

    def compact(self) -> None:
        """Drop the finished runs from every array."""
        keep = self.state.active
        self.state = take(self.state, keep)  # type: ignore[assignment]  # take() returns the dataclass it is given
        self.par = take(self.par, keep)  # type: ignore[assignment]  # take() returns the dataclass it is given
        self.obs, self.s = self.obs[keep], self.s[keep]
        self.kinds = kinds_of(self.par.rank)
        self.env.compact(keep)
        self.agent_draws.compact(keep)
        if self.users is not None:
            self.users.compact(keep)

    def results(self) -> list[RunResults]:
        return results_of(self.jobs, self.steps_out, self.reward_out, self.inter_out)

    def _insert_rule(self, r: int) -> None:
        """Run ``r`` (a position in the batch) takes the rule its user hands over."""
        st = self.state
        assert self.users is not None and st.table is not None
        name, condition, conclusion = self.users.rule_for(r)
        row = int(self.par.row[r])
        prov = Provenance(by=f"sim:{name}", episode=int(st.episode[r]), step=int(st.ep_step[r]))
        case = self.schema.case_from_observation(self.obs[r])
        self.kbs[row], _ = insert_rule(self.kbs[row], case, condition, conclusion, prov)
        st.table[r] = self.users.action_table(self.kbs[row], r)
