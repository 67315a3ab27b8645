"""The browser side of ``--serve``: one session that a page reload reattaches to.

textual-serve starts the command once per websocket and ends it when the socket closes, so
a reload (or a closed tab) ended the session and the next page started training from
episode 1. ``AttachingServer`` keeps one session for the server: a socket that closes
detaches it (its output is read and dropped, so the session never blocks on a full pipe),
and the next page attaches to it: the terminal modes the session set at its start are sent
to the new page, and two resizes make the session draw the whole screen again. A second
tab takes the session over from the first, as a second ``tmux attach`` would.

The page also gives the terminal the keyboard focus as soon as the session has drawn: the
stock page waited for a first click, and until then keys went nowhere and the footer
(which Textual hides while the app has no focus) was missing.

The terminal size a client asks for (in the socket's URL, or in a ``resize`` message) is
held to ``MAX_WIDTH`` x ``MAX_HEIGHT`` cells, and a message that is not one the page sends is
ignored: a client asking for 100000 x 100000 made the session lay out ten billion cells, at
100% of a core and 6 GB and growing, without ever drawing a first screen.
"""

from __future__ import annotations

import asyncio
import json
import tempfile
from pathlib import Path
from typing import Any

from aiohttp import WSMsgType, web
from textual_serve.app_service import AppService
from textual_serve.server import Server

__all__ = ["AttachingServer", "FOCUS_SCRIPT", "MAX_HEIGHT", "MAX_WIDTH", "terminal_size"]

#: The largest terminal a page may ask for, in cells. A 4K screen at a small font is about
#: 480 x 135; at 500 x 200 the session draws at ~18% of a core, at 1000 x 500 at ~47%.
MAX_WIDTH, MAX_HEIGHT = 500, 200

# What the session's driver wrote when it started (alternate screen, mouse reporting, no
# cursor, bracketed paste): a new page's terminal starts without them.
_MODES = b"\x1b[?1049h\x1b[?1000h\x1b[?1003h\x1b[?1015h\x1b[?1006h\x1b[?25l\x1b[?2004h"

#: Focus the terminal once the session has drawn (textual.js marks the body "-first-byte").
FOCUS_SCRIPT = """<script>
  /* rdrkit: the terminal takes the keys when the page loads, not at the first click */
  (function () {
    const timer = setInterval(function () {
      const area = document.querySelector("#terminal textarea");
      if (area && document.body.classList.contains("-first-byte")) {
        area.focus();
        clearInterval(timer);
      }
    }, 100);
  })();
</script>
"""


def _cells(value: object, default: int, most: int) -> int:
    """One side of the terminal: a whole number held to 1..most, ``default`` when not one."""
    if isinstance(value, str):
        try:
            value = int(value)
        except ValueError:
            return default
    if not isinstance(value, int) or isinstance(value, bool):
        return default
    return min(max(value, 1), most)


def terminal_size(width: object, height: object) -> tuple[int, int]:
    """The size a client asked for, as the session may take it (80 x 24 when it gave none)."""
    return _cells(width, 80, MAX_WIDTH), _cells(height, 24, MAX_HEIGHT)


def _envelope(text: str) -> tuple[str, Any] | None:
    """A page's message ``[kind, data]``, or None for anything else (then it is ignored)."""
    try:
        envelope = json.loads(text)
    except ValueError:
        return None
    if not isinstance(envelope, list) or not envelope or not isinstance(envelope[0], str):
        return None
    return envelope[0], envelope[1] if len(envelope) > 1 else None


async def _dropped(*_: Any) -> None:
    """Where a detached session's output goes."""


def _closer(socket: web.WebSocketResponse | None) -> Any:
    """What the session calls when it ends: close the page's socket, if one is attached."""

    async def close() -> None:
        if socket is not None:
            await socket.close()

    return close


def page_templates() -> Path:
    """A templates folder with textual-serve's page and the focus script added to it."""
    import textual_serve

    stock = Path(textual_serve.__file__).parent / "templates" / "app_index.html"
    page = stock.read_text(encoding="utf-8")
    if "</body>" not in page:  # a textual-serve whose page we do not know: keep it as it is
        return stock.parent
    folder = Path(tempfile.mkdtemp(prefix="rdrkit-serve-"))
    (folder / "app_index.html").write_text(
        page.replace("</body>", FOCUS_SCRIPT + "</body>"), encoding="utf-8"
    )
    return folder


class AttachingServer(Server):
    """textual-serve's server with one session that outlives the page showing it."""

    def __init__(self, command: str, **kwargs: Any) -> None:
        super().__init__(command, templates_path=page_templates(), **kwargs)
        self._service: AppService | None = None
        self._socket: web.WebSocketResponse | None = None

    def _running(self) -> AppService | None:
        service = self._service
        task = None if service is None else service._task
        return service if task is not None and not task.done() else None

    def _attach(self, service: AppService, socket: web.WebSocketResponse | None) -> None:
        self._socket = socket
        service.remote_write_bytes = socket.send_bytes if socket else _dropped
        service.remote_write_str = socket.send_str if socket else _dropped
        service.remote_close = _closer(socket)

    async def handle_websocket(self, request: web.Request) -> web.WebSocketResponse:
        socket = web.WebSocketResponse(heartbeat=15)
        width, height = terminal_size(request.query.get("width"), request.query.get("height"))
        await socket.prepare(request)
        service = self._running()
        if service is None:
            service = AppService(
                self.command,
                write_bytes=socket.send_bytes,
                write_str=socket.send_str,
                close=_closer(socket),
                download_manager=self.download_manager,
                debug=self.debug,
            )
            self._service = service
            self._attach(service, socket)
            await service.start(width, height)
        else:
            previous = self._socket
            self._attach(service, socket)
            if previous is not None:
                await previous.close()  # the other tab lets go of the session
            await socket.send_bytes(_MODES)
            # A size it already has draws nothing: a row more, then the page's own size.
            await service.set_terminal_size(width, height + 1 if height < MAX_HEIGHT else height - 1)
            await asyncio.sleep(0.1)
            await service.set_terminal_size(width, height)
        try:
            await self._process_messages(socket, service)
        except asyncio.CancelledError:
            pass
        finally:
            if self._socket is socket:
                self._attach(service, None)  # detached: the session goes on training
        return socket

    async def _process_messages(self, websocket: web.WebSocketResponse, app_service: AppService) -> None:
        """The page's keys, resizes, pings and focus changes, passed on to the session."""
        async for message in websocket:
            envelope = _envelope(message.data) if message.type == WSMsgType.TEXT else None
            if envelope is None:
                continue
            kind, data = envelope
            if kind == "stdin" and isinstance(data, str):
                await app_service.send_bytes(data.encode("utf-8"))
            elif kind == "resize" and isinstance(data, dict):
                await app_service.set_terminal_size(*terminal_size(data.get("width"), data.get("height")))
            elif kind == "ping":
                await websocket.send_json(["pong", data])
            elif kind == "blur":
                await app_service.blur()
            elif kind == "focus":
                await app_service.focus()

    async def on_shutdown(self, app: web.Application) -> None:
        service = self._running()
        if service is not None:
            await service.stop()
