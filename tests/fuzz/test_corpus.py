"""The fuzz campaign's guarantees, replayed: its minimised failures, and a small campaign per target.

``tests/fuzz/corpus/TARGET-<hash>.bin`` are inputs that once broke a guarantee
(``fuzz/campaign.py`` minimised and wrote them); each must now pass its target. The small
campaign runs every target on seeded random inputs (a few hundred each; the full campaign's
counts are in docs/reliability.md).
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from fuzz.targets import FIX_RULES, TARGETS, kb_text, stats

CORPUS = Path(__file__).resolve().parent / "corpus"
FOUND = sorted(CORPUS.glob("*.bin"))


def _target(path: Path):
    name = next(t for t in sorted(TARGETS, key=len, reverse=True) if path.name.startswith(t + "-"))
    return TARGETS[name]


@pytest.mark.parametrize("path", FOUND, ids=[p.stem for p in FOUND])
def test_a_minimised_failure_holds_now(path):
    _target(path)(path.read_bytes())


SMALL = {
    "parse": 300,
    "case": 300,
    "lint": 60,
    "fmt": 60,
    "fix": 60,
    "store": 40,
    **{f"fix-{n}": 60 for n in FIX_RULES},
}


@pytest.mark.parametrize("name", list(TARGETS))
def test_a_small_campaign(name):
    rnd = random.Random(name)
    before = stats.get(name, 0)
    for _ in range(SMALL[name]):
        TARGETS[name](rnd.randbytes(rnd.randrange(1, 64)))
    if name.startswith("fix") or name in ("lint", "fmt", "store"):
        assert stats.get(name, 0) > before, f"{name}: no input exercised the guarantee"


def test_the_generator_is_deterministic_and_mostly_valid():
    from rdrkit.errors import RdrkitError
    from rdrkit.syntax import parse

    rnd = random.Random(7)
    inputs = [rnd.randbytes(40) for _ in range(100)]
    assert [kb_text(d) for d in inputs] == [kb_text(d) for d in inputs]
    valid = 0
    for d in inputs:
        try:
            parse(kb_text(d))
            valid += 1
        except RdrkitError:
            pass
    assert valid >= 60


def test_the_fix_target_tries_every_fix_kind_on_one_input():
    # Tab-indented, with a misspelt feature and a non-canonical colon: three kinds fire at once.
    text = "@feature velocity number\nIF velocty > 0 : GO LEFT\n\tIF velocity>0.01:GO RIGHT\n"
    before = {k: stats.get(k, 0) for k in ("fix", *(f"fix-{n}" for n in FIX_RULES))}
    TARGETS["fix"](b"\xff" + text.encode())
    grown = {k for k, v in before.items() if stats.get(k, 0) > v}
    assert {"fix", "fix-tab-indentation", "fix-unknown-feature", "fix-non-canonical-format"} <= grown
    assert "fix-type-mismatch" not in grown
