"""``run_batch``/``run_batches``: every run of one or more experiments stepped together.

Runs advance in lockstep, one env step each per iteration; a run whose episode ends starts
its next one at once, and a run that has done all its episodes is dropped from the arrays
once enough have finished, so stragglers do not pay for finished runs.
Q-tables are one array (runs, states, actions). Each run draws from its own streams exactly
what ``Trainer`` draws (``rdrkit.agents.streams``), and every decision below is
``Trainer.step``'s, element-wise, so the arrays equal ``run_reference``'s bit for bit.
Runs of different experiments on the same environment share one batch, each with its own
agent, user and parameters: per-step costs are a fixed number of array operations, so a
large batch is what makes this fast. Rule insertions are rare (a user gives each rule once)
and go through the same ``insert_rule`` as the reference, one run at a time.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_env import make_batch_env
from rdrkit.agents.batch_layout import Job, kinds_of, per_run, sort_key
from rdrkit.agents.batch_users import BatchUsers
from rdrkit.agents.qlearning import epsilon_greedy_batch, q_update_batch
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import ExperimentSpec, RunResults
from rdrkit.agents.streams import AGENT_DRAWS, USER_DRAWS, UniformBlocks, run_streams
from rdrkit.agents.users import EVALUATION
from rdrkit.agents.vectorised import ConditionSet, action_table, feature_columns
from rdrkit.conditions import Truth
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
    """Several experiments' runs in shared batches (one per environment); results in job order."""
    out: list[RunResults | None] = [None] * len(jobs)
    for env in dict.fromkeys(spec.env for spec, _ in jobs):
        picked = [i for i, (spec, _) in enumerate(jobs) if spec.env == env]
        # Other gymnasium envs run on the reference Trainer, run by run (docs/environments.md).
        run = _run_env if env in PAPER_ENV_IDS else _run_reference_jobs
        for i, result in zip(picked, run([jobs[i] for i in picked]), strict=False):
            out[i] = result
    return out  # type: ignore[return-value]


def _run_reference_jobs(jobs: Sequence[Job]) -> list[RunResults]:
    from rdrkit.agents.reference import run_reference

    return [RunResults.concat([run_reference(spec, int(r)) for r in runs]) for spec, runs in jobs]


def _run_env(jobs: Sequence[Job]) -> list[RunResults]:
    """The jobs of one env in one batch; runs sorted by kind so that each kind's rows are contiguous."""
    for spec, _ in jobs:
        spec.check_pairing()
    order = sorted(range(len(jobs)), key=lambda i: sort_key(jobs[i][0]))
    results = _run_sorted([jobs[i] for i in order])
    out: list[RunResults] = [results[0]] * len(jobs)
    for position, i in enumerate(order):
        out[i] = results[position]
    return out


def _run_sorted(jobs: Sequence[Job]) -> list[RunResults]:
    env_id = jobs[0][0].env
    job_runs = [tuple(int(r) for r in runs) for _, runs in jobs]
    if any(len(set(r)) != len(r) for r in job_runs):
        raise RdrValueError("run indices must be distinct within an experiment")
    schema, disc = schema_for(env_id), discretiser(env_id)
    state_index = disc.index
    streams = [
        run_streams(spec.seed, r) for (spec, _), runs in zip(jobs, job_runs, strict=False) for r in runs
    ]
    n = len(streams)
    par = per_run(jobs)
    par["row"] = np.arange(n)
    users_of = [spec.user for (spec, _), runs in zip(jobs, job_runs, strict=False) for _ in runs]

    conditions = ConditionSet([Truth(True)], schema.feature_names)
    users = None
    if any(u is not None for u in users_of):
        users = BatchUsers(
            users_of,
            env_id,
            persistent=par["persistent"],
            conditions=conditions,
            n_states=disc.n_states,
            blocks=UniformBlocks([s.user for s in streams], USER_DRAWS),
        )
    rdr_runs = np.flatnonzero(par["rdr"])
    kbs = {int(r): initial_kb(env_id) for r in rdr_runs}
    any_rdr = bool(kbs)
    table = None
    if any_rdr:
        start = action_table(initial_kb(env_id), conditions, schema)
        table = np.tile(start, (n, 1))
    agent_draws = UniformBlocks([s.agent for s in streams], AGENT_DRAWS)
    env = make_batch_env(env_id, [s.env_seed for s in streams], par["max_steps"])

    longest = int(par["episodes"].max())
    steps_out = np.zeros((n, longest), dtype=np.int64)
    reward_out = np.zeros((n, longest))
    inter_out = np.zeros((n, longest), dtype=np.int64)
    state = {
        "q": np.zeros((n, disc.n_states, disc.n_actions)),
        "retained": np.full((n, disc.n_states), -1, dtype=np.int8),  # small: gathered at random
        "episode": np.zeros(n, dtype=np.int64),
        "ep_step": np.zeros(n, dtype=np.int64),
        "ep_reward": np.zeros(n),
        "ep_inter": np.zeros(n, dtype=np.int64),
    }
    if par["pe"].any():
        # the sign of each retained evaluation (0: none); simulated users give +-EVALUATION only
        state["retained_eval"] = np.zeros((n, disc.n_states, disc.n_actions), dtype=np.int8)
    if table is not None:
        state["table"] = table
    state.update(par)

    n_states, n_actions = disc.n_states, disc.n_actions
    ppr_width, n_patterns = par["ppr"].shape[1], 1 << len(conditions.conditions)
    obs = env.reset().astype(np.float64)  # exact: what the reference's Case holds
    s = state_index(obs)
    active = np.ones(n, dtype=bool)
    n_active = n
    kinds = kinds_of(par["rank"])
    while True:
        st = state
        episode, idx = st["episode"], np.arange(len(s))
        q = st["q"].reshape(-1, n_actions)  # row run * n_states + state
        base = idx * n_states + s
        u = agent_draws.next()
        p = st["ppr"].ravel()[idx * ppr_width + episode]
        q_rows = q[base]
        action, _ = epsilon_greedy_batch(q_rows, u, st["epsilon"])
        inf, rules, ev, pe = kinds.informative, kinds.rules, kinds.evaluative, kinds.persistent_evaluative
        if inf.start != inf.stop:  # retained advice, reused with the PPR probability
            advice = st["retained"].ravel()[base[inf]]
            action[inf] = np.where((advice >= 0) & (u[inf, 3] < p[inf]), advice, action[inf])
        cols = feature_columns(schema, obs) if users is not None else None
        rule_patterns = None
        if rules.start != rules.stop:  # the RDR model's advice, with the PPR probability
            rule_patterns = conditions.patterns(
                {k: v[rules] for k, v in cols.items()}, rules.stop - rules.start
            )
            advice = st["table"][rules].ravel()[
                np.arange(rules.stop - rules.start) * n_patterns + rule_patterns
            ]
            action[rules] = np.where((advice >= 0) & (u[rules, 3] < p[rules]), advice, action[rules])
        supplementary = 0.0
        if users is not None:
            resp = users.respond(cols, rule_patterns, base, action, active, kinds)
            given = resp.given
            st["ep_inter"] += given
            for r in np.flatnonzero(resp.rule):
                name, condition, conclusion = users.rule_for(r)
                row = int(st["row"][r])
                prov = Provenance(by=f"sim:{name}", episode=int(episode[r]), step=int(st["ep_step"][r]))
                kbs[row], _ = insert_rule(
                    kbs[row], schema.case_from_observation(obs[r]), condition, conclusion, prov
                )
                st["table"][r] = action_table(kbs[row], conditions, schema)
            for rows in (inf, rules):  # a recommendation is taken on the step it is given
                told = given[rows] & (resp.action[rows] >= 0)
                action[rows] = np.where(told, resp.action[rows], action[rows])
            if inf.start != inf.stop:
                keep = given[inf] & st["retains"][inf] & (resp.action[inf] >= 0)
                st["retained"].ravel()[base[inf][keep]] = resp.action[inf][keep]
            if ev.start != ev.stop:
                supplementary = np.zeros(len(s))
                supplementary[ev] = np.where(given[ev], resp.evaluation[ev], 0.0)
            if pe.start != pe.stop:  # retain evaluations; replay them with the PPR probability
                flat = base[pe] * n_actions + action[pe]
                now = given[pe]
                signs = st["retained_eval"].ravel()
                signs[flat[now]] = np.sign(resp.evaluation[pe][now])
                stored = signs[flat]
                replay = ~now & (stored != 0) & (u[pe, 3] < p[pe])
                supplementary[pe] = np.where(replay, stored * EVALUATION, supplementary[pe])
        obs2, reward, terminated, truncated = env.step(action)
        obs2 = obs2.astype(np.float64)
        s2 = state_index(obs2)
        q_update_batch(
            q,
            base,
            action,
            reward + supplementary,
            idx * n_states + s2,
            terminated,
            st["alpha"],
            st["gamma"],
            q_rows[idx, action],
        )
        st["ep_step"] += 1
        st["ep_reward"] += reward
        done = terminated | truncated | (st["ep_step"] >= st["max_steps"])
        if done.any():
            finished = done & active
            rows, eps = st["row"][finished], episode[finished]
            steps_out[rows, eps] = st["ep_step"][finished]
            reward_out[rows, eps] = st["ep_reward"][finished]
            inter_out[rows, eps] = st["ep_inter"][finished]
            episode[finished] += 1
            active &= episode < st["episodes"]
            n_active = int(active.sum())
            st["ep_step"][done] = 0
            st["ep_reward"][done] = 0.0
            st["ep_inter"][done] = 0
            obs2 = env.reset_done(obs2, done).astype(np.float64)
            s2 = state_index(obs2)
        obs, s = obs2, s2
        if n_active == 0:
            break
        if len(active) - n_active >= _COMPACT_AT * len(active):
            keep = active
            state = {k: v[keep] for k, v in st.items()}
            obs, s, active = obs[keep], s[keep], active[keep]
            kinds = kinds_of(state["rank"])
            env.compact(keep)
            agent_draws.compact(keep)
            if users is not None:
                users.compact(keep)
    env.close()
    results, start = [], 0
    for (spec, _), runs in zip(jobs, job_runs, strict=False):
        rows = slice(start, start + len(runs))
        start += len(runs)
        e = spec.episodes
        results.append(
            RunResults(
                runs, steps_out[rows, :e].copy(), reward_out[rows, :e].copy(), inter_out[rows, :e].copy()
            )
        )
    return results
