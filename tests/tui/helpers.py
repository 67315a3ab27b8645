"""Shared steps of the TUI tests (the fixtures are in conftest.py): an app, waiting, typing."""

from __future__ import annotations

from pathlib import Path

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.tui.app import TeachApp
from rdrkit.tui.session import TeachSession


def new_kb_file(directory: Path) -> Path:
    path = directory / "teach.rdr"
    TeachSession.create(path, MC, user="tester")
    return path


def make_app(path: Path, **kw) -> TeachApp:
    session = TeachSession.open(path, user="tester")
    return TeachApp(session, MC, running=False, **kw)


async def until(pilot, predicate, timeout: float = 5.0) -> None:
    waited = 0.0
    while not predicate():
        if waited > timeout:
            raise AssertionError("timed out waiting for the UI")
        await pilot.pause(0.02)
        waited += 0.02


_KEYS = {
    " ": "space",
    ">": "greater_than_sign",
    "<": "less_than_sign",
    "=": "equals_sign",
    "-": "minus",
    ".": "full_stop",
    "!": "exclamation_mark",
    "(": "left_parenthesis",
    ")": "right_parenthesis",
}


async def type_text(pilot, text: str) -> None:
    await pilot.press(*(_KEYS.get(ch, ch) for ch in text))


async def steps(app, pilot, n: int) -> None:
    await until(pilot, lambda: app.loop is not None)
    start = app.loop.total_steps
    for _ in range(n):
        await pilot.press("n")
    await until(
        pilot,
        lambda: (
            app.loop.total_steps == start + n
            and app.snapshot is not None
            and app.snapshot.total_steps == start + n
        ),
    )


async def step_in(app, pilot):
    from rdrkit.tui.screens.step_in import StepInScreen

    await pilot.press("i")
    await until(pilot, lambda: isinstance(app.screen, StepInScreen))
    await pilot.pause()
    return app.screen


async def write_rule(app, pilot, conclusion: str, condition: str, *, keys: bool = False) -> None:
    """Pick the conclusion with the keyboard, enter the condition, press enter.

    The condition is typed key by key when ``keys``; otherwise it is put into the focused
    editor at once (as a paste would), which keeps the tests fast.
    """
    from textual.widgets import Input, OptionList

    screen = app.screen
    picker = screen.query_one("#conclusions", OptionList)
    await pilot.press("home")
    for _ in range(screen.conclusions.index(conclusion)):
        await pilot.press("down")
    assert picker.highlighted == screen.conclusions.index(conclusion)
    await pilot.press("enter")  # to the difference list (the editor when it has text)
    screen.query_one("#condition", Input).focus()  # as a click on the editor would
    await pilot.pause()
    await pilot.press("ctrl+u")
    if keys:
        await type_text(pilot, condition)
    else:
        field = screen.query_one("#condition", Input)
        assert field.has_focus
        field.insert_text_at_cursor(condition)
        await pilot.pause()
    await pilot.press("enter")


def sync(coroutine_function):
    """Run an async test with asyncio (no async pytest plugin is installed)."""
    import asyncio
    import functools

    @functools.wraps(coroutine_function)
    def wrapper(*args, **kwargs):
        return asyncio.run(coroutine_function(*args, **kwargs))

    return wrapper


async def commit_rule(app, pilot, conclusion: str, condition: str) -> None:
    """Step in, write the rule, and wait until the session is back to training."""
    from rdrkit.tui.screens.step_in import StepInScreen

    await step_in(app, pilot)
    await write_rule(app, pilot, conclusion, condition)
    await until(pilot, lambda: not isinstance(app.screen, StepInScreen))
