"""mkdocs hook: the docs' ``.rdr`` examples are highlighted as ``rdr``.

A fenced block tagged ```` ```rdr ```` is an example; so is an untagged one whose text rdrkit
parses as a knowledge base or a condition (the pages write most examples untagged, which reads
the same on GitHub), and the hook tags it. tests/highlight reads the examples the same way, so
every one of them is checked against the parser.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

# A fence: its indentation, its tag (maybe none), its text, the closing fence at the same indent.
FENCE = re.compile(
    r"^(?P<indent>[ \t]*)```(?P<tag>[^\n`]*)\n(?P<body>.*?)^(?P=indent)```[ \t]*$", re.M | re.S
)


def _dedent(body: str, indent: str) -> str:
    return "".join(line[len(indent) :] if line.startswith(indent) else line for line in body.splitlines(True))


def is_rdr(text: str) -> bool:
    """Whether rdrkit reads ``text`` as a knowledge base or as a condition."""
    from rdrkit.errors import RdrkitError
    from rdrkit.syntax import parse, parse_condition

    for read in (parse, parse_condition):
        try:
            read(text)
        except (RdrkitError, ValueError):
            continue
        return "IF" in text or read is parse_condition
    return False


def examples(markdown: str) -> Iterator[tuple[re.Match[str], str, bool]]:
    """Each fenced block of ``markdown`` that is ``.rdr``: the match, its text, whether it was tagged."""
    for m in FENCE.finditer(markdown):
        tag = m["tag"].strip()
        text = _dedent(m["body"], m["indent"])
        if tag == "rdr":
            yield m, text, True
        elif not tag and text.strip() and is_rdr(text):
            yield m, text, False


def on_page_markdown(markdown: str, **_: object) -> str:
    """Tag the untagged examples ``rdr`` (mkdocs calls this for every page)."""
    out, last = [], 0
    for m, _text, tagged in examples(markdown):
        if not tagged:
            at = m.start() + len(m["indent"]) + 3
            out += [markdown[last:at], "rdr"]
            last = at
    out.append(markdown[last:])
    return "".join(out)
