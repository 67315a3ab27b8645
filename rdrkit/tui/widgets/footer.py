"""The key footer every screen of the session shows: Textual's, without its leak.

Textual's ``Footer`` rebuilds its keys whenever the bindings change (each screen shown or
closed, each focus move), and every key it builds watches the footer's ``compact`` setting.
The footer keeps that watch, and through it the key and its styles and caches, until
``compact`` changes, which in this app it never does: about 15 keys, some 3,000 objects,
stayed alive per screen shown, and each full garbage collection (which a key then waits
for) took longer as a session went on (33 ms after 40 help screens, 72 ms after 80).
This footer drops the watches of keys that are gone before it builds new ones.

And each widget's style cache is kept by a cache of Textual's own (1,024 entries, keyed by
the style cache) after the widget is gone: with the footer's keys rebuilt per screen, that
held another 1,900 objects per screen shown, until 1,024 of them were kept. The footer
empties that cache when it rebuilds its keys; it costs a few recomputed colours.
"""

from __future__ import annotations

from textual._styles_cache import StylesCache
from textual.app import ComposeResult
from textual.widgets import Footer as TextualFooter

__all__ = ["Footer"]


class Footer(TextualFooter):
    """``textual.widgets.Footer``, letting the keys it replaced go."""

    def compose(self) -> ComposeResult:
        # The watch list is stored on the footer under this name (not name-mangled: Textual
        # sets it with setattr). Textual prunes it of closing nodes, but only when the watched
        # value changes. Here, before the new keys exist, every key that watches is an old one:
        # removed from the screen, if not always closed yet.
        watchers = getattr(self, "__watchers", {})
        for entries in watchers.values():
            entries[:] = [(node, call) for node, call in entries if node.is_attached and not node._closing]
        StylesCache.get_inner_outer.cache_clear()
        yield from super().compose()
