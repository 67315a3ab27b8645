"""The difference list of the step-in screen: tick the features that tell the case apart."""

from __future__ import annotations

from dataclasses import replace

from rich.table import Table
from rich.text import Text
from textual.binding import Binding
from textual.reactive import reactive
from textual.widget import Widget

from rdrkit.kb import Case, FeatureSpec, Value
from rdrkit.tui.differences import DiffRow, condition_text, flip, nudge, rows_for
from rdrkit.tui.messages import DifferencesTicked

__all__ = ["DifferenceList", "fmt_value"]


def fmt_value(value: Value | None) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    return f"{value:.6g}"


class DifferenceList(Widget, can_focus=True):
    """Rows of feature / this case / cornerstone / difference / the test a tick adds.

    ``space`` ticks a row (its test joins the condition with AND), ``←`` ``→`` move its
    threshold, ``o`` takes the other side of the value (without a cornerstone). Every
    change posts ``DifferencesTicked`` with the condition the ticks build.
    """

    BINDINGS = [
        Binding("up", "move(-1)", "Up", show=False),
        Binding("down", "move(1)", "Down", show=False),
        Binding("space", "tick", "Tick row"),
        Binding("left", "nudge(-1)", "Lower", key_display="←"),
        Binding("right", "nudge(1)", "Raise", key_display="→"),
        Binding("o", "flip", "Other side", show=False),
    ]

    cursor: reactive[int] = reactive(0)

    def __init__(
        self,
        case: Case,
        cornerstone: Case | None,
        features: tuple[FeatureSpec, ...] = (),
        *,
        id: str | None = None,
    ) -> None:
        super().__init__(id=id)
        self.has_cornerstone = cornerstone is not None
        self.rows: tuple[DiffRow, ...] = rows_for(case, cornerstone, features)

    @property
    def condition(self) -> str:
        return condition_text(self.rows)

    # -- actions ----------------------------------------------------------------------
    def action_move(self, delta: int) -> None:
        self.cursor = min(max(self.cursor + delta, 0), len(self.rows) - 1)

    def action_tick(self) -> None:
        row = self.rows[self.cursor]
        if not row.offers:
            self.notify(f"{row.feature} is the same in both cases: it cannot tell them apart", timeout=4)
            return
        self._set(replace(row, ticked=not row.ticked))

    def action_nudge(self, steps: int) -> None:
        row = self.rows[self.cursor]
        moved = nudge(row, steps)
        self._set(replace(moved, ticked=True) if moved.offers else moved)

    def action_flip(self) -> None:
        row = self.rows[self.cursor]
        if self.has_cornerstone and row.size is not None:
            self.notify("the side is set by the cornerstone: the test must exclude it", timeout=4)
            return
        self._set(flip(row))

    def tick(self, feature: str, on: bool = True) -> None:
        """Tick (or untick) the row of ``feature`` (for the demonstration and tests)."""
        for i, row in enumerate(self.rows):
            if row.feature == feature and row.offers:
                self.cursor = i
                self._set(replace(row, ticked=on))

    def _set(self, row: DiffRow) -> None:
        rows = list(self.rows)
        rows[self.cursor] = row
        self.rows = tuple(rows)
        self.refresh()
        self.post_message(DifferencesTicked(self.condition))

    # -- drawing ----------------------------------------------------------------------
    def watch_cursor(self) -> None:
        self.refresh()

    def render(self) -> Table:
        # Narrow panes keep the essentials: tick, feature, the two values and the difference;
        # the test a tick adds and the range come as room allows (and in the detail line).
        width = self.size.width or 80
        with_range = width >= 64
        with_test = width >= 50
        narrow = width < 44

        def value(v: Value | None) -> str:
            return f"{v:.3g}" if narrow and isinstance(v, float) else fmt_value(v)

        table = Table(expand=False, box=None, padding=(0, 1), header_style="bold", show_edge=False)
        table.add_column("", width=1, no_wrap=True)
        table.add_column("feature", no_wrap=True, max_width=14)
        table.add_column("case", no_wrap=True, justify="right")
        if self.has_cornerstone:
            table.add_column("corner", no_wrap=True, justify="right")
            table.add_column("Δ", no_wrap=True, justify="right")
        if with_range:
            table.add_column("range", no_wrap=True, style="dim")
        if with_test:
            table.add_column("tick adds", no_wrap=True)
        for i, row in enumerate(self.rows):
            here = i == self.cursor and self.has_focus
            style = "bold" if row.differs and self.has_cornerstone else "" if row.offers else "dim"
            box = Text("✓" if row.ticked else "·", "bold green" if row.ticked else "dim")
            cells: list[Text | str] = [box, Text(row.feature, style), Text(value(row.value), style)]
            if self.has_cornerstone:
                cells.append(Text(value(row.other), style))
                cells.append(_delta(row, narrow))
            if with_range:
                cells.append(row.range_text)
            if with_test:
                cells.append(Text(row.test, "green" if row.ticked else "dim"))
            table.add_row(*cells, style="reverse" if here else None)
        return table

    def detail(self) -> Text:
        """The row under the cursor: the feature's range and description."""
        row = self.rows[self.cursor]
        text = Text(f"{row.feature}", "bold")
        if row.test:
            text.append(f"  adds {row.test}", "green")
        if row.range_text:
            text.append(f"  range {row.range_text}")
        if row.spec is not None and row.spec.description:
            text.append(f"  {row.spec.description}", "dim")
        return text


def _delta(row: DiffRow, narrow: bool = False) -> Text:
    """The direction (the case's value above or below the cornerstone's) and the size."""
    size = row.size
    if size is None:
        return Text("≠", "bold red") if row.differs else Text("=", "dim")
    if size == 0:
        return Text("=", "dim")
    arrow = "↑" if size > 0 else "↓"
    return Text(arrow if narrow else f"{arrow}{abs(size):.2g}", "bold yellow")
