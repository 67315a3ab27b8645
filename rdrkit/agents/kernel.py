"""The compiled kernel: ``Trainer.step`` as numba code, one run at a time, in the Trainer's phases.

A run is stepped, drawing from its own generators, until it has done its episodes or its
user hands over a rule (which Python inserts into its RDR model before the run goes on:
``rdrkit.agents.fast``). One step is the Trainer's, phase by phase, with the same float64
operations in the same order:

- ``select``: the intended action; kept advice with the reuse probability, else
  epsilon-greedy (random tie-break); "q-init" raises Q-values here, and "trial" reads the
  arm of the unit of advice that applies (``follow_unit``);
- ``advise``: the user answers (``rdrkit.agents.kernel_users``); a recommendation is
  taken and kept, an evaluation given or replayed;
- ``learn``: the env steps (``env_step``: the envs' one definitions, compiled,
  ``rdrkit.envs.compiled``; a car that restarts after a collision takes its next start) and
  Q-learning updates;
- ``end_episode``: the episode's figures are written and the next start is taken; a
  "trial" run stops (``EPISODE_ENDED``) so that Python judges its units of advice between
  episodes with the Trainer's own code (``rdrkit.agents.trial``).

A run whose car restarts after collisions stops (``STARTS_USED``) when its pool of starts
runs low, for Python to draw more from the env's generator (``rdrkit.agents.kernel_starts``).

Each phase reads a few records (``rdrkit.agents.kernel_records``). Tests hold the result
equal to the reference ``Trainer``, bit for bit, for every agent kind, user and knob.
"""

from __future__ import annotations

import numpy as np

from rdrkit._jit import compiled
from rdrkit.agents.kernel_users import answer, pattern_of
from rdrkit.agents.user_table import EVALUATIVE, NONE, RULES
from rdrkit.agents.users import EVALUATION
from rdrkit.envs.compiled import car_move_c, car_sense_c, mountain_car_move_c, state_index_c

__all__ = ["CAR", "EPISODE_ENDED", "FINISHED", "MC", "RULE_GIVEN", "STARTS_USED", "run"]

MC, CAR = 0, 1
# why a run stopped
FINISHED, RULE_GIVEN, EPISODE_ENDED, STARTS_USED = 0, 1, 2, 3


@compiled
def observe(world, kind, i, f):
    """Run ``i``'s observation into ``f`` (float64 of the float32 observation, as the
    Trainer's case holds it) and its tabular state."""
    state = world.state
    if kind == MC:
        f[0] = np.float64(np.float32(state[i, 0]))
        f[1] = np.float64(np.float32(state[i, 1]))
    else:
        n = world.lit.shape[1]
        for q in range(n):
            f[q] = 1.0 if world.lit[i, q] else 0.0
        f[n] = np.float64(np.float32(state[i, 3]))
    b = world.bins
    return state_index_c(f, b.lows, b.widths, b.top, b.places)


@compiled
def best(q_row):
    """The largest Q-value of a row (``q_row.max()``, which numba runs ~100 times slower)."""
    value = q_row[0]
    for a in range(1, q_row.shape[0]):
        value = max(value, q_row[a])
    return value


@compiled
def greedy(q_row, u, epsilon):
    """``rdrkit.agents.qlearning.epsilon_greedy``: explore with ``u[0] < epsilon`` (action
    ``u[1]``), else the best action, ties broken by ``u[2]``."""
    n = q_row.shape[0]
    if u[0] < epsilon:
        return min(np.int64(u[1] * n), n - 1)
    top = best(q_row)
    ties = 0
    for a in range(n):
        ties += q_row[a] == top
    pick = min(np.int64(u[2] * ties), ties - 1)
    for a in range(n):
        if q_row[a] == top:
            if pick == 0:
                return a
            pick -= 1
    return 0


@compiled
def follow_unit(trials, i, unit):
    """ "trial": the reuse probability of unit ``unit`` in this episode, 1 or 0 by its arm
    (``RuleTrials.follows``: the unit is marked as having applied)."""
    trials.fired[i, unit] = True
    return 1.0 if trials.follow[i, unit] else 0.0


@compiled
def select(par, learnt, progress, trials, i, s, u, pattern):
    """The intended action and the reuse probability ``p`` (``Trainer.step``'s first part)."""
    kept = -1  # the kept advice for this state (-1: none)
    if par.rdr_model[i]:
        kept = learnt.table[i, pattern]
    elif par.retains_action[i]:
        kept = learnt.retained[i, s]
    p = 0.0  # read only to follow kept advice or replay a kept evaluation
    if kept >= 0 or par.retains_evaluation[i]:
        count = learnt.visits[i, s] if par.per_visit[i] else progress.episode[i]
        if par.per_step[i]:
            count = progress.ep_step[i]
        p = par.reuse[par.reuse_at[i] + count]
        if par.trial[i]:  # the arm of the rule that applies (a state-based advisor's: unit 0)
            p = (
                0.0
                if kept < 0
                else follow_unit(trials, i, trials.unit[i, pattern] if par.rdr_model[i] else 0)
            )
    if par.per_visit[i]:  # the visits count only for "per-visit"
        learnt.visits[i, s] += 1
    q_row = learnt.q[i, s]
    if kept >= 0 and par.q_init_from_advice[i] and not learnt.q_initialised[i, s]:
        # the first visit of a state the advice model covers: its advice becomes greedy
        q_row[kept] = best(q_row) + par.retention_bonus[i]
        learnt.q_initialised[i, s] = True
    epsilon = par.epsilon[par.epsilon_at[i] + progress.episode[i]]
    action = greedy(q_row, u, epsilon)
    if kept >= 0 and u[3] < p and (not par.explore_only[i] or u[0] < epsilon):
        action = kept
    return action, p


@compiled
def advise(par, learnt, progress, trials, users, conds, draws, i, f, s, pattern, action, u, p):
    """The user's answer used: (the action taken, the supplementary reward, whether a rule
    was handed over). As ``Trainer.step``'s second part."""
    given, recommended, evaluation, rule_given = answer(users, conds, draws, i, f, s, pattern, action)
    replaces = not users.accumulates[i] or users.erred[i]  # "+accumulate": only wrong advice replaces
    supplementary = 0.0
    if given:
        progress.ep_inter[i] += 1
        if recommended >= 0:
            action = recommended
            if par.retains_action[i] and (replaces or learnt.retained[i, s] < 0):
                learnt.retained[i, s] = recommended
        if users.kind[i] == EVALUATIVE:
            supplementary = evaluation
    if par.retains_evaluation[i]:
        if given:
            if replaces or learnt.retained_eval[i, s, action] == 0:
                learnt.retained_eval[i, s, action] = 1 if evaluation > 0 else (-1 if evaluation < 0 else 0)
        else:
            stored = learnt.retained_eval[i, s, action]
            if stored != 0 and par.trial[i]:  # the replayed evaluations are one unit
                p = follow_unit(trials, i, 0)
            if stored != 0 and u[3] < p:
                supplementary = stored * EVALUATION
    if rule_given:  # what Python needs to insert the rule: the case, episode and step
        for k in range(f.shape[0]):
            progress.rule_obs[i, k] = f[k]
        progress.rule_when[i, 0], progress.rule_when[i, 1] = progress.episode[i], progress.ep_step[i]
    return action, supplementary, rule_given


@compiled
def take_start(world, kind, i):
    """Run ``i``'s env at its next start (the car's sensors read there)."""
    st, k = world.state, world.taken[i] % world.starts.shape[1]
    for q in range(st.shape[1]):
        st[i, q] = world.starts[i, k, q]
    world.taken[i] += 1
    if kind == CAR:
        car_sense_c(st[i, 0], st[i, 1], int(st[i, 2]), world.car, world.lit[i])


@compiled
def env_step(world, kind, par, i, action):
    """Run ``i``'s env after ``action``: (reward, terminated); its state is updated. A car
    that collides ends the episode, or (``world.resets``) restarts at its next start while
    the episode goes on, as the env with ``terminate_on_collision=False``."""
    st = world.state
    if kind == MC:
        st[i, 0], st[i, 1], terminated = mountain_car_move_c(world.mc, st[i, 0], st[i, 1], action)
        return (par.goal_reward[i] if terminated else -1.0), terminated
    g = world.car
    x, y, h, v = car_move_c(st[i, 0], st[i, 1], int(st[i, 2]), st[i, 3], action, g.dt, g.cos, g.sin)
    st[i, 0], st[i, 1], st[i, 2], st[i, 3] = x, y, h, v
    crashed = car_sense_c(x, y, h, g, world.lit[i])
    if crashed and world.resets[i]:
        take_start(world, kind, i)
        return g.collision_reward, False
    return (g.collision_reward if crashed else v), crashed


@compiled
def learn(par, learnt, progress, i, s, action, reward, supplementary, s2, terminated):
    """Q-learning updates (``rdrkit.agents.qlearning.q_update``) on the env's reward plus the
    supplementary reward; the episode's step and reward are counted."""
    current = learnt.q[i, s, action]
    r = reward + supplementary
    target = r if terminated else r + par.gamma[i] * best(learnt.q[i, s2])
    learnt.q[i, s, action] = current + par.alpha[i] * (target - current)
    progress.ep_step[i] += 1
    progress.ep_reward[i] += reward


@compiled
def end_episode(par, progress, world, kind, i):
    """The episode's figures are written; the next episode starts where it was drawn to."""
    e = progress.episode[i]
    progress.steps_out[i, e] = progress.ep_step[i]
    progress.reward_out[i, e] = progress.ep_reward[i]
    progress.inter_out[i, e] = progress.ep_inter[i]
    progress.episode[i] = e + 1
    progress.ep_step[i], progress.ep_reward[i], progress.ep_inter[i] = 0, 0.0, 0
    if e + 1 < par.episodes[i]:
        take_start(world, kind, i)


@compiled
def run(par, learnt, progress, trials, draws, users, conds, world, i, scratch):
    """Run ``i``, step after step, until it stops (``FINISHED``, ``RULE_GIVEN``, for a
    "trial" run ``EPISODE_ENDED``, for a car that restarts ``STARTS_USED``); ``scratch`` is two rows of one observation's features
    (compiled code here allocates nothing).

    One copy of the steps serves both envs (``run_env`` with ``world.kind``), compiled once
    per env's records. A copy per env with ``kind`` a constant saved a test of ``world.kind``
    a step (~3% of Mountain Car's step against the limit loop: 0.681x against 0.661x), but a
    fresh install compiled for 54 s against 34 s (and for 138 s with both copies behind one
    entry point): a new user's first ``reproduce --quick`` is mostly compiling."""
    return run_env(par, learnt, progress, trials, draws, users, conds, world, world.kind, i, scratch)


@compiled
def run_env(par, learnt, progress, trials, draws, users, conds, world, kind, i, scratch):
    """``run`` for the env ``kind`` (``MC`` or ``CAR``, ``world.kind``)."""
    f, f2 = scratch[0], scratch[1]
    fresh = False  # whether f and s hold the run's current observation and state
    s = 0
    # what this run does on every step, looked up once (rdrkit._jit: why calls are kept few)
    rules = par.rdr_model[i] or users.kind[i] == RULES
    advised = users.kind[i] != NONE or par.retains_evaluation[i]
    u = draws.agent_row
    resets = kind == CAR and world.resets[i]
    while progress.episode[i] < par.episodes[i]:
        if resets and world.drawn[i] - world.taken[i] < 2:  # a step takes at most two starts
            return STARTS_USED  # Python draws more; the next call observes the env afresh
        if not fresh:
            s = observe(world, kind, i, f)
        for k in range(u.shape[0]):  # the Trainer's AGENT_DRAWS uniforms, from the same stream
            u[k] = draws.agent.random()
        pattern = pattern_of(users, conds, i, f) if rules else 0
        action, p = select(par, learnt, progress, trials, i, s, u, pattern)
        supplementary, rule_given = 0.0, False
        if advised:
            action, supplementary, rule_given = advise(
                par, learnt, progress, trials, users, conds, draws, i, f, s, pattern, action, u, p
            )
        reward, terminated = env_step(world, kind, par, i, action)  # learn: the env steps, Q updates
        s2 = observe(world, kind, i, f2)
        learn(par, learnt, progress, i, s, action, reward, supplementary, s2, terminated)
        s = s2
        f, f2 = f2, f  # the next step's observation is this one's outcome
        fresh = True
        if terminated or progress.ep_step[i] >= par.max_steps[i]:
            end_episode(par, progress, world, kind, i)
            fresh = False
            if par.trial[i]:  # Python judges the units (after inserting a rule just given)
                return RULE_GIVEN if rule_given else EPISODE_ENDED
        if rule_given:  # Python inserts the rule; the next call observes the env afresh
            return RULE_GIVEN
    return FINISHED
