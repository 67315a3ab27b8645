"""Sets of numbers as finite unions of intervals: the values a feature may take.

A region is a tuple of disjoint intervals in increasing order; an interval is a tuple
``(low, low_closed, high, high_closed)``. Points are closed intervals of width zero, so a
finite set of values (the car's velocities 1, 1.5, ..., 5) is a region too, and so is a
Boolean (``{0, 1}``: the comparisons of ``rdrkit.conditions.evaluate`` treat ``True`` as 1).
Everything is exact: no sampling, no tolerance.
"""

from __future__ import annotations

import math

__all__ = [
    "INF",
    "Interval",
    "Region",
    "EVERYTHING",
    "BOOLEAN",
    "interval",
    "points",
    "compare_region",
    "intersect",
    "union",
    "complement",
    "is_subset",
    "contains",
    "nice_point",
    "describe",
]

INF = float("inf")

Interval = tuple[float, bool, float, bool]
Region = tuple[Interval, ...]

EVERYTHING: Region = ((-INF, False, INF, False),)
BOOLEAN: Region = ((0.0, True, 0.0, True), (1.0, True, 1.0, True))


def interval(low: float, high: float, low_closed: bool = True, high_closed: bool = True) -> Region:
    """The region ``[low, high]`` (bounds open or closed); empty when it holds no number."""
    iv = (low, low_closed and low != -INF, high, high_closed and high != INF)
    return (iv,) if _nonempty(iv) else ()


def points(values: tuple[float, ...] | list[float]) -> Region:
    """The finite set of ``values`` as a region."""
    return tuple((v, True, v, True) for v in sorted(set(float(v) for v in values)))


def compare_region(op: str, k: float) -> Region:
    """The numbers ``x`` for which ``x op k`` holds."""
    if op == "<":
        return ((-INF, False, k, False),)
    if op == "<=":
        return ((-INF, False, k, True),)
    if op == ">":
        return ((k, False, INF, False),)
    if op == ">=":
        return ((k, True, INF, False),)
    if op == "==":
        return ((k, True, k, True),)
    if op == "!=":
        return ((-INF, False, k, False), (k, False, INF, False))
    raise ValueError(f"unknown comparison operator {op!r}")


def _nonempty(iv: Interval) -> bool:
    """Whether the interval holds a float: features are floats, so ``(0.3, 0.30000000000000004)``,
    between two neighbouring floats, holds no case."""
    _, _, hi, hc = iv
    first = _first(iv)
    return first < hi or (first == hi and hc)


def _first(iv: Interval) -> float:
    """The smallest float the interval may hold (its low bound, or the float after it)."""
    return iv[0] if iv[1] else math.nextafter(iv[0], INF)


def _last(iv: Interval) -> float:
    """The largest float the interval may hold (its high bound, or the float before it)."""
    return iv[2] if iv[3] else math.nextafter(iv[2], -INF)


def _meet(a: Interval, b: Interval) -> Interval:
    if a[0] > b[0] or (a[0] == b[0] and not a[1]):
        lo, lc = a[0], a[1]
    else:
        lo, lc = b[0], b[1]
    if a[2] < b[2] or (a[2] == b[2] and not a[3]):
        hi, hc = a[2], a[3]
    else:
        hi, hc = b[2], b[3]
    return (lo, lc, hi, hc)


def _ends_before(a: Interval, b: Interval) -> bool:
    """Whether ``a``'s upper end comes no later than ``b``'s (to advance a sweep)."""
    return a[2] < b[2] or (a[2] == b[2] and (not a[3] or b[3]))


def intersect(a: Region, b: Region) -> Region:
    """The numbers in both regions."""
    if a is b or a == EVERYTHING:
        return b
    if b == EVERYTHING:
        return a
    if len(a) == 1 and len(b) == 1:  # the usual case, without the sweep
        m = _meet(a[0], b[0])
        return (m,) if _nonempty(m) else ()
    out: list[Interval] = []
    i = j = 0
    while i < len(a) and j < len(b):
        m = _meet(a[i], b[j])
        if _nonempty(m):
            out.append(m)
        if _ends_before(a[i], b[j]):
            i += 1
        else:
            j += 1
    return tuple(out)


def complement(a: Region) -> Region:
    """The numbers not in ``a``."""
    out: list[Interval] = []
    lo, lc = -INF, False
    for iv in a:
        gap = (lo, lc, iv[0], not iv[1])
        if _nonempty(gap):
            out.append(gap)
        lo, lc = iv[2], not iv[3]
    gap = (lo, lc, INF, False)
    if _nonempty(gap) or (lo == -INF and not a):
        out.append(gap)
    return tuple(out)


def union(a: Region, b: Region) -> Region:
    """The numbers in either region (kept in canonical, merged form)."""
    return complement(intersect(complement(a), complement(b)))


def is_subset(a: Region, b: Region) -> bool:
    """Whether every number of ``a`` is in ``b``."""
    return not intersect(a, complement(b))


def contains(region: Region, x: float) -> bool:
    """Whether the number ``x`` is in ``region``."""
    return any((lo < x or (lc and lo == x)) and (x < hi or (hc and x == hi)) for lo, lc, hi, hc in region)


def _round_inside(lo: float, lc: bool, hi: float, hc: bool) -> float:
    """A short number inside the (non-empty, bounded or not) interval: 0, an integer, a short decimal."""
    iv = (lo, lc, hi, hc)
    if contains((iv,), 0.0):
        return 0.0
    if lo == -INF or hi == INF:
        # Half-open to infinity: the integer nearest the finite bound, on the inside.
        x = float(math.floor(hi)) if lo == -INF else float(math.ceil(lo))
        step = -1.0 if lo == -INF else 1.0
        # Beyond 2**53 an integer step may not move; the float next to the bound always does.
        for candidate in (x, x + step, _last(iv) if lo == -INF else _first(iv)):
            if contains((iv,), candidate):
                return candidate
        return x
    if lo == hi:
        return lo
    mid = (lo + hi) / 2
    for digits in range(0, 12):
        for candidate in (round(mid, digits), round(lo, digits), round(hi, digits)):
            if contains((iv,), candidate):
                return candidate + 0.0
    for candidate in (mid, _first(iv), _last(iv)):  # an interval narrower than any decimal
        if contains((iv,), candidate):
            return candidate + 0.0
    return mid


def nice_point(region: Region) -> float | None:
    """A representative number of ``region`` that reads well in a message (None when empty)."""
    if not region:
        return None
    if contains(region, 0.0):
        return 0.0
    best = None
    for iv in region:
        x = _round_inside(*iv)
        if contains(region, x) and (best is None or len(_short(x)) < len(_short(best))):
            best = x
    return best


def _short(x: float) -> str:
    """The shortest text that reads back as ``x`` (``0.1234568``, not ``0.123457``)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def describe(region: Region) -> str:
    """``[-1.2, 0.6]``, ``(0, inf)``, ``{1, 1.5, 2}``: a region as people write it."""
    if not region:
        return "{}"
    if all(lo == hi for lo, _, hi, _ in region):
        return "{" + ", ".join(_short(lo) for lo, *_ in region) + "}"
    parts = []
    for lo, lc, hi, hc in region:
        if lo == hi:
            parts.append("{" + _short(lo) + "}")
        else:
            parts.append(f"{'[' if lc else '('}{_short(lo)}, {_short(hi)}{']' if hc else ')'}")
    return " or ".join(parts)
