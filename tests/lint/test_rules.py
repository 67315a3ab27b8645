"""Every rule's test cases (data in its module) and the registry's promises (meta-tests)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rdrkit.lint.config import LintConfig
from rdrkit.lint.docs import rule_markdown
from rdrkit.lint.output import render_text
from rdrkit.lint.rules import RULES, rule_by
from rdrkit.lint.runner import lint_text

DOCS = Path(__file__).resolve().parents[2] / "docs" / "rules"

CASES = [
    pytest.param(rule, sample, id=f"{rule.code}-{rule.name}-{i}")
    for rule in RULES
    for i, sample in enumerate(rule.samples)
]


@pytest.mark.parametrize(("rule", "sample"), CASES)
def test_rule_sample(rule, sample, snapshot):
    """Each sample's findings, and their whole rendered diagnostic (message, source line, carets,
    hint, fix) as a snapshot: update with ``pytest tests/lint/test_rules.py --snapshot-update``
    after a deliberate change, and review the diff of ``__snapshots__/test_rules.ambr``."""
    config = LintConfig(select=(rule.code,))
    findings = lint_text(sample.source, "sample.rdr", env_id=sample.env, config=config)
    assert all(f.code == rule.code and f.name == rule.name for f in findings)
    assert tuple(f.line for f in findings) == sample.lines, [f.message for f in findings]
    for f in findings:
        assert f.severity == rule.severity and f.message and f.column >= 1 and f.end_line >= f.line
    rendered = render_text(findings, {"sample.rdr": sample.source.splitlines()})
    assert rendered == snapshot


def test_every_rule_has_failing_and_passing_cases():
    for rule in RULES:
        assert any(s.lines for s in rule.samples), rule.name
        assert any(not s.lines for s in rule.samples), rule.name


def test_codes_and_names_are_unique_and_well_formed():
    assert len({r.code for r in RULES}) == len(RULES)
    assert len({r.name for r in RULES}) == len(RULES)
    for rule in RULES:
        assert re.fullmatch(r"RDR\d{3}", rule.code)
        assert re.fullmatch(r"[a-z]+(-[a-z]+)*", rule.name)
        assert rule.severity in ("info", "warning", "error")
        assert (
            rule_by(rule.code) is rule and rule_by(rule.name) is rule and rule_by(rule.code.lower()) is rule
        )


def test_every_rule_module_is_registered():
    package = Path(__file__).resolve().parents[2] / "rdrkit" / "lint" / "rules"
    modules = {p.stem for p in package.glob("*.py") if p.stem != "__init__"}
    assert modules == {r.name.replace("-", "_") for r in RULES}


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.name)
def test_rule_is_documented(rule):
    for heading in ("## What it does", "## Why is this bad?", "## Example", "Use instead"):
        assert heading in rule.doc, (rule.name, heading)
    page = DOCS / f"{rule.name}.md"
    assert page.is_file(), f"missing {page}; run python -m rdrkit.lint.docs"
    assert page.read_text(encoding="utf-8") == rule_markdown(rule), (
        f"{page} is stale; run python -m rdrkit.lint.docs"
    )


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.name)
def test_documented_examples_behave(rule):
    """The bad example of each rule's page triggers it; the good one does not."""
    blocks = re.findall(r"```rdr\n(.*?)```", rule.doc, re.S)
    assert len(blocks) == 2, rule.name
    bad, good = blocks
    config = LintConfig(select=(rule.code,))
    assert lint_text(bad, "bad.rdr", config=config), rule.name
    assert not lint_text(good, "good.rdr", config=config), rule.name
