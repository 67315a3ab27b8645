"""The schema a command reasons with: the knowledge bases' headers, or an ``--env`` id.

``test``, ``diff`` and ``fit`` all need the features (to type case files, to bound the
feature space) and the conclusions (to check ``expected`` cells). ``--env`` wins over a
header; with neither, features are untyped numbers and any conclusion is accepted.
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.kb import FeatureSpec, Header, KnowledgeBase

__all__ = ["Schema", "schema_of"]


@dataclass(frozen=True)
class Schema:
    """Features and conclusion names (empty: not declared), and the no-advice conclusion."""

    features: tuple[FeatureSpec, ...] = ()
    conclusions: tuple[str, ...] = ()
    no_advice: str = "EXPLORE"
    env: str | None = None
    header: Header | None = None


def schema_of(kb: KnowledgeBase | None, env: str | None = None) -> Schema:
    """The schema of ``env`` (when given) or of the knowledge base's header."""
    if env:
        from rdrkit.envs.schemas import schema_for

        s = schema_for(env)
        return Schema(s.features, s.conclusion_names, s.no_advice, env, s.header())
    if kb is None:
        return Schema()
    h = kb.header
    names = tuple(c.name for c in h.conclusions)
    if names and h.no_advice_conclusion not in names:
        names += (h.no_advice_conclusion,)
    return Schema(h.features, names, h.no_advice_conclusion, h.env, h)
