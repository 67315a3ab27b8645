"""The help screen: what the session is for, and every key."""

from __future__ import annotations

from rich.markdown import Markdown
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from rdrkit.tui.widgets.footer import Footer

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
| `i` | step in at the next step |
| `b` | breakpoints: `position < -1`, `line 7`, `crash`, `steps 300` |
| `t` | the rule browser: telemetry, `e` edit, `d` delete a leaf |
| `n` | one step (when paused) |
| `+` / `-` | faster / slower (up to *max*) |
| `r` | choose which advice to review (step in automatically when the model gives it) |
| `u` / `y` | undo / redo, any number of steps |
| `ctrl+r` | reload the file after someone else changed it (asks first) |
| `?` | this help |
| `q` | quit (asks only when something is not saved) |

## Stepping in

| key | does |
|---|---|
| `escape` | agree with the agent: no rule, training goes on |
| `↑` `↓` `enter` | pick the conclusion (THEN); `enter` moves to the difference list |
| `space` | tick the difference row under the cursor: its test joins the condition |
| `←` `→` | move that row's threshold; `o` the other side (no cornerstone) |
| `ctrl+s` | commit the rule (after reviewing the cornerstones it would change) |
| `ctrl+o` | stop reviewing: no more automatic step-ins |
| `ctrl+↑` / `ctrl+↓` | rewind to an earlier step of the last 200 / come back |
| `ctrl+g` | use the highlighted suggestion |
| `tab` | move between the lists and the editor |

The editor checks as you type or tick: the syntax, that the rule **holds on this case**, and
that it does **not hold on the cornerstone**. Each difference row shows the two values, the
direction and size of the difference, the feature's range, and the test a tick adds.

## A `@kind multiple` (MCRDR) knowledge base

Every rule that holds gives its conclusion, so the case gets a **set** of acceptable actions
and the agent takes the one its Q-values rate highest. Stepping in, first pick what to
correct (`↑` `↓` `enter`): **stop** a wrong conclusion (a `STOP` exception under the rule
that gave it), **replace** it (an exception there with another conclusion), or **add** a
missing one (under the root, or under a rule that held and whose context it refines). The
difference list is against the cornerstone of the rule the new one goes under; every stored
cornerstone whose conclusions would change is listed before the commit. The rule browser
does not edit MCRDR rules: correct them by an exception in step-in.

## Keys where you are

Each screen's footer shows what its keys mean there: `escape` is Agree in step-in, Refine
in the cornerstone review, Cancel in the rule editor, Done in the lists. In a text field
`q` and `?` are letters: `ctrl+c` quits and `f1` opens this help.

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
