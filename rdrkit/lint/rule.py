"""The shape of a lint rule: its code, name, severity, documentation, check and test cases.

Each rule is one module under ``rdrkit/lint/rules/`` that defines ``RULE = Rule(...)``; its
module docstring is its documentation (what it does, why it matters, a bad example, a good
one), printed by ``rdrkit rule NAME`` and rendered to ``docs/rules/<name>.md``. ``samples``
are its test cases as data: a snippet and the lines the rule must report (none: it must
stay silent), run by one parametrized test.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

from rdrkit.errors import did_you_mean

if TYPE_CHECKING:
    from rdrkit.lint.context import LintContext
    from rdrkit.lint.finding import Finding

__all__ = ["Sample", "Rule", "CATEGORIES", "close_name"]

#: Categories, by the hundreds digit of the code.
CATEGORIES: dict[str, str] = {
    "0": "syntax",
    "1": "logic",
    "2": "schema",
    "3": "cornerstone",
    "4": "style",
}


@dataclass(frozen=True)
class Sample:
    """A test case of a rule: ``source`` and the lines the rule reports on it (empty: none).

    ``env`` lints the snippet against that environment's live schema (``validate --env``).
    """

    source: str
    lines: tuple[int, ...] = ()
    env: str | None = None
    note: str = ""


@dataclass(frozen=True)
class Rule:
    """A lint rule. ``check`` yields the findings of this rule for one file."""

    code: str
    name: str
    severity: str
    summary: str
    doc: str
    check: Callable[[LintContext], Iterable[Finding]]
    samples: tuple[Sample, ...]
    default: bool = True  # off-by-default rules run only when selected explicitly

    @property
    def category(self) -> str:
        return CATEGORIES[self.code[3]]

    def selected_by(self, token: str) -> bool:
        """Whether a ``--select``/``--ignore`` entry (code, code prefix, name, ``ALL``) names this rule."""
        token = token.strip()
        return (
            token.upper() == "ALL"
            or token == self.name
            or token == self.category
            or (token.upper().startswith("RDR") and self.code.startswith(token.upper()))
        )


@lru_cache(maxsize=4096)
def close_name(name: str, known: tuple[str, ...]) -> str | None:
    """``did_you_mean(name, known)``, remembered: lint asks it of every comment and every
    unknown name, mostly the same few questions, and each answer costs a difflib search."""
    return did_you_mean(name, known)
