"""Which rules run and what fails the run: ``[tool.rdrkit.lint]`` and the command line.

The configuration of a file is the ``[tool.rdrkit.lint]`` table of the nearest
``pyproject.toml`` above it that has a ``[tool.rdrkit]`` table (as ruff finds its own).
Keys: ``select``, ``extend-select``, ``ignore`` (lists of codes, code prefixes, names,
categories or ``ALL``), ``fail-level`` (``info``, ``warning``, ``error``) and
``per-file-ignores`` (glob relative to the pyproject -> list). Command-line options override.
Any other key or table under ``[tool.rdrkit]`` (``select`` one level too high, a misspelt
``[tool.rdrkit.lnt]``) is an error, not silently ignored.
"""

from __future__ import annotations

import fnmatch
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.fileio import read_bytes
from rdrkit.lint.finding import SEVERITIES
from rdrkit.lint.rule import Rule
from rdrkit.lint.rules import RULES

__all__ = ["LintConfig", "load_config", "find_config", "check_selectors"]

_KEYS = ("select", "extend-select", "ignore", "fail-level", "per-file-ignores")


@dataclass(frozen=True)
class LintConfig:
    """Rule selection and failure threshold. ``select`` None means the default rule set."""

    select: tuple[str, ...] | None = None
    extend_select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    fail_level: str = "info"
    per_file_ignores: tuple[tuple[str, tuple[str, ...]], ...] = ()
    root: Path | None = field(default=None, compare=False)  # the pyproject's folder
    source: str | None = field(default=None, compare=False)

    def enabled(self, rule: Rule, file: str | None = None) -> bool:
        """Whether ``rule`` runs on ``file``."""
        if self.select is None:
            on = rule.default
        else:
            on = any(rule.selected_by(t) for t in self.select)
        on = on or any(rule.selected_by(t) for t in self.extend_select)
        ignored = list(self.ignore)
        if file is not None and self.per_file_ignores:
            rel = self._relative(file)
            for pattern, tokens in self.per_file_ignores:
                if fnmatch.fnmatch(rel, pattern) or fnmatch.fnmatch(Path(rel).name, pattern):
                    ignored.extend(tokens)
        return on and not any(rule.selected_by(t) for t in ignored)

    def _relative(self, file: str) -> str:
        p = Path(os.path.realpath(file))
        if self.root is not None:
            try:
                return p.relative_to(os.path.realpath(self.root)).as_posix()
            except ValueError:
                pass
        return p.as_posix()

    def fails(self, severity: str) -> bool:
        return SEVERITIES.index(severity) >= SEVERITIES.index(self.fail_level)

    def override(self, **changes: Any) -> LintConfig:
        """This configuration with the command line's options (None: keep)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


def check_selectors(tokens: tuple[str, ...], where: str) -> None:
    """Refuse a selector that names no rule (with did-you-mean)."""
    names = [r.name for r in RULES] + [r.code for r in RULES]
    for t in tokens:
        if not any(r.selected_by(t) for r in RULES):
            hint = did_you_mean(t, names)
            raise RdrValueError(
                f"{where}: unknown rule selector {t!r}"
                + (f"; did you mean {hint!r}?" if hint else "")
                + " (use a code such as RDR104, a prefix such as RDR1, a name, or ALL)"
            )


def _strings(value: object, key: str, where: str) -> tuple[str, ...]:
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise RdrValueError(f"{where}: {key} must be a list of strings, got {value!r}")
    return tuple(value)


#: The tables rdrkit reads under ``[tool.rdrkit]``.
SECTIONS = ("lint",)


def _check_sections(tool: dict[str, Any], path: Path) -> None:
    """Refuse keys of ``[tool.rdrkit]`` that rdrkit would not read (a lint key one level up, a typo)."""
    for key in tool:
        if key in SECTIONS:
            continue
        if key in _KEYS:
            raise RdrValueError(
                f"{path} [tool.rdrkit]: {key!r} is a lint setting: put it under [tool.rdrkit.lint]"
            )
        hint = did_you_mean(key, SECTIONS)
        raise RdrValueError(
            f"{path} [tool.rdrkit]: unknown {'table' if isinstance(tool[key], dict) else 'key'} {key!r}"
            + (f"; did you mean [tool.rdrkit.{hint}]?" if hint else "")
            + f" (rdrkit reads: {', '.join(f'[tool.rdrkit.{t}]' for t in SECTIONS)})"
        )


def load_config(path: Path) -> LintConfig | None:
    """The lint configuration in ``path`` (a pyproject.toml); None when it has no ``[tool.rdrkit]``."""
    import tomllib

    from rdrkit import tomltext

    try:
        data = tomltext.loads(read_bytes(path).decode("utf-8"))
    except UnicodeDecodeError:
        raise RdrValueError(f"{path}: not UTF-8 text (save it as UTF-8)") from None
    except tomllib.TOMLDecodeError as exc:
        raise RdrValueError(f"{path}: not valid TOML: {exc}") from None
    tool = data.get("tool", {})
    if not isinstance(tool, dict):
        raise RdrValueError(f"{path}: [tool] must be a table")
    tool = tool.get("rdrkit")
    if tool is None:
        return None
    if not isinstance(tool, dict):
        raise RdrValueError(f"{path}: [tool.rdrkit] must be a table")
    _check_sections(tool, path)
    table = tool.get("lint", {})
    where = f"{path} [tool.rdrkit.lint]"
    if not isinstance(table, dict):
        raise RdrValueError(f"{where}: must be a table")
    for key in table:
        if key not in _KEYS:
            hint = did_you_mean(key, _KEYS)
            raise RdrValueError(
                f"{where}: unknown key {key!r}"
                + (f"; did you mean {hint!r}?" if hint else "")
                + f" (known: {', '.join(_KEYS)})"
            )
    cfg = LintConfig(root=path.parent, source=str(path))
    if "select" in table:
        cfg = replace(cfg, select=_strings(table["select"], "select", where))
    if "extend-select" in table:
        cfg = replace(cfg, extend_select=_strings(table["extend-select"], "extend-select", where))
    if "ignore" in table:
        cfg = replace(cfg, ignore=_strings(table["ignore"], "ignore", where))
    if "fail-level" in table:
        level = table["fail-level"]
        if level not in SEVERITIES:
            raise RdrValueError(f"{where}: fail-level must be one of {', '.join(SEVERITIES)}, got {level!r}")
        cfg = replace(cfg, fail_level=level)
    if "per-file-ignores" in table:
        pfi = table["per-file-ignores"]
        if not isinstance(pfi, dict):
            raise RdrValueError(f"{where}: per-file-ignores must be a table of glob = [selectors]")
        cfg = replace(
            cfg,
            per_file_ignores=tuple((g, _strings(v, f"per-file-ignores.{g}", where)) for g, v in pfi.items()),
        )
    for tokens in (cfg.select or (), cfg.extend_select, cfg.ignore, *(t for _, t in cfg.per_file_ignores)):
        check_selectors(tuple(tokens), where)
    return cfg


_CACHE: dict[tuple[Path, int, int], LintConfig | None] = {}


def find_config(file: str) -> LintConfig:
    """The configuration for ``file``: the nearest pyproject.toml with ``[tool.rdrkit]`` above it."""
    # os.path.realpath, not Path.resolve: a symbolic-link loop is the reader's error to report, not ours
    start = Path(os.path.realpath(file)).parent if file not in ("-", "<stdin>") else Path.cwd()
    for folder in (start, *start.parents):
        candidate = folder / "pyproject.toml"
        try:
            st = candidate.stat()
        except OSError:
            continue
        key = (candidate, st.st_mtime_ns, st.st_size)  # re-read a file that changed
        if key not in _CACHE:
            _CACHE[key] = load_config(candidate)
        found = _CACHE[key]
        if found is not None:
            return found
    return LintConfig()
