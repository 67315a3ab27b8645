"""The writer's sampled cases (rdrkit.samples): the same cases, in the same order, as ever.

The reference below is how ``rdrkit.rewrite.sampled_difference`` drew and compared cases
before the draw was written out and the trees compiled: ``random.Random(0)``'s own
``choice`` and ``uniform``, one case at a time, each tree walked by the interpreter. The
cases must match it bit for bit (``repr`` tells -0.0 from 0.0), so refusals never change.
"""

from __future__ import annotations

import contextlib
import math
import random

import pytest

from fuzz.targets import kb_text
from rdrkit import samples
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case
from rdrkit.lint import regions as rg
from rdrkit.lint.reasoning import Domain
from rdrkit.rewrite import _features as features_of
from rdrkit.rewrite import conclusion_of, default_domain, sampled_difference
from rdrkit.syntax import parse


def reference_cases(plan: samples.Plan, count: int) -> list[dict]:
    rnd = random.Random(0)

    def draw(near, region):
        if region is None:
            return rnd.random() < 0.5
        if near and rnd.random() < 0.6:
            return rnd.choice(near)
        lo, _, hi, _ = rnd.choice(region)
        lo, hi = max(lo, -1e6), min(hi, 1e6)
        x = lo if lo == hi else rnd.uniform(lo, hi)
        return x if rg.contains(region, x) else rg.nice_point(region) or 0.0

    return [{name: draw(near, region) for name, near, region in plan} for _ in range(count)]


def reference_difference(old, new, domain, features, count):
    names = sorted(set(features) | set(domain.regions))
    for values in reference_cases(samples.plan_of((old, new), domain, names), count):
        if conclusion_of(old, values) != conclusion_of(new, values):
            return Case.of(values)
    return None


REGIONS = [
    rg.EVERYTHING,
    rg.interval(-1.2, 0.6),
    rg.interval(0.0, math.inf, low_closed=False),  # open at 0: uniform may land on it
    rg.interval(-3e6, -2e6),  # beyond the clamp: every draw falls outside, nice_point instead
    rg.points([1, 1.5, 2, 2.5, 3]),
    rg.union(rg.interval(-1, -0.5), rg.points([0.0, 7.0])),
]


def random_plan(rnd: random.Random) -> samples.Plan:
    plan = []
    for i in range(rnd.randrange(0, 7)):
        if rnd.random() < 0.3:
            plan.append((f"b{i}", (), None))
            continue
        region = rnd.choice(REGIONS)
        pool = [-0.0, 0.0, 0.07, -0.53, 1.5, 5e-324, 1e9, 0.6]
        near = tuple(sorted({x for x in rnd.sample(pool, rnd.randrange(0, 6)) if rg.contains(region, x)}))
        plan.append((f"x{i}", near, region))
    return tuple(plan)


@pytest.mark.parametrize("count", [1, 32, 256, 300])
def test_cases_are_the_reference_draw_bit_for_bit(count):
    rnd = random.Random(count)
    for _ in range(60):
        plan = random_plan(rnd)
        samples._SKELETONS.clear()
        first = samples.cases(plan, count)  # drawn now
        again = samples.cases(plan, count)  # from the kept outcomes when count <= KEPT
        assert repr(first) == repr(again) == repr(reference_cases(plan, count)), plan


def test_a_smaller_count_is_the_first_cases_of_a_larger_one():
    plan = (("a", (0.0, 0.5), rg.interval(-1, 1)), ("b", (), None), ("c", (), rg.points([1, 2, 3])))
    assert repr(samples.cases(plan, 32)) == repr(samples.cases(plan, 256)[:32])
    assert repr(samples.cases(plan, 3000)[:256]) == repr(samples.cases(plan, 256))


def test_plans_that_share_a_signature_keep_their_own_values():
    one = (("v", (0.1, 0.2), rg.interval(-1, 1)),)
    two = (("w", (-0.0, 0.5), rg.interval(2, 3)),)
    assert samples._signature(one) == samples._signature(two)
    assert repr(samples.cases(two, 64)) == repr(reference_cases(two, 64))
    assert repr(samples.cases(one, 64)) == repr(reference_cases(one, 64))


def test_an_empty_region_fails_as_random_choice_does():
    with pytest.raises(IndexError):
        samples.cases((("x", (), ()),), 4)


def _trees(seed: int, count: int):
    rnd = random.Random(seed)
    out = []
    while len(out) < count:
        with contextlib.suppress(RdrkitError):
            out.append(parse(kb_text(rnd.randbytes(60))))
    return out


def test_sampled_difference_finds_the_reference_case():
    trees = _trees(3, 120)
    found = 0
    for i, old in enumerate(trees[:-1]):
        new = trees[i + 1] if i % 3 else old
        for domain in (default_domain(old), Domain({"velocity": rg.interval(-0.07, 0.07)}, {"front"})):
            features = sorted({*domain.regions, *features_of(old), *features_of(new)})
            for count in (32, 256):
                got = sampled_difference(old, new, domain, features, count)
                assert repr(got) == repr(reference_difference(old, new, domain, features, count))
                found += got is not None
    assert found > 50  # the pairs of different trees mostly differ somewhere
