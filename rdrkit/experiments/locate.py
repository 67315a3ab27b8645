"""Where in a TOML text a table or key was written: tomllib parses without positions.

Config errors must say ``FILE:LINE:COL``, so the config checker asks a ``Locator`` built
from the same text. It reads table headers and ``key =`` lines, which is all a config uses;
a key it cannot place is reported at its table's header, or at line 1.
"""

from __future__ import annotations

import re

from rdrkit.errors import SourceLocation

__all__ = ["Locator", "decode_error_location"]


def decode_error_location(exc: Exception, source: str) -> tuple[SourceLocation, str]:
    """Where a ``tomllib.TOMLDecodeError`` happened (its message ends "(at line L, column C)")."""
    message = str(exc)
    found = re.search(r"\(at line (\d+), column (\d+)\)", message)
    if found is None:
        return SourceLocation(source, 1, 1), f"not valid TOML: {message}"
    message = message[: found.start()].strip()
    line, column = int(found.group(1)), int(found.group(2))
    return SourceLocation(source, line, column), f"not valid TOML: {message}"


class Locator:
    """Finds the line and column where a table or key was written (tomllib keeps no positions)."""

    _HEADER = re.compile(r"^\s*\[\[?\s*(?P<path>[^\]]+?)\s*\]\]?\s*(#.*)?$")
    _KEY = re.compile(r"""^(?P<indent>\s*)(?P<key>"[^"]*"|'[^']*'|[A-Za-z0-9_.\-]+)\s*=""")

    def __init__(self, text: str) -> None:
        self.places: dict[tuple[str, ...], tuple[int, int]] = {}
        table: tuple[str, ...] = ()
        for number, line in enumerate(text.splitlines(), start=1):
            header = self._HEADER.match(line)
            if header:
                table = self._split(header.group("path"))
                self.places.setdefault(table, (number, line.index("[") + 1))
                continue
            key = self._KEY.match(line)
            if key:
                where = (number, len(key.group("indent")) + 1)
                self.places.setdefault(table + self._split(key.group("key")), where)

    @staticmethod
    def _split(dotted: str) -> tuple[str, ...]:
        parts = re.findall(r'"[^"]*"|\'[^\']*\'|[^.\s]+', dotted)
        return tuple(p.strip("\"'") for p in parts)

    def find(self, source: str, *path: str) -> SourceLocation:
        """The place of ``path``, or of its nearest written parent, or line 1."""
        for end in range(len(path), 0, -1):
            if path[:end] in self.places:
                line, column = self.places[path[:end]]
                return SourceLocation(source, line, column)
        return SourceLocation(source, 1, 1)
