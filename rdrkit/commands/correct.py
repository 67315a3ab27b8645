"""``rdrkit correct KB --case K=V,...``: correct a ``@kind multiple`` knowledge base, MCRDR's way.

Prints the case's conclusions. ``--want "A|B"`` adds what to do by MCRDR practice (stop or
replace each wrong conclusion under the rule that gave it; add each missing one at the root).
``--if COND --then CONCLUSION [--under LINE]`` adds that rule for the case as the last child of
the rule on LINE (the root when not given): every cornerstone whose conclusions would change
is listed for review, and the rule is written only when none would, or with ``--accept``.
The file is written in the canonical layout (``rdrkit fmt``'s), checked to read back as the
new tree. Exit 0 when written (or nothing to add), 1 when refused for review, 2 on errors.
"""

from __future__ import annotations

import argparse
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import read_kb, report_error, use_color
from rdrkit.errors import RdrkitError, RdrValueError
from rdrkit.kb import KnowledgeBase

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="KB", help="a @kind multiple .rdr file")
    parser.add_argument("--case", required=True, metavar="K=V,...", help="the case to correct")
    parser.add_argument("--want", metavar="A|B", help="the conclusions the case should get, separated by |")
    parser.add_argument("--if", dest="condition", metavar="COND", help="the new rule's condition")
    parser.add_argument(
        "--then", dest="conclusion", metavar="CONCLUSION", help="its conclusion (STOP: a stopping rule)"
    )
    parser.add_argument(
        "--under", type=int, metavar="LINE", help="the line of the rule it goes under (default: the root)"
    )
    parser.add_argument(
        "--accept", action="store_true", help="add it even though cornerstones' conclusions change"
    )
    parser.add_argument(
        "--output", "-o", metavar="FILE", help="write the result to FILE and leave KB unchanged"
    )
    parser.add_argument("--dry-run", action="store_true", help="report, write nothing")
    add_color_option(parser)


def _line_of(kb: KnowledgeBase, path: str) -> str:
    return str(kb.node_at(path).line or "?")


def _parent(kb: KnowledgeBase, line: int | None) -> str:
    if line is None:
        return ""
    for path, node in kb.nodes():
        if node.line == line:
            return path
    raise RdrValueError(f"--under {line}: no rule of {kb.source} starts on line {line}")


def _label(text: str, option: str) -> str:
    """A conclusion as given on the command line: bare words, or a label in quotes as a rule
    writes it (``"Iris-setosa"``, JSON escapes)."""
    import json

    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] == '"':
        try:
            label = json.loads(text)
        except ValueError:
            raise RdrValueError(f'{option} {text}: not a label in quotes (JSON escapes: \\" \\\\)') from None
        if not isinstance(label, str) or not label.strip():
            raise RdrValueError(f"{option} {text}: a conclusion is not empty")
        return label
    return " ".join(text.split())


def _conclusion(kb: KnowledgeBase, text: str) -> str:
    """``--then``'s conclusion, checked against the schema's (STOP is always one)."""
    from rdrkit.errors import suggestion
    from rdrkit.lint.context import schema_of
    from rdrkit.multiple import STOP

    conclusion = _label(text, "--then")
    schema = schema_of(kb)  # the header's, else its @env's: what check accepts
    known = (
        () if schema.conclusions is None else tuple(dict.fromkeys([*schema.conclusions, schema.no_advice]))
    )
    if known and conclusion != STOP and conclusion not in known:
        raise RdrValueError(
            f"--then {conclusion!r}: {kb.source} has no such conclusion{suggestion(conclusion, known, 'it has')}"
        )
    return conclusion


def _plan(kb: KnowledgeBase, case, want: str) -> list[str]:
    from rdrkit.multiple import corrections

    wanted = [_label(w, "--want") for w in want.split("|") if w.strip()]
    plan = corrections(kb, case, wanted)
    if not plan:
        return ["nothing to correct: the case gets exactly those conclusions"]
    out = ["to correct it (write each rule's condition; --if COND --then ... --under LINE adds one):"]
    for step in plan:
        if step.action == "stop":
            out.append(f"  stop {step.wrong}: a STOP rule under line {_line_of(kb, step.parent)}")
        elif step.action == "replace":
            out.append(
                f"  replace {step.wrong} by {step.conclusion}: a rule under line {_line_of(kb, step.parent)}"
            )
        else:
            out.append(f"  add {step.conclusion}: a rule under the root (line {_line_of(kb, '')})")
    return out


def run(args: argparse.Namespace) -> int:
    from rdrkit.commands.classify import _multiple_text, case_for
    from rdrkit.multiple import add_rule, classify_all
    from rdrkit.syntax import format_case, parse_condition
    from rdrkit.writer import refuse_overwriting_inputs

    color = use_color(args, sys.stderr)
    refuse_overwriting_inputs(args.output, [args.file])  # --output leaves KB unchanged: not KB itself
    kb, code = read_kb(args.file, color)
    if kb is None:
        return code
    if (args.condition is None) != (args.conclusion is None):
        print("rdrkit correct: error: give --if COND and --then CONCLUSION together", file=sys.stderr)
        return 2
    try:
        if not kb.header.multiple:
            raise RdrValueError(
                f"{kb.source} is not @kind multiple: rdrkit correct adds MCRDR rules "
                "(rdrkit teach or rdrkit fit add single-classification ones)"
            )
        case = case_for(kb, args.case)
        print("\n".join(_multiple_text(kb, classify_all(kb, case))))
        if args.want:
            print("\n".join(_plan(kb, case, args.want)))
        if args.condition is None:
            return 0
        condition = parse_condition(args.condition, "--if")
        parent = _parent(kb, args.under)
        done = add_rule(
            kb,
            case,
            condition,
            _conclusion(kb, args.conclusion),
            parent=parent,
            accept_cornerstone_change=True,
        )
    except RdrkitError as err:
        report_error(err, color)
        return 2
    for change in done.changes:
        before = ", ".join(change.before) or "none"
        after = ", ".join(change.after) or "none"
        print(
            f"review: the cornerstone of line {_line_of(kb, change.path)} ({format_case(change.cornerstone)}) "
            f"would get {after} instead of {before}"
        )
    if done.changes and not args.accept:
        print(
            f"not added: {len(done.changes)} cornerstone(s) would change; test a feature where the case "
            "differs from them, or give --accept to change them",
            file=sys.stderr,
        )
        return 1
    if not args.dry_run:
        code = _write(args, kb, done.kb, color)
        if code:
            return code  # (its error says why; nothing is said to be added)
    added = "would add" if args.dry_run else "added"
    print(f"{added}: IF {args.condition}: {done.node.conclusion} under line {_line_of(kb, parent)}")
    print("now: " + "; ".join(_multiple_text(done.kb, classify_all(done.kb, case))[:1]))
    return 0


def _write(args: argparse.Namespace, old: KnowledgeBase, new: KnowledgeBase, color: bool) -> int:
    import hashlib

    from rdrkit.authoring.inputs import read_input
    from rdrkit.rewrite import write_verified
    from rdrkit.syntax import format_checked

    target = args.output or args.file
    try:
        original = read_input(args.file)
        write_verified(
            target,
            format_checked(new),
            original=original if target == args.file else None,
            expect=new,
            expected_sha256=hashlib.sha256(original).hexdigest() if target == args.file else None,
        )
    except RdrkitError as err:
        report_error(err, color)
        return 2
    except OSError as exc:
        print(
            f"rdrkit: error: cannot write {target}: {exc.strerror or exc}; the rule was not saved",
            file=sys.stderr,
        )
        return 2
    return 0
