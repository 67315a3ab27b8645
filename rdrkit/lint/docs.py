"""Rule documentation: the Markdown page of a rule, the text ``rdrkit rule`` prints, the index.

``python -m rdrkit.lint.docs`` writes ``docs/rules/<name>.md`` (one page per rule) and
``docs/rules/README.md`` from the rules' docstrings; a test checks the pages are current.
"""

from __future__ import annotations

import sys
from pathlib import Path

from rdrkit.lint.rule import Rule
from rdrkit.lint.rules import RULES

__all__ = ["rule_markdown", "index_markdown", "write_pages"]


def rule_markdown(rule: Rule) -> str:
    """The documentation page of one rule."""
    default = "yes" if rule.default else "no (select it explicitly)"
    body = rule.doc.strip()
    first, _, rest = body.partition("\n")
    return (
        f"# {rule.name} ({rule.code})\n\n"
        f"{first}\n\n"
        f"- code: `{rule.code}`\n- name: `{rule.name}`\n- category: {rule.category}\n"
        f"- default severity: {rule.severity}\n- enabled by default: {default}\n"
        f"- suppress with: `# rdrkit: ignore[{rule.name}]`\n"
        f"{rest.rstrip()}\n"
    )


def index_markdown() -> str:
    """The table of all rules."""
    rows = "\n".join(
        f"| [{r.code}]({r.name}.md) | `{r.name}` | {r.category} | {r.severity} | {'yes' if r.default else 'no'} | {r.summary} |"
        for r in RULES
    )
    return (
        "# Lint rules\n\nGenerated from the rules' docstrings by `python -m rdrkit.lint.docs`; "
        "`rdrkit rule NAME` prints the same text.\n\n"
        "| code | name | category | severity | default | what it finds |\n|---|---|---|---|---|---|\n"
        f"{rows}\n"
    )


def write_pages(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for rule in RULES:
        (folder / f"{rule.name}.md").write_text(rule_markdown(rule), encoding="utf-8")
    (folder / "README.md").write_text(index_markdown(), encoding="utf-8")


if __name__ == "__main__":
    write_pages(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/rules"))
