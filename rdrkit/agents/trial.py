"""Trial retention: each unit of kept advice is followed while following it has paid off.

A *unit* is what the agent judges as one: each rule of the RDR agent's model (by its node's
path), or the whole of a state-based advisor's kept advice (``ACTIONS``: the retained actions;
``EVALUATIONS``: the replayed evaluations). In every episode a unit is either followed
whenever it applies (reuse probability 1) or not at all (0), and the episode's return is
credited to that arm of every unit that applied at least once in it. The arm a unit takes
is the one with the better running mean return (a new unit, and one never tried unfollowed,
is followed: the teacher is trusted first; a tie goes to not following, so advice that does
not help is dropped); now and then, one unit per episode is put on *trial* and takes the
other arm, after 1, ``growth``, ``growth**2``, ... episodes in which it applied, so both arms
keep getting data but a settled unit costs fewer and fewer trials.

In an episode where the unit on trial applied, only that unit is credited, so each unit's
two arms are compared with every other unit on its own preferred arm. The running means weigh episode ``n`` of an arm by ``max(1 / n, step)``: a plain mean of
the first few episodes, then an exponential recency weighting, because the agent's own
policy (the unfollowed arm) improves as it learns.

"trial-recheck" (``margin > 0``) is the same but for one thing: a unit followed for a lead
smaller than ``margin`` times the unfollowed arm's size (its return's absolute value) keeps
its trial schedule at its start, so it is put on trial again after the next episode it
applies in, until the lead grows or the unfollowed arm (the improving agent) overtakes it.

Both engines run this code between episodes (the reference ``Trainer`` and the compiled
engine's episode hook), so its floats are the same in both. docs/agents.md ("Trial
retention") says why it is built this way and where it fails.
"""

from __future__ import annotations

__all__ = ["ACTIONS", "EVALUATIONS", "RuleTrials", "UnitRecord"]

#: The unit of a state-based advisor's retained actions (``pi``, ``state``, ``pi-noppr``).
ACTIONS = "actions"
#: The unit of a persistent evaluative agent's replayed evaluations (``pe``).
EVALUATIONS = "evaluations"


class UnitRecord:
    """What the agent has seen of one unit of advice (plain attributes, read by the TUI).

    ``follows``: whether the unit is followed in the current episode; ``on_trial``: whether
    that is its trial arm. ``on_episodes``/``on_return``: how many episodes it applied in
    while followed, and their running mean return; ``off_episodes``/``off_return`` the same
    while not followed. ``trials``: trials taken; ``since_trial``: episodes it applied in
    since its last trial (or since it was made).
    """

    __slots__ = (
        "fired",
        "follows",
        "fresh",
        "off_episodes",
        "off_return",
        "on_episodes",
        "on_return",
        "on_trial",
        "since_trial",
        "trials",
    )

    def __init__(self) -> None:
        self.follows = True
        self.on_trial = False
        self.fired = False
        self.fresh = True  # made during this episode: it is not credited with it
        self.on_episodes = 0
        self.on_return = 0.0
        self.off_episodes = 0
        self.off_return = 0.0
        self.trials = 0
        self.since_trial = 0

    def preferred(self) -> bool:
        """Whether following is the better arm so far (trusted until both arms have data)."""
        if self.on_episodes == 0 or self.off_episodes == 0:
            return True
        return self.on_return > self.off_return

    def close(self, margin: float) -> bool:
        """Whether following leads, but by less than ``margin`` times the unfollowed arm's
        size: a lead the agent's own learning may soon erase ("trial-recheck"; never with 0)."""
        lead = self.advantage()
        return lead is not None and 0.0 < lead < margin * abs(self.on_return)

    def advantage(self) -> float | None:
        """Running mean return followed minus not followed; None until both arms have data."""
        if self.on_episodes == 0 or self.off_episodes == 0:
            return None
        return self.on_return - self.off_return


class RuleTrials:
    """One run's units of advice and their trials (``TRIAL_GROWTH``, ``TRIAL_STEP``, and the
    retention's margin: ``TRIAL_MARGINS``)."""

    def __init__(self, growth: float, step: float, margin: float = 0.0) -> None:
        self.growth = growth
        self.step = step
        self.margin = margin
        self.units: dict[str, UnitRecord] = {}  # in the order they were made

    def unit(self, key: str) -> UnitRecord:
        """The unit ``key``, made (followed, untried) the first time it is named."""
        record = self.units.get(key)
        if record is None:
            record = self.units[key] = UnitRecord()
        return record

    def follows(self, key: str) -> bool:
        """Whether unit ``key`` applies and is followed on this step (it is marked as applied)."""
        record = self.unit(key)
        record.fired = True
        return record.follows

    def plan(self) -> None:
        """Each unit's arm for the episode that starts: its preferred arm, or one unit's trial."""
        trial_taken = False
        for record in self.units.values():
            record.fresh = False
            preferred = record.preferred()
            due = (
                record.on_episodes + record.off_episodes > 0
                and record.since_trial >= self.growth**record.trials
            )
            record.on_trial = due and not trial_taken
            trial_taken = trial_taken or record.on_trial
            record.follows = preferred != record.on_trial

    def end_episode(self, episode_return: float) -> None:
        """Credit the episode's return to the arm of every unit that applied in it.

        In an episode where a unit on trial applied, only that unit is credited: the others
        kept their arms, and crediting them with a trial's return (often a bad one: a good
        rule not followed) would make them look worse than they are.
        """
        on_trial = [r for r in self.units.values() if r.on_trial and r.fired and not r.fresh]
        credited = on_trial if on_trial else [r for r in self.units.values() if r.fired and not r.fresh]
        for record in credited:
            was = record.preferred()
            informed = record.on_episodes > 0 and record.off_episodes > 0
            if record.follows:
                record.on_episodes += 1
                weight = max(1.0 / record.on_episodes, self.step)
                record.on_return += weight * (episode_return - record.on_return)
            else:
                record.off_episodes += 1
                weight = max(1.0 / record.off_episodes, self.step)
                record.off_return += weight * (episode_return - record.off_return)
            if record.on_trial:
                record.trials += 1
                record.since_trial = 0
            else:
                record.since_trial += 1
            if record.close(self.margin) or (informed and record.preferred() != was):
                # the evidence changed its mind, or its lead is too small to last: check again soon
                record.trials = 0
        for record in self.units.values():
            record.fired = False
        self.plan()

    def share_followed(self) -> float:
        """The share of units followed in this episode (1.0 with none yet: advice would be)."""
        if not self.units:
            return 1.0
        return sum(r.follows for r in self.units.values()) / len(self.units)
