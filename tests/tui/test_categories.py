"""Teaching Taxi with categories: the case shows names, a rule on them commits and reads back."""

from __future__ import annotations

from rdrkit.conditions import Symbol, walk
from rdrkit.syntax import parse_file
from rdrkit.tui.app import TeachApp
from rdrkit.tui.differences import rows_for
from rdrkit.tui.rulecheck import check_condition
from rdrkit.tui.session import TeachSession

from .helpers import commit_rule, steps, sync


def test_a_category_row_offers_its_value_and_a_typed_test_reads_it():
    from rdrkit.envs.schemas import schema_for

    schema = schema_for("Taxi-v3")
    case, corner = schema.case_from_observation(328), schema.case_from_observation(0)
    rows = {r.feature: r for r in rows_for(case, corner, schema.features)}
    assert rows["passenger"].value == "yellow" and rows["passenger"].test == "passenger == yellow"
    assert rows["passenger"].range_text == "red, green, yellow, blue, in-taxi"
    check = check_condition("passenger == yellow AND destination == red", case, corner, schema.feature_names)
    assert check.condition is not None and check.holds_on_case and not check.holds_on_cornerstone


@sync
async def test_a_rule_on_a_category_is_taught_and_written_by_name(tmp_path):
    path = tmp_path / "taxi.rdr"
    session = TeachSession.create(path, "Taxi-v3", user="tester")
    app = TeachApp(session, "Taxi-v3", running=False)
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        # holds on any case: a category is one of its values
        await commit_rule(app, pilot, "PICKUP", "passenger in {red, green, yellow, blue} OR passenger != red")
    kb = parse_file(path)
    written = [c for _, n in kb.nodes() for c in walk(n.condition)]
    assert any(isinstance(getattr(c, "right", None), Symbol) for c in written)
    assert "passenger != " in path.read_text()
