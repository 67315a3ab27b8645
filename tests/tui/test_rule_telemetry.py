"""Per-rule telemetry: the agent's own estimate where a rule fired, not the return after it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from textual.widgets import DataTable, Static

from rdrkit.tui.screens.rule_browser import RuleBrowserScreen
from rdrkit.tui.telemetry import Telemetry, q_margin

from .helpers import commit_rule, make_app, new_kb_file, steps, sync, until


def _step(path: str, conclusion: str = "GO LEFT"):
    return SimpleNamespace(classification=SimpleNamespace(conclusion=conclusion, classification_path=path))


def test_the_margin_is_the_advised_actions_value_over_the_best_other():
    assert q_margin(np.array([-3.0, -5.0, -4.0]), 0) == 1.0  # GO LEFT rated 1 above the best other
    assert q_margin(np.array([-3.0, -5.0, -4.0]), 2) == -1.0
    assert q_margin(None, 0) is None


def test_the_figures_average_the_margin_where_the_rule_fired_and_keep_recent_follows():
    t = Telemetry()
    t.on_step(_step("T"), True, -1.0, False, "EXPLORE", 2.0)
    t.on_step(_step("T"), False, -1.0, False, "EXPLORE", -1.0)
    t.on_step(
        _step("", "EXPLORE"), False, -1.0, True, "EXPLORE", 5.0
    )  # the root gives no advice: not counted
    f = t.figures()["T"]
    assert (f.fired, f.followed, f.margin) == (2, 1, 0.5)
    assert f.recent == (1,) and f.now == 0  # one follow in the finished episode
    assert "" not in t.figures()


@sync
async def test_the_browser_shows_the_agents_estimate_in_words(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(140, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")  # fires on every step
        await steps(app, pilot, 30)
        figures = app.telemetry.figures()["T"]
        assert figures.fired == 30 and figures.margin is not None
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down")
        await pilot.pause()
        table = app.screen.query_one(DataTable)
        assert "agent rates it" in [str(c.label) for c in table.columns.values()]
        assert table.get_row_at(1)[3] == f"{figures.margin:+.3g}"
        words = str(app.screen.query_one("#rule-figures", Static).render())
        assert "the agent's own estimate rates GO RIGHT" in words
        assert ("above its best other action" in words) == (figures.margin > 0)
