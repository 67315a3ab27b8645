"""Reading the authoring commands' inputs: regular files, standard input, and pipes.

``rdrkit diff OLD <(rdrkit fmt - < OLD)`` hands ``diff`` a process substitution, a pipe
under ``/dev/fd``; ``rdrkit.fileio.read_bytes`` reads regular files only (a FIFO nobody
writes would block, a device may never end). A pipe that is an argument of ``diff`` or
``test`` has a writer (the shell started it), so it is read here, within the same size limit.
"""

from __future__ import annotations

import os
import stat

from rdrkit.fileio import InputRefused, max_input_bytes, read_bytes

__all__ = ["read_input"]


def read_input(path: str) -> bytes:
    """The bytes of ``path`` (``-``: standard input; a pipe is read too); OSError otherwise."""
    try:
        return read_bytes(path)
    except InputRefused:
        if path == "-" or not stat.S_ISFIFO(os.stat(path).st_mode):
            raise
    limit = max_input_bytes()
    # O_NONBLOCK: a named FIFO nobody writes must not block the open; once open, a read of a
    # FIFO without a writer is end of file at once, and a pipe's writer is waited for.
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    os.set_blocking(fd, True)
    with os.fdopen(fd, "rb") as f:
        data = f.read() if limit is None else f.read(limit + 1)
    if limit is not None and len(data) > limit:
        raise InputRefused(
            f"{path}: larger than the input limit of {limit} bytes "
            "(set RDRKIT_MAX_INPUT_BYTES to raise it, 0 for no limit)"
        )
    return data
