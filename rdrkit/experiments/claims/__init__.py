"""The paper's empirical claims as tests on our results: which of them our runs show.

Every claim, its source in the paper, its test and its threshold were written from the
paper's wording and committed before the results they decide were looked at; none is tuned
afterwards. The paper reports no variance and no test, so each "better", "worse", "similar"
or "significant" is decided here by a test on one number per run (``summary.per_run``),
at ``ALPHA`` = 0.05 with Holm's correction across the tested claims of one setting: a
better/worse claim by a one-sided Welch t-test, a "similar" claim by two one-sided tests
(TOST) with a +-10% margin, a count by its stated tolerance (``stats`` says how each is
computed). A claim is checked only when every experiment it needs is in the results, so a
single config gets the claims that apply to it.

The modules follow the paper: ``ppr`` (section 6.1, Figure 4), ``state_based`` (6.2,
Figure 5), ``interactions`` (6.2, Table 5), ``rules`` (6.3, Tables 6-7, Figures 6-7, and
the abstract's and introduction's claims about rules); ``untested`` holds the claims
matched by construction (reported, never counted) and those these results cannot decide.
"""

from __future__ import annotations

from typing import Any

from . import interactions, ppr, rules, state_based, untested  # noqa: F401  (each registers its claims)
from .model import REGISTRY, Claim
from .stats import ALPHA, MARGIN, Test
from .untested import NOT_DECIDED, NotDecided

__all__ = [
    "ALPHA",
    "CLAIM_IDS",
    "MARGIN",
    "NOT_DECIDED",
    "Claim",
    "NotDecided",
    "Test",
    "check_claims",
    "construction_claims",
    "missing_claims",
]

#: Every counted claim's id, in the order they are checked and listed.
CLAIM_IDS: tuple[str, ...] = tuple(c.id for c in REGISTRY if not c.construction)


def check_claims(entries: dict[str, dict[str, Any]]) -> list[Claim]:
    """The counted claims the present experiments can decide, in ``CLAIM_IDS`` order."""
    from .model import decide

    return decide([c for c in REGISTRY if not c.construction], entries)


def construction_claims(entries: dict[str, dict[str, Any]]) -> list[Claim]:
    """The claims matched by construction, measured on these results but never counted."""
    from .model import decide

    return decide([c for c in REGISTRY if c.construction], entries)


def missing_claims(entries: dict[str, dict[str, Any]]) -> list[tuple[str, str, tuple[str, ...]]]:
    """Claims with some of their experiments here but not all: (id, text, the experiments missing)."""
    out = []
    for c in REGISTRY:
        missing = tuple(n for n in c.needs if n not in entries)
        if missing and len(missing) < len(c.needs):
            out.append((c.id, c.text, missing))
    return out
