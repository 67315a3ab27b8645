"""How rdrkit compiles with numba: ``compiled``, for the kernel and the functions it calls.

Cached beside the module (``cache=True``: only the first process compiles), inlined into
its callers (numba's own inlining), and without numba's reference counting (``_nrt=False``,
numba's flag). Measured (numba 0.68, this 2-core machine under load): with reference
counting, every array a compiled function hands to another costs an atomic increment and
decrement, about 20-30 ns per array, so a phase that takes a record of fourteen arrays cost
~400 ns a call and the kernel ~1.4 us a step; without it a record costs nothing to pass.
Nothing compiled this way allocates (scratch arrays come from Python), which is what
turning reference counting off requires.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba as nb

__all__ = ["compiled", "entry_point"]


def compiled(fn: Callable[..., Any]) -> Any:
    """``fn`` compiled by numba as the module docstring says."""
    options: dict[str, Any] = {"cache": True, "_nrt": False, "inline": "always"}
    return nb.njit(**options)(fn)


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
