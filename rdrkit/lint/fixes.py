"""Applying the fixes findings carry (``rdrkit lint --fix``).

Edits of one round must not overlap; overlapping ones wait for the next round, after the file
is linted again, so every applied edit was computed on the text it is applied to. Only safe
fixes are applied unless unsafe ones are asked for (a did-you-mean replacement is a guess).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from rdrkit.lint.finding import Edit, Finding

__all__ = ["apply_edits", "fix_text"]


def _offset(starts: list[int], text: str, line: int, column: int) -> int:
    if line > len(starts):
        return len(text)
    return min(starts[line - 1] + column - 1, len(text))


def apply_edits(text: str, edits: Sequence[Edit]) -> tuple[str, int]:
    """``text`` with the edits that do not overlap an earlier one applied; (text, how many)."""
    starts = [0]
    for i, ch in enumerate(text):
        if ch == "\n":
            starts.append(i + 1)
    spans = sorted(
        (
            (_offset(starts, text, e.line, e.column), _offset(starts, text, e.end_line, e.end_column), e)
            for e in edits
        ),
        key=lambda t: (t[0], t[1]),
    )
    out, pos, applied = [], 0, 0
    for start, end, edit in spans:
        if start < pos:
            continue  # overlaps an accepted edit: next round
        out.append(text[pos:start])
        out.append(edit.replacement)
        pos = end
        applied += 1
    out.append(text[pos:])
    return "".join(out), applied


def fix_text(
    text: str, lint: Callable[[str], list[Finding]], *, unsafe: bool = False, rounds: int = 8
) -> tuple[str, int, list[Finding]]:
    """Apply fixes until none applies: (new text, fixes applied, findings on the new text)."""
    total = 0
    findings = lint(text)
    for _ in range(rounds):
        fixes = [f.fix for f in findings if f.fix is not None and f.fix.edits and (unsafe or f.fix.safe)]
        if not fixes:
            break
        # One finding's edits go together or not at all: take whole fixes, first come first.
        edits: list[Edit] = []
        for fix in fixes:
            edits.extend(fix.edits)
        new, applied = apply_edits(text, edits)
        if applied == 0 or new == text:
            break
        text, total = new, total + applied
        findings = lint(text)
    return text, total, findings
