"""What each rule does in training: how often it fired, was followed, and what following it did.

A rule *fires* on a step when it is the one that classifies the case (and it gives advice);
it is *followed* when the agent took its advice (``chosen_by == "advice"``), and *passed by*
when it fired but the agent chose for itself (the reuse draw said no, or the agent explored).

The figure a teacher reads (the *follow gain*) compares the rule with the agent's own
choice in the same states: the mean return from a step where the rule fired to the end of
that step's episode, when it was followed, minus the same mean when it fired and was passed
by. Both halves come from the rule's own region of states, so the bias of the raw return
after following (it depends on when in an episode a rule fires: two correct Mountain Car
rules read -363.7 and -77.3) largely cancels. It is shown only once each half has data from
``MIN_EPISODES`` finished episodes; until then the words say there is not enough to compare.
A gain under ``SMALL`` of the returns compared is said to be too small to tell: where
episodes end at the step cap, the return after a step is set by the cap, not by the rule
(two reversed Mountain Car rules, in episodes all cut off at 1000 steps, read +6.2 and +1.8).
Under ``--retention trial`` the rule's own trial comparison (``rdrkit.agents.trial``: the
running mean episode return of the episodes it was followed in, minus of those it was not)
is the headline when both arms have data, since that is exactly what the agent decides by.

The Q-margin (the advised action's Q-value minus the best other action's, averaged over the
firings) is kept as a secondary figure: it reads correct rules as disfavoured early on
(Q starts at 0 and every step costs -1, so the most-taken action falls below rarely tried
ones; REPRODUCTION.md explains this). Rules are keyed by tree path, which stays put as rules
are added (always as leaves); a deleted rule's figures go with it. ``recent`` holds how often
the rule was followed in each of the last ``RECENT`` episodes, for saying which rules the
agent followed while it fell behind the no-rules agent.

Fed from the training thread, read from the UI thread: every change and read holds a lock.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

__all__ = [
    "MIN_EPISODES",
    "RECENT",
    "SMALL",
    "RuleFigures",
    "Telemetry",
    "advice_margin",
    "gain_cell",
    "margin_words",
    "q_margin",
    "rule_fired",
]

RECENT = 20  # episodes of per-rule follow counts kept
MIN_EPISODES = 3  # finished episodes each half of the follow gain needs before it is shown
# A gain under this share of the returns compared is called too small to tell: in episodes
# cut off at the step cap the return after a step is set by the cap, whatever the rule did.
SMALL = 0.05


@dataclass(frozen=True)
class RuleFigures:
    fired: int = 0
    followed: int = 0
    returns: float = 0.0  # the sum of the returns after following
    finished: int = 0  # how many of those have a finished episode
    off_returns: float = 0.0  # the sum of the returns after firing and being passed by
    off_finished: int = 0  # how many of those have a finished episode
    on_episodes: int = 0  # finished episodes with at least one followed firing
    off_episodes: int = 0  # finished episodes with at least one passed-by firing
    margins: float = 0.0  # the sum of Q(advised) - max Q(other) where it fired
    measured: int = 0  # how many firings have a margin (a Q-table was there to read)
    recent: tuple[int, ...] = ()  # times followed in each of the last RECENT finished episodes
    now: int = 0  # times followed in the episode running
    # "trial" retention: the rule's unit (running mean episode returns, episodes per arm)
    trial_on: float | None = None
    trial_off: float | None = None
    trial_on_episodes: int = 0
    trial_off_episodes: int = 0

    @property
    def mean_return(self) -> float | None:
        """The mean return from a followed firing to the end of its episode."""
        return self.returns / self.finished if self.finished else None

    @property
    def mean_return_off(self) -> float | None:
        """The mean return from a firing the agent passed by to the end of its episode."""
        return self.off_returns / self.off_finished if self.off_finished else None

    @property
    def follow_gain(self) -> float | None:
        """Mean return after following minus after passing by; None until both halves have
        data from ``MIN_EPISODES`` finished episodes."""
        on, off = self.mean_return, self.mean_return_off
        if on is None or off is None or min(self.on_episodes, self.off_episodes) < MIN_EPISODES:
            return None
        return on - off

    @property
    def trial_gain(self) -> float | None:
        """The trial's running mean return followed minus not followed (None without both arms)."""
        if self.trial_on is None or self.trial_off is None:
            return None
        if not (self.trial_on_episodes and self.trial_off_episodes):
            return None
        return self.trial_on - self.trial_off

    @property
    def margin(self) -> float | None:
        """The advised action's value over the best other action's, on average where it fired."""
        return self.margins / self.measured if self.measured else None

    def as_dict(self, path: str, line: int | None) -> dict[str, Any]:
        def r(x: float | None, n: int = 3) -> float | None:
            return None if x is None else round(x, n)

        return {
            "path": path,
            "line": line,
            "fired": self.fired,
            "followed": self.followed,
            "mean_return_after": r(self.mean_return),
            "mean_return_after_unfollowed": r(self.mean_return_off),
            "followed_finished": self.finished,
            "unfollowed_finished": self.off_finished,
            "followed_episodes": self.on_episodes,
            "unfollowed_episodes": self.off_episodes,
            "follow_gain": r(self.follow_gain),
            "trial_return_followed": r(self.trial_on),
            "trial_return_unfollowed": r(self.trial_off),
            "trial_episodes_followed": self.trial_on_episodes,
            "trial_episodes_unfollowed": self.trial_off_episodes,
            "trial_gain": r(self.trial_gain),
            "q_margin": r(self.margin, 4),
        }


def gain_cell(f: RuleFigures) -> str:
    """The browser's and tree's headline: the trial gain (marked), else the follow gain."""
    if f.trial_gain is not None:
        return f"{f.trial_gain:+.4g} (trial)"
    return "" if f.follow_gain is None else f"{f.follow_gain:+.4g}"


def margin_words(f: RuleFigures, action: str) -> str:
    """What following the rule has done, as a sentence for a domain expert (then the Q-margin)."""
    t = f.trial_gain
    g = f.follow_gain
    if t is not None:
        assert f.trial_on is not None and f.trial_off is not None
        said = (
            f"in its trials, episodes where the agent followed it returned {f.trial_on:.4g} "
            f"(a running mean of {f.trial_on_episodes} episodes, recent ones weighted more), "
            f"episodes where it did not {f.trial_off:.4g} ({f.trial_off_episodes}): "
        )
        said += _verdict(
            t,
            max(abs(f.trial_on), abs(f.trial_off)),
            "so far following it has done better",
            "so far following it has done worse",
        )
    elif g is None:
        which = "unfollowed" if f.off_episodes < MIN_EPISODES else "followed"
        said = (
            f"not enough {which} firings to compare yet (followed in {f.on_episodes} finished "
            f"episodes, passed by in {f.off_episodes}; {MIN_EPISODES} of each are needed)"
        )
    else:
        assert g is not None and f.mean_return is not None and f.mean_return_off is not None
        said = (
            f"from where it was followed, the rest of the episode returned {f.mean_return:.4g} on "
            f"average ({f.finished} firings, {f.on_episodes} episodes); from where it was passed by, "
            f"{f.mean_return_off:.4g} ({f.off_finished} firings, {f.off_episodes} episodes): "
        )
        said += _verdict(
            g,
            max(abs(f.mean_return), abs(f.mean_return_off)),
            "where it fired, following it has done better than the agent's own choice so far",
            "where it fired, following it has done worse than the agent's own choice so far "
            "(the rule may be wrong, or the firings compared differ in other ways)",
        )
    m = f.margin
    if m is not None:
        said += f"; Q-value of {action} minus the best other action there: {m:+.3g}"
    return said


def _verdict(gain: float, scale: float, better: str, worse: str) -> str:
    """``better`` or ``worse`` by the sign of ``gain``; a gain under ``SMALL`` of ``scale``
    (the larger of the two returns compared) is said to be too small to tell."""
    if abs(gain) < 1e-9:
        return "so far no difference"
    if abs(gain) < SMALL * scale:
        return (
            f"the difference is small (under {SMALL:.0%} of the returns compared): "
            "not enough to say whether following it helps"
        )
    return better if gain > 0 else worse


class Telemetry:
    """Per-rule figures for the run, updated after every step."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._figures: dict[str, RuleFigures] = {}
        # (path that fired, followed, return before that step)
        self._pending: list[tuple[str, bool, float]] = []
        self._episode_return = 0.0
        self.marks: list[int] = []  # episodes in which rules were added
        # Where the figures are counted elsewhere (the trainer's process), forgetting is told there.
        self.relay: Callable[[str | None, bool], None] | None = None

    def on_step(
        self,
        opportunity: Any,
        followed: bool,
        reward: float,
        episode_over: bool,
        no_advice: str,
        margin: float | None = None,
        trials: Any = None,
        *,
        fired: str | None = None,
    ) -> None:
        """One step: ``margin`` is Q(advised) - max Q(other) in the step's state, if known;
        ``trials`` the trainer's ``RuleTrials`` under "trial" retention (read as an episode ends);
        ``fired`` the rule that gave the advice where the opportunity carries no classification
        (a ``@kind multiple`` model: the rule whose conclusion the agent chose of the set)."""
        c = getattr(opportunity, "classification", None)
        path: str | None = None
        if c is not None and c.conclusion is not None and c.conclusion != no_advice:
            path = c.classification_path
        elif c is None:
            path = fired
        with self._lock:
            if path is not None:
                f = self._figures.get(path, RuleFigures())
                self._figures[path] = replace(
                    f,
                    fired=f.fired + 1,
                    followed=f.followed + followed,
                    now=f.now + followed,
                    margins=f.margins + (margin or 0.0),
                    measured=f.measured + (margin is not None),
                )
                self._pending.append((path, followed, self._episode_return))
            self._episode_return += reward
            if episode_over:
                seen: set[tuple[str, bool]] = set()
                for path, on, before in self._pending:
                    f = self._figures.get(path, RuleFigures())
                    after = self._episode_return - before
                    first = (path, on) not in seen
                    seen.add((path, on))
                    if on:
                        f = replace(
                            f,
                            returns=f.returns + after,
                            finished=f.finished + 1,
                            on_episodes=f.on_episodes + first,
                        )
                    else:
                        f = replace(
                            f,
                            off_returns=f.off_returns + after,
                            off_finished=f.off_finished + 1,
                            off_episodes=f.off_episodes + first,
                        )
                    self._figures[path] = f
                units = getattr(trials, "units", None) or {}
                self._figures = {
                    p: _with_trial(replace(f, recent=(*f.recent, f.now)[-RECENT:], now=0), units.get(p))
                    for p, f in self._figures.items()
                }
                self._pending.clear()
                self._episode_return = 0.0

    def rule_added(self, episode: int) -> None:
        with self._lock:
            if not self.marks or self.marks[-1] != episode:
                self.marks.append(episode)

    def forget(self, path: str | None = None, *, exact: bool = False) -> None:
        """Drop a deleted rule's figures (``exact``: that rule's only, for an edited rule;
        all of them when ``path`` is None: a reload)."""

        def gone(p: str) -> bool:
            return path is None or (p == path if exact else p.startswith(path))

        with self._lock:
            self._figures = {p: f for p, f in self._figures.items() if not gone(p)}
            self._pending = [item for item in self._pending if not gone(item[0])]
        if self.relay is not None:
            self.relay(path, exact)

    def set_figures(self, figures: dict[str, RuleFigures]) -> None:
        """Take the figures counted elsewhere (the trainer's process)."""
        with self._lock:
            self._figures = dict(figures)

    def figures(self) -> dict[str, RuleFigures]:
        with self._lock:
            return dict(self._figures)


def _with_trial(f: RuleFigures, unit: Any) -> RuleFigures:
    """``f`` with its trial unit's arms (a ``UnitRecord``; ``f`` as it was without one)."""
    if unit is None:
        return f
    return replace(
        f,
        trial_on=float(unit.on_return) if unit.on_episodes else None,
        trial_off=float(unit.off_return) if unit.off_episodes else None,
        trial_on_episodes=int(unit.on_episodes),
        trial_off_episodes=int(unit.off_episodes),
    )


def q_margin(q_row: Any, action: int | None) -> float | None:
    """Q(action) - max Q(other actions) in one state's row of a Q-table (None without one)."""
    if q_row is None or action is None or len(q_row) < 2:
        return None
    others = [float(v) for i, v in enumerate(q_row) if i != action]
    return float(q_row[action]) - max(others)


def rule_fired(trainer: Any, opportunity: Any, schema: Any) -> tuple[str | None, float | None]:
    """The rule that advised on ``opportunity``'s step where its classification does not say
    (a ``@kind multiple`` model: the rule whose conclusion, of the case's set, the agent's
    Q-values rated highest: what "trial" retention credits too), and its advice's Q-margin."""
    if getattr(opportunity, "classification", None) is not None:
        return None, advice_margin(trainer, opportunity, schema)
    kb = getattr(trainer, "kb", None)
    path = getattr(trainer, "_advice_path", None)
    if kb is None or path is None or not kb.header.multiple:
        return None, None
    try:
        conclusion = kb.node_at(path).conclusion
    except KeyError:
        return None, None
    q = getattr(trainer, "q", None)
    return path, None if q is None else q_margin(q[opportunity.state], schema.action_of(conclusion))


def advice_margin(trainer: Any, opportunity: Any, schema: Any) -> float | None:
    """The margin of the advice the model gave on ``opportunity``, from ``trainer``'s Q-table."""
    c = getattr(opportunity, "classification", None)
    q = getattr(trainer, "q", None)
    advice = getattr(c, "advice", None)
    if c is None or q is None or advice is None:
        return None
    return q_margin(q[opportunity.state], schema.action_of(advice))
