"""The paper's five knowledge bases parse exactly as typeset and classify as docs/language.md says."""

import pytest

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Number, Or
from rdrkit.engine import classify
from rdrkit.envs.schemas import SENSOR_NAMES
from rdrkit.syntax import BUNDLED, bundled_kb, bundled_text, format_checked


def shape(kb):
    """(path, conclusion) of every node: the tree's structure in file order."""
    return [(path, node.conclusion) for path, node in kb.nodes()]


def test_mc_full_is_the_tree_the_paper_draws():
    kb = bundled_kb("mc_full")
    assert shape(kb) == [("", "EXPLORE"), ("T", "GO RIGHT"), ("TF", "GO LEFT")]
    # the colon-less last line of the paper still parses as a rule
    assert kb.node_at("TF").condition == Compare(Feature("velocity"), "<=", Number(0.0, "0"))
    assert "IF velocity <=0 GO LEFT" in bundled_text("mc_full")


@pytest.mark.parametrize("name", ["mc_half", "mc_quarter", "mc_middle"])
def test_partial_mc_users_keep_the_papers_layout(name):
    kb = bundled_kb(f"typeset/{name}")
    # velocity >= 0 is the TRUE child, velocity < 0 the FALSE child of the region rule
    assert shape(kb) == [("", "EXPLORE"), ("T", "GO RIGHT"), ("TT", "GO RIGHT"), ("TF", "GO LEFT")]
    assert kb.root.false is None


def test_mc_quarter_wraps_its_region_rule_over_two_lines():
    text = bundled_text("typeset/mc_quarter")
    assert "IF position < -0.53 AND\n    position > -0.86: GO RIGHT" in text
    region = bundled_kb("typeset/mc_quarter").node_at("T").condition
    assert region == And(
        (
            Compare(Feature("position"), "<", Number(-0.53, "-0.53")),
            Compare(Feature("position"), ">", Number(-0.86, "-0.86")),
        )
    )


def test_sc_avoid_wraps_after_the_colon():
    kb = bundled_kb("sc_avoid")
    assert shape(kb) == [("", "EXPLORE"), ("T", "TURN LEFT"), ("TF", "TURN RIGHT")]
    assert kb.node_at("T").condition == Or((FeatureTest("right"), FeatureTest("right-front-close")))
    assert kb.node_at("TF").condition == Or((FeatureTest("left"), FeatureTest("left-front-close")))


@pytest.mark.parametrize(
    "case, expected",
    [
        ({"position": -0.7, "velocity": 0.01}, "GO RIGHT"),
        ({"position": -0.7, "velocity": -0.01}, "GO RIGHT"),  # the literal reading: no GO LEFT inside
        ({"position": 0.0, "velocity": -0.01}, "GO LEFT"),  # ... and GO LEFT outside the region
        ({"position": 0.0, "velocity": 0.01}, "EXPLORE"),
    ],
)
def test_mc_half_classifies_by_the_literal_layout(case, expected):
    assert classify(bundled_kb("typeset/mc_half"), case).conclusion == expected


def test_mc_full_advises_everywhere():
    kb = bundled_kb("mc_full")
    assert classify(kb, {"position": 0, "velocity": 0.01}).advice == "GO RIGHT"
    assert classify(kb, {"position": 0, "velocity": 0.0}).advice == "GO LEFT"


def sensors(**on):
    return {n: on.get(n.replace("-", "_"), False) for n in SENSOR_NAMES} | {"velocity": 2.0}


@pytest.mark.parametrize(
    "case, advice",
    [
        (sensors(right=True), "TURN LEFT"),
        (sensors(right_front_close=True), "TURN LEFT"),
        (sensors(left=True), "TURN RIGHT"),
        (sensors(left_front_close=True), "TURN RIGHT"),
        (sensors(left=True, right=True), "TURN LEFT"),
        (sensors(front=True), None),
    ],
)
def test_sc_avoid_turns_away(case, advice):
    assert classify(bundled_kb("sc_avoid"), case).advice == advice


@pytest.mark.parametrize("name", BUNDLED)
def test_every_bundled_kb_has_a_header_and_formats_back_to_itself(name):
    kb = bundled_kb(name)
    h = kb.header
    assert h.env in ("rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0")
    assert h.title == name.upper().replace("_", "-")
    assert h.source and "Bignold" in h.source
    assert h.no_advice == "EXPLORE"
    assert {c.name for c in h.conclusions} >= set(kb.conclusions())
    assert {f.name for f in h.features} >= {f for _, n in kb.nodes() for f in _features(n)}
    format_checked(kb)


def _features(node):
    from rdrkit.conditions import features_read

    return features_read(node.condition)


def test_mc_schema_matches_the_architecture():
    h = bundled_kb("mc_full").header
    assert [(c.name, c.action) for c in h.conclusions[:3]] == [
        ("GO LEFT", 0),
        ("DO NOTHING", 1),
        ("GO RIGHT", 2),
    ]
    pos = h.feature("position")
    assert (pos.type, pos.low, pos.high) == ("number", -1.2, 0.6)


def test_sc_schema_matches_the_architecture():
    h = bundled_kb("sc_avoid").header
    assert [f.name for f in h.features][:8] == [
        "front",
        "front-close",
        "left-front",
        "left-front-close",
        "right-front",
        "right-front-close",
        "left",
        "right",
    ]
    assert h.feature("velocity").values == tuple(1 + 0.5 * i for i in range(9))
    assert [c.action for c in h.conclusions[:5]] == [0, 1, 2, 3, 4]
