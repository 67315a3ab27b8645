"""docs/architecture.md's layout table is the package's layout: every package and top-level
module of rdrkit/ is in it, and every path it names exists. And TEAM.md's rule that no function
in rdrkit/agents/ runs over 80 lines."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "architecture.md"


def _layout_paths() -> set[str]:
    """The ``rdrkit/...`` paths of the first column of the "Layout and ownership" table."""
    text = DOC.read_text(encoding="utf-8")
    section = text[text.index("## Layout and ownership") :]
    section = section[: section.index("\n## ", 1)]
    paths = set()
    for line in section.splitlines():
        if line.startswith("| `"):
            first = line.split("|")[1]
            paths.update(p for p in re.findall(r"`([^`]+)`", first) if p.startswith("rdrkit/"))
    return paths


def _normalised(path: str) -> str:
    """``rdrkit/commands/<name>.py`` names the package ``rdrkit/commands/``."""
    return path.split("<")[0] if "<" in path else path


def test_every_package_and_top_level_module_is_in_the_layout_table() -> None:
    named = {_normalised(p) for p in _layout_paths()}
    package = ROOT / "rdrkit"
    packages = {f"rdrkit/{d.name}/" for d in package.iterdir() if (d / "__init__.py").is_file()}
    modules = {f"rdrkit/{f.name}" for f in package.glob("*.py") if f.name != "__init__.py"}
    assert packages - named == set(), "packages missing from docs/architecture.md's layout table"
    assert modules - named == set(), "modules missing from docs/architecture.md's layout table"


def test_every_path_the_layout_table_names_exists() -> None:
    paths = {_normalised(p) for p in _layout_paths()}
    assert paths, "the layout table names no paths: has its heading changed?"
    missing = sorted(p for p in paths if not (ROOT / p).exists())
    assert missing == [], f"docs/architecture.md names paths that do not exist: {missing}"
    for p in paths:  # a directory is written with its slash, a module without
        assert (ROOT / p).is_dir() == p.endswith("/"), p


def test_no_function_in_agents_is_over_80_lines() -> None:
    import ast

    long = []
    for path in sorted((ROOT / "rdrkit" / "agents").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                first = min([d.lineno for d in node.decorator_list], default=node.lineno)
                assert node.end_lineno is not None
                if node.end_lineno - first + 1 > 80:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name}")
    assert long == [], f"functions over 80 lines (TEAM.md): {long}"
