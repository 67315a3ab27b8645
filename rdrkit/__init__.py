"""rdrkit: ripple-down rule knowledge bases for interactive reinforcement learning.

The public API is small and loaded lazily, so that ``import rdrkit`` (and the ``check`` and
``lint`` commands) stays fast and imports neither numpy nor gymnasium nor textual.

Importing rdrkit registers its environments (``rdrkit/MountainCar-v0``,
``rdrkit/SelfDrivingCar-v0``) with gymnasium: at once if gymnasium is already imported,
otherwise the moment it is.
"""

from __future__ import annotations

import sys as _sys
from contextlib import suppress as _suppress
from typing import Any as _Any

from rdrkit._lazy import lazy_exports as _lazy_exports

__all__ = [
    "__version__",
    # model
    "Case",
    "Header",
    "FeatureSpec",
    "ConclusionSpec",
    "Provenance",
    "Node",
    "KnowledgeBase",
    # engine
    "classify",
    "add_rule",
    "classify_all",
    "difference",
    "Classification",
    # syntax
    "parse",
    "parse_file",
    "parse_condition",
    "format_kb",
    # authoring
    "Expert",
    "RulePolicy",
    # errors
    "RdrkitError",
    "RdrSyntaxError",
]


def _version() -> str:
    """The installed distribution's version (pyproject.toml's), "0+unknown" outside an install."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rdrkit")
    except PackageNotFoundError:
        return "0+unknown"


_LAZY = {
    "Case": "rdrkit.kb",
    "Header": "rdrkit.kb",
    "FeatureSpec": "rdrkit.kb",
    "ConclusionSpec": "rdrkit.kb",
    "Provenance": "rdrkit.kb",
    "Node": "rdrkit.kb",
    "KnowledgeBase": "rdrkit.kb",
    "classify": "rdrkit.engine",
    "add_rule": "rdrkit.engine",
    "classify_all": "rdrkit.multiple",
    "difference": "rdrkit.engine",
    "Classification": "rdrkit.engine",
    "parse": "rdrkit.syntax",
    "parse_file": "rdrkit.syntax",
    "parse_condition": "rdrkit.syntax",
    "format_kb": "rdrkit.syntax",
    "Expert": "rdrkit.authoring.expert",
    "RulePolicy": "rdrkit.policy",
    "RdrkitError": "rdrkit.errors",
    "RdrSyntaxError": "rdrkit.errors",
}


__getattr__, __dir__ = _lazy_exports("rdrkit", globals(), _LAZY, {"__version__": _version})


def _register_envs() -> None:
    from rdrkit.envs import register_envs

    register_envs()


class _RegisterWhenGymnasiumLoads:
    """A meta-path finder that registers rdrkit's environments right after gymnasium loads.

    Registering eagerly would import gymnasium (about 0.1 s, and numpy) on every
    ``rdrkit check``; registering lazily keeps ``gymnasium.make("rdrkit/...")`` working after
    ``import rdrkit``, in whichever order the two are imported.
    """

    def find_spec(self, fullname: str, path: _Any = None, target: _Any = None) -> _Any:
        if fullname != "gymnasium":
            return None
        _sys.meta_path.remove(self)
        from importlib.util import find_spec

        spec = find_spec(fullname)
        if spec is None or spec.loader is None:
            return spec
        loader = spec.loader
        original_exec = loader.exec_module

        def exec_module(module: _Any) -> None:
            original_exec(module)
            with _suppress(ImportError):  # rdrkit.envs not importable (a partial install)
                _register_envs()

        loader.exec_module = exec_module  # type: ignore[method-assign]  # wrapping the loader's exec_module is the point
        return spec


if "gymnasium" in _sys.modules:
    with _suppress(ImportError):
        _register_envs()
elif not any(isinstance(f, _RegisterWhenGymnasiumLoads) for f in _sys.meta_path):
    _sys.meta_path.insert(0, _RegisterWhenGymnasiumLoads())
