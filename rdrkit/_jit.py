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

__all__ = ["compiled"]


def compiled(fn: Callable[..., Any]) -> Any:
    """``fn`` compiled by numba as the module docstring says."""
    options: dict[str, Any] = {"cache": True, "_nrt": False, "inline": "always"}
    return nb.njit(**options)(fn)
