"""TOML text to data, with a located error where ``tomllib`` would overflow Python's stack.

``tomllib`` parses nested arrays and inline tables recursively: a config of 5,000 nested
``[`` raises ``RecursionError``, an internal error. ``loads`` refuses nesting deeper than
``MAX_NESTING`` first, as a ``tomllib.TOMLDecodeError`` whose message ends
``(at line L, column C)`` like tomllib's own, so every config reader reports it located.
"""

from __future__ import annotations

import tomllib
from typing import Any

__all__ = ["MAX_NESTING", "loads"]

#: No config rdrkit reads nests deeper than a few levels; tomllib's recursion allows ~300.
MAX_NESTING = 100


def _too_deep(text: str) -> tuple[int, int] | None:
    """Where brackets outside strings and comments first nest deeper than ``MAX_NESTING``."""
    depth, line, column = 0, 1, 0
    quote: str | None = None
    comment = False
    for ch in text:
        column += 1
        if ch == "\n":
            line, column, comment = line + 1, 0, False
            if quote in ('"', "'"):
                quote = None  # a basic string ends at the line (tomllib reports it)
            continue
        if comment:
            continue
        if quote is not None:
            if ch == quote:
                quote = None
            continue
        if ch in "\"'":
            quote = ch
        elif ch == "#":
            comment = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_NESTING:
                return line, column
        elif ch in "]}":
            depth = max(0, depth - 1)
    return None


def loads(text: str) -> dict[str, Any]:
    """``tomllib.loads(text)``, refusing arrays and tables nested deeper than ``MAX_NESTING``."""
    where = _too_deep(text)
    if where is None:
        try:
            return tomllib.loads(text)
        except RecursionError:
            where = (1, 1)
    raise tomllib.TOMLDecodeError(
        f"arrays or tables nested more than {MAX_NESTING} deep (at line {where[0]}, column {where[1]})"
    )
