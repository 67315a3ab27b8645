"""How ``rdrkit test`` reports: text for people, JSON for scripts, JUnit XML for CI.

The JUnit shape is the one CI systems read (Jenkins, GitLab, GitHub annotations): a
``<testsuites>`` root with totals, one ``<testsuite>`` per kind of test (cornerstones, each
case file) and one ``<testcase>`` per test, a failing one holding a ``<failure>`` whose
``message`` is the one-line failure and whose text is the trace.
"""

from __future__ import annotations

import json
from xml.etree import ElementTree as ET

from rdrkit.authoring.testing import TestOutcome

__all__ = ["as_text", "as_json", "as_junit"]


def _summary(outcomes: list[TestOutcome]) -> str:
    failed = sum(not o.passed for o in outcomes)
    corner = sum(o.kind == "cornerstone" for o in outcomes)
    cases = len(outcomes) - corner
    what = f"{corner} cornerstone{'s' if corner != 1 else ''}, {cases} case{'s' if cases != 1 else ''}"
    if not outcomes:
        return "no tests: the knowledge base has no cornerstones and no case file was given"
    if failed:
        return f"{failed} of {len(outcomes)} tests failed ({what})"
    return f"all {len(outcomes)} tests passed ({what})"


def as_text(outcomes: list[TestOutcome]) -> str:
    lines: list[str] = []
    for o in outcomes:
        if o.passed:
            continue
        lines.append(o.message)
        lines.extend("    " + t for t in o.trace)
    lines.append(_summary(outcomes))
    return "\n".join(lines) + "\n"


def as_json(outcomes: list[TestOutcome], kb_source: str) -> str:
    doc = {
        "file": kb_source,
        "passed": sum(o.passed for o in outcomes),
        "failed": sum(not o.passed for o in outcomes),
        "tests": [
            {
                "kind": o.kind,
                "where": o.where,
                "name": o.name,
                "expected": o.expected,
                "got": o.got,
                "rule_line": o.got_line,
                "passed": o.passed,
                **({"message": o.message, "trace": list(o.trace)} if not o.passed else {}),
            }
            for o in outcomes
        ],
    }
    return json.dumps(doc, indent=2) + "\n"


def as_junit(outcomes: list[TestOutcome], kb_source: str) -> str:
    suites: dict[str, list[TestOutcome]] = {}
    for o in outcomes:
        key = "cornerstones" if o.kind == "cornerstone" else o.where.rsplit(":", 1)[0]
        suites.setdefault(key, []).append(o)
    root = ET.Element(
        "testsuites",
        name=f"rdrkit test {kb_source}",
        tests=str(len(outcomes)),
        failures=str(sum(not o.passed for o in outcomes)),
        errors="0",
        time="0",
    )
    for key, items in suites.items():
        suite = ET.SubElement(
            root,
            "testsuite",
            name=f"{kb_source} {key}" if key == "cornerstones" else key,
            tests=str(len(items)),
            failures=str(sum(not o.passed for o in items)),
            errors="0",
            skipped="0",
            time="0",
        )
        for o in items:
            file, _, line = o.where.rpartition(":")
            case = ET.SubElement(
                suite,
                "testcase",
                name=o.name,
                classname=key.replace("/", "."),
                file=file,
                line=line,
                time="0",
            )
            if not o.passed:
                failure = ET.SubElement(case, "failure", message=o.message, type="WrongConclusion")
                failure.text = "\n".join((o.message, *o.trace))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
