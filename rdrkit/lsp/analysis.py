"""What the language server knows about one open document, computed once per version.

Pure Python over rdrkit's own parser, lint and formatter (no pygls, no NumPy), so it can be
tested without a client. Positions here are rdrkit's: 1-based lines and columns counted in
characters (``rdrkit.conditions.Span``); ``rdrkit.lsp.server`` converts them to the
client's units.

While a person types, the document often does not parse. The schema (for completion and
hover on features) then comes from the header lines alone, which usually still parse.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from functools import cached_property

from rdrkit.errors import RdrkitError, RdrSyntaxError
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.lint.context import LintSchema, schema_of
from rdrkit.lint.finding import Finding, Fix

__all__ = ["Analysis", "analyse", "formatted", "fix_all", "fixes_touching"]


@dataclass
class Analysis:
    """One version of a document: its tree (None if it does not parse), findings and schema."""

    text: str
    file: str
    kb: KnowledgeBase | None
    findings: list[Finding]
    schema: LintSchema
    syntax_error: RdrSyntaxError | None = None
    lines: list[str] = field(default_factory=list)

    @cached_property
    def nodes(self) -> list[tuple[str, Node]]:
        """Every (path, node) in file order."""
        return list(self.kb.nodes()) if self.kb is not None else []

    @cached_property
    def cornerstone_counts(self) -> Counter[str]:
        """Per rule path, how many of the tree's cornerstones it classifies.

        Computed on first hover only: a large tree has as many cornerstones as rules.
        A cornerstone lacking a feature a rule on its path reads is left out.
        """
        from rdrkit.engine import classify

        out: Counter[str] = Counter()
        if self.kb is None:
            return out
        multiple = self.kb.header.multiple
        for _, node in self.nodes:
            if node.cornerstone is None:
                continue
            try:
                if multiple:  # every rule that gives it a conclusion classifies it
                    from rdrkit.multiple import classify_all

                    out.update(classify_all(self.kb, node.cornerstone).paths)
                    continue
                path = classify(self.kb, node.cornerstone).classification_path
            except KeyError:
                continue
            if path is not None:
                out[path] += 1
        return out

    @cached_property
    def cornerstones(self) -> int:
        return sum(1 for _, node in self.nodes if node.cornerstone is not None)

    def rule_at(self, line: int) -> tuple[str, Node] | None:
        """The rule written on ``line``, or whose ``@cornerstone``/``@added`` lines it is on."""
        while line >= 1:
            for path, node in self.nodes:
                span = node.span
                if span is not None and span.line <= line <= span.end_line:
                    return path, node
            text = self.lines[line - 1].strip() if line <= len(self.lines) else ""
            if not text.startswith(("@cornerstone", "@added")):
                return None
            line -= 1
        return None


def _config(file: str):
    from rdrkit.lint.config import LintConfig, find_config

    try:
        return find_config(file)
    except RdrkitError:
        return LintConfig()  # a broken pyproject is reported by ``rdrkit lint``; lint by default here


def analyse(text: str, file: str) -> Analysis:
    """Parse and lint ``text`` (named ``file``, whose pyproject settings apply)."""
    from rdrkit.lint.runner import context_for, lint_text
    from rdrkit.syntax import source_lines

    ctx = context_for(text, file)
    findings = lint_text(text, file, config=_config(file), error=ctx.syntax_error)
    schema = ctx.schema if ctx.kb is not None else _header_schema(text, file)
    return Analysis(text, file, ctx.kb, findings, schema, ctx.syntax_error, source_lines(text))


def _header_schema(text: str, file: str) -> LintSchema:
    """The schema the header lines declare (or their ``@env`` names), read without the rules."""
    from rdrkit.syntax import parse, source_lines

    head = []
    for line in source_lines(text):
        stripped = line.strip()
        if stripped and not stripped.startswith(("@", "#")):
            break
        head.append(line)
    try:
        return schema_of(parse("\n".join(head) + "\n", file))
    except RdrkitError:
        return LintSchema()


def formatted(text: str, file: str) -> str | None:
    """What ``rdrkit fmt`` writes for ``text`` (CRLF kept); None when it does not parse."""
    from rdrkit.syntax import format_checked, parse_counting_comments

    try:
        kb, comments = parse_counting_comments(text, file)
        out = format_checked(kb, comments)
    except RdrkitError:
        return None
    return out.replace("\n", "\r\n") if "\r\n" in text else out


def fix_all(analysis: Analysis) -> tuple[str, int] | None:
    """(text, fixes applied) after every safe fix, checked as ``rdrkit lint --fix`` checks it.

    None when there is nothing to fix, the file does not parse, or the check refuses the result.
    """
    from rdrkit.lint.fixes import fix_outcome
    from rdrkit.lint.runner import context_for, lint_text
    from rdrkit.rewrite import RewriteRefused, verify, with_booleans

    if analysis.kb is None or not any(f.fix and f.fix.edits and f.fix.safe for f in analysis.findings):
        return None
    config = _config(analysis.file)
    out = fix_outcome(analysis.text, lambda t: lint_text(t, analysis.file, config=config))
    if not out.applied or out.text == analysis.text:
        return None
    ctx = context_for(analysis.text, analysis.file)
    try:
        verify(
            out.text,
            analysis.file,
            same_answers_as=ctx.kb,
            domain=with_booleans(ctx.domain, out.booleans),
            renames=out.renames,
        )
    except RewriteRefused:
        return None
    return out.text, len(out.applied)


def fixes_touching(analysis: Analysis, line: int, end_line: int) -> list[tuple[Finding, Fix]]:
    """The findings on lines ``line..end_line`` that carry a fix with edits."""
    return [
        (f, f.fix)
        for f in analysis.findings
        if f.fix is not None and f.fix.edits and f.line <= end_line and f.end_line >= line
    ]
