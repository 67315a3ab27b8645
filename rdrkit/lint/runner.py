"""Lint one text or file: parse, build the context, run the enabled rules, drop suppressed findings."""

from __future__ import annotations

from rdrkit.errors import RdrSyntaxError
from rdrkit.lint.config import LintConfig
from rdrkit.lint.context import LintContext, LintSchema, schema_of
from rdrkit.lint.finding import Finding
from rdrkit.lint.rules import RULES
from rdrkit.lint.suppress import suppressions_of

__all__ = ["lint_text", "lint_file", "context_for"]


def context_for(
    text: str, file: str = "<string>", env_id: str | None = None, error: RdrSyntaxError | None = None
) -> LintContext:
    """Parse ``text`` and build what the rules see (a syntax error is kept, not raised)."""
    from rdrkit.syntax import parse

    kb = None
    if error is None:
        try:
            kb = parse(text, source=file)
        except RdrSyntaxError as exc:
            error = exc
    schema = schema_of(kb, env_id) if kb is not None else LintSchema()
    return LintContext(file=file, text=text, kb=kb, schema=schema, env_id=env_id, syntax_error=error)


def lint_text(
    text: str,
    file: str = "<string>",
    *,
    env_id: str | None = None,
    config: LintConfig | None = None,
    error: RdrSyntaxError | None = None,
) -> list[Finding]:
    """The findings of the enabled rules on ``text``, suppressions applied, in file order."""
    config = config or LintConfig()
    ctx = context_for(text, file, env_id, error)
    findings: list[Finding] = []
    for rule in RULES:
        if config.enabled(rule, file):
            findings.extend(rule.check(ctx))
    quiet = suppressions_of(ctx.lines)
    return sorted((f for f in findings if not quiet.silences(f)), key=lambda f: f.sort_key)


def lint_file(
    path: str, *, env_id: str | None = None, config: LintConfig | None = None
) -> tuple[str, list[Finding]]:
    """(text, findings) of the file at ``path``. OSError when it cannot be read.

    Bytes that are not text (invalid UTF-8, NUL) are reported as a syntax-error finding; a
    file that is not a regular file, or is over the input limit, is ``InputRefused``.
    """
    from rdrkit.fileio import decode_source, read_bytes

    data = read_bytes(path)  # regular files only, within the input size limit
    try:
        text = decode_source(data, path)
    except RdrSyntaxError as exc:
        raw = data.decode("utf-8", errors="replace")
        return raw, lint_text(raw, path, env_id=env_id, config=config, error=exc)
    return text, lint_text(text, path, env_id=env_id, config=config)
