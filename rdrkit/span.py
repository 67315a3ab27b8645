"""Where a piece of syntax stands in its file: ``Span``, one packed number per place.

A syntax tree holds a Span per node, and a line can be all comparisons, so spans are much of
a parse's memory (docs/reliability.md, bounded inputs). ``rdrkit.conditions`` re-exports it.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from numbers import Number as _AnyNumber
from typing import TYPE_CHECKING, NoReturn, cast

__all__ = ["Span", "line_span"]


# A Span is one number: from the low bits, the widths of line, column and end_line - line (6
# bits each), then those three, each as wide as it needs, then end_column - column (the
# differences zigzag-coded: 0, -1, 1, -2 ... -> 0, 1, 2, 3 ...). A syntax tree holds a Span
# per node and a line can be all comparisons, so spans are much of a parse's memory
# (docs/reliability.md). The number is a float, 40 bytes, while the packing fits its 53 exact
# bits (35 for the four: a comparison at column 10**6 of line 1 takes 24, a 60-line rule at
# line 10,000 28), else an int, 56 bytes or more; four int fields would cost 64 bytes and an
# int object each past 256.
_WIDTH = 63  # the mask of one width
_TOP = 1 << 62  # the numbers are below this, so a zigzag-coded difference fits in 63 bits
_POWERS = tuple(2.0**k for k in range(54))  # the float packing's shifts


class Span:
    """Where a piece of syntax stands in its file: 1-based lines and columns, end exclusive.

    An immutable value of four whole numbers from 0 to 2**62 - 1, compared and hashed by
    value. It is stored as one number, a float or an int, but it is not one: arithmetic
    and ordering are errors, it is unequal to every int and float, and ``int(span)`` is only its packing
    (so is what ``json.dumps`` would write: write its fields).
    """

    __slots__ = ()
    __match_args__ = ("line", "column", "end_line", "end_column")

    def __new__(cls, line: int, column: int, end_line: int, end_column: int) -> Span:
        try:
            wl, wc = line.bit_length(), column.bit_length()
            ok = 0 <= line < _TOP and 0 <= column < _TOP and 0 <= end_line < _TOP and 0 <= end_column < _TOP
        except (AttributeError, TypeError):
            raise TypeError(
                f"a Span is four ints, not {line!r}, {column!r}, {end_line!r}, {end_column!r}"
            ) from None
        if not ok:
            raise ValueError(
                f"a Span's numbers are from 0 to 2**62 - 1, not {line}, {column}, {end_line}, {end_column}"
            )
        lines = end_line - line
        lines = lines << 1 if lines >= 0 else ~lines << 1 | 1
        columns = end_column - column
        columns = columns << 1 if columns >= 0 else ~columns << 1 | 1
        wd = lines.bit_length()
        if 18 + wl + wc + wd + columns.bit_length() <= 53:
            # float arithmetic, exact below 2**53: an int operation makes an int object
            # each (a parse makes millions of spans), a float one reuses freed floats
            p = _POWERS
            body = ((columns * p[wd] + lines) * p[wc] + column) * p[wl] + line
            return _small(body * 262144.0 + (wd * 4096.0 + wc * 64.0 + wl))
        packed = (((columns << wd | lines) << wc | column) << wl | line) << 18 | wd << 12 | wc << 6 | wl
        return _large(packed)

    if TYPE_CHECKING:

        def __int__(self) -> int: ...  # the float's or the int's conversion: the packing

    @property
    def line(self) -> int:
        v = int(self)
        return v >> 18 & ((1 << (v & _WIDTH)) - 1)

    @property
    def column(self) -> int:
        v = int(self)
        return v >> (18 + (v & _WIDTH)) & ((1 << (v >> 6 & _WIDTH)) - 1)

    @property
    def end_line(self) -> int:
        v = int(self)
        wl, wc = v & _WIDTH, v >> 6 & _WIDTH
        z = v >> (18 + wl + wc) & ((1 << (v >> 12 & _WIDTH)) - 1)
        return (v >> 18 & ((1 << wl) - 1)) + (~(z >> 1) if z & 1 else z >> 1)

    @property
    def end_column(self) -> int:
        v = int(self)
        wl, wc = v & _WIDTH, v >> 6 & _WIDTH
        z = v >> (18 + wl + wc + (v >> 12 & _WIDTH))
        return (v >> (18 + wl) & ((1 << wc) - 1)) + (~(z >> 1) if z & 1 else z >> 1)

    def __repr__(self) -> str:
        return f"Span(line={self.line}, column={self.column}, end_line={self.end_line}, end_column={self.end_column})"

    __str__ = __repr__
    __format__ = object.__format__  # f"{span}" is its repr; a number's format is an error

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Span):
            return int(self) == int(other)
        return False if isinstance(other, _AnyNumber) else NotImplemented

    def __ne__(self, other: object) -> bool:
        if isinstance(other, Span):
            return int(self) != int(other)
        return True if isinstance(other, _AnyNumber) else NotImplemented

    def __bool__(self) -> bool:
        return True  # a place, not a number: Span(0, 0, 0, 0) is a Span too

    def __reduce__(self) -> tuple[type[Span], tuple[int, int, int, int]]:
        return Span, (self.line, self.column, self.end_line, self.end_column)


def _not_a_number(self: Span, *other: object) -> NoReturn:
    raise TypeError(f"{self!r} is a place in a file, not a number")


# The number's operators, refused (to order places, compare (span.line, span.column)).
_REFUSED = (
    "add sub mul truediv floordiv mod divmod pow lshift rshift and or xor radd rsub rmul rtruediv"
    " rfloordiv rmod rdivmod rpow rlshift rrshift rand ror rxor neg pos abs invert lt le gt ge"
    " float index round trunc floor ceil"
)
for _name in _REFUSED.split():
    setattr(Span, f"__{_name}__", _not_a_number)
del _name


class _SmallSpan(Span, float):
    __slots__ = ()
    __hash__ = float.__hash__  # of an integral float: the int's hash, as _LargeSpan's


class _LargeSpan(Span, int):
    __slots__ = ()
    __hash__ = int.__hash__


_small = cast(Callable[[float], Span], partial(float.__new__, _SmallSpan))
_large = cast(Callable[[int], Span], partial(int.__new__, _LargeSpan))


def line_span(line: int, column: int, end_column: int) -> Span:
    """``Span(line, column, line, end_column)``, at half the cost, for a place on one line.

    The parser's fast path (rdrkit.syntax.canonical) makes one for every operand, comparison
    and rule; ``Span.__new__``'s checks and its general packing were a tenth of its time. The
    same packing as ``Span.__new__`` with the line difference 0 (tests/test_span.py holds the
    two equal); anything else, or a packing past 53 bits, goes to ``Span`` itself.
    """
    wl = line.bit_length()
    wc = column.bit_length()
    z = (end_column - column) * 2
    if z >= 0 and 18 + wl + wc + z.bit_length() <= 53 and line >= 0 and column >= 0:
        p = _POWERS
        return _small(((z * p[wc] + column) * p[wl] + line) * 262144.0 + (wc * 64.0 + wl))
    return Span(line, column, line, end_column)
