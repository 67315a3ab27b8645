"""The MCRDR step-in at 80x24: the rule tree, which got a box with no line in it, is a line that
says what it holds, and the left column's answers stay in view; at 120x40 the tree is drawn."""

from __future__ import annotations

import shutil

from textual.widgets import Static

from rdrkit.syntax import bundled_path
from rdrkit.tui.screens.step_in_multiple import SHORT

from .helpers import make_app, sync
from .test_multiple_teach import FAR_LEFT_FALLING, _open_on


def _shown(screen, selector: str) -> bool:
    """Whether the widget is displayed and has a row on the screen."""
    widget = screen.query_one(selector)
    return widget.display and widget.region.height > 0 and bool(screen.region.intersection(widget.region))


@sync
async def test_at_80x24_the_tree_is_a_line_and_at_120x40_a_tree(tmp_path):
    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    app = make_app(path)
    async with app.run_test(size=(80, 24)) as pilot:
        assert 24 < SHORT < 40
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        await pilot.pause()
        assert not _shown(screen, "#tree-scroll")
        assert _shown(screen, "#tree-line")
        line = str(screen.query_one("#tree-line", Static).render())
        assert f"{len(app.session.kb)} rules" in line and "held" in line
        left = screen.query_one("#step-left")
        assert left.max_scroll_y == 0  # every answer of the left column in view, none scrolled off
        for selector in ("#corrections", "#differences", "#diff-title"):
            assert _shown(screen, selector), selector
        await pilot.resize_terminal(120, 40)
        await pilot.pause()
        assert _shown(screen, "#tree-scroll") and not _shown(screen, "#tree-line")
        assert screen.query_one("#tree-scroll").region.height > 10


@sync
async def test_every_title_of_the_mcrdr_step_in_is_whole_at_120x40_and_80x24(tmp_path):
    """A title naming what is withdrawn ("STOP (withdraws GO LEFT)") lost its end at 120
    columns: the titles wrap in their column."""
    from textual.widgets import Label

    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        for size in ((120, 40), (80, 24)):
            await pilot.resize_terminal(*size)
            await pilot.pause()
            for label in screen.query(Label):
                if not label.display or not label.region.height:
                    continue
                assert label.region.width <= label.parent.content_region.width, str(label.render())
                drawn = " ".join(label.render_line(y).text for y in range(label.size.height))
                assert drawn.split() == str(label.render()).split(), (size, str(label.render()))
