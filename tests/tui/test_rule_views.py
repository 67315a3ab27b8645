"""The teaching session's rule views: coloured as ``rdrkit show`` colours .rdr, fitted to their pane."""

from __future__ import annotations

from pathlib import Path

from rich.style import Style
from rich.text import Text
from textual.app import App
from textual.widgets import DataTable

from rdrkit.engine import classify
from rdrkit.highlight.rules import Kind
from rdrkit.highlight.terminal import STYLE_OF
from rdrkit.kb import Case
from rdrkit.syntax import parse_file
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.widgets.rule_tree import tree_text

from .helpers import sync, until

KB = """\
@env rdrkit/MountainCar-v0
IF TRUE: EXPLORE
  IF velocity > 0: GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
"""


def _style_at(text, word: str, after: str = "") -> Style:
    """The style drawn at the first ``word`` past ``after`` (every span over it, in order), in
    a rich ``Text`` or in the ``Content`` Textual turns one into (a selection list's prompt)."""
    start = text.plain.index(word, text.plain.index(after) if after else 0)
    over = [
        getattr(text, "style", ""),
        *(span.style for span in text.spans if span.start <= start < span.end),
    ]
    return Style.combine(Style.parse(s) if isinstance(s, str) else getattr(s, "rich_style", s) for s in over)


def _kb(tmp_path):
    path = tmp_path / "kb.rdr"
    path.write_text(KB)
    return parse_file(path)


def test_the_tree_colours_each_rule_as_rdr_and_keeps_where_the_case_went(tmp_path):
    kb = _kb(tmp_path)
    result = classify(kb, Case.of(position=-0.5, velocity=0.02))
    text = tree_text(kb, result)
    name, number, conclusion = (Style.parse(STYLE_OF[k]) for k in (Kind.NAME, Kind.NUMBER, Kind.CONCLUSION))
    assert _style_at(text, "velocity").color == name.color
    assert _style_at(text, "0", "velocity >").color == number.color
    assert _style_at(text, "GO RIGHT").color == conclusion.color
    # The rule the case stops at still has its bar behind its colours, and only it.
    bar = _style_at(text, "velocity").bgcolor
    assert bar is not None and _style_at(text, "GO RIGHT").bgcolor == bar and _style_at(text, "GO RIGHT").bold
    assert _style_at(text, "EXPLORE").bgcolor is None  # the root held but is not the classification


@sync
async def test_the_browser_colours_rules_and_cornerstones(tmp_path):
    kb = _kb(tmp_path)
    browser = RuleBrowserScreen(kb, {}, ("GO LEFT", "GO RIGHT"), ("position", "velocity"))

    class Host(App[None]):
        def on_mount(self) -> None:
            self.push_screen(browser)

    host = Host()
    async with host.run_test(size=(120, 30)) as pilot:
        await until(pilot, lambda: host.screen is browser and browser.query_one(DataTable).row_count == 2)
        table = browser.query_one(DataTable)
        rule, corner = table.get_cell_at((1, 5)), table.get_cell_at((1, 7))
        assert isinstance(rule, Text) and isinstance(corner, Text)
        assert rule.plain.strip() == "IF velocity > 0: GO RIGHT"
        assert _style_at(rule, "velocity").color == Style.parse(STYLE_OF[Kind.NAME]).color
        assert _style_at(corner, "-0.5").color == Style.parse(STYLE_OF[Kind.NUMBER]).color


def test_a_rules_figures_go_under_it_where_they_would_not_fit_beside_it(tmp_path):
    from rdrkit.tui.telemetry import RuleFigures

    kb = _kb(tmp_path)
    figures = {
        "T": RuleFigures(
            fired=70,
            followed=61,
            returns=-610.0,
            finished=61,
            off_returns=-180.0,
            off_finished=9,
            on_episodes=3,
            off_episodes=3,
            margins=12.5,
            measured=10,
        )
    }
    wide = tree_text(kb, None, figures, width=100).plain.split("\n")
    narrow = tree_text(kb, None, figures, width=45).plain.split("\n")
    said = "fired 70, followed 61, follow gain +10"  # -10 after following, -20 after passing by
    assert any("GO RIGHT" in line and line.endswith(said) for line in wide)
    rule = next(i for i, line in enumerate(narrow) if "GO RIGHT" in line)
    assert "fired" not in narrow[rule] and " ".join(narrow[rule + 1 :]).split() == said.split()
    assert max(len(line) for line in narrow) <= 45


@sync
async def test_the_step_in_tree_shows_a_rules_figures_whole_at_120x40(tmp_path):
    from .helpers import commit_rule, make_app, new_kb_file, step_in, steps

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 6)
        screen = await step_in(app, pilot)
        await pilot.pause()
        tree = screen.query_one("#rule-tree")
        pane = screen.query_one("#tree-scroll").scrollable_content_region.width
        drawn = [tree.render_line(y).text.rstrip() for y in range(tree.size.height)]
        f = app.telemetry.figures()["T"]
        assert f.fired and any(f"fired {f.fired}, followed {f.followed}" in line for line in drawn)
        assert max(len(line) for line in drawn) <= pane  # nothing past the pane's edge
        from textual.widgets import Label

        for label in screen.query(Label):  # and every instruction whole (one was cut at its end)
            assert len(str(label.content)) <= label.parent.content_region.width, label.content


@sync
async def test_the_mcrdr_step_in_tree_fits_its_pane_with_its_figures_at_120x40(tmp_path):
    """Figures beside a rule ran past the pane's edge: it scrolled sideways, and the end of
    its horizontal scrollbar was a stray mark above the bottom border."""
    import shutil

    from rdrkit.syntax import bundled_path
    from rdrkit.tui.screens.step_in_multiple import MultipleStepInScreen

    from .helpers import make_app, steps, until

    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 40)
        await pilot.press("i")
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        await pilot.pause()
        screen = app.screen
        tree = screen.query_one("#rule-tree")
        pane = screen.query_one("#tree-scroll")
        drawn = [tree.render_line(y).text.rstrip() for y in range(tree.size.height)]
        fired = {p: f for p, f in app.telemetry.figures().items() if f.fired}
        assert fired  # 40 steps fire rules: there are figures to fit
        for f in fired.values():
            assert any(f"fired {f.fired}, followed {f.followed}" in line for line in drawn)
        assert max(len(line) for line in drawn) <= pane.scrollable_content_region.width
        assert pane.max_scroll_x == 0 and not pane.show_horizontal_scrollbar


def _colour(text, word: str, after: str = ""):
    """The colour at ``word``, as a triplet (the same whether named "green" or "color(2)")."""
    colour = _style_at(text, word, after).color
    return None if colour is None else colour.get_truecolor()


@sync
async def test_every_rule_view_of_a_session_colours_rdr_through_the_one_highlighter(tmp_path):
    """The step-in screen (its tree, difference list and suggestions), the review of changed
    cornerstones, and the edit screen opened from the rule browser: each rule, condition and
    case in the colours ``rdrkit show`` gives it."""
    import re

    from textual.widgets import OptionList, SelectionList, Static

    from rdrkit.tui.screens.edit_rule import EditRuleScreen
    from rdrkit.tui.screens.review_changes import ReviewChangesScreen
    from rdrkit.tui.screens.step_in import StepInScreen
    from rdrkit.tui.widgets.difference_list import DifferenceList
    from rdrkit.tui.widgets.rule_tree import RuleTree

    from .helpers import commit_rule, make_app, new_kb_file, step_in, steps, write_rule

    name, number, operator, conclusion = (
        Style.parse(STYLE_OF[k]).color.get_truecolor()
        for k in (Kind.NAME, Kind.NUMBER, Kind.OPERATOR, Kind.CONCLUSION)
    )
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 6)
        screen = await step_in(app, pilot)

        tree = screen.query_one(RuleTree).content
        assert isinstance(tree, Text)
        assert _colour(tree, "velocity") == name and _colour(tree, "GO RIGHT") == conclusion
        assert _colour(tree, "-1", "velocity >") == number

        diffs = screen.query_one(DifferenceList).render()
        test = re.search(r"[<>]", diffs.plain)  # the first test a tick adds (unticked: dim)
        assert test is not None
        assert _colour(diffs, test.group()) == operator and _style_at(diffs, test.group()).dim

        suggestion = screen.query_one("#suggestions", OptionList).get_option_at_index(0).prompt
        assert isinstance(suggestion, Text) and suggestion.plain.startswith(("position", "velocity"))
        assert _colour(suggestion, suggestion.plain.split()[0]) == name
        assert _colour(suggestion, suggestion.plain.split()[1]) == operator

        await write_rule(app, pilot, "GO LEFT", "position < 1")  # its cornerstone's conclusion changes
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))
        change = app.screen.query_one(SelectionList).get_option_at_index(0).prompt
        assert "velocity=" in change.plain
        assert _colour(change, "velocity", "→") == name and _colour(change, "=", "velocity") is None
        assert _style_at(change, "velocity", "→").bold  # the case stands out from the change
        await pilot.press("escape")  # refine: back to the step-in screen
        await until(pilot, lambda: isinstance(app.screen, StepInScreen))
        await pilot.press("escape")  # agree
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen))

        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down", "e")
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        rule = app.screen.query_one("#edit-rule", Static).content
        corner = app.screen.query_one("#edit-cornerstone", Static).content
        assert isinstance(rule, Text) and rule.plain == "IF velocity > -1: GO RIGHT"
        assert _colour(rule, "velocity") == name and _colour(rule, "GO RIGHT") == conclusion
        assert isinstance(corner, Text) and corner.plain.startswith("its cornerstone: position=")
        assert _colour(corner, "position") == name
        assert _colour(corner, "-", "position=") == number or _colour(corner, "0", "position=") == number


def test_a_rule_too_long_for_the_pane_goes_on_under_itself_in_its_colours():
    from pathlib import Path

    kb = parse_file(Path(__file__).parents[2] / "knowledge_bases" / "gym" / "taxi.rdr")
    wide, narrow = tree_text(kb, None, width=200), tree_text(kb, None, width=56)
    rule = "IF passenger == in-taxi AND destination == red AND taxi-row == 0 AND taxi-col == 0: DROPOFF"
    assert any(line.strip().endswith(rule) for line in wide.plain.split("\n"))  # whole where it fits
    lines = narrow.plain.split("\n")
    assert max(len(line) for line in lines) <= 56
    at = next(i for i, line in enumerate(lines) if line.strip().endswith("IF passenger == in-taxi"))
    assert " ".join(" ".join(lines[at : at + 4]).split()).endswith(rule)  # every word, in order
    assert lines[at + 1].strip().startswith("AND")  # broken before a conjunction
    name = Style.parse(STYLE_OF[Kind.NAME]).color
    assert _style_at(narrow, "destination == red").color == name  # coloured on its next line too


@sync
async def test_a_tall_trees_rules_are_not_cut_by_its_scrollbar(tmp_path):
    """Taxi's tree is taller than the pane at 120x40: the scrollbar that appears once it is
    drawn took two columns the rules had been fitted to ("taxi-row ==" lost its 4)."""
    import shutil
    from pathlib import Path

    from rdrkit.tui.app import TeachApp
    from rdrkit.tui.session import TeachSession

    from .helpers import step_in, steps

    path = tmp_path / "taxi.rdr"
    shutil.copy(Path(__file__).parents[2] / "knowledge_bases" / "gym" / "taxi.rdr", path)
    app = TeachApp(TeachSession.open(path, user="tester"), "Taxi-v3", running=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        await pilot.pause()
        pane = screen.query_one("#tree-scroll")
        tree = screen.query_one("#rule-tree")
        assert pane.show_vertical_scrollbar  # the tree is taller than its pane
        drawn = [tree.render_line(y).text.rstrip() for y in range(tree.size.height)]
        words = " ".join(" ".join(drawn).split())  # the rule's words, whichever lines they are on
        assert "IF passenger == yellow AND taxi-row == 4 AND taxi-col == 0: PICKUP" in words
        assert max(len(line) for line in drawn) <= pane.scrollable_content_region.width


@sync
async def test_the_browser_shows_each_rules_figures_at_120_columns_however_long_its_rules(tmp_path):
    """Taxi's rules are wider than the screen: after them, the figures (what following
    each rule has done) were off its right edge at 120 columns."""
    kb = parse_file(Path(__file__).parents[2] / "knowledge_bases" / "gym" / "taxi.rdr")
    browser = RuleBrowserScreen(kb, {}, ("PICKUP", "DROPOFF"), ("taxi-row", "taxi-col"))

    class Host(App[None]):
        def on_mount(self) -> None:
            self.push_screen(browser)

    host = Host()
    async with host.run_test(size=(120, 30)) as pilot:
        await until(
            pilot, lambda: host.screen is browser and browser.query_one(DataTable).row_count == len(kb)
        )
        await pilot.pause()
        table = browser.query_one(DataTable)
        header = table.render_line(0).text
        for column in ("line", "fired", "followed", "follow gain", "Q margin", "rule"):
            assert column in header, header
        assert table.get_row_at(1)[5].plain.strip().startswith("IF passenger == red")


@sync
async def test_the_breakpoints_colour_a_condition_as_rdr_and_leave_the_other_kinds_plain():
    from textual.widgets import OptionList

    from rdrkit.tui.breakpoints import parse_breakpoint
    from rdrkit.tui.screens.breakpoints import BreakpointsScreen

    features = ("position", "velocity")
    points = tuple(parse_breakpoint(t, features) for t in ("velocity > 0", "crash", "line 12"))
    screen = BreakpointsScreen(points, features)

    class Host(App[None]):
        def on_mount(self) -> None:
            self.push_screen(screen)

    host = Host()
    async with host.run_test(size=(100, 30)) as pilot:
        await until(pilot, lambda: host.screen is screen and screen.query_one(OptionList).option_count == 3)
        options = screen.query_one(OptionList)
        condition, crash, line = (options.get_option_at_index(i).prompt for i in range(3))
        name = Style.parse(STYLE_OF[Kind.NAME]).color.get_truecolor()
        assert _colour(condition, "velocity") == name
        assert _colour(crash, "crash") != name and _colour(line, "line") != name
