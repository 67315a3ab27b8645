"""The limit: the least a Mountain Car learning step can cost, as one hand-written numba loop.

Written for this benchmark, importing nothing of rdrkit: tabular Q-learning on gymnasium's
Mountain Car (its constants and order of float64 operations), the float32 observation cut
into 20 x 20 bins, epsilon-greedy with a random tie-break, the Q update, and the same random
draws as rdrkit (the run's three streams from ``SeedSequence(seed, spawn_key=(run,))``:
four agent uniforms a step, drawn inside the loop from the run's own generator; the env's
starts from gymnasium's seeding of the env seed). So it must give rdrkit's step counts, run
for run, and ``bench_learning.py`` checks that it does before it times anything.

Two loops: ``uql`` (no advice: rdrkit's UQL) and ``rdr_full`` (rdrkit's MCRDR-FULL: an RDR
agent advised by the MC-FULL rule user, "push in the direction of motion", with PPR). In
``rdr_full`` the user's rule and the rules the agent was handed are evaluated on the
observation at every step, as plain comparisons: what advice costs a loop that knows its
rules when it is compiled.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

__all__ = ["rdr_full", "run_streams", "uql"]

# gymnasium's MountainCarEnv constants
FORCE, GRAVITY, MAX_SPEED = 0.001, 0.0025, 0.07
MIN_POSITION, MAX_POSITION, GOAL_POSITION = -1.2, 0.6, 0.5
LOW = (-1.2, -0.07)
WIDTH = ((0.6 - -1.2) / 20, (0.07 - -0.07) / 20)
ALPHA, GAMMA, EPSILON, CAP = 0.25, 0.9, 0.1, 1000


def run_streams(seed: int, run: int) -> tuple[np.random.Generator, np.random.Generator]:
    """(the agent's generator, the env's) of run ``run``: rdrkit's derivation, written out."""
    agent, _user, env = np.random.SeedSequence(entropy=seed, spawn_key=(run,)).spawn(3)
    env_seed = int(env.generate_state(1, np.uint32)[0])
    # gymnasium's seeding.np_random(env_seed): PCG64 over SeedSequence(env_seed)
    return np.random.Generator(np.random.PCG64(agent)), np.random.Generator(np.random.PCG64(env_seed))


@nb.njit(cache=True)
def _state(position, velocity):
    p = np.float64(np.float32(position))
    v = np.float64(np.float32(velocity))
    b0 = min(max(math.floor((p - LOW[0]) / WIDTH[0]), 0), 19)
    b1 = min(max(math.floor((v - LOW[1]) / WIDTH[1]), 0), 19)
    return b0 * 20 + b1, v


@nb.njit(cache=True)
def _greedy(q, s, u0, u1, u2):
    if u0 < EPSILON:
        return min(np.int64(u1 * 3), 2)
    best = max(q[s, 0], max(q[s, 1], q[s, 2]))
    ties = (q[s, 0] == best) + (q[s, 1] == best) + (q[s, 2] == best)
    pick = min(np.int64(u2 * ties), ties - 1)
    for a in range(3):
        if q[s, a] == best:
            if pick == 0:
                return a
            pick -= 1
    return 0


@nb.njit(cache=True)
def _move(position, velocity, action):
    velocity = velocity + ((action - 1) * FORCE + math.cos(3 * position) * (-GRAVITY))
    velocity = min(max(velocity, -MAX_SPEED), MAX_SPEED)
    position = min(max(position + velocity, MIN_POSITION), MAX_POSITION)
    if position == MIN_POSITION and velocity < 0:
        velocity = 0.0
    return position, velocity, position >= GOAL_POSITION and velocity >= 0.0


@nb.njit(cache=True)
def _learn(q, s, a, r, s2, terminated):
    target = r if terminated else r + GAMMA * max(q[s2, 0], max(q[s2, 1], q[s2, 2]))
    q[s, a] = q[s, a] + ALPHA * (target - q[s, a])


@nb.njit(cache=True)
def uql(agent, env, episodes, steps_out):
    """Unassisted Q-learning for ``episodes`` episodes; each episode's steps into ``steps_out``."""
    q = np.zeros((400, 3))
    for e in range(episodes):
        position, velocity = -0.6 + (-0.4 - -0.6) * env.random(), 0.0  # gymnasium's uniform start
        s, _ = _state(position, velocity)
        t = 0
        while t < CAP:
            u0, u1, u2, _u3 = agent.random(), agent.random(), agent.random(), agent.random()
            a = _greedy(q, s, u0, u1, u2)
            position, velocity, terminated = _move(position, velocity, a)
            s2, _ = _state(position, velocity)
            _learn(q, s, a, -1.0, s2, terminated)
            s, t = s2, t + 1
            if terminated:
                break
        steps_out[e] = t


@nb.njit(cache=True)
def rdr_full(agent, env, episodes, steps_out, interactions_out):
    """The RDR agent with the MC-FULL rule user: PPR 0.8 x 0.95^episode on the agent's rules.

    The user's tree: GO RIGHT (2) when ``velocity > 0``, else GO LEFT (0) (its rule
    ``velocity <= 0``); it hands each rule over once, when its action differs from the
    agent's; the agent's tree then advises that rule's action where it holds.
    """
    q = np.zeros((400, 3))
    handed_right = handed_left = False
    for e in range(episodes):
        p = 0.8 * (1.0 - 0.05) ** e
        position, velocity = -0.6 + (-0.4 - -0.6) * env.random(), 0.0
        s, v = _state(position, velocity)
        t = given = 0
        while t < CAP:
            u0, u1, u2, u3 = agent.random(), agent.random(), agent.random(), agent.random()
            kept = -1  # the agent's tree
            if handed_right and v > 0:
                kept = 2
            elif handed_left and v <= 0:
                kept = 0
            a = _greedy(q, s, u0, u1, u2)
            if kept >= 0 and u3 < p:
                a = kept
            told = 2 if v > 0 else 0  # the user's tree
            if told != a and not (handed_right if told == 2 else handed_left):
                if told == 2:
                    handed_right = True
                else:
                    handed_left = True
                a, given = told, given + 1
            position, velocity, terminated = _move(position, velocity, a)
            s2, v = _state(position, velocity)
            _learn(q, s, a, -1.0, s2, terminated)
            s, t = s2, t + 1
            if terminated:
                break
        steps_out[e], interactions_out[e] = t, given
