"""How fast ``rdrkit check`` and ``rdrkit fmt`` are, against baselines measured in the same run.

    python benchmarks/bench_parse.py            # paper files and a 16,000-node knowledge base
    python benchmarks/bench_parse.py --quick    # fewer repetitions

Targets (issue 2): ``rdrkit check`` on a 16,000-node file <= 2 s wall; ``check``/``fmt`` on a
paper-sized file <= 0.25 s wall, importing neither numpy, gymnasium nor textual. The machine
is shared, so every figure is the best of several runs, and each is also given as a ratio to
a baseline taken in the same run: ``python -c pass`` (interpreter start) for the commands,
and reading the same file with ``str.split`` into lines for the in-process parse.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))


def _best_wall(cmd: list[str], repeat: int) -> tuple[float, float]:
    """(best wall time, its CPU time) of running ``cmd`` ``repeat`` times; it must exit 0."""
    best = (float("inf"), 0.0)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for _ in range(repeat):
        before = os.times()
        start = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, env=env)
        wall = time.perf_counter() - start
        after = os.times()
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr.decode()}")
        cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
        best = min(best, (wall, cpu))
    return best


def _best_cpu(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best


def _heavy_modules(path: Path) -> list[str]:
    code = (
        "import sys; from rdrkit.cli import main; main(['check', '-q', sys.argv[1]]);"
        "print(','.join(m for m in ('numpy', 'gymnasium', 'textual') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(path)],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    return [m for m in out.stdout.strip().split(",") if m]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--nodes", type=int, default=16000)
    args = ap.parse_args(argv)
    repeat = 3 if args.quick else 7

    from make_big_kb import build

    from rdrkit.syntax import format_kb, parse

    paper = ROOT / "knowledge_bases" / "sc_avoid.rdr"
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "big.rdr"
        big.write_text(format_kb(build(args.nodes)), encoding="utf-8")
        deep = Path(tmp) / "deep.rdr"
        deep.write_text(format_kb(build(2000, "chain")), encoding="utf-8")
        py = [sys.executable]
        base, base_cpu = _best_wall(py + ["-c", "pass"], repeat)
        print(f"baseline: python -c pass                 {base:7.3f} s wall  {base_cpu:6.3f} s cpu")
        rows = [
            (
                "rdrkit check  paper file (sc_avoid.rdr)",
                py + ["-m", "rdrkit", "check", "-q", str(paper)],
                0.25,
            ),
            (
                "rdrkit fmt --check paper file",
                py + ["-m", "rdrkit", "fmt", "--check", str(ROOT / "knowledge_bases" / "mc_half.rdr")],
                0.25,
            ),
            (f"rdrkit check  {args.nodes}-node file", py + ["-m", "rdrkit", "check", "-q", str(big)], 2.0),
            ("rdrkit check  2000-deep chain", py + ["-m", "rdrkit", "check", "-q", str(deep)], None),
        ]
        for label, cmd, target in rows:
            if "fmt" in label:  # fmt --check exits 1 on the (not canonical) paper file: use a canonical copy
                canon = Path(tmp) / "canon.rdr"
                canon.write_text(format_kb(parse(Path(cmd[-1]).read_text())), encoding="utf-8")
                cmd = cmd[:-1] + [str(canon)]
            wall, cpu = _best_wall(cmd, repeat)
            goal = f"  target <= {target} s: {'ok' if wall <= target else 'MISSED'}" if target else ""
            print(f"{label:41s} {wall:7.3f} s wall  {cpu:6.3f} s cpu  {wall / base:5.1f}x python start{goal}")
        text = big.read_text(encoding="utf-8")
        split = _best_cpu(lambda: text.split("\n"), repeat)
        t_parse = _best_cpu(lambda: parse(text), max(2, repeat // 2))
        kb = parse(text)
        t_fmt = _best_cpu(lambda: format_kb(kb), max(2, repeat // 2))
        size = len(text) / 1e6
        print(
            f"in-process parse of {args.nodes} nodes ({size:.1f} MB)    {t_parse:7.3f} s cpu  "
            f"({t_parse / split:,.0f}x str.split into lines, {args.nodes / t_parse:,.0f} rules/s)"
        )
        print(
            f"in-process format_kb of {args.nodes} nodes         {t_fmt:7.3f} s cpu  "
            f"({t_fmt / split:,.0f}x str.split into lines)"
        )
        heavy = _heavy_modules(paper)
        print(f"heavy modules imported by check: {', '.join(heavy) or 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
