"""The teaching session's rule views colour ``.rdr`` as ``rdrkit show`` does (one table)."""

from __future__ import annotations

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


def _style_at(text: Text, word: str, after: str = "") -> Style:
    """The style drawn at the first ``word`` past ``after`` (every span over it, in order)."""
    start = text.plain.index(word, text.plain.index(after) if after else 0)
    over = [text.style, *(span.style for span in text.spans if span.start <= start < span.end)]
    return Style.combine(Style.parse(s) if isinstance(s, str) else s for s in over)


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
        rule, corner = table.get_cell_at((1, 1)), table.get_cell_at((1, 6))
        assert isinstance(rule, Text) and isinstance(corner, Text)
        assert rule.plain.strip() == "IF velocity > 0: GO RIGHT"
        assert _style_at(rule, "velocity").color == Style.parse(STYLE_OF[Kind.NAME]).color
        assert _style_at(corner, "-0.5").color == Style.parse(STYLE_OF[Kind.NUMBER]).color
