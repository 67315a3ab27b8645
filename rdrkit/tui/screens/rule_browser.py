"""The rule browser (``t``): every rule with what it does, to edit, delete, undo and redo.

Each row: the line, the rule's telemetry (fired, followed, the follow gain: the mean return
after following it minus after passing it by where it fired, or its trial's comparison; and
the Q-margin of the advised action), refreshed as training goes, the rule
(indented by depth), who added it and its cornerstone; the line under the table says it in
words for the rule under the cursor.
"""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.screen import Screen
from textual.widgets import DataTable, Static

from rdrkit.kb import FeatureSpec, KnowledgeBase
from rdrkit.tui.highlight import case_text, rule_line
from rdrkit.tui.messages import BrowserAsks
from rdrkit.tui.telemetry import RuleFigures, gain_cell
from rdrkit.tui.widgets.footer import Footer

__all__ = ["RuleBrowserScreen"]


class RuleBrowserScreen(Screen[None]):
    BINDINGS = [
        Binding("escape", "close", "Back", priority=True),
        # Priority: the dialog opens when the key arrives, not when it has bubbled up from
        # the table, after the keys typed behind it (which went to the table and were lost).
        Binding("e", "edit", "Edit", priority=True),
        Binding("d", "delete", "Delete leaf", priority=True),
        ("u", "undo", "Undo"),
        ("y", "redo", "Redo"),
    ]

    def __init__(
        self,
        kb: KnowledgeBase,
        figures: dict[str, RuleFigures],
        conclusions: tuple[str, ...],
        features: tuple[str, ...],
        specs: tuple[FeatureSpec, ...] = (),
    ) -> None:
        # What it shows is given, and each change is asked of the app (BrowserAsks), which
        # makes it and answers with done(): the screen holds no session, teacher or telemetry.
        super().__init__()
        self.kb = kb
        self.conclusions = conclusions
        self.features = features
        self.specs = specs  # the environment's feature specs, for the edit dialog's ranges
        self._paths: list[str] = []
        self._said_of: str | None = None  # the rule under the cursor when the line under it spoke
        self._figures: dict[str, RuleFigures] = dict(figures)

    def compose(self) -> ComposeResult:
        keys = (
            "  d deletes a last child, u/y undo/redo; i in step-in stops or replaces a rule's conclusion"
            if self.kb.header.multiple
            else "  e edits, d deletes a leaf, u/y undo/redo"
        )
        yield Static(Text(" rules ", "bold reverse") + Text(keys), id="title-bar")
        yield DataTable(id="rules", cursor_type="row", zebra_stripes=True)
        yield Static("", id="rule-figures")
        yield Static("", id="rule-detail")
        yield Footer()

    def on_mount(self) -> None:
        table = self.query_one(DataTable)
        # The figures before the rule: a rule can be wider than the screen (Taxi's are), and
        # what the agent makes of it stays in sight.
        table.add_columns("line", "fired", "followed", "follow gain", "Q margin", "rule", "by", "cornerstone")
        self.fill()
        table.focus()

    def fill(self) -> None:
        table = self.query_one(DataTable)
        row = table.cursor_row
        table.clear()
        self._paths = []
        for path, node in self.kb.nodes():
            f = self._figures.get(path, RuleFigures())
            margin = f.margin
            prov = node.provenance
            rule = rule_line(node.condition, node.conclusion)
            table.add_row(
                str(node.line or ""),
                str(f.fired),
                str(f.followed),
                gain_cell(f),
                "" if margin is None else f"{margin:+.3g}",
                Text("  " * self.kb.level(path)) + rule,
                prov.by if prov else "",
                case_text(node.cornerstone) if node.cornerstone else "",
            )
            self._paths.append(path)
        if self._paths:
            table.move_cursor(row=min(row, len(self._paths) - 1))

    def on_data_table_row_highlighted(self) -> None:
        self._explain()
        if self._path() != self._said_of:  # what was said of another rule does not stand here
            self._said_of = None
            self.query_one("#rule-detail", Static).update("")

    def _explain(self) -> None:
        """The rule under the cursor's figures, in words."""
        from rdrkit.tui.telemetry import margin_words

        path = self._path()
        if path is None:
            return
        node = self.kb.node_at(path)
        f = self._figures.get(path, RuleFigures())
        multiple = self.kb.header.multiple
        if multiple and node.conclusion == "STOP":
            words = "a stopping rule: where it holds, its parent's conclusion is withdrawn (no advice)"
        elif path == "" or node.conclusion == self.kb.no_advice:
            words = "this rule gives no advice: the agent chooses for itself where it classifies"
        elif not f.fired:
            words = "this rule has not fired yet"
        else:
            words = f"fired {f.fired} times, followed {f.followed}; " + margin_words(f, node.conclusion)
        if multiple and node.conclusion not in ("STOP", self.kb.no_advice):
            # of a case's set, the agent takes the action its Q-values rate highest
            words += " (it fires when the agent's Q-values pick its conclusion of the case's set)"
        self.query_one("#rule-figures", Static).update(Text(f"line {node.line}: {words}", "dim"))

    def show_figures(self, figures: dict[str, RuleFigures], kb: KnowledgeBase | None = None) -> None:
        """New telemetry from training, and the tree if it changed (a reload, say)."""
        if figures == self._figures and (kb is None or kb is self.kb):
            return
        self._figures = dict(figures)
        if kb is not None:
            self.kb = kb
        self.fill()
        self._explain()

    def _path(self) -> str | None:
        row = self.query_one(DataTable).cursor_row
        return self._paths[row] if 0 <= row < len(self._paths) else None

    def _say(self, text: str, style: str = "") -> None:
        self._said_of = self._path()
        self.query_one("#rule-detail", Static).update(Text(text, style))

    def done(self, kb: KnowledgeBase, outcome, done: str) -> None:
        """The app's answer to what was asked: the tree as it is now, and what became of it
        (``done`` when it was made, else why not). Each action says its own, so no message
        of an earlier action is left standing."""
        self.kb = kb
        self.fill()
        self._explain()
        if outcome is None:
            self._say(done, "yellow")
        elif outcome.error:
            self._say(f"not done: {outcome.error}", "bold red")
        elif not outcome.saved:
            why = outcome.save_error or outcome.outside_edit
            self._say(f"{done}, in the session only: not saved ({why})", "bold red")
        else:
            self._say(done, "green")

    def action_edit(self) -> None:
        from rdrkit.tui.screens.edit_rule import Edit, EditRuleScreen

        path = self._path()
        if path is None:
            return
        if path == "":
            self._say("the root rule is the default: add exceptions to it instead", "yellow")
            return
        if self.kb.header.multiple:
            # An edit would change every cornerstone below and beside the rule at once; MCRDR
            # corrects by exception, and the step-in does (u undoes a rule added in this session).
            self._say(
                "a @kind multiple rule is not edited here: step in on a case (i) to stop or "
                "replace its conclusion with an exception; d deletes a last child, u undoes",
                "yellow",
            )
            return

        def edited(edit: Edit | None) -> None:
            if edit is None:
                self._say("edit discarded: the rule is unchanged", "yellow")
            else:
                self.post_message(BrowserAsks("edit", path, edit))

        self.app.push_screen(
            EditRuleScreen(self.kb, path, self.conclusions, self.features, specs=self.specs), edited
        )

    def action_delete(self) -> None:
        from rdrkit.tui.screens.choice import ChoiceScreen

        path = self._path()
        if path is None:
            return
        node = self.kb.node_at(path)
        if path == "" or node.true is not None or node.false is not None:
            said = (
                "only a rule with no exceptions and no rule after it under its parent can be deleted"
                if self.kb.header.multiple
                else "only a leaf (a rule with no exceptions below it) can be deleted"
            )
            self._say(said, "yellow")
            return

        def answered(key: str | None) -> None:
            if key == "d":
                self.post_message(BrowserAsks("delete", path))
            else:
                self._say("not deleted", "yellow")

        self.app.push_screen(
            ChoiceScreen(
                "Delete this rule?",
                f"line {node.line}: the rule and its cornerstone go.",
                (("d", "Delete"), ("c", "Cancel")),
            ),
            answered,
        )

    def action_undo(self) -> None:
        self.post_message(BrowserAsks("undo"))

    def action_redo(self) -> None:
        self.post_message(BrowserAsks("redo"))

    def action_close(self) -> None:
        self.dismiss(None)
