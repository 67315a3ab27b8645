"""Defects found in the teaching session's second review, each driven through the UI."""

from __future__ import annotations

import pytest
from textual.widgets import Input, RichLog

from rdrkit.engine import remove_leaf
from rdrkit.syntax import format_kb, parse_file
from rdrkit.tui.loop_controls import SPEEDS, next_speed
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.edit_rule import EditRuleScreen
from rdrkit.tui.screens.review_changes import ReviewChangesScreen
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.screens.step_in import StepInScreen
from rdrkit.tui.widgets.difference_list import DifferenceList

from .helpers import commit_rule, make_app, new_kb_file, step_in, steps, sync, until, write_rule


async def _commit_exception(app, pilot, conclusion: str) -> str:
    """Step in and commit a rule whose condition is the first difference-list row's test (it
    holds on this case and excludes the cornerstone, so no review comes up); returns it."""
    screen = await step_in(app, pilot)
    row = next(r for r in screen.query_one(DifferenceList).rows if r.offers and r.size)
    await write_rule(app, pilot, conclusion, row.test)
    await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
    return row.test


def _log_text(app) -> str:
    return "\n".join(strip.text for strip in app.main.query_one("#events", RichLog).lines)


@sync
async def test_a_long_log_line_wraps_within_a_narrow_log(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(60, 20)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        app._note("a long line " + "word " * 30 + "THE-END")
        await pilot.pause()
        log = app.main.query_one("#events", RichLog)
        assert "THE-END" in _log_text(app)
        # Every line fits the log: nothing is drawn past its right edge, so nothing is cut.
        assert max(strip.cell_length for strip in log.lines) <= log.scrollable_content_region.width


@sync
async def test_the_log_gives_a_rules_line_as_it_is_now_not_when_it_was_written(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(120, 36)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        line = app.session.line_of("T")
        await until(pilot, lambda: f"saved, line {line}" in _log_text(app))
        await pilot.press("u")  # the rule is gone: its log line must not name a line any more
        await until(pilot, lambda: "no longer in the tree" in _log_text(app))
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO LEFT", "position < 1")  # lands where the first one was
        assert app.session.line_of("T") == line
        await until(pilot, lambda: _log_text(app).count(f"line {line}") == 1)
        log = _log_text(app)
        assert "velocity > -1" in log.split("no longer in the tree")[0]
        assert "position < 1: GO LEFT  (saved, line" in log


@sync
async def test_after_a_reload_the_session_counts_its_rules_still_in_the_file(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(120, 36)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 30)
        await _commit_exception(app, pilot, "GO LEFT")  # an exception of the first
        assert app.session.committed == 2
        # Someone else removes the second rule; the session reloads the file.
        kb = parse_file(path)
        path.write_text(format_kb(remove_leaf(kb, "TT")), encoding="utf-8")
        await until(pilot, lambda: app._conflict, timeout=5)
        await pilot.press("ctrl+r")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("r")  # drop the undo history and reload
        await until(pilot, lambda: len(app.session.kb) == 2)
        assert app.session.committed == 1  # the exit summary's "added in this session"
        await pilot.press("u")  # nothing to undo after a reload
        assert app.session.committed == 1


@sync
async def test_keys_shown_are_the_keys_that_work_where_the_focus_is(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 36)) as pilot:
        await steps(app, pilot, 3)
        assert app.screen.active_bindings["q"].binding.description == "Quit"
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 3)
        screen = await step_in(app, pilot)
        assert screen.active_bindings["escape"].binding.description == "Agree"
        screen.query_one("#condition", Input).focus()
        await pilot.pause()
        shown = screen.active_bindings
        # In the editor q and ? are letters: the footer offers ^c Quit and f1 Help instead.
        assert "q" not in shown and "question_mark" not in shown
        assert shown["ctrl+c"].binding.description == "Quit" and shown["ctrl+c"].binding.show
        assert shown["f1"].binding.description == "Help"
        await pilot.press("q")
        assert isinstance(app.screen, StepInScreen) and screen.query_one("#condition", Input).value == "q"
        await pilot.press("backspace")
        await write_rule(app, pilot, "GO LEFT", "position < 1")  # changes the first rule's cornerstone
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        assert app.screen.active_bindings["escape"].binding.description == "Refine the rule"
        await pilot.press("escape")
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
        await pilot.press("ctrl+c")  # quits from the editor too (asking first: a rule is being written)
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))


@sync
async def test_the_edit_screen_has_the_step_in_difference_list(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 30)
        await _commit_exception(app, pilot, "GO LEFT")  # cornerstone: step 31's case
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down", "down", "e")
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        screen = app.screen
        diffs = screen.query_one(DifferenceList)
        assert diffs.has_cornerstone  # this rule's cornerstone against its parent's
        first = app.session.kb.node_at("T").cornerstone
        assert {r.feature: r.other for r in diffs.rows} == dict(first)
        row = next(i for i, r in enumerate(diffs.rows) if r.offers)
        diffs.focus()
        diffs.cursor = row
        await pilot.press("space")
        await pilot.pause()
        condition = screen.query_one("#condition", Input).value
        assert condition and condition == diffs.condition
        assert "✓ valid" in str(screen.query_one("#check").render())


def test_both_loops_take_the_same_controls():
    from rdrkit.tui.training_loop import TrainingLoop

    loop = TrainingLoop(object(), lambda s: None, running=False, speed=100)
    loop.change_speed(+1)
    assert loop.speed == 300
    loop.set_speed(None)
    loop.change_speed(+1)
    assert loop.speed is None  # the fastest stays the fastest
    assert next_speed(1, -1) == 1 and next_speed(7, 0) == 100 and next_speed(None, -1) == SPEEDS[-2]
    loop.set_running(True)
    assert loop.running
    loop.stop()
    assert loop.stopped
    with pytest.raises(ValueError, match="unknown control"):
        loop.control("faster")


def test_no_freeze_after_a_step_in_of_any_length():
    from rdrkit.tui.training_loop import TrainingLoop

    for rest, interactive in ((0.1, 2.0), (0.0, 2.0)):  # in a thread, in the training process
        loop = TrainingLoop(object(), lambda s: None, speed=None, rest=rest, rest_interactive=interactive)
        loop.hold(5.0)  # keys were pressed in step-in: the interactive rest applies
        # A batch whose one step waited ten minutes for the person's answer rests no longer
        # than a batch of full-speed steps would.
        assert loop.rest_after(600.0, 1, None) == loop.rest_after(0.04, 500, None) <= 0.1
    loop.set_speed(10)
    assert loop.rest_after(600.0, 1, 10) < 0  # at a set speed: no rest and no catching up


@sync
async def test_the_then_title_names_the_conclusion_a_commit_gives_even_after_a_late_event(tmp_path):
    from textual.widgets import Label, OptionList

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        picker = screen.query_one("#conclusions", OptionList)
        picker.highlighted = screen.conclusions.index("DO NOTHING")
        await pilot.pause()
        # An OptionHighlighted for GO LEFT handled after the move (as once after enter from the
        # editor): the title must still name what is highlighted, which is what is committed.
        late = picker.get_option_at_index(screen.conclusions.index("GO LEFT"))
        picker.post_message(OptionList.OptionHighlighted(picker, late, screen.conclusions.index("GO LEFT")))
        await pilot.pause()
        title = str(screen.query_one("#then-label", Label).render())
        assert title.endswith("DO NOTHING") and screen._conclusion() == "DO NOTHING"
        await write_rule(app, pilot, "DO NOTHING", "velocity > -1")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        assert {n.conclusion for _, n in app.session.kb.nodes()} >= {"DO NOTHING"}


@sync
async def test_the_logs_rule_lines_are_coloured_as_rdr(tmp_path):
    from rdrkit.highlight.terminal import highlighted

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: "rule IF" in _log_text(app))
        entry = next(e for e in reversed(app.main._entries) if e[0].startswith("rule IF"))
        text = app.main._entry_text(*entry)
    rule = entry[3]
    assert rule == "IF velocity > -1: GO RIGHT"
    at = text.plain.index(rule)
    spans = {(s.start - at, s.end - at, str(s.style)) for s in text.spans if s.start >= at}
    wanted = {(s.start, s.end, str(s.style)) for s in highlighted(rule).spans}
    assert wanted and wanted <= spans  # the keyword, the feature, the number, the conclusion
    assert text.plain.startswith("rule IF velocity > -1: GO RIGHT  (saved, line ")


@sync
async def test_a_test_typed_in_another_spacing_keeps_its_row_ticked(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 4)
        screen = await step_in(app, pilot)
        diffs = screen.query_one(DifferenceList)
        await pilot.press("enter")  # to the difference list
        await pilot.press("space")
        test = diffs.rows[0].test
        assert diffs.rows[0].ticked
        field = screen.query_one("#condition", Input)
        field.value = test.replace(" ", "")  # the same test, typed without spaces
        await pilot.pause()
        assert diffs.rows[0].ticked and diffs.rows[0].test == test
        field.value = test.replace(" ", "") + "1"  # another threshold: the row no longer shows it
        await pilot.pause()
        assert not diffs.rows[0].ticked


@sync
async def test_typing_and_after_a_tick_keeps_the_row_ticked_and_ticks_a_typed_rows_test(tmp_path):
    from .helpers import type_text

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 4)
        screen = await step_in(app, pilot)
        diffs = screen.query_one(DifferenceList)
        await pilot.press("enter")  # to the difference list
        await pilot.press("space")  # tick the first row
        first, second = diffs.rows[0], diffs.rows[1]
        assert first.ticked and not second.ticked and second.offers
        screen.query_one("#condition", Input).focus()
        await pilot.press("end")
        await type_text(pilot, " AND " + second.test)  # key by key, through text that drops the tick
        await pilot.pause()
        assert screen.query_one("#condition", Input).value == f"{first.test} AND {second.test}"
        assert diffs.rows[0].ticked and diffs.rows[1].ticked
