"""Suppression comments: ``# rdrkit: ignore[...]`` on a line, ``# rdrkit: ignore-file[...]``.

Inside the brackets: rule codes, code prefixes or names, separated by commas. Without
brackets every rule is silenced (on that line, or in the whole file). A finding is silenced
when a comment on any of its lines names its rule. ``problems_of`` finds the comments that
look like suppressions but are not (``# rdrkit: ignroe``, ``# rdrkti: ignore``, a rule name
that names no rule), so that a misspelt one is reported rather than silently ignored.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import close_name
from rdrkit.lint.rules import RULES

__all__ = ["Suppressions", "suppressions_of", "problems_of", "comment_of", "Problem"]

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


_DIRECTIVES = ("ignore", "ignore-file")
_LOOKALIKE = re.compile(r"\s*([A-Za-z][\w-]*)\s*(:?)\s*([A-Za-z][\w-]*)?\s*(\[[^\]]*\]?)?")


@dataclass(frozen=True)
class Problem:
    """A comment that was probably meant as a suppression but does not work: where, and why."""

    line: int
    column: int
    end_column: int
    message: str


def comment_of(line: str) -> tuple[int, str] | None:
    """(0-based column of ``#``, the text after it) of ``line``'s comment; ``#`` in quotes is not one."""
    quoted = escaped = False
    for i, ch in enumerate(line):
        if escaped:
            escaped = False
        elif ch == "\\" and quoted:
            escaped = True
        elif ch == '"':
            quoted = not quoted
        elif ch == "#" and not quoted:
            return i, line[i + 1 :]
    return None


def _unknown_selectors(inside: str) -> list[str]:
    tokens = [t.strip() for t in inside.strip("[]").split(",") if t.strip()]
    return [t for t in tokens if not any(r.selected_by(t) for r in RULES)]


def problems_of(lines: list[str]) -> list[Problem]:
    """The comments of ``lines`` that look like suppressions but would silence nothing."""
    out: list[Problem] = []
    names = tuple([r.name for r in RULES] + [r.code for r in RULES])
    for n, text in enumerate(lines, 1):
        found = comment_of(text) if "#" in text else None
        if found is None:
            continue
        col, comment = found
        m = _LOOKALIKE.match(comment)
        if m is None:
            continue
        tag, colon, verb, brackets = m.group(1), m.group(2), m.group(3) or "", m.group(4) or ""
        end = col + 2 + m.end()
        is_tag = tag == "rdrkit"
        if not is_tag and not close_name(tag.lower(), ("rdrkit",)):
            continue
        if not is_tag:
            if (verb and close_name(verb, _DIRECTIVES)) or verb in _DIRECTIVES:
                out.append(Problem(n, col + 1, end, f"'# {tag}:' is not read; did you mean '# rdrkit:'?"))
            continue
        if verb not in _DIRECTIVES:
            hint = close_name(verb, _DIRECTIVES) if verb else None
            what = f"unknown directive {verb!r}" if verb else "no directive"
            out.append(
                Problem(
                    n,
                    col + 1,
                    end,
                    f"'# rdrkit:' with {what}"
                    + (f"; did you mean {hint!r}?" if hint else " (write ignore[...] or ignore-file[...])"),
                )
            )
            continue
        if not colon:
            out.append(Problem(n, col + 1, end, "'# rdrkit ignore' needs a colon: '# rdrkit: ignore'"))
            continue
        if brackets and not brackets.endswith("]"):
            out.append(Problem(n, col + 1, end, "the rule list is not closed with ']'"))
            continue
        for token in _unknown_selectors(brackets):
            hint = close_name(token, names)
            out.append(
                Problem(
                    n,
                    col + 1,
                    end,
                    f"no rule {token!r} to ignore" + (f"; did you mean {hint!r}?" if hint else ""),
                )
            )
    return out
