"""No keystroke sequence produces a traceback: random key storms over every screen."""

from __future__ import annotations

import random

import pytest

from .helpers import make_app, new_kb_file, steps, sync

KEYS = [
    "space",
    "n",
    "i",
    "i",
    "plus",
    "minus",
    "r",
    "u",
    "ctrl+r",
    "question_mark",
    "f1",
    "escape",
    "escape",
    "enter",
    "enter",
    "tab",
    "shift+tab",
    "down",
    "up",
    "home",
    "end",
    "ctrl+s",
    "ctrl+g",
    "ctrl+u",
    "backspace",
    "delete",
    "left",
    "right",
    "v",
    "e",
    "l",
    "o",
    "c",
    "i",
    "t",
    "y",
    "p",
    "s",
    "greater_than_sign",
    "less_than_sign",
    "equals_sign",
    "minus",
    "0",
    "1",
    "full_stop",
    "d",
]


@pytest.mark.parametrize("seed", [1, 2])
@sync
async def test_random_key_storm_never_crashes(tmp_path, seed):
    rng = random.Random(seed)
    path = new_kb_file(tmp_path)
    app = make_app(path)
    async with app.run_test(size=(80, 24)) as pilot:
        await steps(app, pilot, 1)
        for _ in range(60):
            await pilot.press(rng.choice(KEYS))
        assert app.is_running
        # Whatever state it is in, the session ends cleanly.
        await pilot.press("ctrl+c")
        for _ in range(3):
            await pilot.press("d")  # answer "drop"/"discard" if quitting asks
    assert app.return_code == 0
    from rdrkit.syntax import parse_file

    parse_file(path)  # the file is still a valid knowledge base
