"""The teaching session driven through its UI (Pilot), on the fake trainer."""

from __future__ import annotations

from textual.widgets import Input, Static

from rdrkit.syntax import format_condition, parse_file
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.help import HelpScreen
from rdrkit.tui.screens.review_changes import ReviewChangesScreen
from rdrkit.tui.screens.step_in import StepInScreen
from rdrkit.tui.widgets.stats_panel import StatsPanel

from .helpers import commit_rule, make_app, new_kb_file, step_in, steps, sync, until, write_rule

SIZE = (100, 32)


def _rules(path):
    kb = parse_file(path)
    return [(p, format_condition(n.condition), n.conclusion, n) for p, n in kb.nodes()]


@sync
async def test_add_a_rule_through_the_ui_and_find_it_in_the_file(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 3)
        screen = await step_in(app, pilot)
        case = screen.case
        await write_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        await steps(app, pilot, 1)  # the agent goes on, with the rule in its model
        assert app.loop.trainer.kb == app.session.kb
    rules = _rules(path)
    assert [(p, c, k) for p, c, k, _ in rules] == [
        ("", "TRUE", "EXPLORE"),
        ("T", "velocity > -1", "GO RIGHT"),
    ]
    node = rules[1][3]
    assert dict(node.cornerstone) == dict(case)
    assert node.provenance.by == "user:tester"
    assert (node.provenance.episode, node.provenance.step) == (0, 3)
    assert node.provenance.at


@sync
async def test_an_invalid_condition_is_refused_with_a_visible_message(tmp_path):
    path = new_kb_file(tmp_path)
    before = path.read_text()
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO LEFT", "velocity >> 0", keys=True)
        await pilot.pause()
        assert isinstance(app.screen, StepInScreen)  # still there: nothing committed
        message = str(app.screen.query_one("#check", Static).render())
        assert "✗" in message and "cannot be added" in message
        await pilot.press("ctrl+u")
        await pilot.press("p", "o", "s")  # an unknown feature, checked as it is typed
        message = str(app.screen.query_one("#check", Static).render())
        assert "unknown feature 'pos'" in message and "position" in message
        await pilot.press("escape")  # agree: back to training
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
    assert path.read_text() == before


@sync
async def test_a_rule_that_holds_on_the_case_only_is_required(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO LEFT", "velocity > 1")  # false on every case
        await pilot.pause()
        assert isinstance(app.screen, StepInScreen)
        assert "does not hold on this case" in str(app.screen.query_one("#check", Static).render())
        await pilot.press("escape")
    assert len(_rules(path)) == 1


@sync
async def test_undo_removes_the_last_rule_from_the_file(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: len(_rules(path)) == 2)
        await pilot.press("u")
        await until(pilot, lambda: len(_rules(path)) == 1)
        await steps(app, pilot, 1)
        assert app.loop.trainer.kb == app.session.kb
        await pilot.press("u")  # nothing left to undo: a warning, no change
        await pilot.pause()
    assert len(_rules(path)) == 1


@sync
async def test_an_outside_edit_is_detected_and_not_overwritten(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        edited = path.read_text() + "# edited by someone else\n"
        path.write_text(edited)
        app._watch_file()  # the 1-second timer's check, without waiting for it
        await pilot.pause()
        assert app.query_one(StatsPanel).file_state == "changed on disk"
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        assert path.read_text() == edited  # the session did not overwrite it
        assert app.session.dirty and app.query_one(StatsPanel).file_state == "NOT SAVED"
        await pilot.press("q")  # something is unsaved: quitting asks
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("c")
        await until(pilot, lambda: not isinstance(app.screen, ChoiceScreen))
        assert app.is_running
        await pilot.press("ctrl+r")  # reload: the outside edit wins, after asking
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("r")
        await until(pilot, lambda: not app.session.dirty)
        assert len(app.session.kb) == 1
    assert path.read_text() == edited


@sync
async def test_quit_does_not_ask_when_everything_is_saved(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await pilot.press("q")
        await pilot.pause()
        assert not isinstance(app.screen, ChoiceScreen)
    assert app.return_code == 0


@sync
async def test_a_rule_that_changes_a_cornerstone_is_reviewed_before_it_is_committed(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 2)
        screen = await step_in(app, pilot)
        assert screen.cornerstone is not None  # the first rule's case
        await write_rule(app, pilot, "GO LEFT", "position < 1")  # true on both cases
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        assert len(app.screen.changed) == 1
        await pilot.press("escape")  # refine
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
        await pilot.press("enter")  # submit the same rule again
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        await pilot.press("ctrl+s")  # accept the change
        await until(pilot, lambda: not isinstance(app.screen, (StepInScreen, ReviewChangesScreen)))
    rules = _rules(path)
    assert [(p, c, k) for p, c, k, _ in rules][-1] == ("TT", "position < 1", "GO LEFT")


@sync
async def test_suggestion_is_one_key_and_agreeing_is_one_key(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 2)
        screen = await step_in(app, pilot)
        assert screen.suggestions
        await pilot.press("ctrl+g")
        assert screen.query_one("#condition", Input).value == screen.suggestions[0].text
        assert "✓ valid" in str(screen.query_one("#check", Static).render())
        await pilot.press("escape")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        await steps(app, pilot, 1)
    assert len(_rules(path)) == 1


@sync
async def test_training_keys_run_pause_and_speed(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("space")
        await until(pilot, lambda: app.loop.total_steps > 5)
        speed = app.loop.speed
        await pilot.press("plus")
        assert app.loop.speed != speed
        await pilot.press("space")
        assert not app.loop.running
        await pilot.press("question_mark")
        await pilot.pause()
        assert isinstance(app.screen, HelpScreen)
        assert "Teaching an agent" in app.screen.query_one("#help-text").content.markup
        await pilot.press("space")  # training keys do nothing under the help
        assert not app.loop.running
        await pilot.press("escape")


@sync
async def test_ticking_difference_rows_builds_the_condition_and_commits_it(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 2)
        screen = await step_in(app, pilot)
        await pilot.press("home", "enter")  # pick GO LEFT: the difference list takes the keys
        diffs = screen.query_one("#differences")
        assert diffs.has_focus
        await pilot.press("down", "space")  # tick velocity: a threshold on the side of the case
        field = screen.query_one("#condition", Input)
        row = diffs.rows[1]
        assert row.feature == "velocity" and field.value == row.test
        await pilot.press("up", "space")  # and position: joined with AND
        assert field.value == f"{diffs.rows[0].test} AND {row.test}"
        await pilot.press("right")  # the threshold moves, and stays on the case's side
        assert field.value.startswith(diffs.rows[0].test) and "✓ valid" in str(
            screen.query_one("#check", Static).render()
        )
        await pilot.press("ctrl+s")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
    assert [c for _, c, _, _ in _rules(path)][1] == field.value


@sync
async def test_the_trainer_in_a_process_of_its_own_steps_in_and_takes_the_rule(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path, process=True)
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.snapshot is not None, timeout=30)  # the process started
        screen = await step_in(app, pilot)
        await write_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        await steps(app, pilot, 2)  # the child got the new tree: its model now says GO RIGHT
        assert app.snapshot.model is not None and app.snapshot.model.startswith("GO RIGHT")
        await pilot.press("q")
    rules = _rules(path)
    assert [(p, c, k) for p, c, k, _ in rules][1] == ("T", "velocity > -1", "GO RIGHT")
    assert dict(rules[1][3].cornerstone) == dict(screen.case)
