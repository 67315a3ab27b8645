"""Teaching a ``@kind multiple`` (MCRDR) knowledge base: step in, stop, replace or add a
conclusion, review the cornerstones that change, commit, and the file on disk."""

from __future__ import annotations

import shutil

import pytest
from textual.widgets import Input, OptionList, Static

from rdrkit.agents.advice import Opportunity
from rdrkit.cli import main
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.kb import Case
from rdrkit.multiple import STOP, classify_all, cornerstone_changes
from rdrkit.syntax import bundled_kb, bundled_path, format_kb, parse, parse_condition, parse_file
from rdrkit.tui.screens.review_changes import ReviewChangesScreen
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.screens.step_in_multiple import Fix, MultipleStepInScreen, fixes_for
from rdrkit.tui.session import TeachSession
from rdrkit.tui.widgets.difference_list import DifferenceList

from .helpers import make_app, steps, sync, until

FAR_LEFT_FALLING = Case.of(position=-1.15, velocity=-0.02)  # GO LEFT (line 22) and GO RIGHT (line 25)
NEAR_GOAL = Case.of(position=0.55, velocity=0.01)  # velocity > 0 held, its STOP fired: no conclusion


@pytest.fixture
def mc_file(tmp_path):
    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    return path


def _opportunity(case: Case, intended: str = "GO LEFT") -> Opportunity:
    action = {"GO LEFT": 0, "DO NOTHING": 1, "GO RIGHT": 2}[intended]
    return Opportunity(MC, case, 0, action, intended, "advice", None, 0, 5)


async def _open_on(app, pilot, case: Case, intended: str = "GO LEFT") -> MultipleStepInScreen:
    """The step-in on ``case``, as the training thread's request would open it."""
    from rdrkit.tui.messages import AdviceRequested

    await until(pilot, lambda: app.loop is not None)
    app.post_message(AdviceRequested(_opportunity(case, intended)))
    await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
    await pilot.pause()
    return app.screen


async def _pick_fix(pilot, screen: MultipleStepInScreen, key: str) -> None:
    fixes = screen.query_one("#corrections", OptionList)
    fixes.focus()
    await pilot.press("home")
    for _ in range([f.key for f in screen.fixes].index(key)):
        await pilot.press("down")
    await until(pilot, lambda: screen.fix.key == key)
    await pilot.pause()
    await pilot.press("enter")  # on to the THEN list


async def _pick_then(pilot, screen: MultipleStepInScreen, conclusion: str) -> None:
    screen.query_one("#conclusions", OptionList).focus()
    await pilot.pause()
    await pilot.press("home")
    for _ in range(screen.conclusions.index(conclusion)):
        await pilot.press("down")
    assert screen._conclusion() == conclusion


async def _type_condition(pilot, screen: MultipleStepInScreen, condition: str) -> None:
    field = screen.query_one("#condition", Input)
    field.focus()
    await pilot.pause()
    field.value = ""
    field.insert_text_at_cursor(condition)
    await pilot.pause()


def _on_disk(path):
    text = path.read_text()
    kb = parse(text, source=str(path))
    assert format_kb(kb) == text  # the file is in fmt's layout, and reads back as written
    assert main(["lint", str(path)]) == 0
    return kb


def test_the_corrections_offered_follow_mcrdr_practice():
    kb = bundled_kb("multiple/mc_multi")
    both = classify_all(kb, FAR_LEFT_FALLING)
    assert fixes_for(kb, both) == (
        Fix("stop", "TF", "GO LEFT"),
        Fix("replace", "TF", "GO LEFT"),
        Fix("stop", "TFF", "GO RIGHT"),
        Fix("replace", "TFF", "GO RIGHT"),
        Fix("add", ""),
    )
    # the rule that held and whose exception stopped it can take a conclusion under it, and
    # so can the stopping rule (an exception to the STOP)
    stopped = classify_all(kb, NEAR_GOAL)
    assert stopped.conclusions == () and stopped.stopped == ("TT",)
    assert fixes_for(kb, stopped) == (Fix("add", ""), Fix("add", "T"), Fix("add", "TT"))


@sync
async def test_i_steps_into_the_mcrdr_view_of_the_case(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 2)
        await pilot.press("i")
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        await pilot.pause()
        screen = app.screen
        result = classify_all(app.session.kb, screen.case)
        assert screen.result.conclusions == result.conclusions
        summary = str(screen.query_one("#step-summary", Static).render())
        for conclusion in result.conclusions:
            assert conclusion in summary
        # the difference list compares with the cornerstone of the rule the first fix goes under
        assert screen.query_one(DifferenceList).has_cornerstone == (screen.cornerstone is not None)
        await pilot.press("escape")  # agree: nothing written
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
    assert mc_file.read_text() == bundled_path("multiple/mc_multi").read_text()


@sync
async def test_a_wrong_conclusion_is_stopped_under_the_rule_that_gave_it(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "stop:TF")
        assert screen.conclusions == (STOP,)
        # the difference list is against line 22's cornerstone (position=-0.5, velocity=-0.01)
        diffs = screen.query_one(DifferenceList)
        assert {r.feature: r.other for r in diffs.rows} == {"position": -0.5, "velocity": -0.01}
        diffs.focus()
        diffs.tick("position")
        await pilot.pause()
        assert screen.query_one("#condition", Input).value.startswith("position <")
        await pilot.press("ctrl+s")
        # it also holds on line 25's cornerstone, which line 22 gives GO LEFT too: review it
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        assert [(row[0], row[2], row[3]) for row in app.screen.changed] == [
            ("TFF", "{GO LEFT, GO RIGHT}", "{GO RIGHT}")
        ]
        await pilot.press("escape")  # refine: the velocity tells them apart
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        diffs.focus()
        diffs.tick("velocity")
        await pilot.pause()
        assert " AND velocity <" in screen.query_one("#condition", Input).value
        await pilot.press("ctrl+s")
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
        await until(pilot, lambda: app.session.committed == 1)
    kb = _on_disk(mc_file)
    stop = kb.node_at("TFT")  # the first exception of line 22
    assert stop.conclusion == STOP and stop.cornerstone == FAR_LEFT_FALLING
    assert classify_all(kb, FAR_LEFT_FALLING).conclusions == ("GO RIGHT",)


@sync
async def test_a_wrong_conclusion_is_replaced_and_the_agent_takes_the_new_one(mc_file):
    app = make_app(mc_file)
    answers = []
    async with app.run_test(size=(120, 40)) as pilot:
        app.advisor.answer = answers.append  # what the agent is handed for the step
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "replace:TF")
        assert "GO LEFT" not in screen.conclusions
        await _pick_then(pilot, screen, "DO NOTHING")
        await _type_condition(pilot, screen, "velocity < -0.015")
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
    kb = _on_disk(mc_file)
    assert kb.node_at("TFT").conclusion == "DO NOTHING"
    assert set(classify_all(kb, FAR_LEFT_FALLING).conclusions) == {"DO NOTHING", "GO RIGHT"}
    assert answers[-1].action == 1 and answers[-1].condition is None  # the rule is the session's


@sync
async def test_a_missing_conclusion_added_at_the_root_is_reviewed_then_refined(mc_file):
    app = make_app(mc_file)
    before = mc_file.read_text()
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "add:")
        assert screen.conclusions == ("DO NOTHING",)  # the case has the other two already
        await _type_condition(pilot, screen, "position < 0")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        review = app.screen
        expected = cornerstone_changes(
            app.session.kb, FAR_LEFT_FALLING, parse_condition("position < 0"), "DO NOTHING"
        )
        assert {row[0] for row in review.changed} == {c.path for c in expected} and expected
        assert all("DO NOTHING" in row[3] for row in review.changed)  # after: the set with it
        await pilot.press("escape")  # refine
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        assert mc_file.read_text() == before  # nothing written on a refine
        await _type_condition(pilot, screen, "velocity < -0.015")  # excludes them all
        await pilot.press("ctrl+s")
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
    kb = _on_disk(mc_file)
    added = kb.node_at("TFFFF")  # the root's last child
    assert (added.conclusion, added.cornerstone) == ("DO NOTHING", FAR_LEFT_FALLING)
    assert classify_all(kb, FAR_LEFT_FALLING).conclusions == ("GO LEFT", "GO RIGHT", "DO NOTHING")


@sync
async def test_accepting_the_review_commits_and_marks_the_rule(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "add:")
        await _type_condition(pilot, screen, "position < 0")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        await pilot.press("ctrl+s")  # accept all
        await until(pilot, lambda: app.session.committed == 1)
    kb = _on_disk(mc_file)
    node = kb.node_at("TFFFF")
    assert node.conclusion == "DO NOTHING" and "cornerstone-not-excluded" in node.comments.trailing
    assert "DO NOTHING" in classify_all(kb, Case.of(position=-0.5, velocity=-0.01)).conclusions


@sync
async def test_a_conclusion_is_added_under_the_rule_whose_context_it_refines(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, NEAR_GOAL, "GO RIGHT")
        await _pick_fix(pilot, screen, "add:T")
        # under line 17 (velocity > 0: GO RIGHT), against its cornerstone
        assert screen.cornerstone == Case.of(position=-0.5, velocity=0.01)
        await _pick_then(pilot, screen, "DO NOTHING")
        await _type_condition(pilot, screen, "position > 0.53")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: not isinstance(app.screen, MultipleStepInScreen))
        await until(pilot, lambda: app.session.committed == 1)
        log = "\n".join(strip.text for strip in app.main.query_one("#events").lines)
        assert "under line 17" in log
    kb = _on_disk(mc_file)
    assert kb.node_at("TTF").conclusion == "DO NOTHING"  # after the STOP, under line 17
    assert classify_all(kb, NEAR_GOAL).conclusions == ("DO NOTHING",)


@sync
async def test_a_new_mcrdr_file_is_taught_from_its_root(tmp_path):
    path = tmp_path / "new.rdr"
    session = TeachSession.create(path, MC, user="tester", multiple=True)
    assert session.kb.header.multiple and "@kind multiple" in path.read_text()
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        assert [f.key for f in screen.fixes] == ["add:"]  # the root gives no advice
        assert screen.conclusions == ("GO LEFT", "DO NOTHING", "GO RIGHT")
        await _pick_then(pilot, screen, "GO RIGHT")
        await _type_condition(pilot, screen, "position < -1")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: app.session.committed == 1)
    kb = _on_disk(path)
    assert classify_all(kb, FAR_LEFT_FALLING).conclusions == ("GO RIGHT",)


@sync
async def test_a_condition_that_does_not_hold_on_the_case_is_refused_where_it_is_typed(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "stop:TF")
        await _type_condition(pilot, screen, "position > 0")
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, MultipleStepInScreen)
        assert "does not hold on this case" in str(screen.query_one("#check", Static).render())
        await _type_condition(pilot, screen, "positon < 0")
        assert "did you mean 'position'" in str(screen.query_one("#check", Static).render())
    assert parse_file(mc_file) == bundled_kb("multiple/mc_multi")


@sync
async def test_the_rule_browser_shows_mcrdr_rules_by_level_and_says_edit_does_not_apply(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        browser = app.screen
        from textual.widgets import DataTable

        table = browser.query_one(DataTable)
        rules = [str(table.get_row_at(i)[5]) for i in range(table.row_count)]
        assert rules[1] == "  IF velocity > 0: GO RIGHT" and rules[2] == "    IF position > 0.5: STOP"
        assert rules[3] == "  IF velocity < 0: GO LEFT"  # a sibling, not one level deeper
        await pilot.press("down")
        await pilot.press("e")
        await pilot.pause()
        assert isinstance(app.screen, RuleBrowserScreen)
        assert "not edited here" in str(browser.query_one("#rule-detail", Static).render())
        await pilot.press("down")  # the STOP rule
        await pilot.pause()
        assert "stopping rule" in str(browser.query_one("#rule-figures", Static).render())


@pytest.mark.parametrize("retention", ["floor", "trial"])
@sync
async def test_telemetry_and_retention_follow_the_rule_the_agent_took_of_the_set(mc_file, retention):
    app = make_app(mc_file, retention=retention)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 60)
        trainer = app.loop.trainer
        figures = app.telemetry.figures()
        kb = app.session.kb
        assert figures and all(kb.node_at(p).conclusion not in (STOP, kb.no_advice) for p in figures)
        assert sum(f.fired for f in figures.values()) == app.advisor.offered  # one rule a step advised
        if retention == "trial":
            assert set(figures) <= set(trainer.trials.units)  # the units are the same rules
        assert "(line" in (app.snapshot.model or "")  # the stats panel names the set's rules


def test_teach_on_mcrdr_files_refuses_what_does_not_apply_and_locates_errors(mc_file, tmp_path, capsys):
    bad = tmp_path / "bad.rdr"
    bad.write_text(
        "@kind multiple\n@env rdrkit/MountainCar-v0\n\nIF TRUE: EXPLORE\n  IF velocity >: GO RIGHT\n"
    )
    assert main(["teach", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "bad.rdr:5:" in err and "Traceback" not in err
    unknown = tmp_path / "unknown.rdr"
    unknown.write_text(
        "@kind multiple\n@env rdrkit/MountainCar-v0\n\nIF TRUE: EXPLORE\n  IF speed > 0: GO RIGHT\n"
    )
    assert main(["teach", str(unknown)]) == 1
    err = capsys.readouterr().err
    assert "unknown.rdr:5" in err and "speed" in err and "Traceback" not in err
    assert main(["teach", str(mc_file), "--demo", "rules:mc_full"]) == 2
    assert "--demo" in capsys.readouterr().err
    new = tmp_path / "new.rdr"
    assert (
        main(["teach", str(new), "--env", MC, "--new", "--kind", "multiple", "--demo", "rules:mc_full"]) == 2
    )
    assert "simulated users" in capsys.readouterr().err and not new.exists()  # nothing left behind
    assert main(["teach", str(mc_file), "--kind", "single"]) == 2
    assert "--kind is for a new file" in capsys.readouterr().err
    assert main(["teach", str(mc_file)]) == 2  # past the kind: only the missing terminal stops it
    assert "needs a terminal" in capsys.readouterr().err


def test_a_line_breakpoint_hits_on_any_rule_that_gives_the_case_a_conclusion():
    from rdrkit.tui.advisor import HumanAdvisor
    from rdrkit.tui.breakpoints import parse_breakpoint

    kb = bundled_kb("multiple/mc_multi")
    advisor = HumanAdvisor(lambda *a: None)
    advisor.model = lambda: kb
    advisor.breakpoints = (parse_breakpoint("line 25", ("position", "velocity")),)
    assert advisor.why(_opportunity(FAR_LEFT_FALLING)) == "breakpoint: " + advisor.breakpoints[0].describe()
    assert advisor.why(_opportunity(Case.of(position=-0.5, velocity=-0.01))) is None  # line 22 only
    advisor.breakpoints = ()
    advisor.review = {"GO RIGHT"}
    o = _opportunity(FAR_LEFT_FALLING)
    assert advisor.why(o) == "review: the model concludes GO RIGHT"
    advisor.agreed(o)  # agreed: not reviewed again in the episode
    assert advisor.why(o) is None


def test_a_recorded_mcrdr_rule_replays_under_the_rule_it_went_under(mc_file, tmp_path):
    from rdrkit.tui.recording import Recorder, read_recording
    from rdrkit.tui.teacher import Teacher

    recording = tmp_path / "session.jsonl"
    recorder = Recorder(recording, env=MC, agent="rdr", seed=0, kb_text=mc_file.read_text())
    from rdrkit.envs.schemas import schema_for

    session = TeachSession.open(mc_file, user="tester")
    teacher = Teacher(session, schema_for(MC), recorder)
    o = _opportunity(NEAR_GOAL, "GO RIGHT")
    outcome = teacher.commit(o, parse_condition("position > 0.53"), "DO NOTHING", parent="T")
    assert outcome.error is None and outcome.path == "TTF" and outcome.parent == "T"
    recorder.close()
    event = read_recording(recording).events[-1]
    assert (event.kind, event.parent) == ("rule", "T")
    copy = tmp_path / "copy.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), copy)
    again = Teacher(TeachSession.open(copy, user="tester"), schema_for(MC))
    assert again.replay(o, event).path == "TTF"
    assert parse_file(copy).node_at("TTF").conclusion == "DO NOTHING"


@sync
async def test_a_suggestion_that_changes_no_cornerstone_comes_first_and_commits_without_review(mc_file):
    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await _pick_fix(pilot, screen, "stop:TF")
        first = screen.suggestions[0]
        assert first.changes == 0 and [s.changes for s in screen.suggestions] == sorted(
            s.changes for s in screen.suggestions
        )
        assert any(s.changes for s in screen.suggestions)  # position < -1 changes line 25's
        for s in screen.suggestions:
            assert s.changes == len(
                cornerstone_changes(app.session.kb, FAR_LEFT_FALLING, s.condition, STOP, "TF")
            )
        await pilot.press("ctrl+g")
        assert screen.query_one("#condition", Input).value == first.text
        await pilot.press("ctrl+s")  # no review: it changes none
        await until(pilot, lambda: app.session.committed == 1)
    assert parse_file(mc_file).node_at("TFT").condition == first.condition


@sync
async def test_a_rule_written_on_an_earlier_step_is_for_that_steps_case(mc_file):
    app = make_app(mc_file)
    answers = []
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 4)
        app.advisor.answer = answers.append
        await pilot.press("i")
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        await pilot.pause()
        screen = app.screen
        current = screen.opportunity
        await pilot.press("pageup")
        await until(pilot, lambda: screen.opportunity is not current)
        earlier = screen.opportunity
        assert earlier is screen.history[-2] and "1 step back" in str(
            screen.query_one("#step-summary", Static).render()
        )
        await _pick_fix(pilot, screen, "add:")
        await _pick_then(pilot, screen, screen.conclusions[0])
        wanted = screen.conclusions[0]
        await _type_condition(pilot, screen, f"position == {earlier.case['position']!r}")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: app.session.committed == 1)
    kb = parse_file(mc_file)
    added = kb.node_at("TFFFF")
    assert added.cornerstone == earlier.case and added.conclusion == wanted
    # the step waiting gets what the new tree says for its own case (the rule does not hold on it)
    now = classify_all(kb, current.case).advice
    assert answers[-1].action == (None if not now else {"GO LEFT": 0, "DO NOTHING": 1, "GO RIGHT": 2}[now[0]])


@sync
async def test_the_browser_deletes_a_last_child_only_and_undo_brings_it_back(mc_file):
    from textual.widgets import DataTable

    from rdrkit.tui.screens.choice import ChoiceScreen

    app = make_app(mc_file)
    async with app.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        browser = app.screen
        table = browser.query_one(DataTable)
        await pilot.press("down")  # line 17: it has an exception and rules after it
        await pilot.press("d")
        await pilot.pause()
        assert "no rule after it" in str(browser.query_one("#rule-detail", Static).render())
        table.move_cursor(row=browser._paths.index("TFFFT"))  # line 29, the last rule
        await pilot.pause()
        await pilot.press("d")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("d")
        await until(pilot, lambda: len(parse_file(mc_file)) == 6)
        assert "IF position < -0.9" not in mc_file.read_text()
        await pilot.press("u")
        await until(pilot, lambda: len(parse_file(mc_file)) == 7)
    assert parse_file(mc_file) == bundled_kb("multiple/mc_multi")
