"""``rdrkit classify FILE --case k=v,... [--json]``: classify one case, show the trace.

The text output gives the conclusion, every rule evaluated (held or not, and the case values
it read) and where a new rule for this case would go. ``--json`` prints one object with
``conclusion``, ``advice``, ``classification_line``, ``insertion_line``, ``slot`` and
``trace`` (and the paths of those nodes). A ``@kind multiple`` file gives a set of
conclusions: the text lists each with the rules that gave it and the stopping rules that
held; ``--json`` has ``kind``, ``conclusions``, ``advice``, ``rules`` (each rule that gave a
conclusion), ``stopped`` and ``satisfied``. Exit 0, 1 for an invalid file, 2 for a bad case.
"""

from __future__ import annotations

import argparse
import json
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import read_kb, report_error, use_color
from rdrkit.errors import RdrkitError, RdrValueError, did_you_mean, suggestion
from rdrkit.kb import Case, KnowledgeBase

__all__ = ["add_arguments", "run", "case_for", "classification_json", "multiple_json"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help=".rdr file (- for standard input)")
    parser.add_argument(
        "--case",
        required=True,
        action="append",
        metavar="K=V,...",
        help="the case: feature=value pairs (numbers; true/false or 1/0 for Booleans; a category's "
        "value by name); "
        "may be given more than once, each feature once",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    add_color_option(parser)


def case_for(kb: KnowledgeBase, text: str) -> Case:
    """The case ``text`` as the knowledge base's schema types it (1/0 for Booleans).

    The schema is the header's features, or those of the environment its ``@env`` names.
    """
    from rdrkit.authoring.schema import schema_of
    from rdrkit.syntax import parse_case

    case = parse_case(text, "--case")
    features = schema_of(kb).features
    if not features:
        return case
    known = tuple(f.name for f in features)
    specs = {f.name: f for f in features}
    values = []
    for name, value in case.items():
        spec = specs.get(name)
        if spec is None:
            raise RdrValueError(
                f"--case: {kb.source} has no feature {name!r}{suggestion(name, known, 'it has')}"
            )
        if spec.categories is not None:
            if value not in spec.categories or not isinstance(value, str):
                guess = did_you_mean(str(value), spec.categories)
                raise RdrValueError(
                    f"--case: {name} is a category: write one of {', '.join(spec.categories)}, not "
                    f"{_shown(value)}" + (f" (did you mean {guess}?)" if guess else "")
                )
        elif isinstance(value, str):
            raise RdrValueError(
                f"--case: {name} is a {'Boolean' if spec.type == 'bool' else 'number'} feature, "
                f"not the name {value}"
            )
        elif spec.type == "bool" and not isinstance(value, bool):
            if value not in (0, 1):
                raise RdrValueError(
                    f"--case: {name} is a Boolean feature: write true/false or 1/0, not {value:g}"
                )
            value = bool(value)
        elif spec.type == "number" and isinstance(value, bool):
            raise RdrValueError(f"--case: {name} is a number feature, not true/false")
        elif spec.type == "number":
            _check_range(name, float(value), spec)
        values.append((name, value))
    return Case(tuple(values))


def _check_range(name: str, value: float, spec) -> None:
    import math

    if not math.isfinite(value):
        raise RdrValueError(f"--case: {name}={value} is not a finite number")
    low = -math.inf if spec.low is None else spec.low
    high = math.inf if spec.high is None else spec.high
    if not low <= value <= high:  # a working range, not a limit (docs/language.md): classified all the same
        print(
            f"rdrkit: warning: --case: {name}={value!r} is outside its working range [{low:g}, {high:g}]; "
            "the rules classify it as written, but lint and diff reason only inside the range",
            file=sys.stderr,
        )
    if spec.values and value not in spec.values:
        allowed = ", ".join(f"{v:g}" for v in spec.values)
        raise RdrValueError(f"--case: {name}={value:g} is not one of its declared values {{{allowed}}}")


def joined_case(texts: list[str]) -> str:
    """The ``--case`` options as one case text; a feature given twice is an error."""
    from rdrkit.syntax import parse_case

    seen: dict[str, int] = {}
    for i, text in enumerate(texts):
        for name in parse_case(text, "--case"):
            if name in seen:
                raise RdrValueError(f"--case gives {name} twice; give each feature once")
            seen[name] = i
    return ",".join(t for t in texts if t.strip())


def missing_feature_error(kb: KnowledgeBase, case: Case, err) -> RdrValueError:
    """The error for a rule that reads a feature the case lacks, located at that rule."""
    from rdrkit.conditions import evaluate
    from rdrkit.errors import MissingFeatureError

    if kb.header.multiple:  # every sibling is tried: the first rule in the file that reads it
        from rdrkit.conditions import features_read

        for _, rule in kb.nodes():
            if err.feature in features_read(rule.condition):
                where = f"{kb.source}:{rule.span.line}:{rule.span.column}: " if rule.span else ""
                return RdrValueError(
                    f"{where}error: this rule reads {err.feature!r}, which the case does not give; "
                    f"add {err.feature}=... to --case"
                )
    node = kb.root
    while node is not None:
        rule = node
        try:
            node = rule.true if evaluate(rule.condition, case) else rule.false
        except MissingFeatureError:
            where = f"{kb.source}:{rule.span.line}:{rule.span.column}: " if rule.span else ""
            return RdrValueError(
                f"{where}error: this rule reads {err.feature!r}, which the case does not give; "
                f"add {err.feature}=... to --case"
            )
    return RdrValueError(str(err))


def _value(v):
    return v if isinstance(v, (bool, str)) else float(v)


def classification_json(kb: KnowledgeBase, case: Case, result) -> dict:
    """The ``--json`` object for ``result = classify(kb, case)``."""
    from rdrkit.syntax import format_condition

    def line(path):
        return None if path is None else kb.node_at(path).line

    return {
        "file": kb.source,
        "case": {k: _value(v) for k, v in case.items()},
        "conclusion": result.conclusion,
        "advice": result.advice,
        "classification_line": line(result.classification_path),
        "classification_path": result.classification_path,
        "insertion_line": line(result.insertion_path),
        "insertion_path": result.insertion_path,
        "slot": result.slot,
        "new_node_path": result.new_node_path,
        "trace": [
            {
                "path": step.path,
                "line": step.node.line,
                "condition": format_condition(step.node.condition),
                "conclusion": step.node.conclusion,
                "held": step.held,
                "values": {k: _value(v) for k, v in step.values},
            }
            for step in result.trace
        ],
    }


def multiple_json(kb: KnowledgeBase, case: Case, result) -> dict:
    """The ``--json`` object for ``result = classify_all(kb, case)`` of a ``@kind multiple`` file."""

    def rule(path: str) -> dict:
        node = kb.node_at(path)
        return {"path": path, "line": node.line, "conclusion": node.conclusion}

    return {
        "file": kb.source,
        "case": {k: _value(v) for k, v in case.items()},
        "kind": "multiple",
        "conclusions": list(result.conclusions),
        "advice": list(result.advice),
        "rules": [rule(p) for p in result.paths],
        "stopped": [rule(p) for p in result.stopped],
        "satisfied": [rule(p) for p in result.satisfied],
    }


def _multiple_text(kb: KnowledgeBase, result) -> list[str]:
    if kb.root is None:
        return [
            "the knowledge base has no rules: no conclusion",
            "a new rule for this case would be the root",
        ]
    if not result.conclusions:
        why = "a stopping rule withdrew every conclusion" if result.stopped else "no rule held"
        out = [f"conclusions: none ({why})"]
    else:
        advice = ", ".join(result.advice) if result.advice else "none"
        out = [f"conclusions: {', '.join(result.conclusions)}  (advice: {advice})"]
    for conclusion, paths in result.by_conclusion().items():
        lines = ", ".join(str(kb.node_at(p).line or "?") for p in paths)
        out.append(
            f"  {conclusion}  from the rule{'s' if len(paths) > 1 else ''} on line{'s' if len(paths) > 1 else ''} {lines}"
        )
    for path in result.stopped:
        parent = kb.node_at(path.rstrip("F")[:-1])
        out.append(
            f"  stopped: the rule on line {kb.node_at(path).line} withdrew {parent.conclusion} (line {parent.line})"
        )
    held = ", ".join(str(kb.node_at(p).line or "?") for p in result.satisfied)
    out.append(
        f"rules that held: line{'s' if len(result.satisfied) > 1 else ''} {held}" if held else "no rule held"
    )
    return out


def _text(kb: KnowledgeBase, result) -> list[str]:
    from rdrkit.syntax import format_condition

    if not result.trace:
        return [
            "the knowledge base has no rules: no conclusion",
            "a new rule for this case would be the root",
        ]
    if result.conclusion is None:
        out = ["conclusion: none (no rule held)"]
    else:
        node = result.classification_node
        advice = "no advice" if result.advice is None else f"advice {result.advice}"
        out = [f"conclusion: {result.conclusion}  ({advice}; rule on line {node.line})"]
    out.append("trace:")
    width = max(len(format_condition(s.node.condition)) for s in result.trace)
    for step in result.trace:
        read = ", ".join(f"{k}={_shown(v)}" for k, v in step.values)
        mark = "held  " if step.held else "failed"
        cond = format_condition(step.node.condition).ljust(width)
        out.append(f"  line {step.node.line or '?':>4}  IF {cond}  {mark}  {read}".rstrip())
    ins = result.insertion_node
    out.append(
        f"a new rule for this case would be the {result.slot.upper()} child of the rule on line {ins.line}"
    )
    return out


def _shown(v) -> str:
    if isinstance(v, str):
        return v  # a category value, by name
    return ("true" if v else "false") if isinstance(v, bool) else f"{v:g}"


def run(args: argparse.Namespace) -> int:
    from rdrkit.engine import classify
    from rdrkit.multiple import classify_all

    kb, code = read_kb(args.file, use_color(args, sys.stderr))
    if kb is None:
        return code
    from rdrkit.errors import MissingFeatureError

    try:
        case = case_for(kb, joined_case(args.case))
        try:
            result = classify_all(kb, case) if kb.header.multiple else classify(kb, case)
        except MissingFeatureError as missing:
            print(missing_feature_error(kb, case, missing), file=sys.stderr)
            return 2
    except RdrkitError as err:
        report_error(err, use_color(args, sys.stderr))
        return 2
    if kb.header.multiple:
        doc, lines = multiple_json(kb, case, result), _multiple_text(kb, result)
        print(json.dumps(doc, indent=2) if args.json else "\n".join(lines))
        return 0
    if args.json:
        print(json.dumps(classification_json(kb, case, result), indent=2))
    else:
        print("\n".join(_text(kb, result)))
    return 0
