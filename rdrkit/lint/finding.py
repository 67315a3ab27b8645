"""What a lint rule reports: a located finding with its severity, witness case and fix.

Findings are frozen values; every output format (``rdrkit.lint.output``) renders the same
fields. Lines and columns are 1-based, the end exclusive, as in ``rdrkit.conditions.Span``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rdrkit.conditions import Span
from rdrkit.kb import Case

__all__ = ["SEVERITIES", "severity_rank", "Edit", "Fix", "Finding"]

#: The severities, lowest first. ``--fail-level`` takes one of them.
SEVERITIES: tuple[str, ...] = ("info", "warning", "error")


def severity_rank(severity: str) -> int:
    """The position of ``severity`` in ``SEVERITIES`` (higher is worse)."""
    return SEVERITIES.index(severity)


@dataclass(frozen=True)
class Edit:
    """Replace the text from (line, column) up to (end_line, end_column) with ``replacement``."""

    line: int
    column: int
    end_line: int
    end_column: int
    replacement: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "line": self.line,
            "column": self.column,
            "end_line": self.end_line,
            "end_column": self.end_column,
            "replacement": self.replacement,
        }


@dataclass(frozen=True)
class Fix:
    """A suggested repair: what it does, and the text edits that do it (none: advice only).

    ``safe`` fixes keep the meaning the author evidently intended (``rdrkit lint --fix``
    applies them); unsafe ones are guesses, such as a did-you-mean name (``--unsafe-fixes``).
    """

    description: str
    edits: tuple[Edit, ...] = ()
    safe: bool = True
    # What the fix declares it changes, for the verified writer (``rdrkit.rewrite``): names it
    # replaces (old -> new, features or conclusions) and features it takes to be Boolean.
    # Everything else must answer every case as before.
    renames: tuple[tuple[str, str], ...] = ()
    booleans: tuple[str, ...] = ()

    @classmethod
    def replacing(
        cls,
        span: Span | None,
        text: str,
        description: str | None = None,
        safe: bool = True,
        **declared: tuple[Any, ...],
    ) -> Fix | None:
        """The fix that puts ``text`` where ``span`` is (None when the syntax has no span)."""
        if span is None:
            return None
        edit = Edit(span.line, span.column, span.end_line, span.end_column, text)
        return cls(description or f"replace with '{text}'", (edit,), safe, **declared)

    def to_dict(self) -> dict[str, Any]:
        return {
            "description": self.description,
            "safe": self.safe,
            "edits": [e.to_dict() for e in self.edits],
        }


@dataclass(frozen=True)
class Finding:
    """One problem a rule found, where it is, and how to see it (witness) and mend it (fix)."""

    code: str
    name: str
    severity: str
    file: str
    line: int
    column: int
    end_line: int
    end_column: int
    message: str
    witness: Case | None = None
    fix: Fix | None = None
    help: str | None = None
    notes: tuple[str, ...] = field(default=())

    @classmethod
    def at(cls, rule: Any, file: str, span: Span | None, message: str, **kw: Any) -> Finding:
        """A finding of ``rule`` at ``span`` (line 1, column 1 when the syntax has no span)."""
        s = span or Span(1, 1, 1, 1)
        return cls(
            rule.code,
            rule.name,
            kw.pop("severity", rule.severity),
            file,
            s.line,
            s.column,
            s.end_line,
            s.end_column,
            message,
            **kw,
        )

    @property
    def sort_key(self) -> tuple[Any, ...]:
        return (self.file, self.line, self.column, self.code, self.message)

    def to_dict(self) -> dict[str, Any]:
        """The finding as JSON-ready data (the ``--format json`` objects)."""
        return {
            "code": self.code,
            "name": self.name,
            "severity": self.severity,
            "file": self.file,
            "line": self.line,
            "column": self.column,
            "end_line": self.end_line,
            "end_column": self.end_column,
            "message": self.message,
            "help": self.help,
            "notes": list(self.notes),
            "witness": None if self.witness is None else self.witness.as_dict(),
            "fix": None if self.fix is None else self.fix.to_dict(),
        }
