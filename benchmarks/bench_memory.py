"""Peak memory of reading and parsing a rule file, in bytes per input byte, by kind of input.

    python benchmarks/bench_memory.py            # 1 MB and 4 MB of each kind
    python benchmarks/bench_memory.py --quick    # 256 kB and 1 MB
    python benchmarks/bench_memory.py --sizes 1000000 8000000 --kinds blank

Target (issue "Guarantees", bounded resources): at most 50 bytes of peak memory per input
byte on any input, and a ratio that does not grow with the size (linear memory). Each
measurement runs in a fresh interpreter so that nothing of an earlier run is counted: it
imports the parser, builds the input text, starts ``tracemalloc`` and reads the file
(``rdrkit.fileio.read_source``) and parses it (``rdrkit.syntax.parse``); the figure is the
peak of traced allocations during that, divided by the file's size. The inputs:

- ``blank``: a root rule, then blank lines;
- ``comments``: a root rule, then comment lines (``# a comment line``);
- ``rules``: a complete binary tree of ``IF velocity > 0.01: GO RIGHT`` rules (depth about
  log2 of their number, so the indentation stays short);
- ``mixed``: the same tree, each rule with a blank line and a comment line above it;
- ``short-rules``: the same tree of the shortest rules (``IF a: B``);

and one rule whose single line is the whole input, the shapes that cost the most per byte:

- ``and-chain``, ``or-chain``: ``IF a AND a AND ...: X`` (``OR``);
- ``comparisons``, ``comparisons-or``: ``IF x<1 AND x<1 AND ...: X`` (``OR``), the densest
  syntax there is (a comparison, its two operands and their places every seven bytes);
- ``spaced-comparisons``: ``IF velocity > 0.5 AND ...`` as people write them;
- ``wrapped``: the comparisons one per line (``x<1 AND`` and a line end);
- ``groups``: ``IF (a)OR(a)OR...``; ``deep-parens``, ``deep-not``: ``((((a))))`` and
  ``NOT NOT ... a``, nested far past the depth limit (refused once 400 levels are open);
- ``long-number``, ``long-name``, ``long-comment``: one number, feature name or comment that
  long (the number is refused as too large).

The table says, per kind and size, the bytes per input byte and whether it meets the target.
The exit code is 1 when any measurement is over the target (the parser's engineer owns the
parser; this script is the yardstick).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 50.0  # bytes of peak memory per input byte

_MEASURE = r"""
import json, sys, tracemalloc
sys.path.insert(0, sys.argv[3])
from rdrkit.fileio import read_source
from rdrkit.syntax import parse
parse("IF 1==1: A\n  IF x > 0: B\n")  # build the parser's tables before measuring
path, size = sys.argv[1], int(sys.argv[2])
tracemalloc.start()
try:
    parse(read_source(path), path)
    ok = True
except Exception as exc:  # a refusal is a result too (over the size limit, a syntax error)
    ok = type(exc).__name__
_, peak = tracemalloc.get_traced_memory()
print(json.dumps({"peak": peak, "size": size, "ok": ok}))
"""


# One-line shapes: (start, a piece repeated, the piece's separator, end).
_LINES = {
    "and-chain": ("IF a", " AND a", ": X\n"),
    "or-chain": ("IF a", " OR a", ": X\n"),
    "comparisons": ("IF x<1", " AND x<1", ": X\n"),
    "comparisons-or": ("IF x<1", " OR x<1", ": X\n"),
    "spaced-comparisons": ("IF velocity > 0.5", " AND velocity > 0.5", ": X\n"),
    "wrapped": ("IF x<1", " AND\n   x<1", ": X\n"),
    "groups": ("IF (a)", "OR(a)", ": X\n"),
    "deep-not": ("IF ", "NOT ", "a: X\n"),
    "long-number": ("IF x < 1", "0", ": X\n"),
    "long-name": ("IF a", "b", " < 1: X\n"),
    "long-comment": ("IF 1==1: X  # ", "c", "\n"),
}
KINDS = ["blank", "comments", "rules", "mixed", "short-rules", *_LINES, "deep-parens"]


def make(kind: str, size: int) -> str:
    """About ``size`` bytes of input of ``kind`` (see the module docstring)."""
    head = "IF 1==1: EXPLORE\n"
    if kind in _LINES:
        first, piece, last = _LINES[kind]
        return first + piece * max((size - len(first) - len(last)) // len(piece), 1) + last
    if kind == "deep-parens":
        half = max((size - 8) // 2, 1)
        return "IF " + "(" * half + "a" + ")" * half + ": X\n"
    if kind == "blank":
        return head + "\n" * max(size - len(head), 0)
    if kind == "comments":
        line = "# a comment line\n"
        return head + line * max((size - len(head)) // len(line), 1)
    if kind in ("rules", "mixed", "short-rules"):
        above = "\n# why this rule\n" if kind == "mixed" else ""
        rule = "IF a: B\n" if kind == "short-rules" else "IF velocity > 0.01: GO RIGHT\n"
        return _balanced(size, above, rule)
    raise SystemExit(f"unknown kind {kind!r} ({', '.join(KINDS)})")


def _balanced(size: int, above: str, rule: str) -> str:
    """A complete binary tree of rules in file order, about ``size`` bytes (depth ~ log2 of rules)."""
    per = len(rule) + len(above) + 24  # with its indentation, on average
    depth = max(1, (max(size // per, 1) + 1).bit_length() - 1)
    out: list[str] = []
    stack = [0]
    while stack:
        level = stack.pop()
        pad = "  " * level
        out.append(f"{above}{pad}{rule}" if level else "IF 1==1: EXPLORE\n")
        if level + 1 < depth:
            stack.extend((level + 1, level + 1))
    return "".join(out)


def measure(kind: str, size: int) -> dict:
    """Peak traced bytes of reading and parsing ``size`` bytes of ``kind``, in a fresh process."""
    text = make(kind, size)
    with tempfile.NamedTemporaryFile("w", suffix=".rdr", delete=False, encoding="utf-8") as f:
        f.write(text)
    try:
        env = dict(os.environ, RDRKIT_MAX_INPUT_BYTES="0")
        done = subprocess.run(
            [sys.executable, "-c", _MEASURE, f.name, str(len(text.encode())), str(ROOT)],
            capture_output=True,
            text=True,
            env=env,
        )
        if done.returncode != 0:
            return {"peak": None, "size": len(text), "ok": done.stderr.strip().splitlines()[-1:]}
        return json.loads(done.stdout)
    finally:
        os.unlink(f.name)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="256 kB and 1 MB only")
    parser.add_argument("--sizes", type=int, nargs="+", help="input sizes in bytes")
    parser.add_argument("--kinds", nargs="+", default=KINDS, choices=KINDS, metavar="KIND")
    args = parser.parse_args(argv)
    sizes = args.sizes or ([256_000, 1_000_000] if args.quick else [1_000_000, 4_000_000])
    print(f"{'kind':<18} {'bytes':>10} {'peak MB':>9} {'B/byte':>8}  target <= {TARGET:g}")
    over = False
    for kind in args.kinds:
        for size in sizes:
            r = measure(kind, size)
            if r["peak"] is None:
                print(f"{kind:<18} {r['size']:>10} {'-':>9} {'-':>8}  failed: {r['ok']}")
                over = True
                continue
            ratio = r["peak"] / r["size"]
            verdict = "ok" if ratio <= TARGET else "OVER"
            note = "" if r["ok"] is True else f" (refused: {r['ok']})"
            print(f"{kind:<18} {r['size']:>10} {r['peak'] / 1e6:>9.1f} {ratio:>8.1f}  {verdict}{note}")
            over = over or ratio > TARGET
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
