"""The seeded random and boundary cases on which the verified writer compares two trees.

``rdrkit.rewrite.sampled_difference`` tries these cases; the fuzz targets try them on every
fix, hundreds of thousands of times, so drawing them must cost little. Each feature of a
*plan* is drawn, per case and in the plan's order, from one ``random.Random(0)``:

- a Boolean (region None): ``random() < 0.5``;
- a number with boundary values: with chance 0.6 (``random() < 0.6``) ``choice`` of them;
- otherwise ``uniform(lo, hi)`` over a ``choice`` of its region's intervals, clamped to
  +-1e6 (``lo`` itself when the clamped interval is a point); a number that falls outside the
  region (an open end) becomes the region's ``nice_point``.

Which random calls a case makes depends only on the plan's *signature* (per number: how many
boundary values, which intervals are points), not on the values, so the stream's outcomes
(choices made, uniform fractions) are drawn once per signature and kept (``_SKELETONS``);
many plans share one. ``choice`` and ``uniform`` are written out as ``random`` implements them
(``_randbelow`` by rejection on ``getrandbits``; ``a + (b - a) * random()``), and
``tests/test_samples.py`` holds the cases to a draw with the real calls: the same cases in
the same order as ever, so what the writer refuses never changes.
"""

from __future__ import annotations

import math
import random
from array import array
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

from rdrkit.lint import regions as rg

if TYPE_CHECKING:
    from rdrkit.kb import KnowledgeBase
    from rdrkit.lint.reasoning import Domain
    from rdrkit.lint.regions import Region

__all__ = ["Plan", "plan_of", "cases"]

#: Per feature, in drawing order: (name, its boundary values, its region or None for a Boolean).
Plan = tuple[tuple[str, tuple[float, ...], "Region | None"], ...]

Values = dict[str, float | bool]

#: Cases of a signature kept (the writer's backstop tries 256 on every change).
KEPT = 256
# Signature -> the stream's outcomes for KEPT cases, per feature (see ``_skeleton``). Cleared
# when full: a fuzz campaign meets a few thousand signatures, most of them rarely.
_SKELETONS: dict[tuple, list] = {}
_SKELETON_LIMIT = 1024


def _constants(kbs: Iterable[KnowledgeBase]) -> dict[str, set[float]]:
    """Per feature, every finite constant it is compared with in the trees (one walk of each)."""
    from rdrkit.conditions import Compare, walk

    out: dict[str, set[float]] = {}
    for kb in kbs:
        for _, node in kb.nodes():
            for c in walk(node.condition):
                if isinstance(c, Compare) and c.numeric:
                    name, _, k = c.normalised()
                    if name is not None and math.isfinite(k):
                        out.setdefault(name, set()).add(k)
    return out


def _boundaries(constants: Mapping[str, set[float]], region: Region, feature: str) -> tuple[float, ...]:
    """Boundary values of ``feature``: each constant it is compared with and its neighbours,
    and the region's finite ends; those in the region, in increasing order."""
    out: set[float] = set()
    for k in constants.get(feature, ()):
        out.update((k, math.nextafter(k, -math.inf), math.nextafter(k, math.inf)))
    for lo, _, hi, _ in region:
        out.update(x for x in (lo, hi) if math.isfinite(x))
    return tuple(sorted(x for x in out if rg.contains(region, x)))


def plan_of(kbs: Iterable[KnowledgeBase], domain: Domain, names: Iterable[str]) -> Plan:
    """The plan for comparing ``kbs`` over ``domain`` on the features ``names`` (in that order)."""
    constants = _constants(kbs)
    plan = []
    for n in names:
        region = domain.region(n)
        plan.append((n, _boundaries(constants, region, n), None if n in domain.booleans else region))
    return tuple(plan)


def _clamped(region: Region) -> tuple[tuple[float, float], ...]:
    return tuple((max(lo, -1e6), min(hi, 1e6)) for lo, _, hi, _ in region)


def _signature(plan: Plan) -> tuple:
    return tuple(
        None if region is None else (len(near), tuple(lo == hi for lo, hi in _clamped(region)))
        for _, near, region in plan
    )


def _skeleton(signature: tuple, samples: int) -> list:
    """The stream's outcomes for ``samples`` cases: per feature, a list of the Booleans drawn,
    or (picks, fractions): pick ``p >= 0`` is boundary value ``p``, ``~p`` interval ``p``
    with its uniform fraction (0 for a point)."""
    rnd = random.Random(0)
    coin, bits = rnd.random, rnd.getrandbits
    columns: list = []
    steps: list[tuple[Any, ...]] = []
    for sig in signature:
        if sig is None:
            flags: list[bool] = []
            columns.append(flags)
            steps.append((flags.append, None, 0, 0, (), 0, 0))
        else:
            n, points = sig
            picks, fractions = array("q"), array("d")
            columns.append((picks, fractions))
            m = len(points)
            steps.append((picks.append, fractions.append, n, n.bit_length(), points, m, m.bit_length()))
    for _ in range(samples):
        for put, put_fraction, n, k, points, m, km in steps:
            if put_fraction is None:
                put(coin() < 0.5)
                continue
            if n and coin() < 0.6:
                r = bits(k)  # choice: random's _randbelow(n)
                while r >= n:
                    r = bits(k)
                put(r)
                put_fraction(0.0)
                continue
            if not m:
                raise IndexError("Cannot choose from an empty sequence")  # what choice(()) raises
            r = bits(km)
            while r >= m:
                r = bits(km)
            put(~r)
            put_fraction(0.0 if points[r] else coin())
    return columns


def _values(near: tuple[float, ...], region: Region, picks: array, fractions: array, samples: int) -> list:
    """One number feature's values in the first ``samples`` cases, from its stream outcomes."""
    picks, fractions = picks[:samples], fractions[:samples]
    if min(picks, default=0) >= 0:
        return [near[p] for p in picks]
    spans = [(lo, hi - lo, lo == hi) for lo, hi in _clamped(region)]
    one = region[0] if len(region) == 1 else None
    fallback: list[float] = []  # the region's nice_point, computed when first needed
    out = []
    for p, u in zip(picks, fractions, strict=True):
        if p >= 0:
            out.append(near[p])
            continue
        lo, width, point = spans[~p]
        x = lo if point else lo + width * u  # uniform(lo, hi): lo + (hi - lo) * random()
        if one is not None:  # rg.contains(region, x), written out for the usual one interval
            a, ac, b, bc = one
            inside = (a < x or (ac and a == x)) and (x < b or (bc and x == b))
        else:
            inside = rg.contains(region, x)
        if not inside:
            if not fallback:
                fallback.append(rg.nice_point(region) or 0.0)
            x = fallback[0]
        out.append(x)
    return out


def cases(plan: Plan, samples: int) -> list[Values]:
    """The first ``samples`` cases of ``plan``, each a dict of every feature of the plan."""
    if not plan:
        return [{} for _ in range(samples)]
    signature = _signature(plan)
    skeleton = _SKELETONS.get(signature) if samples <= KEPT else None
    if skeleton is None:
        skeleton = _skeleton(signature, max(samples, KEPT))
        if samples <= KEPT:
            if len(_SKELETONS) >= _SKELETON_LIMIT:
                _SKELETONS.clear()
            _SKELETONS[signature] = skeleton
    columns = []
    for (_, near, region), column in zip(plan, skeleton, strict=True):
        if region is None:
            columns.append(column[:samples])
        else:
            columns.append(_values(near, region, column[0], column[1], samples))
    return _rows([name for name, _, _ in plan], columns)


def _rows(names: list[str], columns: list[list]) -> list[Values]:
    """One dict per case from per-feature columns (a dict display when the features are few:
    four times quicker than ``dict(zip(...))``, and most plans have at most four)."""
    if len(names) == 1:
        (a,), (x,) = names, columns
        return [{a: p} for p in x]
    if len(names) == 2:
        (a, b), (x, y) = names, columns
        return [{a: p, b: q} for p, q in zip(x, y, strict=True)]
    if len(names) == 3:
        (a, b, c), (x, y, z) = names, columns
        return [{a: p, b: q, c: r} for p, q, r in zip(x, y, z, strict=True)]
    if len(names) == 4:
        (a, b, c, d), (x, y, z, w) = names, columns
        return [{a: p, b: q, c: r, d: t} for p, q, r, t in zip(x, y, z, w, strict=True)]
    return [dict(zip(names, row, strict=True)) for row in zip(*columns, strict=True)]
