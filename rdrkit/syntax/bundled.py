"""The paper's knowledge bases shipped with rdrkit, by name (``bundled_kb("mc_full")``).

In a wheel they are package data under ``rdrkit/knowledge_bases/``; in a checkout they are the
repository's ``knowledge_bases/`` folder.
"""

from __future__ import annotations

from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import KnowledgeBase

__all__ = ["BUNDLED", "MULTIPLE", "STUDY", "TYPESET", "bundled_path", "bundled_text", "bundled_kb"]

# The paper's table "Rule-based simulated user knowledge bases", in its order.
BUNDLED = ("mc_full", "mc_half", "mc_quarter", "mc_middle", "sc_avoid")
# The three partial users as the paper typesets them (knowledge_bases/typeset/): read
# literally, they advise outside their regions; the bundled ones are what its text describes.
TYPESET = ("typeset/mc_half", "typeset/mc_quarter", "typeset/mc_middle")
# Users of rdrkit's retention study, beyond the paper: one with every rule reversed, one with
# a right rule and a wrong one (docs/agents.md, "Trial retention").
STUDY = ("mc_reversed", "mc_mixed")
# The worked example of multiple classification (docs/language.md, "Multiple classification").
MULTIPLE = ("multiple/mc_multi",)
_KNOWN = BUNDLED + TYPESET + STUDY + MULTIPLE


def _name(name: str) -> str:
    key = name.strip().lower().replace("-", "_")
    if key.endswith(".rdr"):
        key = key[:-4]
    if key not in _KNOWN:
        guess = did_you_mean(key, _KNOWN)
        hint = f"; did you mean {guess!r}?" if guess else ""
        raise RdrValueError(f"no bundled knowledge base {name!r} (there are {', '.join(_KNOWN)}){hint}")
    return key


def bundled_path(name: str) -> Path | Traversable:
    """Where the bundled file ``name`` is (a ``Path`` or an importlib resource)."""
    key = _name(name)
    parts = f"{key}.rdr".split("/")
    packaged = resources.files("rdrkit").joinpath("knowledge_bases", *parts)
    if packaged.is_file():
        return packaged
    return Path(__file__).resolve().parents[2].joinpath("knowledge_bases", *parts)


def bundled_text(name: str) -> str:
    """The text of the bundled knowledge base ``name`` (``mc_full``, ``MC-FULL``, ...)."""
    text: str = bundled_path(name).read_text(encoding="utf-8")
    return text


def bundled_kb(name: str) -> KnowledgeBase:
    """The bundled knowledge base ``name``, parsed (its ``source`` says which file it is)."""
    from rdrkit.syntax.parser import parse

    key = _name(name)
    return parse(bundled_text(key), f"knowledge_bases/{key}.rdr")
