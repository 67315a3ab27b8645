"""The fuzz targets: one function per guarantee, each taking the fuzzer's bytes.

A target returns normally when the guarantee held (an input rdrkit refuses with one of its own
located errors counts as held), and raises ``Broken`` (or lets any other exception out) when
it did not. ``fuzz/campaign.py`` drives them with atheris (coverage-guided) or, without it,
with seeded random mutation; ``tests/fuzz/`` replays the minimised crash corpus through them.

Targets: ``parse`` (bytes -> text -> tree), ``case`` (the ``--case`` parser), ``lint`` (every
rule on any text), ``fmt`` (the checked format run: a tree that parses formats, reads back
the same, and is stable), ``fix-<rule>`` for each rule with a fix (the fix's text parses,
its finding is gone, every random and boundary case gets the same conclusion, and the
verified writer accepts it), and ``store`` (a results directory's manifest, read and
replaced with ``--force`` semantics, deletes nothing outside the directory).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from rdrkit.errors import RdrkitError

__all__ = ["Broken", "TARGETS", "CAMPAIGN", "FIX_RULES", "kb_text", "structured", "Reader", "stats"]

#: The rules whose findings carry a fix (each is a ``fix-<name>`` target).
FIX_RULES = {
    "redundant-exception": "RDR104",
    "unknown-feature": "RDR201",
    "unknown-conclusion": "RDR202",
    "type-mismatch": "RDR203",
    "tab-indentation": "RDR401",
    "non-canonical-format": "RDR403",
}

#: Per target: how many inputs exercised the guarantee itself (a fix applied, a tree parsed).
stats: dict[str, int] = {}


class Broken(AssertionError):
    """A guarantee that did not hold on an input."""


class Reader:
    """Structured choices from fuzzer bytes (0 once they run out), as atheris' data provider does."""

    def __init__(self, data: bytes) -> None:
        self.data, self.pos = data, 0

    def byte(self) -> int:
        if self.pos >= len(self.data):
            return 0
        self.pos += 1
        return self.data[self.pos - 1]

    def pick(self, options):
        return options[self.byte() % len(options)]

    def chance(self, in256: int) -> bool:
        return self.byte() < in256


_NUMBERS = ("0", "0.01", "-0.01", "0.07", "-0.07", "-0.53", "-0.86", "0.5", "1", "1e-3", "-1.2", "0.6")
_OPS = ("<", "<=", ">", ">=", "==", "!=")
_NUMBER_FEATURES = ("velocity", "position", "velocty")
_CONCLUSIONS = ("GO LEFT", "GO RIGHT", "EXPLORE", "DO NOTHING", "GO RIHGT")
_HEADERS = (
    "",
    "@env rdrkit/MountainCar-v0\n",
    "@feature velocity number [-0.07, 0.07]\n@feature position number [-1.2, 0.6]\n@feature front bool\n"
    "@conclusion GO LEFT -> 0\n@conclusion GO RIGHT -> 2\n@conclusion DO NOTHING -> 1\n",
    "@feature front bool\n@feature velocity number\n",
)


def _atom(r: Reader) -> str:
    kind = r.byte() % 8
    if kind < 4:
        f, op, k = r.pick(_NUMBER_FEATURES), r.pick(_OPS), r.pick(_NUMBERS)
        return f"{k} {op} {f}" if kind == 3 else f"{f} {op} {k}"
    if kind == 4:
        return r.pick(("front", "NOT front", "wet"))
    if kind == 5:
        return f"front {r.pick(_OPS)} {r.pick(('0', '1', '0.5'))}"
    if kind == 6:
        return r.pick(("1==1", "TRUE", "FALSE"))
    return f"({_atom(r)} {r.pick(('AND', 'OR'))} {_atom(r)})"


def _condition(r: Reader) -> str:
    parts = [_atom(r)]
    while len(parts) < 3 and r.chance(60):
        parts.append(r.pick(("AND", "OR")))
        parts.append(_atom(r))
    return " ".join(parts)


def kb_text(data: bytes) -> str:
    """A knowledge-base text built from ``data``: valid most of the time, shaped to give findings.

    Random header, a tree of up to 12 rules (TRUE/FALSE children, placeholders where needed
    and sometimes where not), comments on and above lines, blank lines, tabs or odd
    indentation steps, missing colons and wrapped lines.
    """
    r = Reader(data)
    out = [r.pick(_HEADERS)]
    step = r.pick(("  ", "  ", "    ", "\t", " "))
    budget = [2 + r.byte() % 11]

    def line(depth: int, body: str) -> None:
        if r.chance(25):
            out.append(f"{step * depth}# note {r.byte()}\n")
        if r.chance(15):
            out.append("\n")
        trailing = f"  # why {r.byte()}" if r.chance(40) else ""
        out.append(f"{step * depth}{body}{trailing}\n")

    def rule(depth: int) -> None:
        budget[0] -= 1
        cond, concl = _condition(r), r.pick(_CONCLUSIONS)
        colon = " : " if r.chance(200) else " "
        if r.chance(20) and " AND " in cond:
            head, tail = cond.split(" AND ", 1)
            line(depth, f"IF {head} AND")
            out.append(f"{step * (depth + 2)}{tail}{colon}{concl}\n")
        else:
            line(depth, f"IF {cond}{colon}{concl}")
        if depth >= 4:
            return
        has_true = budget[0] > 0 and r.chance(150)
        has_false = budget[0] > 0 and r.chance(90)
        if has_true:
            rule(depth + 1)
        elif has_false or r.chance(10):
            line(depth + 1, "NO TRUE NODE")
        if has_false and budget[0] > 0:
            rule(depth + 1)
        elif (has_true or has_false) and r.chance(50):
            line(depth + 1, "NO FALSE NODE")

    rule(0)
    if r.chance(30):
        out.append(f"# the end {r.byte()}\n")
    return "".join(out)


# -- targets --------------------------------------------------------------------------


def _text(data: bytes) -> str | None:
    from rdrkit.fileio import decode_source

    if data[:1] == b"\xff":  # a seed's marker (see ``structured``); the text follows
        data = data[1:]
    try:
        return decode_source(data, "fuzz.rdr")
    except RdrkitError:
        return None


def target_parse(data: bytes) -> None:
    """Any bytes: a tree or a located ``RdrSyntaxError``, never another exception."""
    from rdrkit.errors import RdrSyntaxError
    from rdrkit.syntax import parse

    text = _text(data)
    if text is None:
        return
    try:
        parse(text, "fuzz.rdr")
    except RdrSyntaxError as err:
        if err.location.line < 1 or err.location.column < 1:
            raise Broken(f"error without a location: {err!r}") from None
        return
    stats["parse"] = stats.get("parse", 0) + 1


def target_case(data: bytes) -> None:
    """Any text as ``--case``: a case or a located error."""
    from rdrkit.syntax import parse_case

    text = _text(data)
    if text is None:
        return
    try:
        case = parse_case(text, "--case")
    except RdrkitError:
        return
    stats["case"] = stats.get("case", 0) + 1
    for name, value in case.items():
        if not isinstance(name, str) or not isinstance(value, (bool, float, int)):
            raise Broken(f"case value of the wrong type: {name!r}={value!r}")


def _lint(text: str, select: tuple[str, ...] = ("ALL",)):
    from rdrkit.lint.config import LintConfig
    from rdrkit.lint.runner import lint_text

    return lint_text(text, "fuzz.rdr", config=LintConfig(select=select))


def target_lint(data: bytes) -> None:
    """Any text (structured half the time): findings, never an exception; each finding located."""
    text = structured(data[1:]) if data[:1] and data[0] & 1 else _text(data)
    if text is None:
        return
    lines = text.count("\n") + 1
    for f in _lint(text):
        if not (1 <= f.line <= max(f.end_line, f.line) <= lines + 1 and f.column >= 1):
            raise Broken(f"finding outside the file: {f}")
    stats["lint"] = stats.get("lint", 0) + 1


def target_fmt(data: bytes) -> None:
    """A text that parses formats (checked), reads back as the same tree, and formats stably."""
    from rdrkit.rewrite import RewriteRefused, verify
    from rdrkit.syntax import FormatCheckError, format_checked, format_kb, parse_counting_comments

    text = structured(data[1:]) if data[:1] and data[0] & 1 else _text(data)
    if text is None:
        return
    try:
        kb, comments = parse_counting_comments(text, "fuzz.rdr")
    except RdrkitError:
        return
    try:
        new = format_checked(kb, comments)
        again = verify(new, "fuzz.rdr", expect=kb)
    except (FormatCheckError, RewriteRefused) as err:
        raise Broken(f"fmt refused a valid file: {err}") from None
    if format_kb(again) != new:
        raise Broken("formatting twice changes the text")
    stats["fmt"] = stats.get("fmt", 0) + 1


def structured(data: bytes) -> str | None:
    """The text of an input: ``\\xff`` + text for a seed file as written, else ``kb_text``."""
    if data[:1] == b"\xff":
        return _text(data[1:])
    return kb_text(data)


def _check_fix(rule_name: str, text: str, ctx) -> bool:
    """The guarantee of ``rule_name``'s fix on one parsed text; True when a fix was applied and held."""
    from rdrkit.lint.context import LintContext, schema_of
    from rdrkit.lint.fixes import apply_fixes
    from rdrkit.lint.rules import rule_by
    from rdrkit.rewrite import RewriteRefused, verify, with_booleans
    from rdrkit.syntax import source_lines

    code = FIX_RULES[rule_name]
    rule = rule_by(code)
    findings = list(rule.check(ctx))
    finding = next((f for f in findings if f.fix is not None and f.fix.edits), None)
    if finding is None:
        return False
    fix = finding.fix
    new, applied = apply_fixes(text, [fix])
    if not applied:
        raise Broken(f"{code}: a lone fix was not applied: {fix}")
    domain = with_booleans(ctx.domain, fix.booleans)
    try:
        fixed = verify(new, "fixed.rdr", same_answers_as=ctx.kb, domain=domain, renames=fix.renames)
    except RewriteRefused as err:  # among the refusals: a fixed text that does not parse
        raise Broken(f"{code}: the verified writer refuses the fix: {err}") from None
    # What ``context_for(new)`` gives, from the tree ``verify`` parsed (the text is parsed once).
    after = LintContext(file="fixed.rdr", text=new, kb=fixed, schema=schema_of(fixed))
    # Gone: fewer findings with its message, or none left on a line that reads like its
    # line (a deletion can make the rule above redundant in turn: that one is new).
    # Lines as lint numbers them (``str.splitlines`` also breaks inside comments).
    old_lines, new_lines = source_lines(text), source_lines(new)
    line = old_lines[finding.line - 1].strip() if 0 < finding.line <= len(old_lines) else ""
    same = [f for f in rule.check(after) if f.message == finding.message]
    still = [f for f in same if 0 < f.line <= len(new_lines) and new_lines[f.line - 1].strip() == line]
    if len(same) >= sum(1 for f in findings if f.message == finding.message) and still:
        raise Broken(f"{code}: the finding is still there after its fix: {finding.message}")
    # Same answers: ``verify`` above walked both trees exactly (and sampled 256 seeded random and
    # boundary cases besides); a sampled check of the target's own would draw the first 32 of
    # those same cases, so it could never fail while verify passes.
    return True


def _parsed(data: bytes):
    """(text, lint context) of a structured input whose text parses, else None."""
    from rdrkit.lint.runner import context_for

    text = structured(data)
    if text is None:
        return None
    ctx = context_for(text, "fuzz.rdr")
    return None if ctx.kb is None else (text, ctx)


def _fix_target(rule_name: str) -> Callable[[bytes], None]:
    def target(data: bytes) -> None:
        parsed = _parsed(data)
        if parsed is not None and _check_fix(rule_name, *parsed):
            stats[f"fix-{rule_name}"] = stats.get(f"fix-{rule_name}", 0) + 1

    target.__name__ = f"target_fix_{rule_name.replace('-', '_')}"
    target.__doc__ = f"A {rule_name} fix parses, removes its finding and keeps every answer."
    return target


_SANDBOX: Path | None = None


def _sandbox() -> Path:
    global _SANDBOX
    if _SANDBOX is None:
        base = "/dev/shm" if os.path.isdir("/dev/shm") else None
        _SANDBOX = Path(tempfile.mkdtemp(prefix="rdrkit-fuzz-store-", dir=base))
    return _SANDBOX


def target_store(data: bytes) -> None:
    """A results directory with any ``manifest.json``: read and replaced (``--force``) inside it only."""
    from rdrkit.agents.spec import ExperimentSpec
    from rdrkit.experiments.store import ResultStore

    box = _sandbox()
    out, victim = box / "out", box / "victim"
    shutil.rmtree(out, ignore_errors=True)
    (out / "runs" / "keep").mkdir(parents=True)
    (victim / "keep").mkdir(parents=True, exist_ok=True)
    (box / "outside.txt").write_text("keep")
    (out / "manifest.json").write_bytes(data)
    spec = ExperimentSpec(name="keep", env="rdrkit/MountainCar-v0", agent="q", runs=1, episodes=1)
    store = ResultStore(out, (spec,), engine="fuzz.targets")
    try:
        store.prepare(force=True)
        store.finished("keep")
    except RdrkitError:
        pass
    if not (victim / "keep").is_dir() or not (box / "outside.txt").is_file():
        raise Broken("the store deleted something outside its directory")
    if sorted(p.name for p in box.iterdir()) != ["out", "outside.txt", "victim"]:
        raise Broken(f"the store wrote outside its directory: {sorted(p.name for p in box.iterdir())}")
    stats["store"] = stats.get("store", 0) + 1


def target_fix(data: bytes) -> None:
    """Every rule's fix on one input: the input is parsed once and tried by each of the six rules.

    Each input therefore counts once for every fix kind; ``stats["fix-<rule>"]`` counts the
    inputs on which that kind's fix was applied and held, ``stats["fix"]`` those with any.
    """
    parsed = _parsed(data)
    if parsed is None:
        return
    held = [name for name in FIX_RULES if _check_fix(name, *parsed)]
    for name in held:
        stats[f"fix-{name}"] = stats.get(f"fix-{name}", 0) + 1
    if held:
        stats["fix"] = stats.get("fix", 0) + 1


TARGETS: dict[str, Callable[[bytes], None]] = {
    "parse": target_parse,
    "case": target_case,
    "lint": target_lint,
    "fmt": target_fmt,
    "fix": target_fix,
    **{f"fix-{name}": _fix_target(name) for name in FIX_RULES},
    "store": target_store,
}

#: What ``campaign.py all`` runs: one target per guarantee (``fix`` tries every fix kind).
CAMPAIGN = ("parse", "case", "lint", "fmt", "fix", "store")
