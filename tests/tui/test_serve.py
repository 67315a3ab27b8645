"""``rdrkit teach --serve`` in a real browser: headless Chromium steps in and adds a rule.

Slow (a server, a browser and a session start): ``pytest -m slow tests/tui/test_serve.py``.
It needs Debian's ``chromium`` (``apt-get install chromium``); playwright drives it through
its executable path, so no browser is downloaded. ``RDRKIT_SCREENSHOTS=1`` also writes the
screenshot to docs/img/teach-browser.png.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rdrkit.syntax import parse_file

from .helpers import MC

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not Path(CHROMIUM).exists(), reason="needs Debian's chromium package"),
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(predicate, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def _listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def _sessions(server_pid: int) -> set[int]:
    """The ids of the ``rdrkit teach`` sessions the server runs (its descendants, less itself)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            pid, rest = stat.read_text().split(" ", 1)
            parent = int(rest.rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        children.setdefault(parent, []).append(int(pid))
    found, todo = set(), [server_pid]
    while todo:
        for child in children.get(todo.pop(), []):
            todo.append(child)
            try:
                argv = (Path("/proc") / str(child) / "cmdline").read_bytes().split(b"\0")
            except OSError:
                continue
            if b"teach" in argv and b"--serve" not in argv and b"-c" not in argv:
                found.add(child)
    return found


def test_a_rule_added_in_the_browser_reaches_the_file_and_a_reload_reattaches(tmp_path):
    playwright = pytest.importorskip("playwright.sync_api")
    kb = tmp_path / "web.rdr"
    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "rdrkit", "teach", str(kb), "--env", MC, "--new", "--paused", "--serve"]
        + ["--host", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    try:
        _wait_for(lambda: _listening(port), 30, "the server")
        with playwright.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.goto(f"http://127.0.0.1:{port}/")
            _wait_for(kb.exists, 60, "the session to start and create the file")
            time.sleep(4)  # the app draws its first screen
            # No click: the page gives the terminal the keys by itself.
            page.keyboard.press("i")  # step in (paused: at the next step)
            time.sleep(3)
            page.keyboard.press("Enter")  # the first conclusion that changes something
            time.sleep(1)
            page.keyboard.press("Space")  # tick the first difference row
            time.sleep(3)  # the editor shows the condition the tick built
            shot = tmp_path / "teach-browser.png"
            page.screenshot(path=str(shot))
            page.keyboard.press("Control+s")  # commit
            _wait_for(lambda: len(parse_file(kb)) == 2, 30, "the rule in the file")
            sessions = _sessions(server.pid)
            assert len(sessions) == 1
            page.reload()  # the same session, not a new one from episode 1
            time.sleep(5)
            assert _sessions(server.pid) == sessions
            page.keyboard.press("u")  # the reloaded page has the keys and the session's undo history
            _wait_for(lambda: len(parse_file(kb)) == 1, 30, "the undo in the file")
            browser.close()
        if os.environ.get("RDRKIT_SCREENSHOTS"):
            shutil.copy(shot, Path(__file__).resolve().parents[2] / "docs" / "img" / "teach-browser.png")
    finally:
        server.terminate()
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
    added = [n for p, n in parse_file(kb).nodes() if p]
    assert added == []  # the rule was added, then undone after the reload
