"""Labelled case files: CSV with a header of feature names, ``expected`` and optional ``name``.

``rdrkit test`` and ``rdrkit fit`` read them. Every cell is typed by the schema (the knowledge
base's header, or ``--env``): Booleans are ``true``/``false``/``1``/``0``, numbers are finite
decimals, a category's values are its names (without a schema, a lower-case name is a
category value); ``expected`` is any label. Anything else is an ``RdrSyntaxError`` located at ``FILE:LINE:COL``, so the CLI shows
the row, a caret under the cell and a hint, like every other input error.
"""

from __future__ import annotations

import csv
import io
import math
import re
import sys
from dataclasses import dataclass

from rdrkit.errors import RdrSyntaxError, SourceLocation, did_you_mean
from rdrkit.kb import Case, FeatureSpec, Value

__all__ = ["LabelledCase", "read_cases", "parse_cases", "warn_outside_working_ranges", "declared_features"]

_NAME = re.compile(r"[a-z][a-z0-9_]*(?:-[a-z0-9_]+)*")  # rdr.lark's NAME: a category value
_CONCLUSION = re.compile(r"[A-Z][A-Z0-9_-]*( [A-Z][A-Z0-9_-]*)*")
_KEYWORDS = {"IF", "AND", "OR", "NOT", "TRUE", "FALSE"}
_TRUE = {"true", "1"}
_FALSE = {"false", "0"}


@dataclass(frozen=True)
class LabelledCase:
    """One row of a case file: where it is, its case, and the conclusion it must get."""

    source: str
    line: int
    case: Case
    expected: str
    name: str | None = None

    @property
    def where(self) -> str:
        return f"{self.source}:{self.line}"


def read_cases(
    path: str, features: tuple[FeatureSpec, ...], conclusions: tuple[str, ...] = ()
) -> list[LabelledCase]:
    """The labelled cases of the CSV file at ``path`` (OSError when it cannot be read)."""
    from rdrkit.authoring.inputs import read_input
    from rdrkit.fileio import decode_source

    data = read_input(path)
    return parse_cases(decode_source(data, path, kind="a case file (CSV)"), path, features, conclusions)


def warn_outside_working_ranges(cases: list[LabelledCase], features: tuple[FeatureSpec, ...]) -> int:
    """Print a warning for the first case beyond a feature's working range (and how many are); returns how many."""
    import sys

    ranges = {f.name: f for f in features if f.type == "number"}
    outside = []
    for lc in cases:
        for name, value in lc.case.items():
            spec = ranges.get(name)
            if spec is None or isinstance(value, (bool, str)):
                continue
            if (spec.low is not None and value < spec.low) or (spec.high is not None and value > spec.high):
                outside.append((lc, name, value, spec))
                break
    if outside:
        lc, name, value, spec = outside[0]
        more = f" (and {len(outside) - 1} more case(s))" if len(outside) > 1 else ""
        print(
            f"{lc.where}: warning: {name}={value!r} is outside its working range "
            f"[{spec.low:g}, {spec.high:g}]{more}; classified all the same (docs/language.md)",
            file=sys.stderr,
        )
    return len(outside)


def declared_features(cases: list[LabelledCase]) -> tuple[FeatureSpec, ...]:
    """The features a schema-less case file's cells type: a column of names is a category (its
    values in order of first appearance), of true/false a Boolean, otherwise a number."""
    kinds: dict[str, list[Value]] = {}
    for lc in cases:
        for name, value in lc.case.items():
            kinds.setdefault(name, []).append(value)
    out = []
    for name, values in kinds.items():
        if all(isinstance(v, str) for v in values):
            out.append(FeatureSpec(name, "category", categories=tuple(dict.fromkeys(values))))  # type: ignore[arg-type]  # all str
        elif all(isinstance(v, bool) for v in values):
            out.append(FeatureSpec(name, "bool"))
        else:
            out.append(FeatureSpec(name, "number"))
    return tuple(out)


def _error(
    source: str, line: int, column: int, raw: str, message: str, hint: str | None = None
) -> RdrSyntaxError:
    return RdrSyntaxError(message, SourceLocation(source, line, column), raw, hint)


def _columns(raw: str) -> list[int]:
    """The 1-based column where each cell of a CSV line starts (exact for unquoted cells)."""
    starts, quoted = [1], False
    for i, ch in enumerate(raw):
        if ch == '"':
            quoted = not quoted
        elif ch == "," and not quoted:
            starts.append(i + 2)
    return starts


def parse_cases(
    text: str, source: str, features: tuple[FeatureSpec, ...], conclusions: tuple[str, ...] = ()
) -> list[LabelledCase]:
    """The labelled cases of CSV ``text``; ``features`` type the columns (empty: all numbers).

    ``conclusions``, when given, are the conclusions an ``expected`` cell may name.
    """
    lines = text.split("\n")
    rows = csv.reader(io.StringIO(text))
    try:
        header = next(rows)
    except StopIteration:
        raise _error(
            source,
            1,
            1,
            "",
            "the case file is empty",
            "the first line names the columns, e.g. position,velocity,expected",
        ) from None
    header = [h.strip() for h in header]
    starts = _columns(lines[0])
    for sep in (";", "\t"):
        if "expected" not in header and "expected" in (h.strip() for h in lines[0].split(sep)):
            name = "semicolons" if sep == ";" else "tabs"
            raise _error(
                source,
                1,
                lines[0].index(sep) + 1,
                lines[0],
                f"the columns are separated by {name}; a case file separates them by commas",
                "save the file as comma-separated values (CSV)",
            )
    if "expected" not in header:
        raise _error(
            source,
            1,
            1,
            lines[0],
            "the header has no 'expected' column",
            "add a column 'expected' with the conclusion each case must get (EXPLORE for no advice)",
        )
    known = {f.name: f for f in features}
    for i, name in enumerate(header):
        col = starts[i] if i < len(starts) else 1
        if name and header.index(name) != i:  # point at the second one
            raise _error(source, 1, col, lines[0], f"the column {name!r} appears twice")
        if name in ("expected", "name"):
            continue
        if not name:
            raise _error(
                source,
                1,
                col,
                lines[0],
                "an empty column name",
                "every column names a feature, 'expected' or 'name'",
            )
        if known and name not in known:
            guess = did_you_mean(name, tuple(known))
            hint = f"did you mean {guess!r}?" if guess else f"the schema's features are: {', '.join(known)}"
            raise _error(source, 1, col, lines[0], f"unknown feature {name!r}", hint)
    if known:
        missing = [n for n in known if n not in header]
        if missing:
            raise _error(
                source,
                1,
                1,
                lines[0],
                f"the header lacks the feature(s) {', '.join(missing)}",
                "every case gives every feature of the schema a value",
            )
    out: list[LabelledCase] = []
    previous_line = 1
    for cells in rows:
        first = previous_line + 1
        previous_line = rows.line_num
        if not cells or all(not c.strip() for c in cells):
            continue
        raw = lines[first - 1] if first - 1 < len(lines) else ""
        starts = _columns(raw)
        if rows.line_num > first and raw.count('"') % 2:  # a quote opened and never closed
            raise _error(
                source,
                first,
                raw.rindex('"') + 1,
                raw,
                "this quote is not closed: the cell runs on to the end of the file",
                'close the quote (") or remove it',
            )
        if len(cells) != len(header):
            raise _error(
                source,
                first,
                1,
                raw,
                f"this row has {len(cells)} cells, the header {len(header)}",
                "one cell per column of the header",
            )
        values: list[tuple[str, Value]] = []
        expected, case_name = "", None
        for i, (column, cell) in enumerate(zip(header, cells, strict=True)):
            cell = cell.strip()
            col = starts[i] if i < len(starts) else 1
            if column == "expected":
                expected = _expected(cell, conclusions, source, first, col, raw)
            elif column == "name":
                case_name = cell or None
            else:
                values.append((column, _value(cell, column, known.get(column), source, first, col, raw)))
        out.append(LabelledCase(source, first, Case(tuple(values)), expected, case_name))
    return out


def _value(
    cell: str, column: str, spec: FeatureSpec | None, source: str, line: int, col: int, raw: str
) -> Value:
    what = column
    if spec is None and cell.lower() in ("true", "false"):
        return cell.lower() == "true"  # no schema: the spelling says it is a Boolean
    if spec is not None and spec.categories is not None:
        if cell in spec.categories:
            return sys.intern(cell)
        guess = did_you_mean(cell, spec.categories)
        raise _error(
            source,
            line,
            col,
            raw,
            f"{spec.name} is a category ({', '.join(spec.categories)}), and {cell!r} is not one of its values"
            if cell
            else f"{what}: the cell is empty",
            f"did you mean {guess}?" if guess else f"its values are {', '.join(spec.categories)}",
        )
    if (spec is None or spec.type not in ("number", "bool")) and _NAME.fullmatch(cell):
        return sys.intern(cell)  # no schema: a name is a category value
    if spec is not None and spec.type == "bool":
        if cell.lower() in _TRUE:
            return True
        if cell.lower() in _FALSE:
            return False
        raise _error(
            source,
            line,
            col,
            raw,
            f"{spec.name} is a Boolean feature, not {cell!r}",
            "write true/false or 1/0",
        )
    try:
        if "_" in cell:  # Python reads 1_0 as 10; a case file's numbers are decimals
            raise ValueError(cell)
        x = float(cell)
    except ValueError:
        raise _error(
            source,
            line,
            col,
            raw,
            f"{what}: {cell!r} is not a number" if cell else f"{what}: the cell is empty",
            "write a decimal number such as -0.52 or 1e-3",
        ) from None
    if not math.isfinite(x):
        raise _error(
            source, line, col, raw, f"{what}: {cell!r} is not a finite number", "write a decimal number"
        )
    if spec is not None and spec.values and x not in spec.values:
        # A value set is what the feature takes; a [low, high] range is only the working range
        # the rules are written for (docs/language.md), so a case beyond it is still a case.
        allowed = ", ".join(f"{v:g}" for v in spec.values)
        raise _error(
            source,
            line,
            col,
            raw,
            f"{spec.name} = {cell} is not one of its values {{{allowed}}}",
            "the header declares the feature's values",
        )
    return x


def _expected(cell: str, conclusions: tuple[str, ...], source: str, line: int, col: int, raw: str) -> str:
    """An ``expected`` cell: one conclusion, or several separated by ``|`` (``GO LEFT|DO NOTHING``,
    for a ``@kind multiple`` knowledge base), each checked; returned joined by ``|``."""
    if "|" not in cell:
        return _conclusion(cell, conclusions, source, line, col, raw)
    parts = [_conclusion(part, conclusions, source, line, col, raw) for part in cell.split("|")]
    if len(set(parts)) < len(parts):
        raise _error(source, line, col, raw, "the 'expected' cell names a conclusion twice", "name each once")
    return "|".join(parts)


def _conclusion(cell: str, conclusions: tuple[str, ...], source: str, line: int, col: int, raw: str) -> str:
    # Any label is a conclusion ("Iris-setosa", "1"); upper-case words are read as the
    # language reads them, single-spaced (GO  LEFT is GO LEFT).
    words = " ".join(cell.split())
    text = words if _CONCLUSION.fullmatch(words) and not set(words.split()) & _KEYWORDS else cell.strip()
    if not text:
        raise _error(
            source,
            line,
            col,
            raw,
            "the 'expected' cell is empty",
            "write the conclusion the case must get, e.g. GO LEFT (EXPLORE for no advice)",
        )
    if conclusions and text not in conclusions:
        guess = did_you_mean(text, conclusions)
        hint = f"did you mean {guess!r}?" if guess else f"the conclusions are: {', '.join(conclusions)}"
        raise _error(source, line, col, raw, f"unknown conclusion {text!r}", hint)
    return text
