"""``run_batch``: every run of an experiment stepped together with NumPy.

Runs advance in lockstep, one env step each per iteration; a run whose episode ends starts
its next one at once, and a run that has done all its episodes idles until the slowest is
done. Q-tables are one array (runs, states, actions). Each run draws from its own streams
exactly what ``Trainer`` draws (``rdrkit.agents.streams``), and every decision below is
``Trainer.step``'s, element-wise, so the arrays equal ``run_reference``'s bit for bit.
Rule insertions are rare (a user gives each rule once) and go through the same
``insert_rule`` as the reference, one run at a time.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.conditions import Truth
from rdrkit.envs import discretiser, schema_for
from rdrkit.kb import KnowledgeBase, Provenance

from rdrkit.agents.batch_env import make_batch_env
from rdrkit.agents.batch_users import BatchRuleUsers, BatchSimulatedUsers, Responses
from rdrkit.agents.ppr import ppr_schedule
from rdrkit.agents.qlearning import epsilon_greedy_batch, q_update_batch
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import ExperimentSpec, RunResults
from rdrkit.agents.streams import AGENT_DRAWS, USER_DRAWS, UniformBlocks, run_streams
from rdrkit.agents.trainer import PERSISTENT
from rdrkit.agents.users import load_user_kb, user_profile
from rdrkit.agents.vectorised import ConditionSet, feature_columns, tree_table

__all__ = ["run_batch"]

_RETAINS_ACTIONS = ("pi", "pi-noppr", "state")


class _RdrModels:
    """The RDR agents' trees (real ``KnowledgeBase``s) and, per run, its pattern -> action table."""

    def __init__(self, env_id: str, conditions: ConditionSet, n_runs: int) -> None:
        self.schema = schema_for(env_id)
        self.conditions = conditions
        self.kbs = [initial_kb(env_id)] * n_runs
        self.table = np.stack([self._table(kb) for kb in self.kbs])

    def _table(self, kb: KnowledgeBase) -> np.ndarray:
        _, conclusions = tree_table(kb, self.conditions)
        return np.array(
            [-1 if c is None or c == kb.no_advice else self.schema.action_of(c) for c in conclusions], dtype=np.int64
        )

    def insert(self, run: int, case, condition, conclusion, provenance: Provenance) -> None:
        self.kbs[run], _ = insert_rule(self.kbs[run], case, condition, conclusion, provenance)
        self.table[run] = self._table(self.kbs[run])


def run_batch(spec: ExperimentSpec, runs: Sequence[int]) -> RunResults:
    """Runs ``runs`` of ``spec``, together; row ``i`` equals ``run_reference(spec, runs[i])``."""
    runs = tuple(int(r) for r in runs)
    n, episodes, agent = len(runs), spec.episodes, spec.agent
    params = spec.resolved()
    schema, disc = schema_for(spec.env), discretiser(spec.env)
    streams = [run_streams(spec.seed, r) for r in runs]
    agent_draws = UniformBlocks([s.agent for s in streams], AGENT_DRAWS)
    env = make_batch_env(spec.env, [s.env_seed for s in streams], params.max_steps)

    ppr = np.ones(episodes) if agent == "pi-noppr" else ppr_schedule(episodes, spec.ppr_initial, spec.ppr_decay, spec.ppr_schedule)
    ppr = np.append(ppr, 0.0)  # finished runs look up episode == episodes
    q = np.zeros((n, disc.n_states, disc.n_actions))
    retained = np.full((n, disc.n_states), -1, dtype=np.int64)
    retained_eval = np.full(q.shape, np.nan)

    users: BatchSimulatedUsers | BatchRuleUsers | None = None
    conditions = ConditionSet([Truth(True)])
    models: _RdrModels | None = None
    if spec.user is not None and spec.user.startswith("rules:"):
        kb_name = spec.user[len("rules:"):]
        users = BatchRuleUsers(load_user_kb(kb_name), spec.env, conditions, n, kb_name.upper().replace("_", "-"))
    elif spec.user is not None:
        users = BatchSimulatedUsers(
            user_profile(spec.user, spec.env),
            spec.env,
            persistent=agent in PERSISTENT,
            blocks=UniformBlocks([s.user for s in streams], USER_DRAWS),
            n_runs=n,
            n_states=disc.n_states,
        )
    if agent == "rdr":
        models = _RdrModels(spec.env, conditions, n)

    steps_out = np.zeros((n, episodes), dtype=np.int64)
    reward_out = np.zeros((n, episodes))
    inter_out = np.zeros((n, episodes), dtype=np.int64)
    episode = np.zeros(n, dtype=np.int64)
    ep_step = np.zeros(n, dtype=np.int64)
    ep_reward = np.zeros(n)
    ep_inter = np.zeros(n, dtype=np.int64)
    active = np.ones(n, dtype=bool)
    idx = np.arange(n)

    obs = env.reset()
    s = disc.index(obs)
    while active.any():
        u = agent_draws.next()
        p = ppr[episode]
        needs_cols = users is not None or models is not None
        cols = feature_columns(schema, obs) if needs_cols else None
        patterns = conditions.patterns(cols, n) if models is not None or isinstance(users, BatchRuleUsers) else None
        if models is not None:
            advice = models.table[idx, patterns]
        elif agent in _RETAINS_ACTIONS:
            advice = retained[idx, s]
        else:
            advice = None
        action, _ = epsilon_greedy_batch(q[idx, s], u, params.epsilon)
        if advice is not None:
            action = np.where((advice >= 0) & (u[:, 3] < p), advice, action)
        supplementary = np.zeros(n)
        if users is not None:
            if isinstance(users, BatchRuleUsers):
                resp = users.respond(patterns, action, active)
            else:
                resp = users.respond(cols, s, action)
            given = resp.given & active
            ep_inter += given
            if models is not None and isinstance(users, BatchRuleUsers):
                for r in np.flatnonzero(given):
                    _, condition, conclusion = users.rule_for(patterns, r)
                    case = schema.case_from_observation(obs[r])
                    prov = Provenance(by=users.name, episode=int(episode[r]), step=int(ep_step[r]))
                    models.insert(r, case, condition, conclusion, prov)
            action, supplementary = _apply(agent, resp, given, action, s, idx, retained, retained_eval, u, p)
        obs2, reward, terminated, truncated = env.step(action)
        s2 = disc.index(obs2)
        q_update_batch(q, s, action, reward + supplementary, s2, terminated, params.alpha, params.gamma)
        ep_step += 1
        ep_reward += reward
        done = terminated | truncated | (ep_step >= params.max_steps)
        finished = done & active
        if finished.any():
            rows, cols_ = idx[finished], episode[finished]
            steps_out[rows, cols_] = ep_step[finished]
            reward_out[rows, cols_] = ep_reward[finished]
            inter_out[rows, cols_] = ep_inter[finished]
            episode[finished] += 1
            active &= episode < episodes
        if done.any():
            ep_step[done] = 0
            ep_reward[done] = 0.0
            ep_inter[done] = 0
            obs2 = env.reset_done(obs2, done)
            s2 = disc.index(obs2)
        obs, s = obs2, s2
    env.close()
    return RunResults(runs, steps_out, reward_out, inter_out)


def _apply(agent, resp: Responses, given, action, s, idx, retained, retained_eval, u, p):
    """The user's responses applied as ``Trainer.step`` applies one: (actions, supplementary rewards)."""
    if agent in ("npe", "pe"):
        supplementary = np.where(given, resp.evaluation, 0.0)
        if agent == "pe":
            retained_eval[idx[given], s[given], action[given]] = resp.evaluation[given]
            stored = retained_eval[idx, s, action]
            replay = ~given & ~np.isnan(stored) & (u[:, 3] < p)
            supplementary = np.where(replay, stored, supplementary)
        return action, supplementary
    recommended = given & (resp.action >= 0)
    if agent in _RETAINS_ACTIONS:
        retained[idx[recommended], s[recommended]] = resp.action[recommended]
    return np.where(recommended, resp.action, action), np.zeros(len(action))
