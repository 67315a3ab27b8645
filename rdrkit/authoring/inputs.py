"""Reading the authoring commands' inputs: regular files, standard input, and shell pipes.

``rdrkit diff OLD <(rdrkit fmt - < OLD)`` hands ``diff`` a process substitution, a pipe
under ``/dev/fd``: ``rdrkit.fileio.read_bytes(path, pipes=True)`` reads it, within the size
limit, because the shell that opened it started its writer. A named FIFO is refused like any
file that is not regular (one nobody writes would read as an empty knowledge base).
"""

from __future__ import annotations

from rdrkit.fileio import read_bytes

__all__ = ["read_input"]


def read_input(path: str) -> bytes:
    """The bytes of ``path`` (``-``: standard input; a ``/dev/fd/N`` pipe too); OSError otherwise."""
    return read_bytes(path, pipes=True)
