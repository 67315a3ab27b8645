"""The rule browser and its edit dialog: what they say after each action, and fast typing."""

from __future__ import annotations

from textual import events
from textual.widgets import Input, Static

from rdrkit.syntax import parse_file
from rdrkit.tui.screens.choice import ChoiceScreen
from rdrkit.tui.screens.edit_rule import EditRuleScreen
from rdrkit.tui.screens.rule_browser import RuleBrowserScreen

from .helpers import commit_rule, make_app, new_kb_file, steps, sync, until


def _said(app) -> str:
    return str(app.screen.query_one("#rule-detail", Static).render())


async def _browser_on_first_rule(app, pilot):
    await steps(app, pilot, 1)
    await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
    await pilot.press("t")
    await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
    await pilot.press("down")


@sync
async def test_keys_typed_at_once_after_e_reach_the_editor(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await _browser_on_first_rule(app, pilot)
        # All at once, as a fast typist's keys reach the app (pilot.press would wait for each).
        for key, char in (("e", "e"), ("end", None), ("space", " "), ("A", "A"), ("N", "N"), ("D", "D")):
            app.post_message(events.Key(key, char))
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        await pilot.pause()
        assert app.screen.query_one("#condition", Input).value == "velocity > -1 AND"


@sync
async def test_the_browser_says_what_undo_discard_and_delete_did_not_what_came_before(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await _browser_on_first_rule(app, pilot)
        await pilot.press("d")
        await until(pilot, lambda: isinstance(app.screen, ChoiceScreen))
        await pilot.press("d")
        await until(pilot, lambda: len(parse_file(path)) == 1)
        assert "deleted" in _said(app)
        await pilot.press("u")
        await until(pilot, lambda: len(parse_file(path)) == 2)
        assert "deleted" not in _said(app) and "undone" in _said(app)
        await pilot.press("y")
        await until(pilot, lambda: len(parse_file(path)) == 1)
        assert "redone" in _said(app)
        await pilot.press("u")
        await until(pilot, lambda: len(parse_file(path)) == 2)
        await pilot.press("down", "e")  # open the editor, then discard the edit
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        await pilot.press("escape")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        assert "undone" not in _said(app) and "unchanged" in _said(app)


@sync
async def test_the_edit_dialog_names_the_rule_it_compares_with_not_the_rule_above(tmp_path):
    from rdrkit.kb import Case
    from rdrkit.syntax import parse_condition
    from rdrkit.tui.session import TeachSession

    path = new_kb_file(tmp_path)
    session = TeachSession.open(path, user="tester")
    for condition, conclusion, velocity in (
        ("velocity > 0", "GO RIGHT", 0.01),
        ("velocity < 0", "GO LEFT", -0.01),
    ):
        case = Case.of(position=-0.5, velocity=velocity)
        session.add_rule(case, parse_condition(condition), conclusion)  # both refine the root
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down", "down", "e")  # the second rule: the row above has a cornerstone
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        root = app.session.kb.node_at("").line
        title = app.screen._differences_title()
        assert "the rule above" not in title
        assert f"it refines line {root}, the root, which has no cornerstone" in title


@sync
async def test_the_editors_hint_names_this_environments_features(tmp_path):
    from rdrkit.envs.schemas import schema_for
    from rdrkit.tui.app import TeachApp
    from rdrkit.tui.screens.breakpoints import BreakpointsScreen
    from rdrkit.tui.session import TeachSession

    from .helpers import step_in

    session = TeachSession.create(tmp_path / "pole.rdr", "CartPole-v1", user="tester")
    app = TeachApp(session, "CartPole-v1", running=False)
    first = schema_for("CartPole-v1").feature_names[0]
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        field = screen.query_one("#condition", Input)
        assert field.placeholder == f"condition, e.g. {first} > 0"  # not Mountain Car's velocity
        assert f"e.g. {first} > 0" in str(screen.query_one("#check", Static).render())
        await pilot.press("escape")
        await until(pilot, lambda: not isinstance(app.screen, type(screen)))
        await pilot.press("b")
        await until(pilot, lambda: isinstance(app.screen, BreakpointsScreen))
        assert app.screen.query_one("#break-input", Input).placeholder.startswith(f"{first} > 0")


@sync
async def test_a_stray_ctrl_p_opens_no_palette_that_swallows_keys(tmp_path):
    from textual.command import CommandPalette

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("ctrl+p")
        await pilot.pause()
        assert not isinstance(app.screen, CommandPalette)
        await pilot.press("t")  # the next key does what it says
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))


@sync
async def test_the_step_in_footer_keeps_help_and_quit_at_60_columns(tmp_path):
    from .helpers import step_in

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(60, 20)) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        shown = [b for b in screen.active_bindings.values() if b.binding.show]
        names = [b.binding.description for b in shown]
        assert names[:2] == ["Help", "Quit"]  # first, so the narrow footer keeps them
        assert names.count("Help") == 1  # the app's f1 was listed as a second "? Help"


@sync
async def test_the_browser_asks_whatever_app_holds_it_and_holds_no_session():
    from textual.app import App

    from rdrkit.tui.messages import BrowserAsks
    from rdrkit.tui.session import new_kb
    from rdrkit.tui.telemetry import RuleFigures

    kb = new_kb("rdrkit/MountainCar-v0")
    browser = RuleBrowserScreen(kb, {"": RuleFigures()}, ("GO LEFT", "GO RIGHT"), ("position", "velocity"))

    class Host(App[None]):
        """Not the teaching app: the browser needs nothing of it but to be asked."""

        asked: list[str] = []

        def on_mount(self) -> None:
            self.push_screen(browser)

        def on_browser_asks(self, message: BrowserAsks) -> None:
            self.asked.append(message.kind)

    host = Host()
    async with host.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: host.screen is browser)
        await pilot.press("u", "y")
        await until(pilot, lambda: len(host.asked) == 2)
        assert host.asked == ["undo", "redo"]
        browser.done(kb, None, "nothing to undo")
        await pilot.pause()
        assert "nothing to undo" in str(browser.query_one("#rule-detail", Static).render())
        assert not hasattr(browser, "teach")  # no way into an app's session, teacher or telemetry


@sync
async def test_what_the_browser_said_of_one_rule_goes_when_the_cursor_moves_to_another(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await _browser_on_first_rule(app, pilot)
        await pilot.press("up", "e")  # the root: it cannot be edited
        await until(pilot, lambda: "root rule is the default" in _said(app))
        await pilot.press("down")  # "the root rule ..." stood beside line 12's figures
        await until(pilot, lambda: "line 12" in str(app.screen.query_one("#rule-figures", Static).render()))
        await pilot.pause()
        assert _said(app) == ""
        await pilot.press("e", "escape")  # said of the rule under the cursor: it stays
        await until(pilot, lambda: "edit discarded" in _said(app))
        await pilot.pause()
        assert "edit discarded" in _said(app)


@sync
async def test_the_edit_dialogs_titles_wrap_rather_than_lose_their_ends(tmp_path):
    from textual.widgets import Label

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await _browser_on_first_rule(app, pilot)
        await pilot.press("e")
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        await pilot.pause()
        title = next(label for label in app.screen.query(Label) if "tick rows (space)" in str(label.content))
        assert title.region.right <= title.parent.content_region.right  # "(space)" was cut off
        assert title.size.height == 2
