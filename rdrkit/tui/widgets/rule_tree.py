"""The rule tree as indented lines, with the current case's path through it highlighted."""

from __future__ import annotations

from typing import Any

from rich.text import Text
from textual.widgets import Static

from rdrkit.engine import Classification
from rdrkit.kb import KnowledgeBase
from rdrkit.multiple import MultiClassification
from rdrkit.tui.highlight import rdr_text, rule_line
from rdrkit.tui.telemetry import gain_cell

__all__ = ["RuleTree", "multiple_tree_text", "rule_text", "tree_text"]

_MAX_LINES = 400  # a teaching view, not a dump: huge trees are cut with a note
_MAX_INDENT = 24  # deep trees stay readable: the depth is shown as a number past this
# The rule the case stops at: a bar behind the rule's own colours (reversing them would turn
# each token into a block of its colour).
_CLASSIFIED = "bold green on #24452a"


def rule_text(source: str, style: str = "") -> Text:
    """A rule as ``.rdr`` in colour (the language's one highlighting table, as ``rdrkit show``
    draws it), with ``style`` beneath: where the case went (green, red) colours what the
    syntax leaves plain, and dim, bold or a background apply to the whole rule."""
    return rdr_text(source, style)


def tree_text(
    kb: KnowledgeBase,
    result: Classification | None,
    figures: dict[str, Any] | None = None,
    width: int | None = None,
) -> Text:
    """The tree, a rule a line; rules on the path marked held (✓) or not (✗).

    The classification node has a bar behind it; the slot where a new rule would go is shown
    as a line of its own. Fitted to ``width`` (the pane cut off what went past it): a rule
    longer than that goes on under itself, and its figures go under it where the two would
    not fit side by side.
    """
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
        rule = rule_line(node.condition, node.conclusion, style)
        lead = 5 + len(indent) + len(slot) + len(mark)  # the gutter, indent, slot and mark
        lines = [rule] if not width else _wrapped(rule, width - lead, width - lead - 2)
        for i, line in enumerate(lines):  # a rule too long for the pane goes on under itself
            text.append_text(line if not i else Text(" " * (lead + 2)) + line)
            if i < len(lines) - 1:
                text.append("\n")
        f = (figures or {}).get(path)
        if f is not None and f.fired:
            # What following it did against passing it by where it fired (or its trial's
            # comparison), not the raw return after it: telemetry.py says why.
            gain = gain_cell(f)
            view = f", follow gain {gain}" if gain else ""
            said = f"fired {f.fired}, followed {f.followed}{view}"
            if width and (len(lines) > 1 or lead + len(rule) + 3 + len(said) > width):
                for part in _fitted(said, max(width - lead - 2, 1)):  # under the rule's text
                    text.append("\n" + " " * (lead + 2) + part, "dim")
            else:
                text.append("   " + said, "dim")
        text.append("\n")
        if new_path is not None and not new_shown and path == new_path[:-1]:
            new_shown = True
            child = "     " + "  " * min(depth + 1, _MAX_INDENT)
            where = "TRUE" if new_path[-1] == "T" else "FALSE"
            said = f"{child}{new_path[-1]} + a new rule goes here ({where} child)"
            if width and len(said) > width:  # shorter where the pane is narrow
                said = f"{child}{new_path[-1]} + new rule ({where})"
            text.append(said + "\n", "bold yellow")
    if kb.root is None:
        text.append("(empty tree)", "dim")
    return text


def multiple_tree_text(
    kb: KnowledgeBase,
    result: MultiClassification | None,
    figures: dict[str, Any] | None = None,
    width: int | None = None,
    under: str | None = None,
) -> Text:
    """A ``@kind multiple`` tree, a rule a line, each indented under the rule it is a child of.

    ✓ a rule that held, ✗ one that was tried (its parent held) and did not; the rules that
    give the case its conclusions have the bar behind them, a stopping rule that withdrew one
    is marked "stopped"; ``under`` (a rule's path) marks where the rule being written goes, as
    its last child.
    """
    from rdrkit.multiple import parent_path

    satisfied = set() if result is None else set(result.satisfied)
    giving = set() if result is None else set(result.paths)
    stopped = set() if result is None else set(result.stopped)
    text = Text(no_wrap=True, overflow="ellipsis")
    for count, (path, node) in enumerate(kb.nodes(), start=1):
        if count > _MAX_LINES:
            text.append(f"… {len(kb) - _MAX_LINES} more rules\n", "dim")
            break
        depth = kb.level(path)
        indent = "  " * min(depth, _MAX_INDENT) + (f"[{depth}] " if depth > _MAX_INDENT else "")
        parent = parent_path(path)
        mark, style = "  ", "dim"
        if path in satisfied:
            mark, style = "✓ ", "green"
        elif parent is None or parent in satisfied:
            mark, style = "✗ ", "red"
        if path in giving:
            style = _CLASSIFIED
        text.append(f"{node.line or '':>4} ", "dim")
        text.append(indent, "dim")
        text.append(mark, "dim" if mark == "  " else style)
        rule = rule_line(node.condition, node.conclusion, style)
        lead = 5 + len(indent) + len(mark)
        lines = [rule] if not width else _wrapped(rule, width - lead, width - lead - 2)
        for i, line in enumerate(lines):
            text.append_text(line if not i else Text(" " * (lead + 2)) + line)
            if i < len(lines) - 1:
                text.append("\n")
        said = []
        if path in stopped:
            said.append("stopped its parent's conclusion")
        f = (figures or {}).get(path)
        if f is not None and f.fired:
            gain = gain_cell(f)
            said.append(f"fired {f.fired}, followed {f.followed}" + (f", follow gain {gain}" if gain else ""))
        words = "; ".join(said)
        if words and width and (len(lines) > 1 or lead + len(rule) + 3 + len(words) > width):
            # Under the rule, as in the single-classification tree: past the pane's edge they
            # made it scroll sideways, and its scrollbar's end was a stray mark in the border.
            for part in _fitted(words, max(width - lead - 2, 1)):
                text.append("\n" + " " * (lead + 2) + part, "dim")
        elif words:
            text.append("   " + words, "dim")
        text.append("\n")
        owner = _new_rule_after(kb, path, under)
        if owner is not None:
            child = "     " + "  " * min(kb.level(owner) + 1, _MAX_INDENT)
            where = "the root" if owner == "" else f"line {kb.node_at(owner).line}"
            text.append(f"{child}+ the new rule (under {where})\n", "bold yellow")
    if kb.root is None:
        text.append("(empty tree)", "dim")
    return text


def _new_rule_after(kb: KnowledgeBase, path: str, under: str | None) -> str | None:
    """``under`` when the rule at ``path`` is the last line of its subtree (where the new rule,
    its last child, is written), else None."""
    if under is None or kb.root is None:
        return None
    from rdrkit.multiple import child_paths

    last = under
    while True:
        kids = [p for p, _ in child_paths(last, kb.node_at(last))]
        if not kids:
            break
        last = kids[-1]
    return under if path == last else None


def _wrapped(rule: Text, first: int, rest: int) -> list[Text]:
    """``rule`` in lines of at most ``first`` cells, then ``rest``, its colours kept: broken
    before an AND or an OR where one is far enough along, else at a space, never inside the
    conclusion (what does not fit still is left whole: the pane scrolls sideways)."""
    plain = rule.plain
    first, rest = max(first, 12), max(rest, 12)  # a pane too narrow for a word a line
    colon = plain.rfind(": ")
    spaces = [i for i, ch in enumerate(plain) if ch == " " and (colon < 0 or i <= colon + 1)]
    joints = {i for i in spaces if plain.startswith(("AND ", "OR "), i + 1)}
    cuts: list[int] = []
    start, room = 0, first
    while len(plain) - start > room:
        fits = [i for i in spaces if start < i <= start + room]
        if not fits:
            fits = [i for i in spaces if i > start][:1]  # a word longer than the line
            if not fits:
                break
        cut = fits[-1]
        before = [i for i in fits if i in joints and i > start + room // 3]
        if before:
            cut = before[-1]
        cuts.append(cut + 1)
        start, room = cut + 1, rest
    lines = list(rule.divide(cuts))
    for line in lines:
        line.rstrip()
    return lines


def _fitted(said: str, width: int) -> list[str]:
    """``said`` in lines of at most ``width``, broken after its commas (a part is never cut)."""
    lines: list[str] = []
    for part in said.split(", "):
        if lines and len(lines[-1]) + 2 + len(part) + 1 <= width:  # room for a comma after it
            lines[-1] += ", " + part
        else:
            if lines:
                lines[-1] += ","
            lines.append(part)
    return lines


class RuleTree(Static):
    """A scrollable view of ``tree_text`` (updated by ``show``), fitted to the pane it is in:
    drawn again once laid out and when ``refit`` is called (the screen was resized)."""

    _shown: (
        tuple[KnowledgeBase, Classification | MultiClassification | None, dict[str, Any] | None, str | None]
        | None
    ) = None

    def show(
        self,
        kb: KnowledgeBase,
        result: Classification | MultiClassification | None,
        figures: dict[str, Any] | None = None,
        under: str | None = None,
    ) -> None:
        """Draw ``kb`` with ``result`` marked; ``under``: in a ``@kind multiple`` tree, the rule
        the rule being written goes under."""
        self._shown = (kb, result, figures, under)
        self._draw()
        self.call_after_refresh(self._draw)  # the pane's width is known once laid out

    def refit(self) -> None:
        self.call_after_refresh(self._draw)

    def _draw(self) -> None:
        if self._shown is None:
            return
        pane = self.parent
        region = getattr(pane, "content_region", None)
        # The vertical scrollbar's columns are kept free: a tree taller than the pane gets one
        # once drawn, and it covered the ends of lines fitted to the width without it.
        bar = pane.styles.scrollbar_size_vertical if pane is not None else 0
        width = region.width - bar if region is not None and region.width > bar else None
        kb, result, figures, under = self._shown
        if kb.header.multiple:
            multi = result if isinstance(result, MultiClassification) else None
            self.update(multiple_tree_text(kb, multi, figures, width, under))
        else:
            single = result if isinstance(result, Classification) else None
            self.update(tree_text(kb, single, figures, width=width))
