"""How a knowledge base and a classification show themselves in Jupyter.

``KnowledgeBase._repr_html_`` and ``Classification._repr_html_`` call here. With Graphviz's
``dot`` on the ``PATH`` the tree is drawn (SVG, the path a case took coloured, as ``rdrkit show
--format dot`` draws it); without it, or for a tree too large to draw legibly, the tree is the
text ``rdrkit show`` prints, with its conditions highlighted. Nothing here runs when rdrkit is
used outside a notebook.
"""

from __future__ import annotations

import html
import shutil
import subprocess
from typing import TYPE_CHECKING

from rdrkit.highlight.rules import Kind, tokenize

if TYPE_CHECKING:
    from rdrkit.engine import Classification
    from rdrkit.kb import KnowledgeBase

__all__ = ["kb_html", "kb_svg", "classification_html", "classification_svg", "MAX_DRAWN"]

# Past this many rules a drawing is a wall of boxes (and dot takes seconds): text instead.
MAX_DRAWN = 150
_DOT_SECONDS = 20

# The colours of the docs' highlighting, as inline styles (a notebook has no stylesheet of ours).
_CSS = {
    Kind.KEYWORD: "color:#a626a4;font-weight:bold",
    Kind.CONSTANT: "color:#a626a4;font-weight:bold",
    Kind.NAME: "color:#50a14f",
    Kind.NUMBER: "color:#0184bc",
    Kind.OPERATOR: "color:#c18401;font-weight:bold",
    Kind.CONCLUSION: "color:#4078f2;font-weight:bold",
    Kind.STRING: "color:#c18401",
    Kind.COMMENT: "color:#a0a1a7;font-style:italic",
    Kind.ERROR: "color:#e45649",
}
_PLAIN = {
    "art": "color:#a0a1a7",
    "line": "color:#a0a1a7",
    "slot": "font-weight:bold",
    "title": "font-weight:bold",
}


def _highlighted(text: str, state: str = "root") -> str:
    out = []
    for start, end, kind in tokenize(text, state):
        piece = html.escape(text[start:end])
        style = _CSS.get(kind)
        out.append(f'<span style="{style}">{piece}</span>' if style else piece)
    return "".join(out)


def _svg(dot_text: str) -> str | None:
    """``dot_text`` drawn by Graphviz, or None without ``dot`` (or when it fails)."""
    dot = shutil.which("dot")
    if dot is None:
        return None
    try:
        done = subprocess.run(
            [dot, "-Tsvg"], input=dot_text, capture_output=True, text=True, timeout=_DOT_SECONDS, check=False
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    if done.returncode != 0 or "<svg" not in done.stdout:
        return None
    return done.stdout[done.stdout.index("<svg") :]


def kb_svg(kb: KnowledgeBase, result: Classification | None = None) -> str | None:
    """The tree drawn as SVG (``result``'s path coloured), or None without Graphviz or when too large."""
    if len(kb) > MAX_DRAWN:
        return None
    from rdrkit.authoring.picture import to_dot

    return _svg(to_dot(kb, result))


def _tree_text(kb: KnowledgeBase) -> str:
    from rdrkit.commands.show import tree_pieces

    lines = []
    for line in tree_pieces(kb):
        parts = []
        for text, how in line:
            if how in ("rdr", "case"):
                parts.append(_highlighted(text, "case" if how == "case" else "root"))
            elif how == "conclusion":
                parts.append(f'<span style="{_CSS[Kind.CONCLUSION]}">{html.escape(text)}</span>')
            elif style := _PLAIN.get(how):
                parts.append(f'<span style="{style}">{html.escape(text)}</span>')
            else:
                parts.append(html.escape(text))
        lines.append("".join(parts))
    return '<pre style="line-height:1.3">' + "\n".join(lines) + "</pre>"


def kb_html(kb: KnowledgeBase) -> str:
    """A knowledge base in a notebook: its title and size, then the drawing or the text tree."""
    h = kb.header
    about = ", ".join(x for x in (h.env, f"{len(kb)} rules", f"depth {kb.depth()}") if x)
    head = f"<p><b>{html.escape(h.title or kb.source)}</b> ({html.escape(about)})</p>"
    if h.description:
        head += f"<p>{html.escape(h.description)}</p>"
    svg = kb_svg(kb)
    return f"<div>{head}{svg if svg is not None else _tree_text(kb)}</div>"


def classification_svg(result: Classification) -> str | None:
    """The tree with the path ``result`` took coloured, as SVG (None as for ``kb_svg``)."""
    return kb_svg(result.kb, result)


def classification_html(result: Classification) -> str:
    """A classification in a notebook: the conclusion, the trace as a table, and the coloured path."""
    from rdrkit.syntax import format_condition

    advice = "no advice" if result.advice is None else f"advice {html.escape(result.advice)}"
    conclusion = html.escape(result.conclusion) if result.conclusion is not None else "none (no rule held)"
    rows = []
    for step in result.trace:
        read = ", ".join(f"{name}={value}" for name, value in step.values)
        held = (
            '<span style="color:#50a14f">held</span>'
            if step.held
            else '<span style="color:#e45649">failed</span>'
        )
        rows.append(
            f"<tr><td><code>{html.escape(step.path or 'root')}</code></td><td>{step.node.line or ''}</td>"
            f"<td><code>{_highlighted('IF ' + format_condition(step.node.condition))}</code></td>"
            f"<td>{held}</td><td><code>{html.escape(read)}</code></td></tr>"
        )
    table = (
        "<table><thead><tr><th>rule</th><th>line</th><th>condition</th><th></th><th>values read</th></tr>"
        f"</thead><tbody>{''.join(rows)}</tbody></table>"
    )
    svg = classification_svg(result) or ""
    head = f"<p>conclusion: <b>{conclusion}</b> ({advice})</p>"
    return f"<div>{head}{table}{svg}</div>"
