"""The difference list fits its pane at every size: values in full, wrapped, never cut off."""

from __future__ import annotations

import pytest

from rdrkit.envs.schemas import schema_for
from rdrkit.kb import Case
from rdrkit.tui.differences import rows_for
from rdrkit.tui.widgets.difference_list import DifferenceList, fmt_value, layout

from .helpers import commit_rule, make_app, new_kb_file, step_in, steps, sync

MC_FEATURES = schema_for("rdrkit/MountainCar-v0").features
CASE = Case.of(position=-0.429769, velocity=-0.000921234)
CORNER = Case.of(position=-0.422272, velocity=-0.00230766)


@pytest.mark.parametrize("width", [20, 26, 40, 50, 58, 70, 90])
@pytest.mark.parametrize("cornerstone", [CORNER, None])
def test_every_value_and_test_is_drawn_in_full_at_any_width(width, cornerstone):
    rows = rows_for(CASE, cornerstone, MC_FEATURES)
    text = layout(rows, width, cornerstone is not None).plain
    assert "…" not in text
    for row in rows:
        assert fmt_value(row.value) in text and row.test in text
        assert cornerstone is None or fmt_value(row.other) in text
    lines = text.split("\n")
    assert max(len(line) for line in lines) <= max(width, 25)  # the narrowest only wraps a test


# 120x40 is the terminal; 145 columns is a 1400-px browser window at textual-serve's font.
@pytest.mark.parametrize("size", [(120, 40), (145, 40), (60, 20)])
@sync
async def test_the_step_in_difference_list_is_drawn_whole(tmp_path, size):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=size) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 4)
        screen = await step_in(app, pilot)
        diffs = screen.query_one(DifferenceList)
        assert screen.cornerstone is not None
        drawn = "\n".join(diffs.render_line(y).text for y in range(diffs.size.height))
        assert "…" not in drawn
        for row in diffs.rows:
            assert fmt_value(row.value) in drawn and fmt_value(row.other) in drawn
            assert row.test in drawn


def test_after_a_finer_move_the_next_move_goes_back_to_the_coarse_step():
    from rdrkit.tui.differences import nudge

    row = next(r for r in rows_for(CASE, CORNER, MC_FEATURES) if r.feature == "position")
    assert (row.op, row.threshold) == ("<", "-0.426")  # the case is -0.429769: steps of 0.001
    down = row
    for _ in range(4):
        down = nudge(down, -1)
    assert down.threshold == "-0.4291"  # -0.430 would not hold on the case: one digit finer
    assert nudge(down, +1).threshold == "-0.428"  # back on the 0.001 step, not -0.4290


@sync
async def test_untick_restores_the_rows_own_test_and_typing_unticks_rows_the_text_dropped(tmp_path):
    from textual.widgets import Input

    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 4)
        screen = await step_in(app, pilot)
        diffs = screen.query_one(DifferenceList)
        offered = diffs.rows[0].test
        await pilot.press("enter")  # to the difference list
        await pilot.press("right")  # nudge (and tick) the first row
        assert diffs.rows[0].ticked and diffs.rows[0].test != offered
        await pilot.press("space", "space")  # untick, tick again
        assert diffs.rows[0].ticked and diffs.rows[0].test == offered
        field = screen.query_one("#condition", Input)
        field.value = "velocity > -0.5"  # typed by hand: the ticked position test is gone
        await pilot.pause()
        assert not diffs.rows[0].ticked
