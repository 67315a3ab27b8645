"""The cornerstone view: the current case beside the cornerstone it must be told apart from."""

from __future__ import annotations

from rich.table import Table
from rich.text import Text
from textual.widget import Widget

from rdrkit.engine import difference
from rdrkit.kb import Case, Value

__all__ = ["CaseTable", "fmt_value"]


def fmt_value(value: Value | None) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    return f"{value:.6g}"


class CaseTable(Widget):
    """Differing features first, marked ``≠``; equal ones dimmed; no cornerstone: the case alone."""

    def __init__(self, case: Case, cornerstone: Case | None, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.case = case
        self.cornerstone = cornerstone

    def render(self) -> Table:
        table = Table(expand=False, box=None, padding=(0, 1), header_style="bold")
        table.add_column(" ", width=1, no_wrap=True)
        table.add_column("feature", no_wrap=True)
        table.add_column("this case", no_wrap=True, justify="right")
        if self.cornerstone is None:
            for name, value in self.case.items():
                table.add_row("", name, fmt_value(value))
            return table
        table.add_column("cornerstone", no_wrap=True, justify="right")
        differing = {d.feature for d in difference(self.case, self.cornerstone)}
        names = list(self.case) + [n for n in self.cornerstone if n not in self.case]
        for name in sorted(names, key=lambda n: n not in differing):  # stable: differences first
            here, there = self.case.get(name), self.cornerstone.get(name)
            if name in differing:
                table.add_row(
                    Text("≠", "bold red"),
                    Text(name, "bold"),
                    Text(fmt_value(here), "bold"),
                    Text(fmt_value(there), "bold"),
                )
            else:
                table.add_row(
                    "", Text(name, "dim"), Text(fmt_value(here), "dim"), Text(fmt_value(there), "dim")
                )
        return table
