"""A knowledge base as a picture (Graphviz dot) and as data (JSON), for ``rdrkit show``.

In dot, each rule is a box with its line, condition and conclusion; edges to children are
labelled TRUE (the exception, tried when the rule held) and FALSE (the alternative). With a
case, the rules evaluated are coloured (green held, red failed), the edges taken are bold,
and the rule that concluded has a double border.

Under ``@kind multiple`` every child is an exception: each edge goes from a rule to one of its
children, labelled "except"; with a case, every rule that gave a conclusion has a double
border and a stopping rule that held a dotted one. The JSON gives each rule its ``children``.
"""

from __future__ import annotations

import json

from rdrkit.engine import Classification
from rdrkit.kb import Case, KnowledgeBase, Node
from rdrkit.multiple import MultiClassification

__all__ = ["to_dot", "to_json"]


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _id(path: str) -> str:
    return "n_" + (path or "root")


def to_dot(
    kb: KnowledgeBase, result: Classification | MultiClassification | None = None, case: Case | None = None
) -> str:
    """The dot text of ``kb``; with ``result`` (the classification of ``case``), its path coloured."""

    if isinstance(result, MultiClassification):
        return _multiple_dot(kb, result, case)
    if kb.header.multiple:
        return _multiple_dot(kb, None, case)
    held = {s.path: s.held for s in result.trace} if result else {}
    title = kb.header.title or kb.source
    out = _graph_head(title, case)
    for path, node in kb.nodes():
        attrs = [f"label={_quote(_node_label(node))}"]
        if path in held:
            attrs.append(f'fillcolor="{"palegreen" if held[path] else "mistyrose"}"')
        if result is not None and path == result.classification_path:
            attrs.append("peripheries=2")
        out.append(f"  {_id(path)} [{', '.join(attrs)}];")
        for slot, child in (("T", node.true), ("F", node.false)):
            if child is None:
                continue
            taken = path in held and path + slot in held
            attrs = [f'label="{"TRUE" if slot == "T" else "FALSE"}"']
            attrs.append('color="darkgreen"' if slot == "T" else 'color="firebrick", style="dashed"')
            if taken:
                attrs.append("penwidth=3")
            out.append(f"  {_id(path)} -> {_id(path + slot)} [{', '.join(attrs)}];")
    out.append("}")
    return "\n".join(out) + "\n"


def _multiple_dot(kb: KnowledgeBase, result: MultiClassification | None, case: Case | None) -> str:
    from rdrkit.multiple import child_paths

    title = kb.header.title or kb.source
    held = set(result.satisfied) if result else set()
    tried = {""} | {p for q in held for p, _ in child_paths(q, kb.node_at(q))} if result else set()
    out = _graph_head(title, case)
    for path, node in kb.nodes():
        attrs = [f"label={_quote(_node_label(node))}"]
        if path in tried:
            attrs.append(f'fillcolor="{"palegreen" if path in held else "mistyrose"}"')
        if result is not None and path in result.paths:
            attrs.append("peripheries=2")
        if result is not None and path in result.stopped:
            attrs.append('style="rounded,filled,dotted"')
        out.append(f"  {_id(path)} [{', '.join(attrs)}];")
        for child_path, _child in child_paths(path, node):
            attrs = ['label="except"', 'color="darkgreen"']
            if path in held and child_path in held:
                attrs.append("penwidth=3")
            out.append(f"  {_id(path)} -> {_id(child_path)} [{', '.join(attrs)}];")
    out.append("}")
    return "\n".join(out) + "\n"


def to_json(kb: KnowledgeBase) -> str:
    """The tree as nested JSON: each rule with its path, line, condition, conclusion, children."""
    from rdrkit.syntax import format_case, format_condition, format_provenance

    def one(path: str, node) -> dict:
        return {
            "path": path,
            "line": node.line,
            "condition": format_condition(node.condition),
            "conclusion": node.conclusion,
            "cornerstone": None if node.cornerstone is None else format_case(node.cornerstone),
            "added": None if node.provenance is None else format_provenance(node.provenance),
            "true": None,
            "false": None,
        }

    # Built top-down without recursion (trees can be thousands deep); emitted by json.
    objects: dict[str, dict] = {}
    multiple = kb.header.multiple
    for path, node in kb.nodes():
        objects[path] = one(path, node)
        if multiple:
            del objects[path]["true"], objects[path]["false"]
            objects[path]["children"] = []
            if path:
                parent = path.rstrip("F")[:-1]  # rdrkit.multiple.parent_path
                objects[parent]["children"].append(objects[path])
        elif path:
            objects[path[:-1]]["true" if path[-1] == "T" else "false"] = objects[path]
    h = kb.header
    doc = {
        "file": kb.source,
        "title": h.title,
        "env": h.env,
        "rules": len(kb),
        "depth": kb.depth(),
        "root": objects.get(""),
    }
    if multiple:
        doc = {**doc, "kind": "multiple"}
    return _dumps_deep(doc)


def _dumps_deep(doc: dict) -> str:
    import sys

    limit = sys.getrecursionlimit()
    try:
        sys.setrecursionlimit(max(limit, 4 * doc["depth"] + 1000))
        return json.dumps(doc, indent=2) + "\n"
    finally:
        sys.setrecursionlimit(limit)


def _graph_head(title: str, case: Case | None) -> list[str]:
    """The dot graph's opening lines, both kinds of tree: its title (and the case) and styles."""
    from rdrkit.syntax import format_case

    return [
        "digraph rdr {",
        f"  label={_quote(title + (f'  (case {format_case(case)})' if case is not None else ''))};",
        '  labelloc="t";',
        '  node [shape=box, style="rounded,filled", fillcolor="white", fontname="Helvetica"];',
        '  edge [fontname="Helvetica", fontsize=10];',
    ]


def _node_label(node: Node) -> str:
    """A rule's box: its line, its condition and its conclusion."""
    from rdrkit.syntax import format_condition

    where = f"line {node.line}: " if node.line else ""
    return f"{where}IF {format_condition(node.condition)}\n{node.conclusion}"
