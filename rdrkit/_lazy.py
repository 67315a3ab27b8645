"""Lazy exports for package ``__init__`` modules, so importing a package stays cheap."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str,
    namespace: dict[str, Any],
    names: Mapping[str, str],
    computed: Mapping[str, Callable[[], Any]] | None = None,
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module ``__getattr__`` and ``__dir__`` that import ``names[attr]`` on first use.

    ``names`` maps an exported name to the module that defines it; ``computed`` maps a name to
    a function that makes its value (``__version__``). Values are cached in ``namespace`` (the
    package's globals) so each is looked up once. ``dir()`` shows the public names only: those
    in ``__all__`` and the module's own dunders, not its private helpers or imports.
    """
    made = dict(computed or {})

    def __getattr__(name: str) -> Any:
        if name in made:
            value = made[name]()
        elif name in names:
            value = getattr(importlib.import_module(names[name]), name)
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        dunders = {k for k in namespace if k.startswith("__") and k.endswith("__")}
        return sorted(dunders | set(namespace.get("__all__", ())))

    return __getattr__, __dir__
