"""The per-run learning loop: one agent, one environment, one advisor, one step at a time.

This is the reference implementation: plain Python over one gymnasium environment, written
to be obviously right, and the engine for any gymnasium environment and the teaching
session. The compiled kernel (``rdrkit.agents.kernel``: the same phases, select, advise,
learn, end of episode) must give the same numbers for the same seed, and a test holds it
to that. The TUI drives ``step()`` from a worker.

One step (the paper's Algorithm 1 and section 3):

1. Intended action: the agent's retained advice for the state (its RDR model's advice,
   for the RDR agent) with the PPR probability, otherwise epsilon-greedy on Q.
2. The advisor sees the ``Opportunity`` and may answer. A recommended action is taken on
   this step, whatever PPR says; a persistent agent retains it (the RDR agent inserts the
   rule). An evaluation is added to this step's reward; a persistent agent retains it and
   replays it, with the PPR probability, when it takes that action in that state again.
3. The environment steps; Q-learning updates (reward plus any supplementary reward).

A ``@kind multiple`` starting model (``kb``) advises a *set* of acceptable actions: the agent
takes, of those, the one its Q-values rate highest in the state (ties: the first conclusion in
file order), and a rule from the advisor is added under the root (a missing conclusion, as
MCRDR adds one; ``rdrkit.agents.rdr_model``). ``Opportunity.classification`` is None then.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from rdrkit.agents.advice import Advice, Advisor, Opportunity
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.knobs import (
    TRIAL_GROWTH,
    TRIAL_MARGINS,
    TRIAL_STEP,
    Knobs,
    epsilon_at,
    goal_position_of,
    mc_start_bounds,
    reuse_probability,
)
from rdrkit.agents.qlearning import epsilon_greedy, q_update
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import MOUNTAIN_CAR, SELF_DRIVING_CAR, paper_params
from rdrkit.agents.streams import AGENT_DRAWS, run_streams
from rdrkit.agents.trial import ACTIONS, EVALUATIONS, RuleTrials
from rdrkit.engine import Classification, classify
from rdrkit.envs import discretiser, register_envs, schema_for
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case, KnowledgeBase, Provenance
from rdrkit.multiple import STOP, classify_all

__all__ = ["StepRecord", "Trainer"]


@dataclass(frozen=True)
class StepRecord:
    """What happened on one step, for the TUI and for tests.

    ``chosen_by`` is "advice" (retained advice / the RDR model, by PPR), "greedy", "explore",
    or "user" (the advisor's recommendation, taken on the step it was given).
    ``supplementary`` is the evaluative reward used this step (given or replayed).
    """

    episode: int
    step: int
    case: Case
    state: int
    intended_action: int
    action: int
    chosen_by: str
    reward: float
    supplementary: float
    advice: Advice | None
    rule_path: str | None
    terminated: bool
    truncated: bool

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated


class Trainer:
    """One run of one agent (a name in ``rdrkit.agents.kinds.KINDS``) on ``env_id``, advised by ``advisor`` (None: nobody).

    ``seed`` and ``run`` pick the run's random streams (``rdrkit.agents.streams``); the
    learning parameters default to the paper's for the environment. ``kb`` is the RDR agent's
    starting model (default ``IF TRUE : EXPLORE``). ``knobs`` are the engine's knobs
    (``rdrkit.agents.knobs``; default: the paper's PPR and today's engine).
    """

    def __init__(
        self,
        env_id: str,
        agent: str = "rdr",
        advisor: Advisor | None = None,
        seed: int = 0,
        kb: KnowledgeBase | None = None,
        *,
        run: int = 0,
        alpha: float | None = None,
        gamma: float | None = None,
        epsilon: float | None = None,
        max_steps: int | None = None,
        knobs: Knobs | None = None,
        on_conflict: str = "accept",
        render_mode: str | None = None,
    ) -> None:
        kind = agent_kind(agent)
        if kind.advice is None and advisor is not None:
            raise RdrValueError(f"the unassisted agent {agent!r} takes no advisor")
        if advisor is not None and advisor.kind not in kind.advisor_kinds:
            raise RdrValueError(
                f"agent {agent!r} needs a {' or '.join(kind.advisor_kinds)} advisor, not {advisor.kind!r}"
            )
        paper = paper_params(env_id)
        self.env_id, self.agent, self.advisor = env_id, agent, advisor
        self.kind = kind
        self.alpha = paper.alpha if alpha is None else alpha
        self.gamma = paper.gamma if gamma is None else gamma
        self.epsilon = paper.epsilon if epsilon is None else epsilon
        self.max_steps = paper.max_steps if max_steps is None else max_steps
        self.knobs = Knobs() if knobs is None else knobs
        self.on_conflict = on_conflict
        self.schema = schema_for(env_id)
        self.discretiser = discretiser(env_id, offset=self.knobs.bins == "offset")
        self.q = np.full((self.discretiser.n_states, self.discretiser.n_actions), self.knobs.q_init)
        self.visits = np.zeros(self.discretiser.n_states, dtype=np.int64)
        self._q_initialised = np.zeros(self.discretiser.n_states, dtype=bool)
        self.retained_action = np.full(self.discretiser.n_states, -1, dtype=np.int64)
        self.retained_evaluation = np.full(self.q.shape, np.nan)
        self.kb = (initial_kb(env_id) if kb is None else kb) if kind.rdr_model else kb
        self._advice_path: str | None = None  # the MCRDR rule whose action _retained_advice chose
        # "trial" retention: every unit of kept advice and how following it has done (the
        # TUI reads ``trials.units``); None for every other retention
        self.trials: RuleTrials | None = self._make_trials()
        streams = run_streams(seed, run)
        self._rng, self._env_seed = streams.agent, streams.env_seed
        self.env = self._make_env(render_mode)
        self._reset_options = None
        if env_id == MOUNTAIN_CAR:
            low, high = mc_start_bounds(self.knobs)
            self._reset_options = {"low": low, "high": high}
        self.episode = 0
        self.episode_step = 0
        self.episode_steps: list[int] = []
        self.episode_rewards: list[float] = []
        self.episode_interactions: list[int] = []
        self.interactions = 0
        self._obs: np.ndarray | None = None
        self._episode_reward = 0.0
        self._episode_interactions = 0

    def _make_trials(self) -> RuleTrials | None:
        """ "trial" (or "trial-recheck") retention's units: the starting model's rules, or a state-based advisor's
        kept advice as one unit; None for any other retention or an agent that keeps none."""
        kind = self.kind
        if not (
            self.knobs.retention in TRIAL_MARGINS
            and kind.uses_ppr
            and (kind.keeps_advice or kind.retains_evaluation)
        ):
            return None
        trials = RuleTrials(TRIAL_GROWTH, TRIAL_STEP, TRIAL_MARGINS[self.knobs.retention])
        if kind.rdr_model and self.kb is not None:
            stop = STOP if self.kb.header.multiple else None  # a stopping rule gives no advice
            for path, node in self.kb.nodes():
                if node.conclusion != self.kb.no_advice and node.conclusion != stop:
                    trials.unit(path)  # the starting model's rules, in file order
        elif not kind.rdr_model:  # a state-based advisor's kept advice: one unit
            trials.unit(ACTIONS if kind.retains_action else EVALUATIONS)
        trials.plan()
        return trials

    def _make_env(self, render_mode: str | None) -> Any:
        """The run's gymnasium env, capped at ``max_steps`` and built as the knobs say."""
        register_envs()
        from rdrkit.envs.modules import import_for
        from rdrkit.gym_make import make

        import_for(self.env_id)  # a module only when named on the command line (or imported already)
        env_kwargs: dict[str, Any] = {}
        if self.env_id == SELF_DRIVING_CAR and self.knobs.car_start_velocity == "random":
            env_kwargs["start_velocity"] = None
        if self.env_id == SELF_DRIVING_CAR and self.knobs.car_collision == "resets":
            env_kwargs["terminate_on_collision"] = False  # the car restarts; the episode goes on
        if self.env_id == MOUNTAIN_CAR and self.knobs.goal_position != Knobs().goal_position:
            env_kwargs["goal_position"] = goal_position_of(self.knobs)
        return make(self.env_id, max_episode_steps=self.max_steps, render_mode=render_mode, **env_kwargs)

    def ppr_probability(self, state: int | None = None) -> float:
        """The probability of reusing kept advice now (in ``state``, for per-visit retention;
        with "trial", the share of units of advice followed in this episode)."""
        if self.trials is not None:
            return self.trials.share_followed()
        visits = 0 if state is None else int(self.visits[state])
        return reuse_probability(self.kind, self.knobs, self.episode, visits, self.episode_step)

    def exploration_rate(self) -> float:
        """Epsilon in the current episode."""
        return epsilon_at(self.epsilon, self.knobs, self.episode)

    def step(self) -> StepRecord:
        """One environment step, advice included; starts a new episode when none is running."""
        if self._obs is None:
            seed = self._env_seed if self.episode == 0 else None
            self._obs, _ = self.env.reset(seed=seed, options=self._reset_options)
        obs = self._obs
        case = self.schema.case_from_observation(obs)
        s = int(self.discretiser.index(obs))
        u = self._rng.random(AGENT_DRAWS)
        classification, retained = self._retained_advice(case, s)
        p = self._reuse(s, classification, retained)
        self.visits[s] += 1
        if retained is not None and self.knobs.retention == "q-init" and not self._q_initialised[s]:
            # the first visit of a state the advice model covers: its advice becomes greedy
            self.q[s, retained] = self.q[s].max() + self.knobs.retention_bonus
            self._q_initialised[s] = True
        if retained is not None and u[3] < p and self._may_reuse(u):
            action, chosen_by = retained, "advice"
        else:
            action, chosen_by = epsilon_greedy(self.q[s], u, self.exploration_rate())
        intended = action
        advice = None
        if self.advisor is not None:
            advice = self.advisor.advise(
                Opportunity(
                    self.env_id,
                    case,
                    s,
                    intended,
                    self.schema.conclusion_of(intended),
                    chosen_by,
                    classification,
                    self.episode,
                    self.episode_step,
                )
            )
        action, chosen_by, supplementary, rule_path = self._use_advice(
            advice, case, s, action, chosen_by, float(u[3]), p
        )
        obs2, reward, terminated, truncated, _ = self.env.step(action)
        if terminated and self.env_id == MOUNTAIN_CAR:
            reward = self.knobs.goal_reward  # the goal step's reward (gymnasium: -1)
        s2 = int(self.discretiser.index(obs2))
        q_update(
            self.q, s, action, float(reward) + supplementary, s2, bool(terminated), self.alpha, self.gamma
        )
        record = StepRecord(
            self.episode,
            self.episode_step,
            case,
            s,
            intended,
            action,
            chosen_by,
            float(reward),
            supplementary,
            advice,
            rule_path,
            bool(terminated),
            bool(truncated),
        )
        self._obs = obs2
        self.episode_step += 1
        self._episode_reward += float(reward)
        if terminated or truncated or self.episode_step >= self.max_steps:
            self._end_episode()
        return record

    def run_episode(self) -> tuple[int, float]:
        """Step until the current (or next) episode ends; (its steps, its reward)."""
        start = self.episode
        while self.episode == start:
            self.step()
        return self.episode_steps[-1], self.episode_rewards[-1]

    def _keep(self, s: int, action: int, advice: Advice) -> float:
        """A persistent agent keeps the advice given in state ``s`` (where it replaces what
        was kept, or nothing was); the step's supplementary reward."""
        if self.kind.advice == "evaluative":
            if advice.evaluation is None:
                return 0.0
            kept = self.retained_evaluation[s, action]
            if self.kind.retains_evaluation and (advice.replaces or math.isnan(kept)):
                self.retained_evaluation[s, action] = advice.evaluation
            return advice.evaluation
        replaces = advice.replaces or self.retained_action[s] < 0
        if advice.action is not None and self.kind.retains_action and replaces:
            self.retained_action[s] = advice.action
        return 0.0

    def _may_reuse(self, u: np.ndarray) -> bool:
        """Whether kept advice may replace this step's choice: always, or with
        ``advice_branch = "explore"`` only when the agent explores (``u[0] < epsilon``)."""
        return self.knobs.advice_branch == "any" or bool(u[0] < self.exploration_rate())

    def _reuse(self, s: int, classification: Classification | None, retained: int | None) -> float:
        """This step's probability of reusing the kept advice for state ``s``."""
        if self.trials is None or retained is None:
            return self.ppr_probability(s) if self.trials is None else 0.0
        if classification is not None:
            assert classification.classification_path is not None  # advice comes from a rule
            return 1.0 if self.trials.follows(classification.classification_path) else 0.0
        if self._advice_path is not None:  # an MCRDR model's: the rule that gave the action chosen
            return 1.0 if self.trials.follows(self._advice_path) else 0.0
        return 1.0 if self.trials.follows(ACTIONS) else 0.0

    def _use_advice(
        self, advice: Advice | None, case: Case, s: int, action: int, chosen_by: str, u: float, p: float
    ) -> tuple[int, str, float, str | None]:
        """The user's answer used (``step``'s second part): (the action taken, who chose it, the
        supplementary reward, the path of a rule taken into the model). A recommendation is
        taken and kept, an evaluation given and kept, or a kept one replayed when ``u < p``."""
        rule_path = None
        supplementary = 0.0
        if advice is not None:
            self.interactions += 1
            self._episode_interactions += 1
            rule_path = self._take_rule(case, advice)
            if advice.action is not None and self.kind.advice != "evaluative" and advice.action != action:
                action, chosen_by = advice.action, "user"
            supplementary = self._keep(s, action, advice)
        elif self.kind.retains_evaluation:
            stored = self.retained_evaluation[s, action]
            if not math.isnan(stored) and self.trials is not None:
                p = 1.0 if self.trials.follows(EVALUATIONS) else 0.0
            if not math.isnan(stored) and u < p:
                supplementary = float(stored)
        return action, chosen_by, supplementary, rule_path

    def _retained_advice(self, case: Case, s: int) -> tuple[Classification | None, int | None]:
        self._advice_path = None
        if self.kind.rdr_model:
            assert self.kb is not None
            if self.kb.header.multiple:
                return None, self._multiple_advice(case, s)
            result = classify(self.kb, case)
            return result, None if result.advice is None else self.schema.action_of(result.advice)
        if self.kind.retains_action and self.retained_action[s] >= 0:
            return None, int(self.retained_action[s])
        return None, None

    def _multiple_advice(self, case: Case, s: int) -> int | None:
        """An MCRDR model's advice: of the acceptable actions its conclusions name, the one with
        the highest Q-value in state ``s`` (ties: the first conclusion in file order)."""
        assert self.kb is not None
        result = classify_all(self.kb, case)
        acceptable = [(c, a) for c in result.advice if (a := self.schema.action_of(c)) is not None]
        if not acceptable:
            return None
        best = max(range(len(acceptable)), key=lambda i: (self.q[s, acceptable[i][1]], -i))
        conclusion, action = acceptable[best]
        self._advice_path = result.by_conclusion()[conclusion][0]
        return action

    def _take_rule(self, case: Case, advice: Advice) -> str | None:
        if not self.kind.rdr_model or advice.condition is None:
            return None
        assert self.kb is not None
        by = getattr(self.advisor, "name", "advisor")
        conclusion = advice.conclusion or self.schema.conclusion_of(advice.action)  # type: ignore[arg-type]  # rule advice always carries its action
        provenance = Provenance(by=by, episode=self.episode, step=self.episode_step)
        self.kb, path = insert_rule(
            self.kb, case, advice.condition, conclusion, provenance, on_conflict=self.on_conflict
        )
        if self.trials is not None and conclusion != self.kb.no_advice:
            self.trials.unit(path)  # a new rule: followed, untried
        return path

    def _end_episode(self) -> None:
        if self.trials is not None:
            self.trials.end_episode(self._episode_reward)
        self.episode_steps.append(self.episode_step)
        self.episode_rewards.append(self._episode_reward)
        self.episode_interactions.append(self._episode_interactions)
        self.episode += 1
        self.episode_step = 0
        self._episode_reward = 0.0
        self._episode_interactions = 0
        self._obs = None
