"""The reasoning engine is exact: it agrees with evaluating conditions on every relevant point."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Group, Not, Number, Or, Truth, evaluate
from rdrkit.kb import FeatureSpec
from rdrkit.lint import regions as rg
from rdrkit.lint.reasoning import Domain, implies, is_satisfiable, witness
from tests.profiles import examples

CONSTANTS = (-1.0, 0.0, 0.5, 2.0)
OPS = ("<", "<=", ">", ">=", "==", "!=")
# Between and beyond the constants, and the constants themselves: every cell the atoms can tell apart.
POINTS = (-2.0, -1.0, -0.5, 0.0, 0.25, 0.5, 1.0, 2.0, 3.0)


def cmp(name, op, value):
    return Compare(Feature(name), op, Number(value))


atoms = st.one_of(
    st.builds(
        lambda f, op, k, flip: Compare(Number(k), op, Feature(f)) if flip else cmp(f, op, k),
        st.sampled_from(("x", "y")),
        st.sampled_from(OPS),
        st.sampled_from(CONSTANTS),
        st.booleans(),
    ),
    st.builds(FeatureTest, st.just("b")),
    st.builds(Truth, st.booleans()),
)
conditions = st.recursive(
    atoms,
    lambda inner: st.one_of(
        st.builds(Not, inner),
        st.builds(Group, inner),
        st.builds(lambda xs: And(tuple(xs)), st.lists(inner, min_size=2, max_size=3)),
        st.builds(lambda xs: Or(tuple(xs)), st.lists(inner, min_size=2, max_size=3)),
    ),
    max_leaves=8,
)
DOMAIN = Domain.from_specs([FeatureSpec("b", "bool")])


def brute_force(conds_with_polarity):
    for x, y, b in itertools.product(POINTS, POINTS, (False, True)):
        case = {"x": x, "y": y, "b": b}
        if all(evaluate(c, case) == held for c, held in conds_with_polarity):
            return True
    return False


@settings(max_examples=examples(4))
@given(conditions)
def test_satisfiable_agrees_with_brute_force(cond):
    assert is_satisfiable(cond, domain=DOMAIN) == brute_force([(cond, True)])


@settings(max_examples=examples(3))
@given(conditions, conditions, st.booleans())
def test_context_steps_agree_with_brute_force(cond, step, held):
    assert is_satisfiable(cond, [(step, held)], domain=DOMAIN) == brute_force([(cond, True), (step, held)])


@settings(max_examples=examples(3))
@given(conditions, conditions)
def test_witness_satisfies_the_condition_and_its_context(cond, step):
    w = witness(cond, [(step, False)], domain=DOMAIN)
    if w is None:
        assert not brute_force([(cond, True), (step, False)])
    else:
        assert evaluate(cond, w) and not evaluate(step, w)
        assert isinstance(w["b"], bool)


@settings(max_examples=examples(4))
@given(conditions, conditions)
def test_implies_is_the_absence_of_a_counterexample(a, b):
    assert implies(a, b, domain=DOMAIN) == (not brute_force([(a, True), (b, False)]))


def test_ranges_and_value_sets_are_part_of_the_domain():
    d = Domain.from_specs(
        [
            FeatureSpec("velocity", "number", -0.07, 0.07),
            FeatureSpec("speed", "number", 1, 5, values=(1, 1.5, 2)),
        ]
    )
    assert not is_satisfiable(cmp("velocity", ">", 0.1), domain=d)
    assert is_satisfiable(cmp("velocity", ">", 0.1))
    assert not is_satisfiable(And((cmp("speed", ">", 1), cmp("speed", "<", 1.5))), domain=d)
    assert witness(cmp("speed", ">", 1), domain=d)["speed"] in (1.5, 2.0)
    assert witness(cmp("velocity", ">", 0), domain=d)["velocity"] == 0.04  # short, inside (0, 0.07]


def test_open_and_closed_bounds_are_exact():
    x_gt_0, x_le_0 = cmp("x", ">", 0), cmp("x", "<=", 0)
    assert not is_satisfiable(And((x_gt_0, x_le_0)))
    assert is_satisfiable(And((cmp("x", ">=", 0), x_le_0)))
    assert witness(And((cmp("x", ">=", 0), x_le_0)))["x"] == 0
    assert not is_satisfiable(
        Truth(True), [(x_gt_0, False), (x_le_0, False)]
    )  # the idiomatic else covers all


def test_regions_algebra():
    lt0, gt1 = rg.compare_region("<", 0), rg.compare_region(">", 1)
    both = rg.union(lt0, gt1)
    assert rg.describe(both) == "(-inf, 0) or (1, inf)"
    assert rg.complement(rg.complement(both)) == both
    assert rg.is_subset(lt0, both) and not rg.is_subset(both, lt0)
    assert rg.intersect(lt0, gt1) == ()
    assert rg.contains(rg.compare_region("!=", 0), 1) and not rg.contains(rg.compare_region("!=", 0), 0)


def test_a_long_false_chain_stays_fast_and_exact():
    # 600 disjoint boxes in sequence, each the FALSE child of the one before (the cost grows
    # with the square of such a chain: see docs/lint.md).
    ctx = Domain().top()
    for i in range(600):
        box = And((cmp("x", ">=", i), cmp("x", "<", i + 1), cmp("y", ">", 0)))
        assert ctx.assume(box).satisfiable
        ctx = ctx.assume(box, False)
    assert ctx.assume(cmp("x", ">=", 0)).satisfiable  # y <= 0 is still open
    assert not ctx.assume(And((cmp("x", ">=", 0), cmp("x", "<", 600), cmp("y", ">", 0)))).satisfiable


@settings(max_examples=examples(3))
@given(conditions, conditions, st.sampled_from(POINTS), st.sampled_from(POINTS), st.booleans())
def test_a_seeded_case_is_used_only_when_it_satisfies_the_context(cond, step, x, y, b):
    case = {"x": x, "y": y, "b": b}
    ctx = DOMAIN.top().assume(step, False).assume(cond)
    took = ctx.seed(case)
    assert took == (evaluate(cond, case) and not evaluate(step, case))
    assert ctx.satisfiable == brute_force([(cond, True), (step, False)])
    if took:
        w = ctx.witness(["x", "y"])
        assert (w["x"], w["y"], w["b"]) == (x, y, b)  # the witness is the known case itself
