"""Findings as SARIF 2.1.0, the format code-scanning services read.

One run, the tool's rules in ``tool.driver.rules`` (stable ``ruleId`` = the code, with the
name, descriptions, default level and the documentation as help), one result per finding
with its region, the witness in ``properties`` and the fix as SARIF ``fixes``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rdrkit.lint.finding import Finding
from rdrkit.lint.rules import RULES
from rdrkit.lint.show import show_case

__all__ = ["SARIF_SCHEMA", "to_sarif", "render_sarif"]

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVEL = {"error": "error", "warning": "warning", "info": "note"}


def _uri(file: str) -> str:
    p = Path(file)
    return p.as_posix() if not p.is_absolute() else p.as_uri()


def _result(f: Finding, index: dict[str, int]) -> dict[str, Any]:
    region = {"startLine": f.line, "startColumn": f.column, "endLine": f.end_line, "endColumn": f.end_column}
    text = f.message + (f" (witness: {show_case(f.witness)})" if f.witness is not None else "")
    result: dict[str, Any] = {
        "ruleId": f.code,
        "ruleIndex": index[f.code],
        "level": _LEVEL[f.severity],
        "message": {"text": text},
        "locations": [{"physicalLocation": {"artifactLocation": {"uri": _uri(f.file)}, "region": region}}],
        "properties": {"name": f.name},
    }
    if f.witness is not None:
        result["properties"]["witness"] = f.witness.as_dict()
    if f.help:
        result["properties"]["help"] = f.help
    if f.fix is not None and f.fix.edits:
        replacements = [
            {
                "deletedRegion": {
                    "startLine": e.line,
                    "startColumn": e.column,
                    "endLine": e.end_line,
                    "endColumn": e.end_column,
                },
                "insertedContent": {"text": e.replacement},
            }
            for e in f.fix.edits
        ]
        result["fixes"] = [
            {
                "description": {"text": f.fix.description},
                "artifactChanges": [
                    {"artifactLocation": {"uri": _uri(f.file)}, "replacements": replacements}
                ],
            }
        ]
    return result


def to_sarif(findings: Sequence[Finding], version: str = "0") -> dict[str, Any]:
    """The SARIF log of ``findings`` as JSON-ready data."""
    index = {r.code: i for i, r in enumerate(RULES)}
    rules = [
        {
            "id": r.code,
            "name": r.name,
            "shortDescription": {"text": r.summary},
            "fullDescription": {"text": r.doc.strip().partition("\n")[0]},
            "help": {"text": r.doc.strip(), "markdown": r.doc.strip()},
            "defaultConfiguration": {"level": _LEVEL[r.severity], "enabled": r.default},
            "properties": {"category": r.category},
        }
        for r in RULES
    ]
    return {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "rdrkit",
                        "version": version,
                        "informationUri": "https://pypi.org/project/rdrkit/",
                        "rules": rules,
                    }
                },
                "columnKind": "unicodeCodePoints",
                "results": [_result(f, index) for f in findings],
            }
        ],
    }


def render_sarif(findings: Sequence[Finding], version: str = "0") -> str:
    return json.dumps(to_sarif(findings, version), indent=2, ensure_ascii=False) + "\n"
