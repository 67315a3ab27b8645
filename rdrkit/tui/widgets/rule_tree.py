"""The rule tree as indented lines, with the current case's path through it highlighted."""

from __future__ import annotations

from typing import Any

from rich.text import Text
from textual.widgets import Static

from rdrkit.engine import Classification
from rdrkit.highlight.terminal import highlighted
from rdrkit.kb import KnowledgeBase

__all__ = ["RuleTree", "rule_text", "tree_text"]

_MAX_LINES = 400  # a teaching view, not a dump: huge trees are cut with a note
_MAX_INDENT = 24  # deep trees stay readable: the depth is shown as a number past this
# The rule the case stops at: a bar behind the rule's own colours (reversing them would turn
# each token into a block of its colour).
_CLASSIFIED = "bold green on #24452a"


def rule_text(source: str, style: str = "") -> Text:
    """A rule as ``.rdr`` in colour (the language's one highlighting table, as ``rdrkit show``
    draws it), with ``style`` beneath: where the case went (green, red) colours what the
    syntax leaves plain, and dim, bold or reverse apply to the whole rule."""
    text = highlighted(source)
    if style:
        text.stylize_before(style)
    return text


def tree_text(
    kb: KnowledgeBase, result: Classification | None, figures: dict[str, Any] | None = None
) -> Text:
    """The tree, one rule a line; rules on the path marked held (✓) or not (✗).

    The classification node is bold and reversed; the slot where a new rule would go is shown
    as a line of its own.
    """
    from rdrkit.syntax import format_condition

    held = {} if result is None else {t.path: t.held for t in result.trace}
    cls_path = None if result is None else result.classification_path
    new_path = None if result is None or result.insertion_path is None else result.new_node_path
    text = Text(no_wrap=True, overflow="ellipsis")
    new_shown = False
    for count, (path, node) in enumerate(kb.nodes(), start=1):
        if count > _MAX_LINES:
            text.append(f"… {len(kb) - _MAX_LINES} more rules\n", "dim")
            break
        depth = len(path)
        indent = "  " * min(depth, _MAX_INDENT) + (f"[{depth}] " if depth > _MAX_INDENT else "")
        slot = "" if not path else ("T " if path[-1] == "T" else "F ")
        mark, style = "  ", "dim"
        if path in held:
            mark, style = ("✓ ", "green") if held[path] else ("✗ ", "red")
        if path == cls_path:
            style = _CLASSIFIED
        text.append(f"{node.line or '':>4} ", "dim")  # a gutter, as in an editor
        text.append(indent + slot, "dim")
        text.append(mark, style if path in held else "dim")
        text.append(rule_text(f"IF {format_condition(node.condition)}: {node.conclusion}", style))
        f = (figures or {}).get(path)
        if f is not None and f.fired:
            # The agent's own estimate where it fired, not the return after (which depends
            # on when in an episode the rule fires): telemetry.py says why.
            m = f.margin
            view = "" if m is None else f", agent rates it {m:+.3g}"
            text.append(f"   fired {f.fired}, followed {f.followed}{view}", "dim")
        text.append("\n")
        if new_path is not None and not new_shown and path == new_path[:-1]:
            new_shown = True
            child = "     " + "  " * min(depth + 1, _MAX_INDENT)
            where = "TRUE" if new_path[-1] == "T" else "FALSE"
            text.append(f"{child}{new_path[-1]} + a new rule goes here ({where} child)\n", "bold yellow")
    if kb.root is None:
        text.append("(empty tree)", "dim")
    return text


class RuleTree(Static):
    """A scrollable view of ``tree_text`` (updated by ``show``)."""

    def show(
        self, kb: KnowledgeBase, result: Classification | None, figures: dict[str, Any] | None = None
    ) -> None:
        self.update(tree_text(kb, result, figures))
