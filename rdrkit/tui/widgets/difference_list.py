"""The difference list of the step-in screen: tick the features that tell the case apart."""

from __future__ import annotations

from dataclasses import replace

from rich.text import Text
from textual.binding import Binding
from textual.reactive import reactive
from textual.widget import Widget

from rdrkit.kb import Case, FeatureSpec
from rdrkit.tui.differences import DiffRow, condition_text, flip, nudge, rows_for
from rdrkit.tui.highlight import fmt_value, rdr_text
from rdrkit.tui.messages import DifferencesTicked

__all__ = ["DifferenceList", "fmt_value"]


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
        self._offered = self.rows  # each row's own test, which an untick goes back to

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
        # Unticked, a row offers its own test again (a nudged or flipped threshold does not
        # survive an untick and a tick).
        self._set(self._offered[self.cursor] if row.ticked else replace(row, ticked=True))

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

    def follow(self, condition: str) -> None:
        """The condition was edited by hand: a row is ticked exactly when its test is one of
        the condition's conjuncts. A ticked row whose test the text dropped goes back to its
        own test, unticked (it showed a test the rule would not have); an unticked row whose
        test was typed is ticked (typing ``AND ...`` after ticks passes through text that
        drops them for a moment, and they come back). No message: the editor is the source."""
        conjuncts = {_canonical(part) for part in condition.split(" AND ")}

        def now(i: int, r: DiffRow) -> DiffRow:
            if r.ticked and _canonical(r.test) not in conjuncts:
                r = self._offered[i]
            if not r.ticked and r.offers and _canonical(r.test) in conjuncts:
                r = replace(r, ticked=True)
            return r

        rows = tuple(now(i, r) for i, r in enumerate(self.rows))
        if rows != self.rows:
            self.rows = rows
            self.refresh()

    def _set(self, row: DiffRow) -> None:
        rows = list(self.rows)
        rows[self.cursor] = row
        self.rows = tuple(rows)
        self.refresh()
        self.post_message(DifferencesTicked(self.condition))

    # -- drawing ----------------------------------------------------------------------
    def watch_cursor(self) -> None:
        self.refresh()

    def render(self) -> Text:
        return layout(self.rows, self.size.width or 80, self.has_cornerstone, self.cursor, self.has_focus)

    def detail(self) -> Text:
        """The row under the cursor: the feature's range and description."""
        row = self.rows[self.cursor]
        text = Text(f"{row.feature}", "bold")
        if row.test:
            text.append("  adds ")
            text.append_text(rdr_text(row.test))
        if row.range_text:
            text.append(f"  range {row.range_text}")
        if row.spec is not None and row.spec.description:
            text.append(f"  {row.spec.description}", "dim")
        return text


def _canonical(test: str) -> str:
    """A test as the formatter writes it (``position>-0.46`` is ``position > -0.46``): a test
    typed by hand in another spacing is still the ticked row's; text that does not parse as is."""
    from rdrkit.errors import RdrkitError
    from rdrkit.syntax import format_condition, parse_condition

    try:
        return format_condition(parse_condition(test))
    except RdrkitError:
        return test.strip()


_GAP = 2  # spaces between two columns


def _delta(row: DiffRow) -> Text:
    """The direction (the case's value above or below the cornerstone's) and the size."""
    size = row.size
    if size is None:
        return Text("≠", "bold red") if row.differs else Text("=", "dim")
    if size == 0:
        return Text("=", "dim")
    return Text(f"{'↑' if size > 0 else '↓'}{abs(size):.2g}", "bold yellow")


def _cells(row: DiffRow, has_cornerstone: bool) -> dict[str, Text]:
    style = "bold" if row.differs and has_cornerstone else "" if row.offers else "dim"
    cells = {
        "tick": Text("✓" if row.ticked else "·", "bold green" if row.ticked else "dim"),
        "feature": Text(row.feature, style),
        "case": Text(fmt_value(row.value), style),
    }
    if has_cornerstone:
        cells["corner"] = Text(fmt_value(row.other), style)
        cells["Δ"] = _delta(row)
    cells["range"] = Text(row.range_text, "dim")
    cells["tick adds"] = rdr_text(row.test, "" if row.ticked else "dim")  # .rdr, dim until ticked
    return cells


def _line(columns: list[str], cells: dict[str, Text], widths: dict[str, int]) -> Text:
    line = Text()
    for i, name in enumerate(columns):
        cell = cells[name].copy()
        pad = widths[name] - cell.cell_len
        right = name in ("case", "corner", "Δ")
        if i:
            line.append(" " * _GAP)
        if right:
            line.append(" " * pad)
        line.append_text(cell)
        if not right and i < len(columns) - 1:
            line.append(" " * pad)
    return line


def layout(
    rows: tuple[DiffRow, ...], width: int, has_cornerstone: bool, cursor: int = -1, focused: bool = False
) -> Text:
    """The rows at ``width`` cells, every value in full (nothing cut with an ellipsis).

    One line a row when it fits; else the range goes (the detail line below the list gives
    it); else the test a tick adds goes to a second line under its row; else (a narrow pane)
    each value gets a labelled line of its own. What is still too long wraps.
    """
    table = [_cells(r, has_cornerstone) for r in rows]
    head = {name: Text(name, "bold") for name in table[0]} if table else {}
    head["tick"] = Text(" ")
    widths = {name: max(c[name].cell_len for c in (head, *table)) for name in head}
    values = ["case", "corner", "Δ"] if has_cornerstone else ["case"]
    full = ["tick", "feature", *values, "range", "tick adds"]
    without_range = [c for c in full if c != "range"]
    first = ["tick", "feature", *values]

    def fits(columns: list[str]) -> bool:
        return sum(widths[c] for c in columns) + _GAP * (len(columns) - 1) <= width

    columns = next((c for c in (full, without_range, first) if fits(c)), None)
    lines: list[tuple[int, Text]] = []  # (row, line); -1 for the header
    if columns is not None:
        lines.append((-1, _line(columns, head, widths)))
    for i, cells in enumerate(table):
        if columns is not None:
            lines.append((i, _line(columns, cells, widths)))
            if columns is first and cells["tick adds"].plain:
                lines.append(
                    (i, Text(" " * (widths["tick"] + _GAP)) + Text("adds ", "dim") + cells["tick adds"])
                )
            continue
        # Narrow: the feature (and the difference) on its line, then each value labelled.
        top = cells["tick"] + Text(" ") + cells["feature"]
        if has_cornerstone:
            top += Text("  ") + cells["Δ"]
        lines.append((i, top))
        pair = Text("  case ", "dim") + cells["case"]
        if has_cornerstone:
            pair += Text("  corner ", "dim") + cells["corner"]
        if pair.cell_len <= width:  # both values on one line where they fit
            lines.append((i, pair))
        else:
            lines.append((i, Text("  case   ", "dim") + cells["case"]))
            lines.append((i, Text("  corner ", "dim") + cells["corner"]))
        if cells["tick adds"].plain:
            lines.append((i, Text("  adds ", "dim") + cells["tick adds"]))
    text = Text(no_wrap=False, overflow="fold")
    for n, (i, line) in enumerate(lines):
        if i == cursor and focused:
            line.stylize("reverse")
        if n:
            text.append("\n")
        text.append_text(line)
    return text
