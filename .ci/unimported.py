"""Fail (exit 1) when a module of rdrkit is imported by nothing: dead code, or a file left behind.

A module counts as imported when another module of the package, or a test, benchmark or
fuzz target, imports it (``import``,
``from ... import``, relative or absolute, a submodule named by ``from pkg import name``),
when the package names it as a string (a lazy-export table's ``"rdrkit.x.y"``, a gymnasium
entry point ``"rdrkit.x.y:Class"``), when a package that builds import names at run time
(``f"rdrkit.commands.{name}"``) names its short name as a string, or when ``pyproject.toml``
names it (the console script). Package ``__init__`` and ``__main__`` modules count as used.

    python .ci/unimported.py        # prints each unimported module; exit 1 if any
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def references(path: Path, name: str, modules: set[str]) -> tuple[set[str], set[str], set[str]]:
    """(modules it imports, string literals it holds, packages it builds import names in)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    imported: set[str] = set()
    strings: set[str] = set()
    dynamic: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            imported.add(base)
            imported.update(f"{base}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            strings.add(node.value.split(":")[0])
        elif isinstance(node, ast.JoinedStr):
            head = node.values[0] if node.values else None
            if isinstance(head, ast.Constant) and str(head.value).startswith("rdrkit."):
                dynamic.add(str(head.value).rstrip("."))
    return imported & modules, strings, dynamic


#: Where importers live besides the package itself.
ELSEWHERE = ("tests", "benchmarks", "fuzz")


def unimported(root: Path = ROOT) -> list[str]:
    """The modules of ``root``'s ``rdrkit`` package that nothing imports, sorted."""
    files = {module_name(p, root): p for p in (root / "rdrkit").rglob("*.py")}
    modules = set(files)
    used: set[str] = {m for m, p in files.items() if p.name in ("__init__.py", "__main__.py")}
    strings: set[str] = set()
    dynamic: set[str] = set()
    others = {module_name(p, root): p for d in ELSEWHERE for p in (root / d).rglob("*.py")}
    for name, path in {**files, **others}.items():
        imported, held, built = references(path, name, modules)
        used |= imported - {name}
        strings |= held
        dynamic |= built
    used |= modules & strings
    used |= {m for m in modules if m.rpartition(".")[0] in dynamic and m.rpartition(".")[2] in strings}
    pyproject = (root / "pyproject.toml").read_text(encoding="utf-8")
    used |= {m for m in modules if f'"{m}:' in pyproject}
    return sorted(modules - used)


def main() -> int:
    dead = unimported()
    for name in dead:
        print(f"{files_path(name)}: module {name} is imported by nothing (remove it, or import it)")
    return 1 if dead else 0


def files_path(name: str) -> str:
    path = ROOT / Path(*name.split("."))
    return str((path / "__init__.py" if path.is_dir() else path.with_suffix(".py")).relative_to(ROOT))


if __name__ == "__main__":
    sys.exit(main())
