"""Findings written out: human text (rustc/ruff style), JSON, GitHub annotations.

SARIF lives in ``rdrkit.lint.sarif``. Text is coloured only when asked (the command decides:
a terminal, and ``NO_COLOR`` unset).
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Mapping, Sequence

from rdrkit.errors import caret_line
from rdrkit.lint.finding import Finding
from rdrkit.lint.show import show_case

__all__ = [
    "render_text",
    "render_concise",
    "render_json",
    "render_github",
    "render_statistics",
    "summary_line",
]

_COLORS = {"error": "\x1b[1;31m", "warning": "\x1b[1;33m", "info": "\x1b[1;36m"}
_BLUE, _BOLD, _RESET = "\x1b[1;34m", "\x1b[1m", "\x1b[0m"


def _paint(text: str, code: str, color: bool) -> str:
    return f"{code}{text}{_RESET}" if color else text


def _one(f: Finding, lines: Sequence[str], color: bool) -> str:
    sev = _COLORS[f.severity]
    head = (
        _paint(f"{f.severity}[{f.code}]", sev, color) + " " + _paint(f"{f.name}: {f.message}", _BOLD, color)
    )
    width = len(str(f.end_line if f.end_line >= f.line else f.line))
    bar = _paint(" " * width + " |", _BLUE, color)
    out = [head, _paint(" " * width + "--> ", _BLUE, color) + f"{f.file}:{f.line}:{f.column}"]
    source = lines[f.line - 1] if 0 < f.line <= len(lines) else None
    if source is not None:
        end = f.end_column if f.end_line == f.line else len(source) + 1
        carets = caret_line(source, f.column, end)
        out += [
            bar,
            _paint(f"{f.line:>{width}} |", _BLUE, color) + f" {source}",
            bar + " " + _paint(carets, sev, color),
        ]
    notes = []
    if f.witness is not None:
        notes.append(("witness", show_case(f.witness)))
    notes += [("note", n) for n in f.notes]
    if f.help:
        notes.append(("help", f.help))
    if f.fix is not None:
        notes.append(("fix", f.fix.description))
    if notes:
        out.append(bar)
    for label, text in notes:
        out.append(_paint(" " * width + " = ", _BLUE, color) + _paint(label + ":", _BOLD, color) + " " + text)
    return "\n".join(out)


def summary_line(findings: Sequence[Finding], n_files: int) -> str:
    """``Found 3 findings (1 error, 2 warnings) in 2 files.`` or ``All checks passed!``."""
    if not findings:
        return "All checks passed!"
    counts = Counter(f.severity for f in findings)
    parts = ", ".join(
        f"{counts[s]} {s}{'s' if counts[s] != 1 else ''}" for s in ("error", "warning", "info") if counts[s]
    )
    files = len({f.file for f in findings})
    plural = "finding" if len(findings) == 1 else "findings"
    return (
        f"Found {len(findings)} {plural} ({parts}) in {files} of {n_files} file{'s' if n_files != 1 else ''}."
    )


def render_text(
    findings: Sequence[Finding],
    sources: Mapping[str, Sequence[str]],
    *,
    color: bool = False,
    n_files: int = 1,
) -> str:
    """Every finding with its source line and carets, then a summary line."""
    blocks = [_one(f, sources.get(f.file, ()), color) for f in findings]
    blocks.append(summary_line(findings, n_files))
    return "\n\n".join(blocks) + "\n"


def render_concise(findings: Sequence[Finding]) -> str:
    """One line per finding, ``FILE:LINE:COL: CODE name: message`` (for editors' error parsers)."""
    return "".join(f"{f.file}:{f.line}:{f.column}: {f.code} {f.name}: {f.message}\n" for f in findings)


def render_statistics(findings: Sequence[Finding]) -> str:
    """How many findings each rule gave, most first."""
    counts = Counter((f.code, f.name) for f in findings)
    return "".join(
        f"{n:>6}  {code}  {name}\n"
        for (code, name), n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    )


def render_json(findings: Sequence[Finding]) -> str:
    """A JSON list of finding objects (``Finding.to_dict``), one per line.

    One object a line reads well in a diff and uses the C encoder (``indent`` would not):
    16,000 findings in 0.1 s instead of 0.8 s.
    """
    if not findings:
        return "[]\n"
    return "[\n" + ",\n".join(json.dumps(f.to_dict(), ensure_ascii=False) for f in findings) + "\n]\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(findings: Sequence[Finding]) -> str:
    """GitHub Actions workflow commands: one ``::error file=...,line=...,col=...::...`` per finding."""
    level = {"error": "error", "warning": "warning", "info": "notice"}
    out = []
    for f in findings:
        props = (
            f"file={_escape_property(f.file)},line={f.line},col={f.column},endLine={f.end_line},"
            f"endColumn={f.end_column},title={_escape_property(f'{f.code} {f.name}')}"
        )
        message = f"{f.code} {f.name}: {f.message}" + (
            f" (witness: {show_case(f.witness)})" if f.witness else ""
        )
        out.append(f"::{level[f.severity]} {props}::{_escape_data(message)}")
    return "".join(line + "\n" for line in out)
