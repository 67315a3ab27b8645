"""The one error root of rdrkit, and the errors every layer shares.

Every error is an ``RdrkitError`` and also the nearest builtin, so callers can catch either.
Messages say what was expected, what was found, and where.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "RdrkitError",
    "SourceLocation",
    "RdrSyntaxError",
    "RdrValueError",
    "MissingFeatureError",
    "CategoryOrderError",
    "RuleDoesNotHoldError",
    "CornerstoneConflictError",
    "did_you_mean",
    "suggestion",
    "caret_line",
]


class RdrkitError(Exception):
    """Root of every error rdrkit raises on purpose."""


@dataclass(frozen=True, slots=True)
class SourceLocation:
    """Where in a source text something is: 1-based line and column, optional end."""

    file: str
    line: int
    column: int
    end_line: int | None = None
    end_column: int | None = None

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class RdrSyntaxError(RdrkitError, SyntaxError):
    """A ``.rdr`` text that does not follow the language: located, with a readable message.

    ``location`` says where; ``source_line`` is the offending line (without its newline);
    ``hint`` is an optional suggestion for a common slip.
    """

    def __init__(
        self,
        message: str,
        location: SourceLocation,
        source_line: str = "",
        hint: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.location = location
        self.source_line = source_line
        self.hint = hint
        # SyntaxError's own attributes, so tools that know SyntaxError can show it too.
        self.filename = location.file
        self.lineno = location.line
        self.offset = location.column
        self.text = source_line

    def __str__(self) -> str:
        return f"{self.location}: {self.message}"


class RdrValueError(RdrkitError, ValueError):
    """A value that is the wrong kind or out of range (a case value, an option, a header field)."""


class MissingFeatureError(RdrkitError, KeyError):
    """A rule read a feature the case does not have."""

    def __init__(self, feature: str, known: tuple[str, ...] = ()) -> None:
        super().__init__(feature)
        self.feature = feature
        self.known = known

    def __str__(self) -> str:
        msg = f"the case has no value for feature {self.feature!r}"
        hint = did_you_mean(self.feature, self.known)
        if hint:
            msg += f"; did you mean {hint!r}?"
        elif self.known:
            msg += f" (it has: {', '.join(self.known)})"
        return msg


class CategoryOrderError(RdrkitError, ValueError):
    """A category value compared with ``<``, ``<=``, ``>`` or ``>=``: categories have no order."""

    def __init__(self, feature: str | None, op: str) -> None:
        super().__init__(feature, op)
        self.feature = feature
        self.op = op

    def __str__(self) -> str:
        what = f"{self.feature} is a category" if self.feature else "a category value"
        return (
            f"{what}: {self.op} compares numbers, and categories have no order "
            "(compare a category with ==, != or in {...})"
        )


class RuleDoesNotHoldError(RdrkitError, ValueError):
    """A new rule whose condition is false on the case it is meant to cover."""


class CornerstoneConflictError(RdrkitError, ValueError):
    """A new rule that also holds on the cornerstone case it must distinguish the case from.

    ``differences`` lists the features where the case and the cornerstone differ: the new
    condition has to test at least one of them.
    """

    def __init__(self, message: str, differences: tuple[object, ...] = ()) -> None:
        super().__init__(message)
        self.differences = differences


def did_you_mean(name: str, known: tuple[str, ...] | list[str]) -> str | None:
    """The known name closest to ``name``, when one is close enough to be a likely typo."""
    import difflib  # stdlib, only paid for when a name is wrong

    matches = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return matches[0] if matches else None


def suggestion(name: str, known: tuple[str, ...] | list[str], listing: str | None = "known") -> str:
    """The tail of a message about an unknown ``name``: ``; did you mean 'x'?`` when one is close,
    else `` (LISTING: a, b, c)`` (nothing when ``listing`` is None)."""
    guess = did_you_mean(name, known)
    if guess:
        return f"; did you mean {guess!r}?"
    return f" ({listing}: {', '.join(known)})" if listing is not None else ""


def caret_line(source_line: str, column: int, end_column: int | None = None) -> str:
    """The line under ``source_line`` that points at columns ``column``..``end_column`` (1-based).

    Tabs before the column are kept as tabs so the caret lines up in a terminal.
    """
    prefix = "".join("\t" if ch == "\t" else " " for ch in source_line[: max(column - 1, 0)])
    width = 1 if end_column is None or end_column <= column else end_column - column
    width = min(width, max(len(source_line) - column + 1, 1))
    return prefix + "^" * width
