"""Before a rule is committed: the stored cornerstones whose conclusion it would change."""

from __future__ import annotations

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Label, SelectionList
from textual.widgets.selection_list import Selection

from rdrkit.engine import classify
from rdrkit.kb import Case, KnowledgeBase
from rdrkit.multiple import CornerstoneChange
from rdrkit.tui.highlight import case_text
from rdrkit.tui.widgets.footer import Footer

__all__ = ["ReviewChangesScreen"]


class ReviewChangesScreen(ModalScreen[bool]):
    """Each affected cornerstone is ticked to accept its change; all ticked commits, else refine."""

    BINDINGS = [
        Binding("escape", "refine", "Refine the rule", priority=True),
        Binding("ctrl+s", "accept", "Accept all, commit", priority=True),
        Binding("space", "toggle_change", "Tick", show=True),
    ]

    def __init__(
        self,
        changed: tuple[tuple[str, Case, str | None], ...] | tuple[CornerstoneChange, ...],
        kb: KnowledgeBase,
        conclusion: str,
        *,
        accept_after: float | None = None,
    ) -> None:
        super().__init__()
        self.accept_after = accept_after  # the demonstration accepts by itself after a while
        self.kb = kb
        # (owner's path, cornerstone, before, after): a set of conclusions each in an MCRDR tree
        self.changed = tuple(self._row(c) for c in changed)
        self.conclusion = conclusion

    def compose(self) -> ComposeResult:
        with Vertical(id="review-box"):
            yield Label(
                f"This rule would change the {'conclusions' if self.kb.header.multiple else 'conclusion'} "
                f"of {len(self.changed)} stored cornerstone(s).",
                classes="title",
            )
            yield Label("Tick (space) each change you accept; refine the rule for any you do not.")
            yield SelectionList[int](
                *(Selection(self._label(*row), i) for i, row in enumerate(self.changed)),
                id="changes",
            )
            yield Label("", id="review-note")
            with Horizontal(id="review-buttons"):
                yield Button("Commit", variant="primary", id="commit")
                yield Button("Refine", id="refine")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(SelectionList).focus()
        if self.accept_after is not None:
            self.set_timer(self.accept_after, self.action_accept)

    def _row(self, change: tuple[str, Case, str | None] | CornerstoneChange) -> tuple[str, Case, str, str]:
        if isinstance(change, CornerstoneChange):
            return change.path, change.cornerstone, _set(change.before), _set(change.after)
        path, case, after = change
        return path, case, str(classify(self.kb, case).conclusion), str(after)

    def _label(self, path: str, case: Case, before: str, after: str) -> Text:
        node = self.kb.node_at(path)
        where = f"line {node.line}" if node.line else f"node {path or 'root'}"
        # The change first: after the case, the list cut the conclusion after the change
        # ("GO RIGHT → GO…") in a 100-column terminal; a long case may still be cut at its end.
        text = Text(f"{where}: ")
        text.append(f"{before} → {after}", "yellow")
        text.append("   ")
        text.append_text(case_text(case, "bold"))
        return text

    def action_toggle_change(self) -> None:
        changes = self.query_one(SelectionList)
        if changes.highlighted is not None:
            changes.toggle(changes.get_option_at_index(changes.highlighted).value)

    def action_accept(self) -> None:
        self.query_one(SelectionList).select_all()
        self.dismiss(True)

    def action_refine(self) -> None:
        self.dismiss(False)

    @on(Button.Pressed, "#commit")
    def _commit(self) -> None:
        picked = self.query_one(SelectionList).selected
        if len(picked) < len(self.changed):
            self.query_one("#review-note", Label).update(
                Text(
                    f"{len(self.changed) - len(picked)} change(s) not accepted: tick them, or refine the rule",
                    "bold red",
                )
            )
            return
        self.dismiss(True)

    @on(Button.Pressed, "#refine")
    def _refine(self) -> None:
        self.dismiss(False)


def _set(conclusions: tuple[str, ...]) -> str:
    return "{" + ", ".join(conclusions) + "}" if conclusions else "{no conclusion}"
