"""The codebase's habit for silencing mypy: every ``# type: ignore`` names its code and says why."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# a comment that silences mypy (not one that speaks of it, as this file's do) ...
_IGNORE = re.compile(r"#\s*type:\s*ignore(?![`\\])")
# ... and how it must read: its codes, then two spaces, ``#`` and the reason
_GOOD = re.compile(r"# type: ignore\[[a-z-]+(, [a-z-]+)*\]  # \S")


def test_every_type_ignore_has_an_error_code_and_a_reason():
    bad = []
    for folder in ("rdrkit", "tests", "fuzz", "benchmarks"):
        for path in sorted((ROOT / folder).rglob("*.py")):
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                if _IGNORE.search(line) and not _GOOD.search(line):
                    bad.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not bad, "\n".join(bad)
