"""The terminals of ``grammars/rdr.lark`` as data, for the modules that must agree with it.

Error messages, hints and the transformer need to know which words are keywords, which lines
are header lines and what a feature name looks like. They read it here, from the grammar lark
loaded, instead of keeping copies that could drift from it.
"""

from __future__ import annotations

import re
from functools import cache
from typing import Any

__all__ = [
    "regexp",
    "literal",
    "punctuation",
    "keywords",
    "lower_keywords",
    "header_keys",
    "meta_keys",
    "at_keys",
]


@cache
def _terminals() -> dict[str, Any]:
    from rdrkit.syntax.parser import built_lark

    return {t.name: t for t in built_lark().terminals}


def regexp(name: str) -> str:
    """The regular expression of terminal ``name`` (``NAME``, ``NUMBER``, ``STRING`` ...)."""
    text: str = _terminals()[name].pattern.to_regexp()
    return text


@cache
def provenance_pair() -> str:
    """The regular expression of one ``key=value`` of an ``@added`` line (PROVENANCE_PAIR).

    lark inlines PROVENANCE_PAIR into PROVENANCE_LINE (``"@added" (_SP PROVENANCE_PAIR)+ ...``)
    and keeps no terminal of its own, so it is cut out of the line's expression.
    """
    line = regexp("PROVENANCE_LINE")
    head, tail = "@added(?:[ \t]+", r")+(?![^\s#])"  # lark writes _SP as a space and a tab
    pair = line[len(head) : -len(tail)]
    if not (line.startswith(head) and line.endswith(tail) and pair.startswith(regexp("NAME") + "=")):
        raise AssertionError(f"PROVENANCE_LINE is no longer '@added' (_SP PROVENANCE_PAIR)+: {line}")
    return pair


def literal(name: str) -> str | None:
    """The text of a terminal the grammar writes as a literal string (``COLON`` -> ``:``), else None."""
    pattern = _terminals()[name].pattern
    return str(pattern.value) if pattern.type == "str" else None


@cache
def punctuation() -> tuple[str, ...]:
    """The terminals that are one literal sign or two (``COLON``, ``ARROW``, ``LPAR`` ...)."""
    return tuple(
        name
        for name in _terminals()
        if (text := literal(name)) is not None and not any(ch.isalnum() or ch == "@" for ch in text)
    )


@cache
def keywords() -> dict[str, str]:
    """Terminal name -> keyword, for the upper-case words of the language (``_AND`` -> ``AND``)."""
    return {
        name: word
        for name in _terminals()
        if (word := literal(name)) is not None and re.fullmatch(r"[A-Z]+", word)
    }


@cache
def lower_keywords() -> dict[str, str]:
    """A keyword written in lower case -> the keyword (``and`` -> ``AND``): a common slip."""
    return {word.lower(): word for word in keywords().values()}


@cache
def header_keys() -> dict[str, str]:
    """Terminal name -> the header line's key (``AT_TITLE`` -> ``@title``)."""
    return {
        name: word for name in _terminals() if name.startswith("AT_") and (word := literal(name)) is not None
    }


@cache
def meta_keys() -> dict[str, str]:
    """Terminal name -> the key of a rule's metadata line (``CORNERSTONE_LINE`` -> ``@cornerstone``)."""
    keys = {}
    for name in _terminals():
        if name.endswith("_LINE") and (m := re.match(r"@[a-z-]+", regexp(name))):
            keys[name] = m.group(0)
    return keys


@cache
def at_keys() -> tuple[str, ...]:
    """Every ``@key`` of the language: the header's, then the rules' metadata lines'."""
    return (*header_keys().values(), *meta_keys().values())
