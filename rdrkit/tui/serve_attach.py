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
"""

from __future__ import annotations

import asyncio
import tempfile
from pathlib import Path
from typing import Any

from aiohttp import web
from textual_serve.app_service import AppService
from textual_serve.server import Server, to_int

__all__ = ["AttachingServer", "FOCUS_SCRIPT"]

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
        width = to_int(request.query.get("width", "80"), 80)
        height = to_int(request.query.get("height", "24"), 24)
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
            await service.set_terminal_size(width, height + 1)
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

    async def on_shutdown(self, app: web.Application) -> None:
        service = self._running()
        if service is not None:
            await service.stop()
