"""Editing one rule's condition or conclusion, with the same checks and review as a new rule."""

from __future__ import annotations

from dataclasses import dataclass, replace

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label, OptionList, Static
from textual.widgets.option_list import Option

from rdrkit.conditions import Condition
from rdrkit.kb import FeatureSpec, KnowledgeBase
from rdrkit.tui.differences import feature_specs
from rdrkit.tui.highlight import case_text, rule_line
from rdrkit.tui.messages import DifferencesTicked
from rdrkit.tui.rulecheck import changed_cornerstones, check_condition, example_condition
from rdrkit.tui.widgets.condition_editor import ConditionEditor
from rdrkit.tui.widgets.difference_list import DifferenceList
from rdrkit.tui.widgets.footer import Footer

__all__ = ["Edit", "EditRuleScreen"]


@dataclass(frozen=True)
class Edit:
    condition: Condition
    conclusion: str
    accept_cornerstone_change: bool


class EditRuleScreen(ModalScreen[Edit | None]):
    """The rule at ``path``: a new condition must still hold on the rule's own cornerstone."""

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", priority=True),
        Binding("ctrl+s", "save", "Save the rule", priority=True),
    ]
    # The editor has the keys from the start: keys typed right after `e` arrive before
    # on_mount, and went to the difference list (the first focusable widget) or were lost.
    AUTO_FOCUS = "#condition"

    def __init__(
        self,
        kb: KnowledgeBase,
        path: str,
        conclusions: tuple[str, ...],
        features: tuple[str, ...],
        *,
        specs: tuple[FeatureSpec, ...] = (),
    ) -> None:
        super().__init__()
        from rdrkit.syntax import format_condition

        self.kb = kb
        self.path = path
        self.node = kb.node_at(path)
        self.conclusions = conclusions
        self.features = features
        self.specs = feature_specs(kb.header.features, specs)  # the environment's where the file has none
        self.original = format_condition(self.node.condition)
        self.parent_path = _exception_of(path)
        parent = kb.node_at(self.parent_path) if self.parent_path is not None else None
        self.parent_cornerstone = parent.cornerstone if parent is not None else None

    def _differences_title(self) -> str:
        # Named by line: "the rule above" read as the row above in the browser, which is
        # often a sibling with a cornerstone of its own, not the rule this one refines.
        parent = self.kb.node_at(self.parent_path or "")
        where = f"line {parent.line}" if parent.line else "the rule it refines"
        if self.parent_path == "":
            where += ", the root"
        if self.parent_cornerstone is None:
            return f"its cornerstone (it refines {where}, which has no cornerstone): tick rows (space)"
        return f"its cornerstone vs the cornerstone of {where}, the rule it refines: tick rows (space)"

    def compose(self) -> ComposeResult:
        n = self.node
        with Vertical(id="review-box"):
            yield Label(f"Edit the rule at line {n.line or '?'}", classes="title")
            # The rule as it is, and its cornerstone, coloured as the file is.
            yield Static(rule_line(n.condition, n.conclusion), id="edit-rule")
            corner = Text("its cornerstone: ", "dim")
            corner.append_text(case_text(n.cornerstone) if n.cornerstone else Text("none", "dim"))
            yield Static(corner, id="edit-cornerstone")
            if n.cornerstone is not None:
                # The step-in screen's list: the rule's cornerstone against the one of the rule
                # it is an exception to; ticks write the condition into the editor.
                yield Label(self._differences_title(), classes="title")
                yield DifferenceList(n.cornerstone, self.parent_cornerstone, self.specs, id="differences")
            yield Label("IF (enter saves)")
            example = example_condition(self.node.cornerstone, self.features)
            yield ConditionEditor(self.original, example=example, id="editor")
            yield Label("THEN")
            yield OptionList(*(Option(c, id=c) for c in self.conclusions), id="edit-conclusions")
            yield Static("", id="edit-note")
        yield Footer()

    def on_mount(self) -> None:
        picker = self.query_one(OptionList)
        if self.node.conclusion in self.conclusions:
            picker.highlighted = self.conclusions.index(self.node.conclusion)
        self.query_one("#condition", Input).focus()
        self._recheck()

    @on(Input.Changed, "#condition")
    def _changed(self) -> None:
        self._recheck()

    @on(DifferencesTicked)
    def _ticked(self, message: DifferencesTicked) -> None:
        self.query_one(ConditionEditor).value = message.condition
        self._recheck()

    @on(Input.Submitted, "#condition")
    def _submitted(self) -> None:
        self.action_save()

    def _recheck(self):
        editor = self.query_one(ConditionEditor)
        case = self.node.cornerstone
        if case is None:
            from rdrkit.kb import Case

            case = Case.of()
        check = check_condition(editor.value, case, None, self.features)
        if self.node.cornerstone is None and check.condition is not None:
            self.query_one("#check", Static).update(
                Text("✓ valid (this rule has no cornerstone to check)", "green")
            )
        else:
            editor.show_check(check, False)
        return check

    def action_save(self) -> None:
        check = self._recheck()
        picker = self.query_one(OptionList)
        if check.condition is None or picker.highlighted is None:
            return
        if self.node.cornerstone is not None and not check.holds_on_case:
            self.query_one("#edit-note", Static).update(
                Text("✗ the condition must hold on the rule's own cornerstone", "bold red")
            )
            return
        conclusion = self.conclusions[picker.highlighted]
        condition = check.condition
        after = self.kb.replace_node(
            self.path, replace(self.node, condition=condition, conclusion=conclusion)
        )
        changed = changed_cornerstones(self.kb, after, own=self.path)
        if not changed:
            self.dismiss(Edit(condition, conclusion, False))
            return
        from rdrkit.tui.screens.review_changes import ReviewChangesScreen

        def reviewed(accepted: bool | None) -> None:
            if accepted:
                self.dismiss(Edit(condition, conclusion, True))
            else:
                self.query_one("#edit-note", Static).update(
                    Text(
                        "refine the condition so that the cornerstones listed keep their conclusion", "yellow"
                    )
                )

        self.app.push_screen(ReviewChangesScreen(changed, self.kb, conclusion), reviewed)

    def action_cancel(self) -> None:
        self.dismiss(None)


def _exception_of(path: str) -> str | None:
    """The path of the rule that the rule at ``path`` is an exception to (None for the root):
    a TRUE branch makes an exception, FALSE branches are its alternatives."""
    cut = path.rfind("T")
    return None if cut < 0 and not path else path[:cut] if cut >= 0 else ""
