"""SVG snapshots of the main screens at 160x48, 80x24 and 60x20 (fixed seed, training paused).

Update them with ``pytest tests/tui/test_snapshots.py --snapshot-update`` after a deliberate
change of the layout, and look at the report it writes before committing.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from .helpers import commit_rule, make_app, new_kb_file, step_in, steps, until, write_rule

SIZES = [(160, 48), (80, 24), (60, 20)]


@pytest.fixture
def app(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the file name shown is "teach.rdr" wherever the test runs
    return make_app(new_kb_file(Path(".")))


async def _with_a_rule(app, pilot):

    await steps(app, pilot, 3)
    await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
    await steps(app, pilot, 4)


@pytest.mark.parametrize("size", SIZES)
def test_main_screen(snap_compare, app, size):
    async def run_before(pilot):
        await steps(app, pilot, 5)

    assert snap_compare(app, terminal_size=size, run_before=run_before)


@pytest.mark.parametrize("size", SIZES)
def test_step_in_screen_with_cornerstone(snap_compare, app, size):
    async def run_before(pilot):
        await _with_a_rule(app, pilot)
        await step_in(app, pilot)

    assert snap_compare(app, terminal_size=size, run_before=run_before)


def test_review_of_changed_cornerstones(snap_compare, app):
    async def run_before(pilot):
        from rdrkit.tui.screens.review_changes import ReviewChangesScreen

        await _with_a_rule(app, pilot)
        await step_in(app, pilot)
        await write_rule(app, pilot, "GO LEFT", "position < 1")
        await until(pilot, lambda: isinstance(app.screen, ReviewChangesScreen))

    assert snap_compare(app, terminal_size=(100, 32), run_before=run_before)


def test_help_screen(snap_compare, app):
    async def run_before(pilot):
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("question_mark")
        await pilot.pause()

    assert snap_compare(app, terminal_size=(100, 32), run_before=run_before)


def test_step_in_screen_of_an_mcrdr_kb(snap_compare, tmp_path, monkeypatch):
    import shutil

    from rdrkit.syntax import bundled_path
    from rdrkit.tui.screens.step_in_multiple import MultipleStepInScreen

    monkeypatch.chdir(tmp_path)
    shutil.copy(bundled_path("multiple/mc_multi"), "multi.rdr")
    app = make_app(Path("multi.rdr"))

    async def run_before(pilot):
        await steps(app, pilot, 3)
        await pilot.press("i")
        await until(pilot, lambda: isinstance(app.screen, MultipleStepInScreen))
        await pilot.pause()

    assert snap_compare(app, terminal_size=(120, 40), run_before=run_before)
