"""Which modules an environment id may import: only those the user names on the command line.

An id ``module:Id`` asks gymnasium to import ``module`` (an env of one's own that registers
itself when imported, docs/environments.md). Importing runs the module's code, and rules are
data: an ``@env`` line of a rule file, an experiment or sweep config, or a message must never
make code run. So ``module`` is imported only when

- the user named that id on the command line (``--env module:Id``; ``rdrkit.cli`` calls
  ``name_on_command_line`` for it), or
- it is imported already (a Python program imported it itself: nothing new runs).

Every other ``module:Id`` is refused with ``RdrValueError`` before gymnasium sees it
(``import_for``), wherever the id came from. A plain id (``CartPole-v1``, ``rdrkit/...``)
imports nothing and resolves only among the ids gymnasium and rdrkit have registered.
"""

from __future__ import annotations

import sys

from rdrkit.errors import RdrValueError

__all__ = ["name_on_command_line", "import_for", "split_module"]

_NAMED: set[str] = set()


def split_module(env_id: str) -> tuple[str | None, str]:
    """``("module", "Id")`` for ``module:Id``; ``(None, env_id)`` for a plain id."""
    if ":" not in env_id:
        return None, env_id
    module, bare = env_id.split(":", 1)
    if not module or not all(part.isidentifier() for part in module.split(".")):
        raise RdrValueError(f"{module!r} is not a module name (in {env_id}): write module:EnvId")
    return module, bare


def name_on_command_line(env_id: str | None) -> None:
    """The user gave ``env_id`` on the command line: its module may be imported."""
    if env_id and ":" in env_id:
        module = env_id.split(":", 1)[0]
        if module:
            _NAMED.add(module)


def import_for(env_id: str) -> str:
    """Import the module of ``module:Id`` when allowed (see the module docstring); the bare id."""
    module, bare = split_module(env_id)
    if module is None or module in sys.modules:
        return bare
    if module not in _NAMED:
        raise RdrValueError(
            f"{env_id}: rdrkit imports the module {module!r} only when you name it on the command "
            f"line (--env {env_id}), as importing runs its code; a rule file or config naming it "
            "is not enough (docs/language.md, @env)"
        )
    import importlib

    try:
        importlib.import_module(module)
    except ImportError as exc:
        raise RdrValueError(f"cannot import {module!r} (for {bare!r}): {exc}") from None
    return bare
