"""Writing the rules ``fit`` added into the file's own text, leaving every other line alone.

Adding rules only fills empty slots, so each new subtree goes in at one place: under a leaf,
after its parent's TRUE subtree, or over a ``NO TRUE NODE``/``NO FALSE NODE`` placeholder
(under ``@kind multiple``: a rule's first child under it, a next sibling after the subtree of
the last one, at its indentation).
It is written in the canonical layout at the indentation the file uses. The result must
read back as exactly the new tree, or ``splice_rules`` returns None and the caller writes
the canonical layout of the whole file instead (``format_checked``).
"""

from __future__ import annotations

from dataclasses import replace

from rdrkit.kb import KnowledgeBase, Node

__all__ = ["splice_rules"]


def _added(old: KnowledgeBase, new: KnowledgeBase) -> list[str]:
    """Paths of the roots of the subtrees ``new`` has where ``old`` has an empty slot."""
    old_paths = {p for p, _ in old.nodes()}
    return [p for p, _ in new.nodes() if p not in old_paths and (p == "" or p[:-1] in old_paths)]


def _unit(lines: list[str]) -> str:
    """The file's indentation step (two spaces when it shows none)."""
    steps = sorted({len(ln) - len(ln.lstrip(" ")) for ln in lines if ln.strip() and ln.startswith(" ")})
    if any(ln.startswith("\t") for ln in lines):
        return "\t"
    return " " * steps[0] if steps else "  "


def _block_end(lines: list[str], node: Node) -> int:
    """The index after a rule's own lines (its text, then its ``@cornerstone``/``@added``)."""
    assert node.span is not None
    i = node.span.end_line  # 0-based index of the line after the rule
    while i < len(lines) and lines[i].lstrip().startswith(("@cornerstone", "@added")):
        i += 1
    return i


def _subtree_end(lines: list[str], root: Node) -> int:
    stack, end = [root], 0
    while stack:
        n = stack.pop()
        end = max(end, _block_end(lines, n))
        stack.extend(c for c in (n.true, n.false) if c is not None)
    return end


def _render(node: Node, indent: str, unit: str, multiple: bool = False) -> list[str]:
    from rdrkit.kb import Header
    from rdrkit.syntax import format_kb, source_lines
    from rdrkit.syntax.formatter import INDENT

    header = Header(kind="multiple") if multiple else Header()  # MCRDR: siblings at one depth
    text = format_kb(KnowledgeBase(root=replace(node, comments=node.comments), header=header))
    out = []
    for ln in source_lines(text):
        if multiple and ln.startswith("@kind"):
            continue
        body = ln.lstrip(" ")
        depth = (len(ln) - len(body)) // len(INDENT)
        out.append(indent + unit * depth + body)
    return out


def splice_rules(text: str, old: KnowledgeBase, new: KnowledgeBase) -> str | None:
    """``text`` (LF line ends) with ``new``'s added rules written in; None when it cannot."""
    from rdrkit.errors import RdrkitError
    from rdrkit.syntax import parse

    lines = text.split("\n")
    unit = _unit(lines)
    # start line index -> (slot order, end, lines): lines[start:end] become the lines; a TRUE
    # and a FALSE child both new under one leaf go in at the same place, TRUE first.
    edits: dict[int, list[tuple[int, int, list[str]]]] = {}
    for path in _added(old, new):
        if path == "":
            return None  # a new root: the whole tree is new
        parent = old.node_at(path[:-1])
        if parent.span is None:
            return None
        indent = lines[parent.span.line - 1][: parent.span.column - 1] + unit
        if new.header.multiple and path[-1] == "F":  # the next sibling: after the last one's subtree
            indent = indent[: len(indent) - len(unit)]
            start = _subtree_end(lines, parent)
            edits.setdefault(start, []).append((True, start, _render(new.node_at(path), indent, unit, True)))
            continue
        body = _render(new.node_at(path), indent, unit, new.header.multiple)
        start = _block_end(lines, parent)
        if path[-1] == "F":
            if parent.true is not None:
                start = _subtree_end(lines, parent.true)
            elif new.node_at(path[:-1]).true is None and not _placeholder(lines, start, "TRUE", indent):
                body = [indent + "NO TRUE NODE", *body]
            end = start + 1 if _placeholder(lines, start, "FALSE", indent) else start
        else:
            end = start + 1 if _placeholder(lines, start, "TRUE", indent) else start
        edits.setdefault(start, []).append((path[-1] == "F", end, body))
    for start in sorted(edits, reverse=True):
        parts = sorted(edits[start], key=lambda e: e[0])
        lines[start : max(e[1] for e in parts)] = [ln for e in parts for ln in e[2]]
    out = "\n".join(lines)
    try:
        again = parse(out, new.source)
    except RdrkitError:
        return None
    return out if again.root == new.root and again.header == new.header else None


def _placeholder(lines: list[str], i: int, word: str, indent: str) -> bool:
    """Whether line ``i`` is the (comment-free) placeholder of this slot, at its indentation."""
    return i < len(lines) and lines[i].rstrip() == f"{indent}NO {word} NODE"
