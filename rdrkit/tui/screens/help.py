"""The help screen: what the session is for, and every key."""

from __future__ import annotations

from rich.markdown import Markdown
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Footer, Static

__all__ = ["HelpScreen", "HELP_TEXT"]

HELP_TEXT = """\
# Teaching an agent with exception rules

The agent learns on its own (Q-learning). Its **advice model** is your knowledge base: a
ripple-down rule tree. When it does something wrong, **step in** (`i`), look at how the
current case differs from the **cornerstone** (the case the rule that fired was written
for), and write an exception rule that tells the two apart. The rule is saved to the file
at once, with its cornerstone and who added it.

## Training (main screen)

| key | does |
|---|---|
| `space` | pause / run |
| `n` | one step (when paused) |
| `+` / `-` | faster / slower (up to *max*) |
| `i` | step in at the next step |
| `r` | choose which advice to review (step in automatically when the model gives it) |
| `u` | undo the last rule you added |
| `ctrl+r` | reload the file after someone else changed it |
| `?` | this help |
| `q` | quit (asks only when something is not saved) |

## Stepping in

| key | does |
|---|---|
| `escape` | agree with the agent: no rule, training goes on |
| `↑` `↓` `enter` | pick the conclusion (THEN), then type the condition (IF) |
| `ctrl+g` | use the highlighted suggestion |
| `enter` / `ctrl+s` | commit the rule (after reviewing the cornerstones it would change) |
| `tab` | move between the lists and the editor |

The editor checks as you type: the syntax, that the rule **holds on this case**, and that it
does **not hold on the cornerstone**. Suggestions are built from the features where the two
cases differ, best first: those that exclude the most stored cornerstones.

Press `escape` to close this help.
"""


class HelpScreen(ModalScreen[None]):
    """Shown by ``?`` or ``f1``; any of escape, q or ? closes it."""

    BINDINGS = [("escape", "close", "Close"), ("q", "close", "Close"), ("question_mark", "close", "Close")]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help-box"):
            # Rich's Markdown in a Static: a fraction of the Markdown widget's cost to open.
            yield Static(Markdown(HELP_TEXT), id="help-text")
        yield Footer()

    def action_close(self) -> None:
        self.dismiss(None)
