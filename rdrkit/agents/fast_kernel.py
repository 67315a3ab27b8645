"""The compiled engine's inner loop (numba): one run at a time, step after step, in machine code.

Every decision is ``Trainer.step``'s, in the order and with the float64 operations of the
NumPy batch engine (``rdrkit.agents.batch``), written as scalar code: a run is stepped until
it has done its episodes, its block of random numbers runs out, or its user hands over a
rule (which Python inserts into its RDR model before the run goes on). The users' side is
``rdrkit.agents.user_table``'s step read one run at a time (``_state_user``, ``_rule_user``),
and conditions are the one compiler's programs (``rdrkit.classifier.programs_kernel``).
Tests hold the result equal to the NumPy engine and to the reference loop, bit for bit.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from rdrkit.agents.user_table import EVALUATIVE, INFORMATIVE, RULES
from rdrkit.agents.users import EVALUATION
from rdrkit.classifier.programs_kernel import holds as _holds

__all__ = ["advance", "MC", "CAR"]

MC, CAR = 0, 1
# why a run stopped
FINISHED, NEED_AGENT_DRAWS, NEED_USER_DRAWS, RULE_GIVEN = 0, 1, 2, 3


@nb.njit(cache=True)
def _mc_features(position, velocity, f) -> None:
    # the observation is float32, and the reference's case holds it as float64
    f[0] = np.float64(np.float32(position))
    f[1] = np.float64(np.float32(velocity))


@nb.njit(cache=True)
def _observe(env_kind, env_state, lit, i, f) -> None:
    """Run ``i``'s observation as the feature vector (float64 of the float32 observation)."""
    if env_kind == MC:
        _mc_features(env_state[i, 0], env_state[i, 1], f)
        return
    n = lit.shape[1]
    for q in range(n):
        f[q] = 1.0 if lit[i, q] else 0.0
    f[n] = np.float64(np.float32(env_state[i, 3]))


@nb.njit(cache=True)
def _state(f, lows, widths, top, places) -> int:
    """``Discretiser.index`` of one feature vector: floor, clip, mixed-radix sum."""
    s = 0
    for k in range(f.shape[0]):
        b = math.floor((f[k] - lows[k]) / widths[k])
        b = min(max(b, 0.0), top[k])
        s += np.int64(b) * places[k]
    return s


@nb.njit(cache=True)
def _car_sense(x, y, k, cos_t, sin_t, boxes, sensors, car_size, reach, lit) -> bool:
    """Crashed?, and each sensor's reading into ``lit``: ``SelfDrivingCarBatch._sense`` for one car.

    An obstacle further than ``reach`` (beyond every sensor disc and the car's corners, with
    a metre to spare) from the car's centre along x or y can neither be hit nor lit: it is
    skipped, which changes no result.
    """
    cos, sin = cos_t[k], sin_t[k]
    length, breadth = car_size[0], car_size[1]
    ac, as_ = abs(cos), abs(sin)
    crashed = False
    for q in range(sensors.shape[0]):
        lit[q] = False
    for m in range(boxes.shape[0]):
        x0, y0, x1, y1 = boxes[m, 0], boxes[m, 1], boxes[m, 2], boxes[m, 3]
        if x0 - x > reach or x - x1 > reach or y0 - y > reach or y - y1 > reach:
            continue
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        hx, hy = (x1 - x0) / 2, (y1 - y0) / 2
        dx, dy = cx - x, cy - y
        if (
            abs(dx) <= hx + (length / 2 * ac + breadth / 2 * as_)
            and abs(dy) <= hy + (length / 2 * as_ + breadth / 2 * ac)
            and abs(dx * cos + dy * sin) <= length / 2 + hx * ac + hy * as_
            and abs(dy * cos - dx * sin) <= breadth / 2 + hx * as_ + hy * ac
        ):
            crashed = True
        for q in range(sensors.shape[0]):
            if lit[q]:
                continue
            fwd, left, r2 = sensors[q, 0], sensors[q, 1], sensors[q, 2]
            px = x + fwd * cos - left * sin
            py = y + fwd * sin + left * cos
            ox = max(max(x0 - px, px - x1), 0.0)
            oy = max(max(y0 - py, py - y1), 0.0)
            if ox * ox + oy * oy < r2:
                lit[q] = True
    return crashed


@nb.njit(cache=True)
def _nan_max(a: float, b: float) -> float:
    """``np.maximum`` of two floats (a NaN wins)."""
    if a != a or b != b:
        return np.nan
    return a if a >= b else b


@nb.njit(cache=True)
def _nan_min(a: float, b: float) -> float:
    """``np.minimum`` of two floats (a NaN wins)."""
    if a != a or b != b:
        return np.nan
    return a if a <= b else b


@nb.njit(cache=True, error_model="numpy")  # x / 0.0 is +-inf or NaN, as in NumPy
def start_headings(xs, ys, cos_t, sin_t, bounds, limit):
    """``SelfDrivingCarEnv.start_headings``: for each point, the ray that runs furthest (ties:
    the first), by ``Track.free_distances``' slab test with its float64 operations."""
    out = np.zeros(xs.shape[0], dtype=np.int64)
    for n in range(xs.shape[0]):
        ox, oy = xs[n], ys[n]
        best = -1.0
        for r in range(cos_t.shape[0]):
            c, s = cos_t[r], sin_t[r]
            d = np.inf
            for m in range(bounds.shape[0]):
                tx0, tx1 = (bounds[m, 0] - ox) / c, (bounds[m, 2] - ox) / c
                ty0, ty1 = (bounds[m, 1] - oy) / s, (bounds[m, 3] - oy) / s
                near = _nan_max(_nan_min(tx0, tx1), _nan_min(ty0, ty1))
                far = _nan_min(_nan_max(tx0, tx1), _nan_max(ty0, ty1))
                if near <= far and far >= 0:
                    d = min(d, _nan_max(near, 0.0))
            d = min(d, limit)
            if d > best:
                best, out[n] = d, r
    return out


@nb.njit(cache=True)
def _state_user(
    kind,
    u,
    optimal,
    known,
    availability,
    accuracy,
    remembers,
    wrong,
    advised_state,
    advised_pair,
    s,
    intended,
):
    """``UserTable``'s step for a state-based user, one run: (given, recommended, evaluation).

    ``optimal`` and ``known`` are the case's optimal action and whether the user knows it.
    """
    ask = known and u[0] < availability and optimal >= 0
    n_wrong = wrong.shape[1]
    target = (
        optimal if u[1] < accuracy else wrong[max(optimal, 0), min(np.int64(u[2] * n_wrong), n_wrong - 1)]
    )
    if kind == EVALUATIVE:
        given = ask and not (remembers and advised_pair[s, intended])
        if given:
            advised_pair[s, intended] = True
            return True, -1, EVALUATION if intended == target else -EVALUATION
        return False, -1, 0.0
    given = ask and not (remembers and advised_state[s])
    if given:
        advised_state[s] = True
        return True, target, 0.0
    return False, -1, 0.0


@nb.njit(cache=True)
def _rule_user(ru, pattern, intended, node_of, action_of, chain, handed, last, i):
    """``UserTable``'s step for a rule-based user, one run: (given, recommended); ``last[i]``
    becomes the node whose rule it hands over."""
    node = node_of[ru, pattern]
    act = action_of[ru, pattern]
    first = chain[ru, node, 0]  # the first rule of the node's chain not handed over yet
    pending = False
    for d in range(chain.shape[2]):
        if not handed[chain[ru, node, d]]:
            first, pending = chain[ru, node, d], True
            break
    last[i] = first
    if act >= 0 and act != intended and pending:
        handed[first] = True
        return True, act
    return False, -1


@nb.njit(cache=True)
def advance(
    env_kind,
    # the runs to step, and their constants
    todo,
    alpha,
    gamma,
    max_steps,
    episodes,
    retains_action,
    retains_evaluation,
    rdr,
    epsilon_flat,
    epsilon_at,
    reuse_flat,
    reuse_at,
    per_visit,
    q_init_from_advice,
    retention_bonus,
    goal_reward,
    # discretiser
    lows,
    widths,
    top,
    places,
    # what each run has learnt, and where it is
    q,
    retained,
    retained_eval,
    table,
    visits,
    q_initialised,
    episode,
    ep_step,
    ep_reward,
    ep_inter,
    env_state,
    lit,
    starts,
    # random numbers: blocks per run and the next row of each
    agent_u,
    agent_row,
    user_u,
    user_row,
    # users: rdrkit.agents.user_table's UserTable and UserMemory
    user_kind,
    accuracy,
    availability,
    remembers,
    limit_id,
    advised_state,
    advised_pair,
    wrong,
    rule_user,
    user_node,
    user_action,
    chain,
    given_rules,
    last_node,
    # conditions: optimal rules, limits, pattern conditions (one program set)
    code,
    consts,
    cstart,
    stack,
    optimal_ids,
    optimal_actions,
    pattern_start,
    # the envs: Mountain Car's constants, the car's
    mc,
    cos_t,
    sin_t,
    boxes,
    sensors,
    car_size,
    reach,
    dt,
    collision_reward,
    # out
    steps_out,
    reward_out,
    inter_out,
    status,
    rule_obs,
    rule_when,
):
    n_actions = q.shape[2]
    n_feat = lows.shape[0]
    f = np.empty(n_feat)
    f2 = np.empty(n_feat)
    for i in todo:
        status[i] = FINISHED
        fresh = False  # whether f and s hold the run's current observation and state
        s = 0
        while episode[i] < episodes[i]:
            if agent_row[i] == agent_u.shape[1]:
                status[i] = NEED_AGENT_DRAWS
                break
            if (user_kind[i] == EVALUATIVE or user_kind[i] == INFORMATIVE) and user_row[i] == user_u.shape[1]:
                status[i] = NEED_USER_DRAWS
                break
            if not fresh:  # the observation, as features and as a tabular state
                _observe(env_kind, env_state, lit, i, f)
                s = _state(f, lows, widths, top, places)
            # select: kept advice with the reuse probability, else epsilon-greedy
            u = agent_u[i, agent_row[i]]
            agent_row[i] += 1
            count = visits[i, s] if per_visit[i] else episode[i]
            p = reuse_flat[reuse_at[i] + count]
            visits[i, s] += 1
            pattern = 0
            if rdr[i] or user_kind[i] == RULES:  # the pattern over the run's user's conditions
                ru = rule_user[i]
                first_bit = pattern_start[ru]
                for j in range(first_bit, pattern_start[ru + 1]):
                    if _holds(code, consts, cstart, j, f, stack):
                        pattern |= 1 << (j - first_bit)
            advice = -1
            if retains_action[i]:
                advice = retained[i, s]
            if rdr[i]:
                advice = table[i, pattern]
            if q_init_from_advice[i] and advice >= 0 and not q_initialised[i, s]:
                best = q[i, s, 0]
                for a in range(1, n_actions):
                    best = max(best, q[i, s, a])
                q[i, s, advice] = best + retention_bonus[i]
                q_initialised[i, s] = True
            eps = epsilon_flat[epsilon_at[i] + episode[i]]
            if u[0] < eps:
                action = min(np.int64(u[1] * n_actions), n_actions - 1)
            else:
                best = q[i, s, 0]
                for a in range(1, n_actions):
                    best = max(best, q[i, s, a])
                ties = 0
                for a in range(n_actions):
                    if q[i, s, a] == best:
                        ties += 1
                pick = min(np.int64(u[2] * ties), ties - 1)
                action = 0
                seen = 0
                for a in range(n_actions):
                    if q[i, s, a] == best:
                        if seen == pick:
                            action = a
                            break
                        seen += 1
            if advice >= 0 and u[3] < p:
                action = advice
            # advise: the user answers; advice is taken, kept or handed over
            given = False
            recommended = -1
            evaluation = 0.0
            rule_given = False
            kind = user_kind[i]
            if kind == EVALUATIVE or kind == INFORMATIVE:  # noqa: SIM109 (numba)
                uu = user_u[i, user_row[i]]
                user_row[i] += 1
                optimal = -1
                for j in range(optimal_ids.shape[0]):
                    if _holds(code, consts, cstart, optimal_ids[j], f, stack):
                        optimal = optimal_actions[j]
                        break
                known = limit_id[i] < 0 or _holds(code, consts, cstart, limit_id[i], f, stack)
                given, recommended, evaluation = _state_user(
                    kind, uu, optimal, known, availability[i], accuracy[i], remembers[i], wrong,
                    advised_state[i], advised_pair[i], s, action,
                )  # fmt: skip
            elif kind == RULES:
                given, recommended = _rule_user(
                    rule_user[i], pattern, action, user_node, user_action, chain, given_rules[i], last_node, i
                )
                rule_given = given
            if rule_given:  # what Python needs to insert the rule: the case, episode and step
                for k in range(n_feat):
                    rule_obs[i, k] = f[k]
                rule_when[i, 0], rule_when[i, 1] = episode[i], ep_step[i]
            supplementary = 0.0
            if given:
                ep_inter[i] += 1
                if recommended >= 0:
                    action = recommended
                    if retains_action[i]:
                        retained[i, s] = recommended
                if kind == 1:
                    supplementary = evaluation
            if retains_evaluation[i]:
                if given:
                    retained_eval[i, s, action] = 1 if evaluation > 0 else (-1 if evaluation < 0 else 0)
                else:
                    stored = retained_eval[i, s, action]
                    if stored != 0 and u[3] < p:
                        supplementary = stored * EVALUATION
            # learn: the env steps, Q-learning updates
            current = q[i, s, action]
            if env_kind == MC:
                position, velocity = env_state[i, 0], env_state[i, 1]
                # rdrkit.envs.mountain_car_physics.mountain_car_step, for one car
                force, gravity, max_speed, low, high, goal, goal_v = (
                    mc[0],
                    mc[1],
                    mc[2],
                    mc[3],
                    mc[4],
                    mc[5],
                    mc[6],
                )
                velocity = velocity + ((action - 1) * force + math.cos(3 * position) * (-gravity))
                velocity = min(max(velocity, -max_speed), max_speed)
                position = min(max(position + velocity, low), high)
                if position == low and velocity < 0:
                    velocity = 0.0
                env_state[i, 0], env_state[i, 1] = position, velocity
                terminated = position >= goal and velocity >= goal_v
                reward = goal_reward[i] if terminated else -1.0
                _observe(env_kind, env_state, lit, i, f2)
            else:
                v = env_state[i, 3]
                if action == 0:
                    v = min(v + 0.5, 5.0)
                elif action == 1:
                    v = max(v - 0.5, 1.0)
                h = np.int64(env_state[i, 2])
                if action == 2:
                    h += 1
                elif action == 3:
                    h -= 1
                h = h % cos_t.shape[0]
                env_state[i, 0] = env_state[i, 0] + v * dt * cos_t[h]
                env_state[i, 1] = env_state[i, 1] + v * dt * sin_t[h]
                env_state[i, 2], env_state[i, 3] = h, v
                terminated = _car_sense(
                    env_state[i, 0], env_state[i, 1], h, cos_t, sin_t, boxes, sensors, car_size, reach, lit[i]
                )
                reward = collision_reward if terminated else v
                _observe(env_kind, env_state, lit, i, f2)
            s2 = _state(f2, lows, widths, top, places)
            r = reward + supplementary
            if terminated:
                target_q = r
            else:
                best = q[i, s2, 0]
                for a in range(1, n_actions):
                    best = max(best, q[i, s2, a])
                target_q = r + gamma[i] * best
            q[i, s, action] = current + alpha[i] * (target_q - current)
            ep_step[i] += 1
            ep_reward[i] += reward
            # end episodes
            f, f2 = f2, f  # the next step's observation is this one's outcome
            s = s2
            fresh = True
            if terminated or ep_step[i] >= max_steps[i]:
                fresh = False
                e = episode[i]
                steps_out[i, e] = ep_step[i]
                reward_out[i, e] = ep_reward[i]
                inter_out[i, e] = ep_inter[i]
                episode[i] = e + 1
                ep_step[i], ep_reward[i], ep_inter[i] = 0, 0.0, 0
                if e + 1 < episodes[i]:
                    for k in range(starts.shape[2]):
                        env_state[i, k] = starts[i, e + 1, k]
                    if env_kind == CAR:
                        _car_sense(
                            env_state[i, 0],
                            env_state[i, 1],
                            np.int64(env_state[i, 2]),
                            cos_t,
                            sin_t,
                            boxes,
                            sensors,
                            car_size,
                            reach,
                            lit[i],
                        )
            if rule_given:
                status[i] = RULE_GIVEN
                break
