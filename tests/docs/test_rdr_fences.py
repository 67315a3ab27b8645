"""Every fenced block of the docs that holds ``.rdr`` is highlighted as ``rdr`` on the site.

The docs hook (docs/hooks/rdr_examples.py) tags an untagged block ``rdr`` when rdrkit parses
it as a knowledge base or a condition. A fragment (two rules at the top level, a rule's
continuation lines) parses as neither, so it must be tagged ```` ```rdr ```` in the page:
"Wrapped lines" in docs/language.md was not, and the site showed it as plain text. Here a
block counts as ``.rdr`` when rdrkit's lexer reads all of it and a line starts a rule (``IF``)
or is a directive (``@feature``, ...).
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest
from lark.exceptions import LarkError

from tests.highlight.reference import parser_tokens

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted([*(ROOT / "docs").rglob("*.md"), ROOT / "README.md"])
_RULE_OR_DIRECTIVE = re.compile(r"^\s*(IF\b|@[a-z][a-z-]*\b)", re.M)


def _hook():
    spec = importlib.util.spec_from_file_location("rdr_examples", ROOT / "docs" / "hooks" / "rdr_examples.py")
    assert spec is not None and spec.loader is not None
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    return hook


HOOK = _hook()


def _reads_as_rdr(text: str) -> bool:
    if not _RULE_OR_DIRECTIVE.search(text):
        return False
    try:
        parser_tokens(text)
    except LarkError:
        return False
    return True


def _untagged_rdr(markdown: str) -> list[str]:
    """The first line of each block the site would show untagged though it reads as ``.rdr``."""
    shown = HOOK.on_page_markdown(markdown)
    out = []
    for m in HOOK.FENCE.finditer(shown):
        text = HOOK._dedent(m["body"], m["indent"])
        if m["tag"].strip() in ("", "text") and _reads_as_rdr(text):
            line = shown.count("\n", 0, m.start()) + 1
            out.append(f"line {line}: {text.splitlines()[0]}")
    return out


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(ROOT)) for p in PAGES])
def test_every_rdr_block_of_the_page_is_tagged_rdr(page):
    assert _untagged_rdr(page.read_text(encoding="utf-8")) == []


def test_an_untagged_fragment_is_found():
    """The check itself: a fragment of two top-level rules, untagged, is reported."""
    page = "Text.\n\n```\nIF a > 1 AND\n    b < 2: GO LEFT\nIF c: GO RIGHT\n```\n"
    assert _untagged_rdr(page) == ["line 3: IF a > 1 AND"]
    assert _untagged_rdr(page.replace("```\nIF", "```rdr\nIF")) == []


def test_other_blocks_are_not_taken_for_rdr():
    page = "```\nusage: rdrkit check [-h] FILE\n```\n\n```\nkind: AT_KIND NAME _NL\n```\n"
    assert _untagged_rdr(page) == []
