"""Both step-ins driven by keys only, as a person does: tab in the order one answers, and a
condition typed wherever the cursor is after ``enter`` ``enter`` lands in the condition field."""

from __future__ import annotations

import shutil

import pytest
from textual.widgets import Input

from rdrkit.multiple import STOP, cornerstone_changes
from rdrkit.syntax import bundled_path, format_condition, parse_condition, parse_file
from rdrkit.tui.screens.step_in import StepInScreen
from rdrkit.tui.screens.step_in_multiple import MultipleStepInScreen
from rdrkit.tui.widgets.difference_list import DifferenceList

from .helpers import make_app, new_kb_file, step_in, steps, sync, type_text, until
from .test_multiple_teach import FAR_LEFT_FALLING, _open_on

# Holds on FAR_LEFT_FALLING (-1.15, -0.02); "o" in "position" is the difference list's own key
STOP_LEFT = "position < -1.14 AND velocity < -0.019"


@pytest.fixture
def mc_file(tmp_path):
    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    return path


def _focused(app) -> str | None:
    return None if app.focused is None else app.focused.id


@sync
async def test_mcrdr_enter_enter_then_typing_writes_the_condition_and_enter_commits_it(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        assert screen.fix.key == "stop:TF"  # the first correction: stop line 22's GO LEFT
        assert not cornerstone_changes(
            app.session.kb, FAR_LEFT_FALLING, parse_condition(STOP_LEFT), STOP, "TF"
        )
        await pilot.press("enter", "enter")  # correct -> THEN -> the difference list
        assert isinstance(app.focused, DifferenceList)
        await type_text(pilot, STOP_LEFT)
        assert screen.query_one("#condition", Input).value == STOP_LEFT
        assert _focused(app) == "condition"
        assert not list(app._notifications)  # no "the side is set by the cornerstone" toasts
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
        await until(pilot, lambda: app.session.committed == 1)
    stop = parse_file(mc_file).node_at("TFT")  # the first exception of line 22
    assert stop.conclusion == STOP
    assert format_condition(stop.condition) == STOP_LEFT


@sync
async def test_a_condition_typed_fast_onto_the_list_arrives_whole(mc_file):
    """Keys that reached the list before the field took the cursor (fast typing, a paste in a
    terminal) are the condition's too: the list's own space and ``o`` included."""
    from textual import events

    from .helpers import _KEYS

    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await pilot.press("enter", "enter")
        assert isinstance(app.focused, DifferenceList)
        for ch in STOP_LEFT:  # all sent before any is handled, as a terminal sends a burst
            app.post_message(events.Key(_KEYS.get(ch, ch), ch))
        await until(pilot, lambda: len(screen.query_one("#condition", Input).value) >= len(STOP_LEFT))
        assert screen.query_one("#condition", Input).value == STOP_LEFT
        await pilot.press("tab", "space")  # on the list again: space ticks, as before
        assert isinstance(app.focused, DifferenceList)
        assert screen.query_one("#condition", Input).value != STOP_LEFT


@sync
async def test_a_condition_pasted_onto_the_list_goes_to_the_field(mc_file):
    from textual import events

    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await pilot.press("enter", "enter")
        assert isinstance(app.focused, DifferenceList)
        app.post_message(events.Paste(STOP_LEFT))
        await until(pilot, lambda: screen.query_one("#condition", Input).value == STOP_LEFT)
        assert _focused(app) == "condition"


@sync
async def test_mcrdr_tab_goes_in_the_order_one_answers(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await _open_on(app, pilot, FAR_LEFT_FALLING)
        order = ["corrections", "conclusions", "condition", "differences", "suggestions"]
        assert _focused(app) == order[0]
        for expected in order[1:]:
            await pilot.press("tab")
            assert _focused(app) == expected
        for expected in reversed(order[:-1]):
            await pilot.press("shift+tab")
            assert _focused(app) == expected


@sync
async def test_bound_keys_on_the_difference_list_keep_their_meaning(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await pilot.press("enter", "enter", "space")  # space ticks the first row
        assert isinstance(app.focused, DifferenceList)
        assert screen.query_one("#condition", Input).value.startswith("position <")


@sync
async def test_single_enter_then_typing_writes_the_condition_and_enter_commits_it(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 3)
        screen = await step_in(app, pilot)
        assert _focused(app) == "conclusions"
        conclusion = screen._conclusion()
        await pilot.press("enter")  # THEN -> the difference list
        assert isinstance(app.focused, DifferenceList)
        await type_text(pilot, "velocity > -1")
        assert _focused(app) == "condition"
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        await until(pilot, lambda: app.session.committed == 1)
    rule = parse_file(path).node_at("T")
    assert (format_condition(rule.condition), rule.conclusion) == ("velocity > -1", conclusion)


@sync
async def test_single_tab_goes_in_the_order_one_answers(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        order = ["conclusions", "condition", "differences", "suggestions"]
        assert _focused(app) == order[0]
        for expected in order[1:]:
            await pilot.press("tab")
            assert _focused(app) == expected


@sync
async def test_a_toast_said_again_replaces_the_one_shown(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await _open_on(app, pilot, FAR_LEFT_FALLING)
        await pilot.press("enter", "enter")
        assert isinstance(app.focused, DifferenceList)
        for _ in range(8):
            await pilot.press("o")  # the side is the cornerstone's: refused, with a toast each
        await pilot.pause()
        said = [n.message for n in app._notifications]  # what the toast rack draws
        assert said == ["the side is set by the cornerstone: the test must exclude it"]
        app.notify("something else")
        await pilot.pause()
        assert len(list(app._notifications)) == 2  # another message is a toast of its own
