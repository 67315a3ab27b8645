"""Breakpoints (the language and the pause), rewinding in step-in, and the rule browser."""

from __future__ import annotations

from rdrkit.syntax import parse_file
from rdrkit.tui.breakpoints import Breakpoint, parse_breakpoint
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.screens.step_in import StepInScreen

from .helpers import commit_rule, make_app, new_kb_file, steps, sync, until

FEATURES = ("position", "velocity")


def test_the_breakpoint_language_and_its_refusals():
    assert parse_breakpoint("velocity < 0", FEATURES).kind == "condition"
    assert parse_breakpoint("line 7", FEATURES) == Breakpoint("line", "line 7", number=7)
    assert parse_breakpoint("steps 300", FEATURES).number == 300
    assert parse_breakpoint("crash", FEATURES).kind == "crash"
    assert "unknown feature 'speed'" in parse_breakpoint("speed > 1", FEATURES)
    assert "whole number" in parse_breakpoint("line -2", FEATURES)
    assert isinstance(parse_breakpoint("velocity <", FEATURES), str)


@sync
async def test_a_condition_breakpoint_pauses_into_step_in_and_rewind_teaches_on_an_earlier_step(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path, breakpoints=(parse_breakpoint("velocity < 0", FEATURES),))
    async with app.run_test(size=(100, 32)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("space")  # run: the breakpoint stops it
        await until(pilot, lambda: isinstance(app.screen, StepInScreen), timeout=20)
        screen = app.screen
        assert "breakpoint" in screen.reason and screen.case["velocity"] < 0
        now = screen.case
        await pilot.press("pageup")  # one step back
        await until(pilot, lambda: app.screen.index == len(app.screen.history) - 2)
        earlier = app.screen.case
        assert earlier != now
        await pilot.press("ctrl+o")  # stop reviewing: training goes on, no more breakpoints
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        assert not any(b.enabled for b in app.advisor.breakpoints)


@sync
async def test_the_rule_browser_deletes_a_leaf_and_undo_redo_go_both_ways(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(120, 32)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 3)
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down", "d")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("d")
        await until(pilot, lambda: len(parse_file(path)) == 1)
        await pilot.press("u")  # undo the delete
        await until(pilot, lambda: len(parse_file(path)) == 2)
        await pilot.press("u")  # undo the rule itself
        await until(pilot, lambda: len(parse_file(path)) == 1)
        await pilot.press("y", "y")  # and redo both
        await until(pilot, lambda: len(parse_file(path)) == 1 and not app.session.can_redo)
        await pilot.press("escape")
    assert len(parse_file(path)) == 1 and app.session.can_undo
