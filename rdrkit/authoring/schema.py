"""The schema a command reasons with: the knowledge bases' headers, or an ``--env`` id.

``test``, ``diff`` and ``fit`` all need the features (to type case files, to bound the
feature space) and the conclusions (to check ``expected`` cells). ``--env`` wins over a
header; a header without ``@feature`` (or ``@conclusion``) lines takes them from the environment
its ``@env`` names, as ``check`` and ``lint`` do (an ``@env module:Id`` is not imported: rules are
data); with none of these, features are untyped numbers and any conclusion is accepted.
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.kb import FeatureSpec, Header, KnowledgeBase

__all__ = ["Schema", "schema_of", "named_env_schema"]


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
    features = h.features
    names = tuple(c.name for c in h.conclusions)
    if not features or not names:
        named = named_env_schema(h.env)
        if named is not None:
            features = features or named.features
            names = names or named.conclusion_names
    if names and h.no_advice_conclusion not in names:
        names += (h.no_advice_conclusion,)
    return Schema(features, names, h.no_advice_conclusion, h.env, h)


def named_env_schema(env_id: str | None):
    """The schema of the environment a header's ``@env`` names, or None.

    None when there is no ``@env``, when the id is unknown, and for an ``@env module:Id`` whose
    module is not imported yet (reading a file imports nothing).
    """
    if not env_id:
        return None
    from rdrkit.envs.schemas import schema_for
    from rdrkit.errors import RdrValueError
    from rdrkit.lint.context import runs_code

    if runs_code(env_id):
        return None
    try:
        return schema_for(env_id)
    except RdrValueError:
        return None
