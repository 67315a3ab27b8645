"""Applying the fixes findings carry (``rdrkit lint --fix``), and counting the hidden ones.

A fix's edits go together or not at all. Fixes of one round must not overlap; an overlapping
one waits for the next round, after the file is linted again, so every applied edit was
computed on the text it is applied to. Only safe fixes are applied unless unsafe ones are
asked for (a did-you-mean replacement is a guess). The text this produces is not trusted: the
command writes it through ``rdrkit.rewrite.write_verified``, which checks it against what the
applied fixes declare (``FixOutcome.renames``, ``FixOutcome.booleans``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rdrkit.lint.finding import Edit, Finding, Fix

__all__ = ["apply_edits", "apply_fixes", "fix_text", "fix_outcome", "FixOutcome", "fix_counts"]


def _starts(text: str) -> list[int]:
    starts = [0]
    pos = text.find("\n")
    while pos >= 0:
        starts.append(pos + 1)
        pos = text.find("\n", pos + 1)
    return starts


def _offset(starts: list[int], text: str, line: int, column: int) -> int:
    if line > len(starts):
        return len(text)
    return min(starts[line - 1] + column - 1, len(text))


def apply_edits(text: str, edits: Sequence[Edit]) -> tuple[str, int]:
    """``text`` with the edits that do not overlap an earlier one applied; (text, how many)."""
    new, applied = apply_fixes(text, [Fix("", (e,)) for e in edits])
    return new, len(applied)


def apply_fixes(text: str, fixes: Sequence[Fix]) -> tuple[str, list[Fix]]:
    """``text`` with every fix applied whose edits overlap no earlier accepted fix's edits."""
    starts = _starts(text)
    taken: list[tuple[int, int]] = []
    accepted: list[tuple[int, int, str]] = []
    applied: list[Fix] = []
    for fix in fixes:
        spans = [
            (_offset(starts, text, e.line, e.column), _offset(starts, text, e.end_line, e.end_column), e)
            for e in fix.edits
        ]
        if any(s > e for s, e, _ in spans):
            continue
        clash = any((s < b and a < e) or (s == e == a == b) for s, e, _ in spans for a, b in taken)
        clash = clash or any(
            s < b2 and a2 < e for i, (s, e, _) in enumerate(spans) for a2, b2, _ in spans[i + 1 :]
        )
        if clash:
            continue
        taken.extend((s, e) for s, e, _ in spans)
        accepted.extend((s, e, ed.replacement) for s, e, ed in spans)
        applied.append(fix)
    out, pos = [], 0
    for start, end, replacement in sorted(accepted, key=lambda t: (t[0], t[1])):
        out.append(text[pos:start])
        out.append(replacement)
        pos = end
    out.append(text[pos:])
    return "".join(out), applied


@dataclass(frozen=True)
class FixOutcome:
    """The result of ``fix_outcome``: the new text, the fixes applied, what is left."""

    text: str
    applied: tuple[Fix, ...]
    remaining: list[Finding]

    @property
    def renames(self) -> tuple[tuple[str, str], ...]:
        return tuple(dict.fromkeys(r for f in self.applied for r in f.renames))

    @property
    def booleans(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(b for f in self.applied for b in f.booleans))


def fix_outcome(
    text: str, lint: Callable[[str], list[Finding]], *, unsafe: bool = False, rounds: int = 8
) -> FixOutcome:
    """Apply fixes until none applies (at most ``rounds`` rounds)."""
    applied: list[Fix] = []
    findings = lint(text)
    for _ in range(rounds):
        fixes = [f.fix for f in findings if f.fix is not None and f.fix.edits and (unsafe or f.fix.safe)]
        if not fixes:
            break
        new, done = apply_fixes(text, fixes)
        if not done or new == text:
            break
        text = new
        applied.extend(done)
        findings = lint(text)
    return FixOutcome(text, tuple(applied), findings)


def fix_text(
    text: str, lint: Callable[[str], list[Finding]], *, unsafe: bool = False, rounds: int = 8
) -> tuple[str, int, list[Finding]]:
    """Apply fixes until none applies: (new text, fixes applied, findings on the new text)."""
    out = fix_outcome(text, lint, unsafe=unsafe, rounds=rounds)
    return out.text, len(out.applied), out.remaining


def fix_counts(findings: Sequence[Finding]) -> tuple[int, int]:
    """(findings with a safe fix, findings with only an unsafe one: the hidden fixes)."""
    safe = sum(1 for f in findings if f.fix is not None and f.fix.edits and f.fix.safe)
    hidden = sum(1 for f in findings if f.fix is not None and f.fix.edits and not f.fix.safe)
    return safe, hidden
