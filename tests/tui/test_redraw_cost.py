"""What a redraw costs: the main screen is redrawn several times a second while the agent
trains, and a key waits for whatever redraw is under way (docs/teaching.md, figures)."""

from __future__ import annotations

import random

from textual.widget import Widget
from textual.widgets import Static

from rdrkit.tui.widgets.learning_curve import curve_text

from .helpers import make_app, new_kb_file, steps, sync

_BLOCKS = " ▁▂▃▄▅▆▇█"


@sync
async def test_a_redraw_that_changes_nothing_lays_out_nothing(tmp_path, monkeypatch):
    # A layout redraws the whole screen: only a change of size may ask for one.
    app = make_app(new_kb_file(tmp_path))
    layouts: list[str] = []
    real = Widget.refresh

    def refresh(self, *regions, layout=False, **kw):
        if layout:
            layouts.append(type(self).__name__)
        return real(self, *regions, layout=layout, **kw)

    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 2)
        monkeypatch.setattr(Widget, "refresh", refresh)
        for _ in range(5):
            app._refresh_stats()
            await pilot.pause()
        assert layouts == []
        app.session.dirty = True  # the title changes: it is shown, still without a layout
        app._refresh_stats()
        await pilot.pause()
        assert "NOT SAVED" in str(app.main.query_one("#title-bar", Static).render())[:60]
        assert layouts == []


def _cell(level: int, floor: int, dot: bool) -> tuple[str, str]:
    return ("•", "magenta") if dot else (_BLOCKS[min(max(level - floor, 0), 8)], "cyan")


def test_the_curve_is_one_span_per_run_of_a_style_and_draws_every_cell():
    r = random.Random(3)
    for _ in range(300):
        values = tuple(r.uniform(0, 200) for _ in range(r.randint(1, 40)))
        baseline = tuple(r.uniform(0, 200) for _ in range(r.randint(0, 40)))
        width, rows = r.randint(1, 40), r.randint(1, 8)
        text = curve_text(values, width, rows, baseline)
        lines = text.plain.split("\n")
        assert len(lines) == rows
        shown = values[-width:]
        top = max((*shown, *baseline[-width:]), default=0.0) or 1.0
        levels = [round(v / top * rows * 8) for v in shown]
        dots = [min(max(round(v / top * rows + 0.5), 1), rows) for v in baseline[-width:]]
        offset = 0
        for k, line in enumerate(lines):
            row = rows - k
            expected = [
                _cell(lv, (row - 1) * 8, i < len(dots) and dots[i] == row) for i, lv in enumerate(levels)
            ]
            assert line == "".join(c for c, _ in expected)
            styles = [
                [str(s.style) for s in text.spans if s.start <= offset + i < s.end] for i in range(len(line))
            ]
            assert styles == [[style] for _, style in expected]
            runs = 1 + sum(expected[i][1] != expected[i - 1][1] for i in range(1, len(expected)))
            assert sum(1 for s in text.spans if offset <= s.start < offset + len(line)) == runs
            offset += len(line) + 1


@sync
async def test_the_footer_lets_go_of_the_keys_it_replaced(tmp_path):
    # Each screen shown rebuilds the footer's keys; the old keys must not stay watched
    # (and so alive, with everything they draw), or a long session grows and its garbage
    # collections, which a key waits for, grow with it.
    from textual.widgets import Footer
    from textual.widgets._footer import FooterKey

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 1)
        for _ in range(6):
            await pilot.press("question_mark")
            await pilot.pause()
            await pilot.press("escape")
            await pilot.pause()
        await pilot.pause(0.2)
        for screen in (app.main, app.get_screen("help")):
            footer = screen.query_one(Footer)
            watched = getattr(footer, "__watchers", {}).get("compact", [])
            keys = list(footer.query(FooterKey))
            assert keys, "the footer shows keys"
            assert len(watched) <= len(keys)
            assert all(node.is_attached for node, _ in watched)
