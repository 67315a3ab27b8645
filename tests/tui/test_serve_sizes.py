"""The served session takes only a terminal size it can draw, whatever a client asks for.

A client that asked for 100000 x 100000 cells (in the socket's URL or in a ``resize``
message) made the session lay out ten billion cells at 100% of a core, its memory growing
past 6 GB, without ever drawing. The server here is the real ``AttachingServer`` over a
stand-in session: a small script that says it is a Textual app and writes down the size it
was started with and every message the server passes it, so no Textual app has to start.
"""

from __future__ import annotations

import asyncio
import json
import sys
from pathlib import Path

import pytest

pytest.importorskip("textual_serve")

from aiohttp import ClientSession, web

from rdrkit.tui.serve_attach import MAX_HEIGHT, MAX_WIDTH, AttachingServer, terminal_size

# Says it is a Textual app, writes COLUMNS x ROWS, then each meta packet it reads, one a line.
_SESSION = r"""
import json, os, sys
log = open(sys.argv[1], "w", buffering=1)
log.write(json.dumps({"start": [os.environ["COLUMNS"], os.environ["ROWS"]]}) + "\n")
sys.stdout.write("__GANGLION__\n"); sys.stdout.flush()
read = sys.stdin.buffer.read
while True:
    head = read(5)
    if len(head) < 5:
        break
    payload = read(int.from_bytes(head[1:], "big"))
    if head[:1] == b"M":
        log.write(payload.decode() + "\n")
        if json.loads(payload).get("type") == "quit":
            break
"""


def _served(tmp_path: Path, query: str, messages: list[object]) -> list[dict]:
    """What the stand-in session was told after one client connected with ``query`` and sent ``messages``."""
    script, log = tmp_path / "session.py", tmp_path / "session.log"
    script.write_text(_SESSION)

    async def run() -> None:
        server = AttachingServer(f"{sys.executable} {script} {log}", host="127.0.0.1", port=0)
        runner = web.AppRunner(await server._make_app())
        await runner.setup()
        site = web.TCPSite(runner, "127.0.0.1", 0)
        await site.start()
        port = runner.addresses[0][1]
        async with ClientSession() as client, client.ws_connect(f"http://127.0.0.1:{port}/ws{query}") as ws:
            for message in messages:
                await ws.send_str(message if isinstance(message, str) else json.dumps(message))
            await ws.send_str(json.dumps(["ping", "last"]))
            reply = await asyncio.wait_for(ws.receive_json(), 10)
            assert reply == ["pong", "last"]  # every message before the ping has been handled
        await runner.cleanup()  # on_shutdown stops the session (a quit packet)

    asyncio.run(run())
    return [json.loads(line) for line in log.read_text().splitlines()]


def _sizes(told: list[dict]) -> list[tuple[int, int]]:
    return [
        (int(t["start"][0]), int(t["start"][1])) if "start" in t else (t["width"], t["height"])
        for t in told
        if "start" in t or t.get("type") == "resize"
    ]


def test_a_client_that_gives_no_size_gets_80_by_24(tmp_path):
    assert _sizes(_served(tmp_path, "", [])) == [(80, 24)]


def test_a_huge_size_in_the_url_or_in_a_resize_is_held_to_the_largest_the_session_draws(tmp_path):
    told = _served(
        tmp_path,
        "?width=100000&height=100000",
        [["resize", {"width": 10**9, "height": 10**9}], ["resize", {"width": -5, "height": 0}]],
    )
    assert _sizes(told) == [(MAX_WIDTH, MAX_HEIGHT), (MAX_WIDTH, MAX_HEIGHT), (1, 1)]


def test_messages_the_page_never_sends_are_ignored_and_the_session_goes_on(tmp_path):
    told = _served(
        tmp_path,
        "?width=120&height=40",
        [
            "not json",
            "{}",
            "[]",
            [5, 6],
            ["resize", {}],
            ["resize", "big"],
            ["resize", {"width": "wide", "height": True}],
            ["stdin", 5],
            ["resize", {"width": 100, "height": 30}],
        ],
    )
    assert _sizes(told) == [(120, 40), (80, 24), (80, 24), (100, 30)]
    assert told[-1] == {"type": "quit"}


@pytest.mark.parametrize(
    ("width", "height", "size"),
    [
        (None, None, (80, 24)),
        ("", "x", (80, 24)),
        ("132", "43", (132, 43)),
        ("0", "-3", (1, 1)),
        (str(10**30), "99999", (MAX_WIDTH, MAX_HEIGHT)),
        (1.5, False, (80, 24)),
        (200, 60, (200, 60)),
    ],
)
def test_terminal_size(width, height, size):
    assert terminal_size(width, height) == size
