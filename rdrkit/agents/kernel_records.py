"""The compiled kernel's records: a batch of runs as a few named tuples of arrays.

The kernel's phases (``rdrkit.agents.kernel``) each take the records they read, not dozens
of positional arrays. A record is a ``NamedTuple`` because numba passes one to compiled
code as a plain struct of its fields (no boxing, no lookup: reading ``par.alpha[i]`` costs
what reading a positional ``alpha[i]`` did); a structured NumPy array would need one dtype
for fields of every shape. Row ``i`` of every per-run field is run ``i`` of the batch.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from rdrkit.envs.car_physics import CarGeometry
from rdrkit.envs.mountain_car_physics import MountainCarPhysics

__all__ = ["Bins", "Conditions", "Draws", "Learnt", "Params", "Progress", "Trials", "Users", "World"]


class Params(NamedTuple):
    """Each run's constants (``rdrkit.agents.batch_layout.RunParams``), and the schedules.

    Run ``i``'s epsilon in episode ``e`` is ``epsilon[epsilon_at[i] + e]``; its reuse
    probability at count ``c`` (the episode, the state's visits when ``per_visit``, the
    episode's step when ``per_step``) ``reuse[reuse_at[i] + c]``; ``explore_only``: kept
    advice replaces only an exploring choice.
    """

    alpha: np.ndarray
    gamma: np.ndarray
    max_steps: np.ndarray
    episodes: np.ndarray
    retains_action: np.ndarray
    retains_evaluation: np.ndarray
    rdr_model: np.ndarray
    epsilon_at: np.ndarray
    reuse_at: np.ndarray
    per_visit: np.ndarray
    per_step: np.ndarray
    explore_only: np.ndarray
    q_init_from_advice: np.ndarray
    trial: np.ndarray
    retention_bonus: np.ndarray
    goal_reward: np.ndarray
    epsilon: np.ndarray
    reuse: np.ndarray


class Learnt(NamedTuple):
    """What each run has learnt: the Trainer's ``q``, ``retained_action`` (-1: none),
    ``retained_evaluation`` (as its sign, 0: none), ``visits``, the "q-init" marks, and the
    RDR model as its action per condition pattern (``table``, -1: no advice)."""

    q: np.ndarray
    retained: np.ndarray
    retained_eval: np.ndarray
    visits: np.ndarray
    q_initialised: np.ndarray
    table: np.ndarray


class Trials(NamedTuple):
    """ "trial" retention's per-step side (``rdrkit.agents.trial`` is the rest, in Python,
    between episodes): each unit's arm in the current episode (``follow``, run x unit) and
    whether it applied (``fired``); for an RDR model, the unit of the rule that classifies
    each condition pattern (``unit``, -1: no advice). A state-based advisor's kept advice
    is unit 0."""

    follow: np.ndarray
    fired: np.ndarray
    unit: np.ndarray


class Progress(NamedTuple):
    """Where each run is (episode, step, the episode's reward and interactions so far), what
    it has done (the ``*_out`` arrays, run x episode), and, when
    its user handed over a rule, the case and when (``rule_obs``, ``rule_when``)."""

    episode: np.ndarray
    ep_step: np.ndarray
    ep_reward: np.ndarray
    ep_inter: np.ndarray
    steps_out: np.ndarray
    reward_out: np.ndarray
    inter_out: np.ndarray
    rule_obs: np.ndarray
    rule_when: np.ndarray


class Draws(NamedTuple):
    """The run's random numbers: its agent's and its user's generators (``rdrkit.agents.streams``;
    numba draws from a NumPy ``Generator`` exactly as NumPy does), and the rows a step's draws
    go into (``AGENT_DRAWS`` agent uniforms every step, ``USER_DRAWS`` for a state-based user)."""

    agent: np.random.Generator
    user: np.random.Generator
    agent_row: np.ndarray
    user_row: np.ndarray


class Users(NamedTuple):
    """``rdrkit.agents.user_table``'s ``UserTable`` (per run and per rule-based user) and
    ``UserMemory``, as the kernel reads them; ``limit_id`` is the run's knowledge limit as
    a condition of ``Conditions`` (-1: it knows every case); ``loses`` (the ``unavailable``
    knob's "lost"), ``accumulates`` (an ``+accumulate`` user) and ``erred`` (whether the
    run's last answer was wrong advice) are per run."""

    kind: np.ndarray
    accuracy: np.ndarray
    availability: np.ndarray
    remembers: np.ndarray
    loses: np.ndarray
    accumulates: np.ndarray
    erred: np.ndarray
    limit_id: np.ndarray
    wrong: np.ndarray
    rule_user: np.ndarray
    node: np.ndarray
    action: np.ndarray
    chain: np.ndarray
    advised_state: np.ndarray
    advised_pair: np.ndarray
    handed: np.ndarray
    last: np.ndarray


class Conditions(NamedTuple):
    """Every condition the users' side tests, as the one compiler's programs
    (``rdrkit.classifier.programs``): each rule user's pattern conditions (bit ``j`` of its
    pattern is condition ``pattern_start[k] + j``), then the optimal rules, then the limits."""

    code: np.ndarray
    consts: np.ndarray
    start: np.ndarray
    stack: np.ndarray
    pattern_start: np.ndarray
    optimal_ids: np.ndarray
    optimal_actions: np.ndarray


class Bins(NamedTuple):
    """The discretiser's arrays (``Discretiser._arrays``), for ``state_index``. As tuples,
    compiled code held them in registers and unrolled the loop (~5 ns of a step), but with one
    copy of the steps for both envs the kernel compiled for 58 s against 34 s on a fresh
    install."""

    lows: np.ndarray
    widths: np.ndarray
    top: np.ndarray
    places: np.ndarray


class World(NamedTuple):
    """The env every run steps: ``kind`` (``MC`` or ``CAR``), each run's ``state``
    (Mountain Car: position, velocity; the car: x, y, heading, velocity), the car's sensor
    readings ``lit``, its starts (``starts``, run x slot x state: run ``i``'s k-th start is
    ``starts[i, k % slots]``; ``taken`` and ``drawn`` count them; Mountain Car's are one per
    episode, drawn ahead: ``rdrkit.agents.kernel_starts``), whether its car restarts after a
    collision (``resets``), the physics of both envs and the discretiser."""

    kind: int
    state: np.ndarray
    lit: np.ndarray
    starts: np.ndarray
    taken: np.ndarray
    drawn: np.ndarray
    resets: np.ndarray
    mc: MountainCarPhysics
    car: CarGeometry
    bins: Bins
