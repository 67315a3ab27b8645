"""How fast ``rdrkit check`` and ``rdrkit fmt`` are, against baselines measured in the same run.

    python benchmarks/bench_parse.py            # paper files and a 16,000-node knowledge base
    python benchmarks/bench_parse.py --quick    # fewer repetitions
    python benchmarks/bench_parse.py --against ../old-checkout   # A/B against another commit

Targets (issue 2): ``check``/``fmt`` on a paper-sized file <= 0.25 s wall, importing neither
numpy, gymnasium nor textual; (issue 20) ``rdrkit check`` on a 16,000-node file <= 1.5 s wall
on a quiet machine. The machine is shared, so every figure is the best of several runs, and
each is also given as a ratio to a baseline taken in the same run: ``python -c pass``
(interpreter start) for the commands, reading the same file with ``str.split`` into lines for
the in-process parse, and the full parser (lexer, postlexer, LALR loop) on the same text for
the fast path (rdrkit.syntax.canonical), the two runs interleaved. ``--against DIR`` also
runs each command from the checkout ``DIR`` (say, a ``git worktree`` of the commit before),
alternating with this one, and prints the two side by side. Each target ends as a ``RESULT``
line (``benchmarks/targets.py``: figure, target, met or not, load); exit status 1 when one is
not met.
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

import targets  # noqa: E402


def _run_once(cmd: list[str], root: Path) -> tuple[float, float]:
    """(wall time, CPU time) of running ``cmd`` once with ``root`` on the path; it must exit 0."""
    env = dict(os.environ, PYTHONPATH=str(root))
    before = os.times()
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, env=env, cwd=root)
    wall = time.perf_counter() - start
    after = os.times()
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr.decode()}")
    return wall, (after.children_user - before.children_user) + (
        after.children_system - before.children_system
    )


def _best_wall(cmd: list[str], repeat: int, roots: tuple[Path, ...] = (ROOT,)) -> list[tuple[float, float]]:
    """(best wall time, its CPU time) of ``cmd`` run from each checkout in ``roots``, the runs
    alternating between them ``repeat`` times."""
    best = [(float("inf"), 0.0)] * len(roots)
    for _ in range(repeat):
        for i, root in enumerate(roots):
            best[i] = min(best[i], _run_once(cmd, root))
    return best


def _best_cpu(fn, repeat: int) -> float:
    return _interleaved_cpu([fn], repeat)[0]


def _interleaved_cpu(fns, repeat: int) -> list[float]:
    """The best CPU time of each function, the runs interleaved."""
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            start = time.process_time()
            fn()
            best[i] = min(best[i], time.process_time() - start)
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
    ap.add_argument("--against", type=Path, help="a checkout of another commit, to run each command from too")
    args = ap.parse_args(argv)
    repeat = 3 if args.quick else 7
    roots = (ROOT,) if args.against is None else (ROOT, args.against.resolve())
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")

    from make_big_kb import build

    from rdrkit.syntax import format_kb, parse
    from rdrkit.syntax.parser import _run, normalise_text

    paper = ROOT / "knowledge_bases" / "sc_avoid.rdr"
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "big.rdr"
        big.write_text(format_kb(build(args.nodes)), encoding="utf-8")
        deep = Path(tmp) / "deep.rdr"
        deep.write_text(format_kb(build(2000, "chain")), encoding="utf-8")
        py = [sys.executable]
        base, base_cpu = _best_wall(py + ["-c", "pass"], repeat)[0]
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
            (f"rdrkit check  {args.nodes}-node file", py + ["-m", "rdrkit", "check", "-q", str(big)], 1.5),
            ("rdrkit check  2000-deep chain", py + ["-m", "rdrkit", "check", "-q", str(deep)], None),
        ]
        results: list[tuple[str, float, float]] = []
        for label, cmd, target in rows:
            if "fmt" in label:  # fmt --check exits 1 on the (not canonical) paper file: use a canonical copy
                canon = Path(tmp) / "canon.rdr"
                canon.write_text(format_kb(parse(Path(cmd[-1]).read_text())), encoding="utf-8")
                cmd = cmd[:-1] + [str(canon)]
            runs = _best_wall(cmd, repeat, roots)
            wall, cpu = runs[0]
            goal = f"  target <= {target} s: {'met' if wall <= target else 'NOT MET'}" if target else ""
            print(f"{label:41s} {wall:7.3f} s wall  {cpu:6.3f} s cpu  {wall / base:5.1f}x python start{goal}")
            if target:
                issue = "issue 20" if "node" in label else "issue 2"
                results.append((f"{' '.join(label.split())}, best wall of {repeat} ({issue})", wall, target))
            if len(runs) > 1:
                (o_wall, o_cpu) = runs[1]
                print(
                    f"{'  ... from ' + str(args.against):41s} {o_wall:7.3f} s wall  {o_cpu:6.3f} s cpu  "
                    f"(this checkout {o_wall / wall:.2f}x faster in wall time, {o_cpu / cpu:.2f}x in cpu)"
                )
        text = big.read_text(encoding="utf-8")
        split = _best_cpu(lambda: text.split("\n"), repeat)
        normal = normalise_text(text)
        t_parse, t_full = _interleaved_cpu(
            [lambda: parse(text), lambda: _run(normal, "<big>", "start", True, fast=False)],
            max(2, repeat // 2),
        )
        kb = parse(text)
        t_fmt = _best_cpu(lambda: format_kb(kb), max(2, repeat // 2))
        size = len(text) / 1e6
        print(
            f"in-process parse of {args.nodes} nodes ({size:.1f} MB)    {t_parse:7.3f} s cpu  "
            f"({t_parse / split:,.0f}x str.split into lines, {args.nodes / t_parse:,.0f} rules/s)"
        )
        print(
            f"  the full parser on the same text              {t_full:7.3f} s cpu  "
            f"(the fast path {t_full / t_parse:.2f}x faster, interleaved)"
        )
        print(
            f"in-process format_kb of {args.nodes} nodes         {t_fmt:7.3f} s cpu  "
            f"({t_fmt / split:,.0f}x str.split into lines)"
        )
        heavy = _heavy_modules(paper)
        print(f"heavy modules imported by check: {', '.join(heavy) or 'none'}")
    print(targets.load())
    met = [
        targets.result("bench_parse", what, wall, " s", target, at_least=False)
        for what, wall, target in results
    ]
    return 0 if all(met) else 1


if __name__ == "__main__":
    sys.exit(main())
