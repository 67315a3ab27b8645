"""``.ci/unimported.py``, the CI check that fails on a module of rdrkit that nothing imports."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _check():
    spec = importlib.util.spec_from_file_location("unimported", ROOT / ".ci" / "unimported.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.unimported


def test_every_module_of_the_tree_is_imported_by_something() -> None:
    assert _check()(ROOT) == []


def test_a_module_nothing_imports_is_named(tmp_path: Path) -> None:
    unimported = _check()
    shutil.copytree(ROOT / "rdrkit", tmp_path / "rdrkit", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    (tmp_path / "rdrkit" / "agents" / "left_behind.py").write_text('"""Nothing imports me."""\n')
    (tmp_path / "rdrkit" / "agents" / "named.py").write_text('"""A lazy table names me."""\n')
    (tmp_path / "rdrkit" / "agents" / "user.py").write_text('TABLE = {"x": "rdrkit.agents.named"}\n')
    # user.py itself is imported by nothing either, and the tests, benchmarks, fuzz of tmp_path are empty
    dead = unimported(tmp_path)
    assert "rdrkit.agents.left_behind" in dead and "rdrkit.agents.user" in dead
    assert "rdrkit.agents.named" not in dead  # named as a string: a lazy export
    assert "rdrkit.cli" not in dead  # the console script in pyproject.toml
