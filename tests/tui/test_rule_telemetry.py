"""Per-rule telemetry: following a rule against passing it by where it fired (and its trial's
comparison), the Q-margin beside it, not the raw return after following."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
from textual.widgets import DataTable, Static

from rdrkit.agents.trial import UnitRecord
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.telemetry import MIN_EPISODES, RuleFigures, Telemetry, gain_cell, margin_words, q_margin

from .helpers import commit_rule, make_app, new_kb_file, steps, sync, until


def _step(path: str, conclusion: str = "GO LEFT"):
    return SimpleNamespace(classification=SimpleNamespace(conclusion=conclusion, classification_path=path))


def test_the_margin_is_the_advised_actions_value_over_the_best_other():
    assert q_margin(np.array([-3.0, -5.0, -4.0]), 0) == 1.0  # GO LEFT rated 1 above the best other
    assert q_margin(np.array([-3.0, -5.0, -4.0]), 2) == -1.0
    assert q_margin(None, 0) is None


def test_the_figures_average_the_margin_where_the_rule_fired_and_keep_recent_follows():
    t = Telemetry()
    t.on_step(_step("T"), True, -1.0, False, "EXPLORE", 2.0)
    t.on_step(_step("T"), False, -1.0, False, "EXPLORE", -1.0)
    t.on_step(
        _step("", "EXPLORE"), False, -1.0, True, "EXPLORE", 5.0
    )  # the root gives no advice: not counted
    f = t.figures()["T"]
    assert (f.fired, f.followed, f.margin) == (2, 1, 0.5)
    assert f.recent == (1,) and f.now == 0  # one follow in the finished episode
    assert "" not in t.figures()


def _episode(t: Telemetry, steps, trials=None) -> None:
    """Feed ``steps`` ((path or None for the root, followed, reward)); the last ends the episode."""
    for i, (path, followed, reward) in enumerate(steps):
        step = _step(path) if path is not None else _step("", "EXPLORE")
        t.on_step(step, followed, reward, i == len(steps) - 1, "EXPLORE", None, trials)


# Returns from each step to the episode's end (-7 in all): -7 (followed), -6 (passed by),
# -4 (the root's), -3 (followed).
_ONE = [("T", True, -1.0), ("T", False, -2.0), (None, False, -1.0), ("T", True, -3.0)]


def test_the_returns_after_following_and_after_passing_by_are_kept_apart():
    t = Telemetry()
    _episode(t, _ONE)
    f = t.figures()["T"]
    assert (f.returns, f.finished, f.on_episodes) == (-10.0, 2, 1)
    assert (f.off_returns, f.off_finished, f.off_episodes) == (-6.0, 1, 1)
    assert (f.mean_return, f.mean_return_off) == (-5.0, -6.0)
    assert f.follow_gain is None  # one episode of each: not enough to compare
    for _ in range(MIN_EPISODES - 1):
        _episode(t, _ONE)
    f = t.figures()["T"]
    assert (f.finished, f.on_episodes, f.off_finished, f.off_episodes) == (6, 3, 3, 3)
    assert f.follow_gain == 1.0  # -5 after following against -6 after passing by
    t.on_step(_step("T"), False, -100.0, False, "EXPLORE")  # an episode not finished: not counted yet
    assert t.figures()["T"].off_finished == 3 and t.figures()["T"].follow_gain == 1.0
    row = t.figures()["T"].as_dict("T", 2)
    assert row["follow_gain"] == 1.0 and row["mean_return_after_unfollowed"] == -6.0
    assert (row["followed_finished"], row["unfollowed_finished"], row["unfollowed_episodes"]) == (6, 3, 3)
    assert row["trial_gain"] is None


def test_a_rule_never_passed_by_has_no_follow_gain():
    t = Telemetry()
    for _ in range(5):
        _episode(t, [("T", True, -1.0), ("T", True, -1.0)])
    f = t.figures()["T"]
    assert f.follow_gain is None and f.off_episodes == 0 and gain_cell(f) == ""
    assert "not enough unfollowed firings to compare yet" in margin_words(f, "GO LEFT")


def test_the_trial_comparison_is_read_from_the_trainers_units_as_an_episode_ends():
    unit = UnitRecord()
    unit.on_episodes, unit.on_return, unit.off_episodes, unit.off_return = 4, -120.0, 1, -1000.0
    t = Telemetry()
    _episode(t, _ONE, SimpleNamespace(units={"T": unit}))
    f = t.figures()["T"]
    assert (f.trial_on, f.trial_off, f.trial_on_episodes, f.trial_off_episodes) == (-120.0, -1000.0, 4, 1)
    assert f.trial_gain == 880.0 and gain_cell(f) == "+880 (trial)"  # the trial first
    assert t.figures()["T"].as_dict("T", 2)["trial_gain"] == 880.0
    unit.off_episodes = 0  # only one arm tried: no trial comparison
    _episode(t, _ONE, SimpleNamespace(units={"T": unit}))
    assert t.figures()["T"].trial_gain is None


def _figures(on: float, off: float, on_eps: int = 3, off_eps: int = 3, margin: float | None = None):
    return RuleFigures(
        fired=20,
        followed=10,
        returns=on * 10,
        finished=10,
        off_returns=off * 10,
        off_finished=10,
        on_episodes=on_eps,
        off_episodes=off_eps,
        margins=0.0 if margin is None else margin,
        measured=0 if margin is None else 1,
    )


def test_the_words_say_only_what_the_figures_show():
    better = margin_words(_figures(-50.0, -80.0), "GO LEFT")
    assert "followed, the rest of the episode returned -50 on average (10 firings, 3 episodes)" in better
    assert "from where it was passed by, -80 (10 firings, 3 episodes)" in better
    assert "following it has done better than the agent's own choice so far" in better
    worse = margin_words(_figures(-80.0, -50.0), "GO LEFT")
    assert "following it has done worse than the agent's own choice so far" in worse
    assert "no difference" in margin_words(_figures(-50.0, -50.0), "GO LEFT")
    small = margin_words(_figures(-496.0, -500.0), "GO LEFT")  # +4 on -500: under 5%
    assert "the difference is small (under 5% of the returns compared)" in small
    assert "better" not in small and "worse" not in small
    few_off = margin_words(_figures(-50.0, -80.0, off_eps=MIN_EPISODES - 1), "GO LEFT")
    assert "not enough unfollowed firings to compare yet" in few_off and "better" not in few_off
    few_on = margin_words(_figures(-50.0, -80.0, on_eps=1), "GO LEFT")
    assert "not enough followed firings to compare yet" in few_on
    # the Q-margin is said as a figure, never as the agent's verdict on the rule
    q = margin_words(_figures(-50.0, -80.0, margin=-0.5), "GO LEFT")
    assert q.endswith("Q-value of GO LEFT minus the best other action there: -0.5")
    assert "agrees" not in q and "harmful" not in q
    trial = replace(_figures(-80.0, -50.0), trial_on=-120.0, trial_off=-1000.0, trial_on_episodes=4)
    assert "in its trials" not in margin_words(trial, "GO LEFT")  # no unfollowed trial episode yet
    trial = replace(trial, trial_off_episodes=1)
    said = margin_words(trial, "GO LEFT")
    assert (
        "in its trials, episodes where the agent followed it returned -120 (a running mean of 4 episodes"
        in said
    )
    assert "where it did not -1000 (1)" in said and "following it has done better" in said


@sync
async def test_the_browser_shows_the_follow_gain_and_its_words(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(140, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        figures = {"T": _figures(-50.0, -80.0, margin=-0.25)}
        app.telemetry.set_figures(figures)  # as the trainer's process relays them
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down")
        await pilot.pause()
        browser = app.screen
        table = browser.query_one(DataTable)
        labels = [str(c.label) for c in table.columns.values()]
        assert labels[3:5] == ["follow gain", "Q margin"]
        assert table.get_row_at(1)[3:5] == ["+30", "-0.25"]
        words = str(browser.query_one("#rule-figures", Static).render())
        assert "following it has done better than the agent's own choice so far" in words
        browser.show_figures({"T": replace(figures["T"], off_episodes=1)})
        await pilot.pause()
        assert table.get_row_at(1)[3] == ""
        words = str(browser.query_one("#rule-figures", Static).render())
        assert "not enough unfollowed firings to compare yet" in words


@sync
async def test_the_browser_reads_the_live_figures_in_words(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(140, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")  # fires on every step
        await steps(app, pilot, 30)
        figures = app.telemetry.figures()["T"]
        assert figures.fired == 30 and figures.margin is not None
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down")
        await pilot.pause()
        table = app.screen.query_one(DataTable)
        assert table.get_row_at(1)[3] == gain_cell(figures)
        assert table.get_row_at(1)[4] == f"{figures.margin:+.3g}"
        words = str(app.screen.query_one("#rule-figures", Static).render())
        assert "fired 30 times" in words
        assert f"Q-value of GO RIGHT minus the best other action there: {figures.margin:+.3g}" in words
        # one episode at most in 30 steps: too few to compare, and the words say so
        assert figures.follow_gain is None and "not enough" in words
