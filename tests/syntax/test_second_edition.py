"""The language's second edition: categories, comparisons between features, any label.

Round trips (``parse(format_kb(kb)) == kb``) over generated trees in the new forms, the fast
path handing them over or agreeing, their meaning under ``evaluate`` and under every compiled
path (the closures, the batch classifier and the numba programs, categories as codes), and
exact reasoning over them in lint.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.classifier.conditions import compile_condition, lower
from rdrkit.conditions import (
    Compare,
    Feature,
    Member,
    Number,
    Symbol,
    evaluate,
    resolve_categories,
)
from rdrkit.errors import CategoryOrderError, RdrSyntaxError
from rdrkit.kb import Case, FeatureSpec, Header, KnowledgeBase
from rdrkit.lint.reasoning import Domain, is_satisfiable, witness
from rdrkit.syntax import format_conclusion, format_kb, parse, parse_case, parse_condition, terminals
from tests.profiles import examples
from tests.strategies import _extend, conclusions, feature_names, trees
from tests.syntax.test_canonical import agree

WEATHER = ("sunny", "rain", "snow", "in-sleet")
_categories = st.lists(feature_names, min_size=1, max_size=4, unique=True).filter(
    lambda xs: not {"true", "false"} & set(xs)
)
# Any label: the bare words, and text that must be quoted.
labels = st.one_of(
    conclusions,
    st.text(st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=12).filter(str.strip),
    st.sampled_from(["Iris-setosa", "1", "go left", "GO  LEFT", 'say "hi"', "IF", "NO TRUE NODE"]),
)


@st.composite
def categorical_kbs(draw) -> KnowledgeBase:
    """A tree over two category features and two numbers, in every new form, with any labels."""
    cats = {"w": tuple(draw(_categories)), "v": tuple(draw(_categories))}
    specs = tuple(FeatureSpec(n, "category", categories=c) for n, c in cats.items()) + (
        FeatureSpec("left-distance", "number"),
        FeatureSpec("right-distance", "number"),
    )
    category = st.sampled_from(sorted(cats))

    @st.composite
    def category_test(draw2):
        name = draw2(category)
        values = cats[name]
        if draw2(st.booleans()):
            op = draw2(st.sampled_from(["==", "!="]))
            return Compare(Feature(name), op, Symbol(draw2(st.sampled_from(values))))
        items = draw2(st.lists(st.sampled_from(values), min_size=1, max_size=3, unique=True))
        return Member(Feature(name), tuple(Symbol(i) for i in items), draw2(st.booleans()))

    numbers = st.sampled_from(["left-distance", "right-distance"]).map(Feature)
    pair = st.builds(Compare, numbers, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), numbers).filter(
        lambda c: c.left != c.right
    )
    numeric_set = st.builds(
        Member,
        numbers,
        st.lists(st.integers(-3, 3).map(float).map(Number), min_size=1, max_size=3, unique=True).map(tuple),
        st.booleans(),
    )
    leaves = st.one_of(category_test(), pair, numeric_set)
    condition = st.recursive(leaves, _extend, max_leaves=4)
    root = draw(trees(4, condition=condition))
    kb = KnowledgeBase(root, Header(features=specs))
    # Any label as a conclusion, and cases that carry category values by name.
    from dataclasses import replace

    nodes = {}
    for path, node in sorted(kb.nodes(), key=lambda pn: -len(pn[0])):
        corner = Case.of(w=draw(st.sampled_from(cats["w"])), **{"left-distance": 1.0})
        true = nodes.pop(path + "T", None)
        false = nodes.pop(path + "F", None)
        nodes[path] = replace(node, conclusion=draw(labels), cornerstone=corner, true=true, false=false)
    return KnowledgeBase(nodes.get(""), kb.header)


@settings(max_examples=examples(1))
@given(categorical_kbs())
def test_the_new_forms_read_back_as_written(kb):
    text = format_kb(kb)
    assert parse(text) == kb
    assert format_kb(parse(text)) == text
    agree(text)  # the fast path hands over what it does not take, or builds the same


@settings(max_examples=examples(1))
@given(labels)
def test_any_label_is_written_bare_only_where_it_reads_back_bare(label):
    written = format_conclusion(label)
    assert parse(f"IF 1 == 1: {written}\n").root.conclusion == label
    bare = re.fullmatch(terminals.regexp("CONCLUSION"), label) is not None and "  " not in label
    assert written == label if bare else written.startswith('"')


def test_labels_are_quoted_where_they_are_no_bare_words():
    assert [format_conclusion(x) for x in ("GO LEFT", "1", "GO  LEFT", "IF", "Iris-setosa")] == [
        "GO LEFT",
        '"1"',
        '"GO  LEFT"',
        '"IF"',
        '"Iris-setosa"',
    ]


def test_quoted_conclusions_and_bare_words_are_one_conclusion():
    kb = parse(
        '@conclusion "Iris-setosa" -> 0\n@no-advice "no idea"\nIF 1==1: "GO LEFT"\n  IF x: "Iris-setosa"\n'
    )
    assert kb.root.conclusion == "GO LEFT" and kb.root.true.conclusion == "Iris-setosa"
    assert kb.header.no_advice == "no idea"
    assert format_kb(kb).splitlines() == [
        '@conclusion "Iris-setosa" -> 0',
        '@no-advice "no idea"',
        "IF 1 == 1: GO LEFT",
        '  IF x: "Iris-setosa"',
    ]


def test_a_header_category_makes_its_value_a_symbol():
    kb = parse("@feature w category {a, b}\nIF w == a AND x == y AND w in {b}: X\n")
    c = kb.root.condition.operands
    assert c[0] == Compare(Feature("w"), "==", Symbol("a"))
    assert c[1] == Compare(Feature("x"), "==", Feature("y"))  # two features
    assert c[2] == Member(Feature("w"), (Symbol("b"),), False)


def test_in_and_not_stay_names_outside_a_set():
    assert parse_condition("in > 1") == Compare(Feature("in"), ">", Number(1.0))
    assert parse_condition("w not in {a}") == Member(Feature("w"), (Symbol("a"),), True)
    assert parse_condition("in in {1, 2}") == Member(Feature("in"), (Number(1.0), Number(2.0)), False)


@pytest.mark.parametrize(
    ("text", "line", "column", "message"),
    [
        ("@feature w category {a, b}\nIF w <= a: X\n", 2, 4, "w is a category; <= compares numbers"),
        ("@feature w category {a, a}\nIF w == a: X\n", 1, 25, "a is a category of w twice"),
        ("@feature w category {a, true}\nIF w == a: X\n", 1, 25, "true is not a category name"),
        ("@feature w category [0, 1] {a}\nIF w == a: X\n", 1, 22, "only number features have a range"),
        ("@feature w bool {a}\nIF w: X\n", 1, 17, "only a category feature has values by name"),
        ("IF w in {}: X\n", 1, 10, "unexpected"),
        ("IF w in {a, 1, a}: X\n", 1, 16, "a is in the set twice"),
        ('IF w: ""\n', 1, 7, "a conclusion is not empty"),
        ("IF w: Iris-setosa\n", 1, 8, "'Iris-setosa' is not a conclusion as it stands"),
    ],
)
def test_mistakes_in_the_new_forms_are_located(text, line, column, message):
    with pytest.raises(RdrSyntaxError) as info:
        parse(text)
    err = info.value
    assert (err.location.line, err.location.column) == (line, column), err
    assert message in err.message


def test_a_bare_lower_case_label_gets_the_quoting_hint():
    with pytest.raises(RdrSyntaxError) as info:
        parse("IF w: setosa\n")
    assert info.value.hint is not None and '"Iris-setosa"' in info.value.hint


def test_cases_carry_categories_by_name():
    assert parse_case("w=rain, x=1, b=true") == Case.of(w="rain", x=1.0, b=True)
    kb = parse("@feature w category {rain, snow}\nIF 1==1: X\n  @cornerstone w=snow, x=2\n")
    assert kb.root.cornerstone == Case.of(w="snow", x=2.0)


# ---- meaning --------------------------------------------------------------------------


def test_category_and_pair_tests_evaluate_as_written():
    case = {"w": "rain", "a": 1.0, "b": 2.0}
    assert evaluate(parse_condition("w in {rain, snow}"), case)
    assert not evaluate(parse_condition("w not in {rain, snow}"), case)
    assert evaluate(parse_condition("a < b AND NOT b <= a AND a != b"), case)
    assert evaluate(Compare(Feature("w"), "==", Symbol("rain")), case)
    # parsed without the header, w == rain is two names: the case's name for w decides
    assert evaluate(parse_condition("w == rain AND w != snow"), case)
    with pytest.raises(CategoryOrderError, match="no order"):
        evaluate(Compare(Feature("w"), "<", Symbol("snow")), case)
    with pytest.raises(CategoryOrderError):
        evaluate(parse_condition("w > 1"), case)


_CATS = {"w": WEATHER}
_CASES = [{"w": w, "a": a, "b": b} for w in WEATHER for a in (-1.0, 0.0, 2.0, math.nan) for b in (0.0, 2.0)]
_TEXTS = [
    "w == rain",
    "w != in-sleet",
    "w in {rain, snow}",
    "NOT w not in {sunny} OR a < b",
    "a >= b AND w in {snow, in-sleet}",
    "a == b OR (a != b AND w == sunny)",
    "b in {0, 2} AND NOT a in {2}",
]


@pytest.mark.parametrize("text", _TEXTS)
def test_every_compiled_path_agrees_with_evaluate(text):
    condition = resolve_categories(parse_condition(text), _CATS)
    want = [evaluate(condition, case) for case in _CASES]
    # closures over one case (values by name), and over columns of codes
    by_name = compile_condition(condition)
    assert [bool(by_name(case)) for case in _CASES] == want
    codes = {"w": np.array([float(WEATHER.index(c["w"])) for c in _CASES])}
    codes |= {n: np.array([c[n] for c in _CASES]) for n in ("a", "b")}
    columns = compile_condition(condition, ("w", "a", "b"), _CATS)(codes)
    assert list(np.broadcast_to(columns, len(_CASES))) == want
    pytest.importorskip("numba")
    from rdrkit.classifier.programs import compile_programs
    from rdrkit.classifier.programs_kernel import holds

    p = compile_programs([condition], ("w", "a", "b"), _CATS)
    stack = np.empty(p.depth, dtype=np.bool_)
    rows = np.stack([codes["w"], codes["a"], codes["b"]], axis=1)
    assert [bool(holds(p.code, p.consts, p.start, 0, row, stack)) for row in rows] == want


def test_the_batch_classifier_reads_category_codes():
    from rdrkit.classifier import BatchClassifier

    kb = parse(
        "@feature w category {sunny, rain, snow, in-sleet}\n@feature a number\n@feature b number\n"
        "IF 1==1: X\n  IF w in {rain, snow}: Y\n    IF a < b: Z\n  IF w == sunny: W\n"
    )
    rows = np.array([[float(WEATHER.index(c["w"])), c["a"], c["b"]] for c in _CASES])
    from rdrkit.engine import classify

    want = [classify(kb, c).conclusion for c in _CASES]
    batch = BatchClassifier(kb, ("w", "a", "b"))
    assert [batch.conclusions[i] for i in batch.classify(rows)] == want


def test_lower_refuses_a_value_the_category_lacks():
    from rdrkit.errors import RdrValueError

    with pytest.raises(RdrValueError, match="not a category of w"):
        lower(parse_condition("w in {hail}"), _CATS)


# ---- reasoning ------------------------------------------------------------------------


def _domain() -> Domain:
    return Domain.from_specs(
        [FeatureSpec("w", "category", categories=WEATHER), FeatureSpec("a", "number", 0.0, 10.0)]
    )


def test_reasoning_over_categories_is_exact():
    d = _domain()
    c = lambda t: resolve_categories(parse_condition(t), _CATS)  # noqa: E731
    assert not is_satisfiable(c("w == rain AND w in {snow, sunny}"), domain=d)
    assert not is_satisfiable(c("w not in {sunny, rain} AND w != snow AND w != in-sleet"), domain=d)
    assert is_satisfiable(c("w != rain AND w != snow AND w != sunny"), domain=d)
    found = witness(c("w not in {sunny, rain, snow}"), domain=d)
    assert found is not None and found["w"] == "in-sleet"


def test_reasoning_over_two_features_is_sound_and_its_witnesses_hold():
    d = _domain()
    assert not is_satisfiable(parse_condition("a < b AND b < a"), domain=d)
    assert not is_satisfiable(parse_condition("a <= b AND NOT b >= a"), domain=d)
    assert not is_satisfiable(parse_condition("(a < b OR a == b) AND a > b"), domain=d)
    cond = parse_condition("a < b AND a > 3")
    found = witness(cond, domain=d)
    assert found is not None and evaluate(cond, found)


def test_lint_flags_what_the_new_forms_make_impossible(tmp_path):
    from rdrkit.lint import lint_text

    text = (
        "@feature w category {sunny, rain}\n@feature a number\n@feature b number\n"
        "IF 1==1: X\n  IF a < b: Z\n    IF b < a: W\n    IF w == rain AND w == sunny: Y\n"
    )
    found = {(f.code, f.line) for f in lint_text(text, "f.rdr")}
    assert ("RDR101", 7) in found  # the two values at once
    assert any(code in ("RDR101", "RDR102") and line == 6 for code, line in found)  # b < a under a < b


@settings(max_examples=examples(0.5), deadline=None)
@given(categorical_kbs())
def test_lint_and_diff_take_every_new_form(kb):
    from rdrkit.authoring.semdiff import semantic_diff
    from rdrkit.lint import lint_text

    text = format_kb(kb)
    findings = lint_text(text, "g.rdr")
    assert all(f.code != "RDR001" for f in findings)  # RDR001: a syntax error
    assert semantic_diff(kb, kb, kb.header.features) == []  # a tree against itself
    if kb.root is not None:  # every region diff reports is one a case confirms
        from dataclasses import replace

        from rdrkit.engine import classify

        other = replace(kb, root=replace(kb.root, conclusion="ZZ CHANGED"))
        for change in semantic_diff(kb, other, kb.header.features):
            case = change.witness
            assert classify(kb, case).conclusion != classify(other, case).conclusion
    for f in findings:  # a witness names the category values by name
        if f.witness is not None and "w" in f.witness:
            assert f.witness["w"] in kb.header.feature("w").categories
