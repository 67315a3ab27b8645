"""The lint paths written out for speed give what their plain forms give, on random input."""

from __future__ import annotations

import contextlib
import random

from fuzz.targets import kb_text
from rdrkit.conditions import Compare, Feature, FeatureTest, walk
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, FeatureSpec
from rdrkit.lint.context import LintContext, schema_of
from rdrkit.lint.rules import cornerstone_out_of_range as rule
from rdrkit.syntax import parse


def _contexts(seed: int, count: int) -> list[LintContext]:
    rnd = random.Random(seed)
    out: list[LintContext] = []
    while len(out) < count:
        text = kb_text(rnd.randbytes(80))
        with contextlib.suppress(RdrkitError):
            kb = parse(text)
            out.append(LintContext(file="t.rdr", text=text, kb=kb, schema=schema_of(kb)))
    return out


def test_uses_lists_every_feature_use_in_walk_order():
    uses = 0
    for ctx in _contexts(5, 150):
        expected = []
        for _, node in ctx.nodes:
            for c in walk(node.condition):
                if isinstance(c, FeatureTest):
                    expected.append((node, c, c, c.name, "bool"))
                elif isinstance(c, Compare):
                    expected += [
                        (node, c, s, s.name, "number") for s in (c.left, c.right) if isinstance(s, Feature)
                    ]
        assert ctx.uses == expected
        uses += len(expected)
    assert uses > 300


SCHEMA = {
    "velocity": FeatureSpec("velocity", "number", -0.07, 0.07),
    "gear": FeatureSpec("gear", "number", values=(1.0, 2.0, 3.0)),
    "front": FeatureSpec("front", "bool"),
    "free": FeatureSpec("free", "number"),
}


GOOD = {"velocity": [0.0, 0.05], "gear": [1.0, 3.0], "front": [True, False], "free": [1e9], "velocty": [0.0]}


def test_a_cornerstone_fits_exactly_when_it_has_no_problems():
    rnd = random.Random(11)
    names = [*SCHEMA, "velocty"]
    values = [0.0, 0.05, -0.07, 0.0701, 2.0, 2.5, 1e9, True, False]
    ctx = _contexts(1, 1)[0]
    ctx.schema = type(ctx.schema)(features=SCHEMA)
    fits = 0
    for _ in range(3000):
        chosen = list(SCHEMA) if rnd.random() < 0.7 else rnd.sample(names, rnd.randrange(0, len(names) + 1))
        case = Case.of({n: rnd.choice(GOOD[n] if rnd.random() < 0.8 else values) for n in chosen})
        fine = rule._fits(case, SCHEMA, {})
        assert fine == (not list(rule._problems(ctx, "", case))), case
        fits += fine
    assert fits > 20
