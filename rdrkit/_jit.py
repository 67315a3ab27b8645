"""How rdrkit compiles with numba: ``compiled``, for the kernel and the functions it calls.

Cached beside the module (``cache=True``: only the first process compiles), inlined into
its callers (numba's own inlining), and without numba's reference counting (``_nrt=False``,
numba's flag). Measured (numba 0.68, this 2-core machine under load): with reference
counting, every array a compiled function hands to another costs an atomic increment and
decrement, about 20-30 ns per array, so a phase that takes a record of fourteen arrays cost
~400 ns a call and the kernel ~1.4 us a step; without it a record costs nothing to pass.
Nothing compiled this way allocates (scratch arrays come from Python), which is what
turning reference counting off requires.

numba checks a cached function against its own file only, not against the files of the
functions it inlined: after a change to ``kernel_users.py`` alone, ``kernel.run`` kept running
the code compiled before it. So every cache folder a ``compiled`` function uses carries a stamp,
a digest of numba's version and of the sources compiled code is built from (``_SOURCES``), and
a folder whose stamp differs has its cache files removed before anything is loaded from it.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable
from contextlib import suppress
from pathlib import Path
from typing import Any

import numba as nb

__all__ = ["compiled", "entry_point", "forget_stale", "sources_digest"]


_PACKAGE = Path(__file__).resolve().parent
# What compiled code is built from: these folders' modules (numba inlines across them) and this one.
_SOURCES = ("_jit.py", "agents", "classifier", "envs")
STAMP = "rdrkit-sources.sha256"


def sources_digest(root: Path = _PACKAGE, parts: tuple[str, ...] = _SOURCES) -> str:
    """A digest of numba's version and of the ``.py`` files of ``parts`` (files or folders) under ``root``."""
    digest = hashlib.sha256(f"numba {nb.__version__}".encode())
    for part in parts:
        path = root / part
        for source in sorted(path.glob("*.py")) if path.is_dir() else [path]:
            digest.update(source.relative_to(root).as_posix().encode() + b"\0")
            digest.update(source.read_bytes() + b"\0")
    return digest.hexdigest()


def forget_stale(folder: Path, digest: str) -> int:
    """Remove numba's cache files (``*.nbi``, ``*.nbc``) in ``folder`` unless its stamp reads
    ``digest``, then stamp it; the number of files removed. A folder rdrkit cannot write (numba
    then caches elsewhere) is left as it is."""
    stamp = folder / STAMP
    with suppress(OSError):
        if stamp.read_text(encoding="ascii") == digest:
            return 0
    removed = 0
    for cached in [*folder.glob("*.nbi"), *folder.glob("*.nbc")]:
        with suppress(OSError):
            cached.unlink()
            removed += 1
    with suppress(OSError):
        folder.mkdir(parents=True, exist_ok=True)
        written = folder / f"{STAMP}.{os.getpid()}"
        written.write_text(digest, encoding="ascii")
        os.replace(written, stamp)  # whole or not at all: another process may be reading it
    return removed


@functools.cache
def _checked(folder: str) -> None:
    """Once per cache folder and process, before numba loads anything from it."""
    forget_stale(Path(folder), _digest())


@functools.cache
def _digest() -> str:
    return sources_digest()


def compiled(fn: Callable[..., Any]) -> Any:
    """``fn`` compiled by numba as the module docstring says."""
    options: dict[str, Any] = {"cache": True, "_nrt": False, "inline": "always"}
    dispatcher = nb.njit(**options)(fn)
    folder = getattr(getattr(dispatcher, "_cache", None), "_cache_path", None)
    if isinstance(folder, str):
        _checked(folder)
    return dispatcher


def entry_point(fn: Any, args: tuple[Any, ...]) -> Callable[..., Any]:
    """The compiled code of ``fn`` (a ``compiled`` function) for the types of ``args``, loaded
    (or compiled) now, to be called directly with arguments of those types.

    Called through its dispatcher, a compiled function first works out its arguments' types,
    every call: for the kernel's records (some sixty arrays) ~80 us a call, against ~14 us
    through the entry point, which only unboxes them (numba 0.68, measured on this machine;
    the car's batches call the kernel once a run and once a rule handed over). The code run
    is the same either way.
    """
    return fn.compile(tuple(fn.typeof_pyval(a) for a in args))
