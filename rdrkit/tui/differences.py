"""The difference list: how the case differs from its cornerstone, one row per feature.

This is how a rule is written the RDR way: the expert picks features from the list of
differences. Each row knows the condition it adds when ticked (a Boolean as ``f`` or
``NOT f``; a number as a threshold between the case's value and the cornerstone's, with the
fewest digits that still separate them, or without a cornerstone between the case's value
and the end of the feature's range), and can nudge that threshold. Pure: no Textual here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from rdrkit.kb import Case, FeatureSpec, Value

__all__ = ["DiffRow", "condition_text", "feature_specs", "flip", "nudge", "rows_for"]


@dataclass(frozen=True)
class DiffRow:
    """One feature of the case beside the cornerstone, and the condition it offers.

    ``op``/``threshold`` are the number test offered (``threshold`` as written); ``op`` is
    ``""`` for a Boolean (the test is the feature or its negation) and for a row that offers
    nothing (equal values).
    """

    feature: str
    value: Value | None
    other: Value | None
    spec: FeatureSpec | None
    op: str = ""
    threshold: str = ""
    ticked: bool = False

    @property
    def differs(self) -> bool:
        return self.other is None or self.value != self.other

    @property
    def offers(self) -> bool:
        """Whether ticking the row adds a test (an equal number cannot separate anything)."""
        if isinstance(self.value, (bool, str)):
            return self.differs
        return bool(self.op)

    @property
    def size(self) -> float | None:
        """The case's value minus the cornerstone's (numbers with a cornerstone only)."""
        if (
            isinstance(self.value, (bool, str))
            or isinstance(self.other, (bool, str))
            or self.value is None
            or self.other is None
        ):
            return None
        return float(self.value) - float(self.other)

    @property
    def test(self) -> str:
        """The condition the row adds when ticked."""
        if isinstance(self.value, bool):
            return self.feature if self.value else f"NOT {self.feature}"
        if isinstance(self.value, str):
            return f"{self.feature} == {self.value}"  # a category: the case's value
        return f"{self.feature} {self.op} {self.threshold}" if self.op else ""

    @property
    def range_text(self) -> str:
        s = self.spec
        if s is None:
            return ""
        if s.type == "bool":
            return "true/false"
        if s.categories is not None:
            return ", ".join(s.categories)
        if s.values:
            return ", ".join(_text(v) for v in s.values)
        if s.low is not None and s.high is not None:
            return f"[{_text(s.low)}, {_text(s.high)}]"
        return ""


def feature_specs(own: tuple[FeatureSpec, ...], env: tuple[FeatureSpec, ...]) -> tuple[FeatureSpec, ...]:
    """The file's ``@feature`` specs, then the environment's for each feature it does not
    declare: a file without ``@feature`` lines (mc_multi.rdr) still gets the ranges its
    environment knows, for the thresholds offered at the root and the range column."""
    declared = {f.name for f in own}
    return own + tuple(f for f in env if f.name not in declared)


def rows_for(
    case: Case, cornerstone: Case | None, features: tuple[FeatureSpec, ...] = ()
) -> tuple[DiffRow, ...]:
    """The rows, differences first, each with the test it offers."""
    specs = {f.name: f for f in features}
    rows = []
    for name, value in case.items():
        other = None if cornerstone is None else cornerstone.get(name)
        row = DiffRow(name, value, other, specs.get(name))
        if not isinstance(value, (bool, str)) and not isinstance(row.other, str):
            row = _offer(row, cornerstone is not None)
        rows.append(row)
    if cornerstone is not None:
        rows.sort(key=lambda r: not r.differs)  # stable: the differences first, in case order
    return tuple(rows)


def _offer(row: DiffRow, has_cornerstone: bool) -> DiffRow:
    v = float(row.value)  # type: ignore[arg-type]  # a row with an op has a number value
    if has_cornerstone:
        if row.other is None or isinstance(row.other, bool) or float(row.other) == v:
            return row
        o = float(row.other)
        op = ">" if v > o else "<"
        t = float(_text(roundest_between(min(v, o), max(v, o))))
        if not (min(v, o) < t < max(v, o)):
            t = o  # a few ulps apart: the cornerstone's own value is the only cut
        return replace(row, op=op, threshold=_text(t))
    low = row.spec.low if row.spec is not None else None
    high = row.spec.high if row.spec is not None else None
    # No cornerstone: cut at the roundest value between the case and the nearer end's side.
    middle = (low + high) / 2 if low is not None and high is not None else 0.0
    if v < middle:
        top = high if high is not None else v + max(abs(v), 1.0)
        return replace(row, op="<", threshold=_text(roundest_between(v, top)))
    bottom = low if low is not None else v - max(abs(v), 1.0)
    return replace(row, op=">", threshold=_text(roundest_between(bottom, v)))


def flip(row: DiffRow) -> DiffRow:
    """The other side of the case's value (``<`` for ``>``), with a threshold that still holds on it."""
    if isinstance(row.value, bool) or not row.op:
        return row
    v = float(row.value)  # type: ignore[arg-type]  # a row with an op has a number value
    op = "<" if row.op in (">", ">=") else ">"
    t = float(row.threshold)
    if (op == "<" and not v < t) or (op == ">" and not v > t):
        t = 2 * v - t  # mirror the threshold around the value
    return replace(row, op=op, threshold=_text(t))


def nudge(row: DiffRow, steps: int) -> DiffRow:
    """Move the threshold by ``steps`` units: a power of ten about a tenth of the gap it cuts.

    A move that would stop it holding on the case goes one digit finer instead.
    """
    if not row.op:
        return row
    v = float(row.value)  # type: ignore[arg-type]  # a row with an op has a number value
    t = float(row.threshold)
    gap = abs(v - (float(row.other) if row.size is not None else t)) or abs(t) or 1.0  # type: ignore[arg-type]  # a row with an op has number values
    # The step comes from the gap alone, not from the threshold's own decimals: after a move
    # that had to go finer, the next one goes back to the coarse step (rounding snaps the
    # threshold back onto its grid) instead of staying fine for good.
    digits = -math.floor(math.log10(gap))
    for d in range(digits, digits + 6):
        moved = round(t + steps * 10.0**-d, d)
        if (row.op == ">" and v > moved) or (row.op == "<" and v < moved):
            return replace(row, threshold=_text(moved))
    return row


def condition_text(rows: tuple[DiffRow, ...]) -> str:
    """The ticked rows' tests joined with AND."""
    return " AND ".join(r.test for r in rows if r.ticked and r.test)


def roundest_between(low: float, high: float) -> float:
    """The number with the fewest decimals in the open interval (low, high); of those, the
    nearest to the middle (a threshold far from both values is the safer cut)."""
    middle = (low + high) / 2
    for digits in range(0, 12):
        step = 10.0**-digits
        first = math.floor(round(low / step, 9)) + 1
        last = math.ceil(round(high / step, 9)) - 1
        if first <= last:
            k = min(max(round(middle / step), first), last)
            candidate = round(k * step, digits)
            if low < candidate < high:
                return candidate
    return middle


def _decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def _text(x: float) -> str:
    text = f"{x:.10g}"
    if "e" in text or float(text) != x:
        text = repr(x)  # the shortest text that reads back as this very number
    return "0" if text in ("-0", "0", "-0.0", "0.0") else text
