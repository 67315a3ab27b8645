"""Each defect a teacher found in the first edition, driven through the UI so it cannot return."""

from __future__ import annotations

import os

from textual.widgets import Footer, Input, Static

from rdrkit.kb import Case
from rdrkit.syntax import format_kb, parse_condition, parse_file
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.review_changes import ReviewChangesScreen
from rdrkit.tui.screens.review_marks import ReviewMarksScreen
from rdrkit.tui.screens.save_as import SaveAsScreen
from rdrkit.tui.screens.step_in import StepInScreen
from rdrkit.tui.session import TeachSession

from .helpers import MC, commit_rule, make_app, new_kb_file, step_in, steps, sync, until, write_rule

SIZE = (100, 32)


@sync
async def test_a_file_that_cannot_be_written_offers_save_as_and_loses_nothing(tmp_path, monkeypatch):
    import rdrkit.fileio

    path = new_kb_file(tmp_path)
    before = path.read_text()
    real = rdrkit.fileio.write_atomic_bytes

    def refuse(target, text):
        if os.fspath(target) == os.fspath(path):
            raise PermissionError(13, "Permission denied")
        return real(target, text)

    monkeypatch.setattr(rdrkit.fileio, "write_atomic_bytes", refuse)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: isinstance(app.screen, SaveAsScreen))
        assert app.session.dirty and "Permission denied" in app.session.save_error
        assert "NOT SAVED" in str(app.main.query_one("#title-bar", Static).render())
        other = tmp_path / "elsewhere.rdr"
        field = app.screen.query_one(Input)
        field.value = str(other)
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, SaveAsScreen))
        assert app.session.path == other and not app.session.dirty
    assert path.read_text() == before  # the refused file is untouched
    assert [n.conclusion for _, n in parse_file(other).nodes()] == ["EXPLORE", "GO RIGHT"]


@sync
async def test_quitting_with_rules_not_written_exits_1(tmp_path, monkeypatch):
    import rdrkit.fileio

    path = new_kb_file(tmp_path)
    monkeypatch.setattr(
        rdrkit.fileio, "write_atomic_bytes", lambda *a: (_ for _ in ()).throw(PermissionError(13, "no"))
    )
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await until(pilot, lambda: isinstance(app.screen, SaveAsScreen))
        await pilot.press("escape")  # keep it in the session
        await pilot.press("q")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("d")
    assert app.return_code == 1


def _kb_with_right(tmp_path):
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC, user="t")
    session.add_rule(Case.of(position=-0.5, velocity=0.0), parse_condition("velocity > -1"), "GO RIGHT")
    return path


@sync
async def test_review_of_a_common_conclusion_asks_once_per_episode_and_can_be_stopped(tmp_path):
    app = make_app(_kb_with_right(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.loop is not None)
        app.advisor.review = {"GO RIGHT"}
        await pilot.press("n")
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
        assert "review" in app.screen.reason
        await pilot.press("escape")  # agree: this rule is fine here
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        await steps(app, pilot, 5)  # the same rule, the same episode: not asked again
        assert not isinstance(app.screen, StepInScreen)
        app.advisor._agreed.clear()
        await pilot.press("n")
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
        await pilot.press("ctrl+o")  # stop reviewing, from the step-in screen itself
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
        assert app.advisor.review == set()
        app.advisor._agreed.clear()
        await steps(app, pilot, 3)
        assert not isinstance(app.screen, StepInScreen)


@sync
async def test_reload_asks_before_dropping_unsaved_rules_and_the_undo_history(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await pilot.press("ctrl+r")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        assert "undo history" in str(app.screen.query_one("#choice-question", Static).render())
        await pilot.press("c")
        await until(pilot, lambda: not isinstance(app.screen, ChoiceScreen))
        assert app.session.can_undo and len(app.session.kb) == 2


@sync
async def test_a_rule_that_concludes_what_the_case_already_gets_is_warned_about(tmp_path):
    app = make_app(_kb_with_right(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        # The list starts on a conclusion that changes something, not on the rule's own.
        assert screen.conclusions[screen.query_one("#conclusions").highlighted] != "GO RIGHT"
        await write_rule(app, pilot, "GO RIGHT", "position < 1")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        assert "changes nothing" in app.screen.title_text
        await pilot.press("b")
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
    assert len(parse_file(app.session.path)) == 2


@sync
async def test_an_accepted_cornerstone_change_is_recorded_so_lint_stays_quiet(tmp_path):
    from rdrkit.lint.runner import lint_text

    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 2)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO LEFT", "position < 1")  # also holds on the first cornerstone
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        bindings = {b.key: b.description for b in app.screen.BINDINGS if hasattr(b, "key")}
        assert bindings["escape"].startswith("Refine")  # the dialog's own keys, not step-in's
        assert app.screen.query_one(Footer) is not None
        await pilot.press("ctrl+s")
        await until(pilot, lambda: len(app.session.kb) == 3)
    text = path.read_text()
    assert "accepted" in text
    assert not [f for f in lint_text(text, str(path), env_id=MC) if f.name == "cornerstone-not-excluded"]


@sync
async def test_enter_closes_the_review_marks_and_space_ticks(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=SIZE) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("r")
        await until(pilot, lambda: isinstance(app.screen, ReviewMarksScreen))
        await pilot.press("space", "enter")
        await until(pilot, lambda: not isinstance(app.screen, ReviewMarksScreen))
        assert app.advisor.review == {"GO LEFT"}


def test_the_curve_knows_which_way_is_better_and_counts_every_episode():
    from rdrkit.tui.widgets.learning_curve import Curve, LearningCurve

    widget = LearningCurve()
    widget.curve = Curve((-5.0, 40.0, 12.0), first=501, label="return/episode", higher_better=True)
    text = str(widget.render())
    assert "best 40" in text and "episodes 504" in text


def test_suggestions_are_round_and_count_only_cornerstones_that_reach_the_rule():
    from rdrkit.tui.rulecheck import suggest_conditions
    from rdrkit.tui.session import new_kb

    kb = new_kb(MC)
    from rdrkit.engine import add_rule

    kb = add_rule(
        kb, Case.of(position=-0.5, velocity=-0.0513407), parse_condition("velocity < 0"), "GO LEFT"
    ).kb
    kb = add_rule(kb, Case.of(position=-0.5, velocity=0.02), parse_condition("velocity > 0"), "GO RIGHT").kb
    case = Case.of(position=-0.4, velocity=-0.0012)  # reaches the GO LEFT rule only
    c = Case.of(position=-0.5, velocity=-0.0513407)
    found = suggest_conditions(kb, case, c, kb.header.features)
    assert "velocity > -0.03" in [s.text for s in found]
    assert all(len(s.text.split()[-1]) <= 6 for s in found)
    assert max(s.excludes for s in found) <= 1  # the GO RIGHT cornerstone never gets there


@sync
async def test_small_terminals_keep_help_quit_and_the_unsaved_state(tmp_path, monkeypatch):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        shown = [b for b in app.main.active_bindings.values() if b.binding.show]
        names = list(dict.fromkeys(b.binding.description for b in shown))
        assert names[:2] == ["Help", "Quit"]  # first, so a narrow footer keeps them
    app = make_app(path)
    async with app.run_test(size=(60, 20)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        app.session.dirty = True
        app._refresh_stats()
        await pilot.pause()
        title = app.main.query_one("#title-bar", Static)
        assert "NOT SAVED" in str(title.render())[:60]


@sync
async def test_the_tree_writes_rules_as_the_file_does(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=SIZE) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        tree = str(screen.query_one("#rule-tree").render())
        assert "IF TRUE: EXPLORE" in tree and "IF TRUE: EXPLORE" in format_kb(parse_file(path))
        log = "".join(line.text for line in app.main.query_one("#events").lines)
        assert "1 rule." in log and "rule(s)" not in log
        await pilot.press("escape")


def test_an_outside_edit_of_the_same_size_and_mtime_is_noticed(tmp_path):
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC)
    st = path.stat()
    text = path.read_text()
    path.write_text(text.replace("EXPLORE", "EXPLORF", 1))  # same size
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))  # as cp -p or rsync keep it
    assert session.changed_on_disk()
