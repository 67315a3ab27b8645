"""The step-ins take the environment's feature ranges for the features a file does not declare
(mc_multi.rdr has no ``@feature`` lines; MountainCar knows position in -1.2..0.6)."""

from __future__ import annotations

import re
import shutil

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import schema_for
from rdrkit.kb import FeatureSpec
from rdrkit.syntax import bundled_path, parse_file
from rdrkit.tui.differences import feature_specs
from rdrkit.tui.widgets.difference_list import DifferenceList

from .helpers import make_app, new_kb_file, step_in, steps, sync
from .test_multiple_teach import FAR_LEFT_FALLING, _open_on

RANGES = {f.name: (f.low, f.high) for f in schema_for(MC).features}


def test_the_files_own_spec_wins_and_the_env_fills_in_the_rest():
    own = (FeatureSpec("position", "number", -1.0, 0.5),)
    specs = feature_specs(own, schema_for(MC).features)
    assert [(f.name, f.low, f.high) for f in specs] == [("position", -1.0, 0.5), ("velocity", -0.07, 0.07)]


@sync
async def test_mcrdr_step_in_offers_the_envs_ranges_to_a_file_without_features(tmp_path):
    path = tmp_path / "multi.rdr"
    shutil.copy(bundled_path("multiple/mc_multi"), path)
    assert not parse_file(path).header.features  # the file declares none
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await _open_on(app, pilot, FAR_LEFT_FALLING)
        for _ in range([f.key for f in screen.fixes].index("add:")):
            await pilot.press("down")  # to "add a conclusion (a rule under the root)"
        await pilot.pause()
        assert screen.fix.key == "add:" and screen.cornerstone is None
        rows = screen.query_one(DifferenceList).rows
        assert {r.feature: (r.spec.low, r.spec.high) for r in rows if r.spec} == RANGES
        assert all(r.range_text for r in rows)


@sync
async def test_single_step_in_offers_the_envs_ranges_to_a_file_without_features(tmp_path):
    path = new_kb_file(tmp_path)
    path.write_text(re.sub(r"(?m)^@feature .*\n", "", path.read_text()))
    assert not parse_file(path).header.features
    app = make_app(path)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 1)
        screen = await step_in(app, pilot)
        rows = screen.query_one(DifferenceList).rows
        assert {r.feature: (r.spec.low, r.spec.high) for r in rows if r.spec} == RANGES


@sync
async def test_the_edit_dialog_offers_the_envs_ranges_to_a_file_without_features(tmp_path):
    from rdrkit.tui.screens.edit_rule import EditRuleScreen
    from rdrkit.tui.screens.rule_browser import RuleBrowserScreen

    from .helpers import commit_rule, until

    path = new_kb_file(tmp_path)
    path.write_text(re.sub(r"(?m)^@feature .*\n", "", path.read_text()))
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")  # under the root: no cornerstone
        await pilot.press("t")
        await until(pilot, lambda: isinstance(app.screen, RuleBrowserScreen))
        await pilot.press("down", "e")
        await until(pilot, lambda: isinstance(app.screen, EditRuleScreen))
        rows = app.screen.query_one(DifferenceList).rows
        assert {r.feature: (r.spec.low, r.spec.high) for r in rows if r.spec} == RANGES
