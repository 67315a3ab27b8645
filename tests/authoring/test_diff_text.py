"""rdrkit diff's region text says nothing twice, and still means the region.

Walking down a tree repeats itself: ``x >= 6 AND y <= 7 AND (x <= 5 OR y >= 2)`` (an OR the
bounds already decide), ``x <= 5 AND (y > 9 OR x > 4) AND (y > 8 OR x > 3)`` (an OR another
implies). The texts are checked by evaluation on a grid of cases against both trees, and
each part of a text against the others with the exact reasoning.
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

import pytest

from rdrkit.authoring.semdiff import domain_for, semantic_diff
from rdrkit.conditions import And, evaluate
from rdrkit.engine import classify
from rdrkit.kb import Case
from rdrkit.lint.reasoning import implies
from rdrkit.syntax import parse, parse_condition
from tests.random_trees import FEATURES, scrdr_kb

ROOT = Path(__file__).resolve().parents[2]

HEAD = """@feature x number [0, 10]
@feature y number [0, 10]
@conclusion A
@conclusion B
@conclusion C

"""
OLD = (
    HEAD
    + """IF TRUE: A
    IF x > 5 AND y < 2: C
        NO TRUE NODE
        IF x > 5: B
            IF y > 7 OR x < 6: A
            IF x > 3 OR y > 8: C
                IF x > 4 OR y > 9: B
"""
)
NEW = HEAD + "IF TRUE: A\n"


def test_the_paths_of_a_false_chain_read_without_repeats():
    regions = [c.region for c in semantic_diff(parse(OLD), parse(NEW))]
    assert regions == [
        "x > 5 AND y < 2",
        # was: x >= 6 AND y <= 7 AND (x <= 5 OR y >= 2)
        "x >= 6 AND y >= 2 AND y <= 7",
        # was: ... AND (x <= 5 OR y >= 2)
        "x <= 4 AND y <= 9 AND (y > 8 OR x > 3)",
        # was: x <= 5 AND (y > 9 OR x > 4) AND (y > 8 OR x > 3) AND (x <= 5 OR y >= 2)
        "x <= 5 AND (y > 9 OR x > 4)",
    ]


def test_the_text_is_the_same_in_every_process(tmp_path):
    (tmp_path / "old.rdr").write_text(OLD)
    (tmp_path / "new.rdr").write_text(NEW)
    outs = {
        subprocess.run(
            [sys.executable, "-m", "rdrkit", "diff", "old.rdr", "new.rdr"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            env={"PYTHONHASHSEED": seed, "PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"},
        ).stdout
        for seed in ("1", "2", "3")
    }
    assert len(outs) == 1 and "x >= 6 AND y >= 2 AND y <= 7" in outs.pop()


_GRID = [i / 20 for i in range(21)]  # the trees' thresholds (tenths) and the points between


def _line(kb, case):
    node = classify(kb, case).classification_node
    return None if node is None else node.line


@pytest.mark.parametrize("seed", range(8))
def test_each_region_holds_exactly_where_its_two_rules_conclude_and_no_part_is_implied(seed):
    old, new = scrdr_kb(2 * seed, 10), scrdr_kb(2 * seed + 1, 10)
    old, new = parse(_text(old)), parse(_text(new))  # lines, as a file has them
    changes = semantic_diff(old, new)
    conditions = [parse_condition(c.region) for c in changes]
    for values in itertools.product(_GRID, repeat=len(FEATURES)):
        case = Case.of(dict(zip(FEATURES, values, strict=True)))
        lines = (_line(old, case), _line(new, case))
        holding = [c for c, cond in zip(changes, conditions, strict=True) if evaluate(cond, case)]
        assert [(c.old_line, c.new_line) for c in holding] in ([], [lines]), (case, holding)
        if not holding:  # outside every region the two trees advise alike
            assert _advice(old, case) == _advice(new, case), case
    domain = domain_for((), old, new)
    for change, cond in zip(changes, conditions, strict=True):
        parts = cond.operands if isinstance(cond, And) else (cond,)
        for i, part in enumerate(parts):
            others = [(p, True) for j, p in enumerate(parts) if j != i]
            assert not implies(parse_condition("TRUE"), part, others, domain), (change.region, i)


def _advice(kb, case):
    c = classify(kb, case).conclusion
    return None if c is None or c == kb.no_advice else c


def _text(kb):
    from rdrkit.syntax import format_kb

    return format_kb(kb)
