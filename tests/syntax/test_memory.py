"""Parsing costs memory linear in the input with a small constant, whatever the input's shape.

Measured with tracemalloc (allocations, not time, so the figure is the same on any machine):
a run of blank or comment lines once cost 430-800 bytes per input byte, from the regular
expression engine's backtracking record of a repeated group and a Python int per line, and
a line of a hundred thousand "(" or NOT cost 90-150, the parser holding each until the
innermost part was read (now refused once 400 are open), and a line of ``x<1 AND x<1 ...`` or
``(a)OR(a)...`` 68-81, from a place (``Span``) of four int fields for every operand (now one
packed number).
"""

import contextlib
import tracemalloc

import pytest

from rdrkit.errors import RdrkitError
from rdrkit.syntax import parse

N = 20_000  # bytes per input: big enough that per-line costs dominate, small enough to be fast
ROOT = "IF 1==1: EXPLORE\n"
INPUTS = {
    "blank lines": ROOT + "\n" * N,
    "empty comments": ROOT + "#\n" * (N // 2),
    "comments": ROOT + "# c\n" * (N // 4),
    "indented blank lines": ROOT + "        \n" * (N // 9),
    "a long conclusion": "IF a: " + " ".join(["X"] * (N // 2)) + "\n",
    "a long string": '@title "' + "x" * N + '"\n' + ROOT,
    "a long cornerstone": ROOT + "  IF a: X\n    @cornerstone " + ", ".join(f"a{i}=1" for i in range(N // 8)),
    "a long value set": "@feature v number {" + ",".join(["1"] * (N // 2)) + "}\n" + ROOT,
    "a long AND": "IF " + " AND ".join(["a"] * (N // 6)) + ": X\n",
    "a long line of comparisons": "IF " + " AND ".join(["velocity > 0.5"] * (N // 18)) + ": X\n",
    # the densest syntax: a comparison, its operands and their three places every 7-8 bytes
    "a long line of dense comparisons": "IF " + " AND ".join(["x<1"] * (N // 8)) + ": X\n",
    "a long OR of dense comparisons": "IF " + " OR ".join(["x<1"] * (N // 7)) + ": X\n",
    "a long OR of groups": "IF " + "OR".join(["(a)"] * (N // 5)) + ": X\n",
    "a long number": "IF x < 1" + "0" * N + ": X\n",
    "a long name": "IF a" + "b" * N + " < 1: X\n",
    "deep parentheses": "IF " + "(" * (N // 2) + "a" + ")" * (N // 2) + ": X\n",
    "deep NOT": "IF " + "NOT " * (N // 4) + "a: X\n",
    "unclosed parentheses": "IF " + "(" * N + ": X\n",
    "rules": ROOT + "".join("  " * (1 + i % 40) + f"IF velocity > {i}: GO RIGHT\n" for i in range(N // 60)),
}
BYTES_PER_BYTE = 50


@pytest.mark.parametrize("name", list(INPUTS))
def test_parse_memory_is_linear_with_a_small_constant(name):
    text = INPUTS[name]
    parse(ROOT)  # the parser itself is built once per process: not part of the figure
    tracemalloc.start()
    try:
        # a located error is a fine outcome; the memory spent on the way is what counts
        with contextlib.suppress(RdrkitError):
            parse(text)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak / len(text) <= BYTES_PER_BYTE, f"{name}: {peak / len(text):.0f} bytes per input byte"
