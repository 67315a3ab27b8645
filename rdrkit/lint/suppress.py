"""Suppression comments: ``# rdrkit: ignore[...]`` on a line, ``# rdrkit: ignore-file[...]``.

Inside the brackets: rule codes, code prefixes or names, separated by commas. Without
brackets every rule is silenced (on that line, or in the whole file). A finding is silenced
when a comment on any of its lines names its rule.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from rdrkit.lint.finding import Finding
from rdrkit.lint.rules import RULES

__all__ = ["Suppressions", "suppressions_of"]

_COMMENT = re.compile(r"#\s*rdrkit:\s*(ignore-file|ignore)\b(?:\[([^\]]*)\])?")


@dataclass(frozen=True)
class Suppressions:
    """Which selectors are silenced on which line (``None`` in a set: every rule)."""

    by_line: dict[int, frozenset[str | None]]
    file: frozenset[str | None]

    def silences(self, finding: Finding) -> bool:
        rule = next((r for r in RULES if r.code == finding.code), None)
        if rule is None:
            return False
        tokens = set(self.file)
        for n in range(finding.line, max(finding.end_line, finding.line) + 1):
            tokens |= self.by_line.get(n, frozenset())
        return None in tokens or any(rule.selected_by(t) for t in tokens if t)


def suppressions_of(lines: list[str]) -> Suppressions:
    """The suppression comments of a file's lines."""
    by_line: dict[int, frozenset[str | None]] = {}
    whole: set[str | None] = set()
    for n, text in enumerate(lines, 1):
        if "rdrkit:" not in text:
            continue
        for m in _COMMENT.finditer(text):
            tokens: set[str | None] = {t.strip() for t in (m.group(2) or "").split(",") if t.strip()} or {
                None
            }
            if m.group(1) == "ignore-file":
                whole |= tokens
            else:
                by_line[n] = by_line.get(n, frozenset()) | frozenset(tokens)
    return Suppressions(by_line, frozenset(whole))
