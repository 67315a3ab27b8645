"""The simulated users' step in compiled code: ``rdrkit.agents.user_table``'s step, one run at a time.

The step is defined in ``user_table``'s docstring and read here as scalar code, over the
``Users`` and ``Conditions`` records (``rdrkit.agents.kernel_records``): ``answer`` is one
opportunity of run ``i``'s user. Conditions are the one compiler's programs, run by
``rdrkit.classifier.programs_kernel.holds``. A test holds the result equal to the one-run
users (``SimulatedUser``, ``RuleUser``) through the ``Trainer``, bit for bit.
"""

from __future__ import annotations

import numpy as np

from rdrkit._jit import compiled
from rdrkit.agents.user_table import EVALUATIVE, INFORMATIVE, RULES
from rdrkit.agents.users import EVALUATION
from rdrkit.classifier.programs_kernel import holds

__all__ = ["answer", "asks_every_step", "pattern_of"]


@compiled
def asks_every_step(users, i) -> bool:
    """Whether run ``i``'s user draws ``USER_DRAWS`` uniforms every step (a state-based user)."""
    return users.kind[i] == EVALUATIVE or users.kind[i] == INFORMATIVE


@compiled
def pattern_of(users, conds, i, f) -> int:
    """The case's pattern over run ``i``'s rule user's conditions (bit ``j``: condition ``j`` held)."""
    ru = users.rule_user[i]
    first = conds.pattern_start[ru]
    pattern = 0
    for j in range(first, conds.pattern_start[ru + 1]):
        if holds(conds.code, conds.consts, conds.start, j, f, conds.stack):
            pattern |= 1 << (j - first)
    return pattern


@compiled
def _state_user(users, conds, i, u, f, s, intended):
    """A state-based user's answer: (given, recommended, evaluation)."""
    optimal = -1
    for j in range(conds.optimal_ids.shape[0]):
        if holds(conds.code, conds.consts, conds.start, conds.optimal_ids[j], f, conds.stack):
            optimal = conds.optimal_actions[j]
            break
    limit = users.limit_id[i]
    known = limit < 0 or holds(conds.code, conds.consts, conds.start, limit, f, conds.stack)
    ask = known and u[0] < users.availability[i] and optimal >= 0
    n_wrong = users.wrong.shape[1]
    target = optimal
    if u[1] >= users.accuracy[i]:
        target = users.wrong[max(optimal, 0), min(np.int64(u[2] * n_wrong), n_wrong - 1)]
    users.erred[i] = target != optimal
    # "lost": an unavailable user that remembers loses the key for good (marking it again is harmless)
    lost = users.loses[i] and known and optimal >= 0 and not u[0] < users.availability[i]
    if users.kind[i] == EVALUATIVE:
        if ask and not (users.remembers[i] and users.advised_pair[i, s, intended]):
            users.advised_pair[i, s, intended] = True
            return True, -1, EVALUATION if intended == target else -EVALUATION
        if lost:
            users.advised_pair[i, s, intended] = True
        return False, -1, 0.0
    if ask and not (users.remembers[i] and users.advised_state[i, s]):
        users.advised_state[i, s] = True
        return True, target, 0.0
    if lost:
        users.advised_state[i, s] = True
    return False, -1, 0.0


@compiled
def _rule_user(users, i, pattern, intended):
    """A rule-based user's answer: (given, recommended); ``last[i]`` becomes the node whose
    rule it hands over (read only then: ``rdrkit.agents.fast``)."""
    ru = users.rule_user[i]
    act = users.action[ru, pattern]
    if act < 0 or act == intended:  # no answer, whatever remains to hand over: the chain is not read
        return False, -1
    node = users.node[ru, pattern]
    for d in range(users.chain.shape[2]):  # the first rule of the node's chain not handed over yet
        first = users.chain[ru, node, d]
        if not users.handed[i, first]:
            users.last[i] = first
            users.handed[i, first] = True
            return True, act
    return False, -1


@compiled
def answer(users, conds, draws, i, f, s, pattern, intended):
    """Run ``i``'s user at this opportunity: (given, recommended (-1: none), evaluation,
    whether it handed over a rule). A state-based user draws its ``USER_DRAWS`` uniforms."""
    if asks_every_step(users, i):
        u = draws.user_row
        for k in range(u.shape[0]):
            u[k] = draws.user.random()
        given, recommended, evaluation = _state_user(users, conds, i, u, f, s, intended)
        return given, recommended, evaluation, False
    if users.kind[i] == RULES:
        given, recommended = _rule_user(users, i, pattern, intended)
        return given, recommended, 0.0, given
    return False, -1, 0.0, False
