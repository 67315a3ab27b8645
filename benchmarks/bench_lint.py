"""Benchmark ``rdrkit lint``: a paper-sized file (target <= 0.25 s wall) and a 16,000-rule file (<= 3 s).

    python benchmarks/bench_lint.py [--repeat 5] [--nodes 16000]

Each figure is the best of ``--repeat`` runs of the real command in a fresh process, so it
includes interpreter start-up and imports, as a user or a pre-commit hook pays them (with
byte-compiled modules, as after an install: ``PYTHONDONTWRITEBYTECODE`` is dropped). Beside
it, measured in the same run: the bare interpreter (``python -c pass``) and ``rdrkit check``
on the same file (parse only), so the ratios show what lint itself adds on a machine of any
speed or load. The 16,000-rule file comes from ``benchmarks/make_big_kb.py`` (balanced, and a
3,000-deep chain); its random cornerstones make most rules a ``cornerstone-not-reaching-node``
finding, so the run also measures reporting ~16,000 findings. A "taught" file grows the way
teaching grows one (a box rule for each random state the tree gets wrong, by ``add_rule``),
with and without its cornerstones (a cornerstone that reaches its rule spares the search).
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "knowledge_bases" / "mc_half.rdr"


def best(cmd: list[str], repeat: int) -> tuple[float, float]:
    """(best wall time, best CPU time) of ``cmd`` in fresh processes; CPU is steadier under load."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    # As installed: byte-compiled modules (a first, untimed run writes them).
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
    walls, cpus = [], []
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
        walls.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return min(walls), min(cpus)


def make(nodes: int, shape: str, folder: Path) -> Path:
    out = folder / f"big-{shape}-{nodes}.rdr"
    subprocess.run(
        [
            sys.executable,
            str(ROOT / "benchmarks" / "make_big_kb.py"),
            "--nodes",
            str(nodes),
            "--shape",
            shape,
            "--out",
            str(out),
        ],
        check=True,
        stdout=subprocess.DEVNULL,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    return out


def make_taught(rules: int, folder: Path) -> tuple[Path, Path]:
    """A knowledge base grown the way teaching grows one: a rule (a box around the case) for each
    random Mountain Car state the tree gets wrong, added by ``add_rule`` (seeded)."""
    sys.path.insert(0, str(ROOT))
    import random

    from rdrkit.conditions import And, Compare, Feature, Number
    from rdrkit.engine import add_rule, classify
    from rdrkit.errors import CornerstoneConflictError
    from rdrkit.kb import Case, KnowledgeBase, Node
    from rdrkit.syntax import bundled_kb, format_kb

    rng = random.Random(1)
    kb = KnowledgeBase(Node(Compare(Number(1), "==", Number(1)), "EXPLORE"), bundled_kb("mc_full").header)
    added = 0
    while added < rules:
        p, v = round(rng.uniform(-1.2, 0.6), 3), round(rng.uniform(-0.07, 0.07), 4)
        w, wv = rng.uniform(0.05, 0.3), rng.uniform(0.005, 0.02)
        cond = And(
            (
                Compare(Feature("position"), ">", Number(round(p - w, 3))),
                Compare(Feature("position"), "<", Number(round(p + w, 3))),
                Compare(Feature("velocity"), ">", Number(round(v - wv, 4))),
                Compare(Feature("velocity"), "<", Number(round(v + wv, 4))),
            )
        )
        conclusion = rng.choice(("GO LEFT", "GO RIGHT", "DO NOTHING"))
        case = Case.of(position=p, velocity=v)
        if classify(kb, case).conclusion == conclusion:
            continue
        try:
            kb = add_rule(kb, case, cond, conclusion).kb
        except CornerstoneConflictError:
            continue
        added += 1
    text = format_kb(kb)
    full, bare = folder / f"taught-{rules}.rdr", folder / f"taught-{rules}-bare.rdr"
    full.write_text(text, encoding="utf-8")
    # The same tree with its cornerstone lines dropped.
    bare.write_text(
        "".join(
            line for line in text.splitlines(keepends=True) if not line.lstrip().startswith("@cornerstone")
        ),
        encoding="utf-8",
    )
    return full, bare


def row(
    name: str,
    lint: tuple[float, float],
    target: float | None,
    baseline: tuple[float, float],
    check: tuple[float, float],
) -> str:
    (wall, cpu), (check_wall, check_cpu) = lint, check
    verdict = "" if target is None else ("  ok" if wall <= target else f"  OVER {target:g} s")
    return (
        f"{name:<30} wall {wall:6.3f} s cpu {cpu:6.3f} s  x{wall / baseline[0]:5.1f} start-up  "
        f"check (parse only) wall {check_wall:6.3f} s cpu {check_cpu:6.3f} s  lint/check cpu "
        f"{cpu / max(check_cpu, 1e-9):4.2f}{verdict}"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--nodes", type=int, default=16000)
    args = ap.parse_args()
    py = sys.executable
    base = best([py, "-c", "pass"], args.repeat)
    print(
        f"python -c pass                 wall {base[0]:6.3f} s cpu {base[1]:6.3f} s  "
        f"(baseline; load average {os.getloadavg()[0]:.1f})"
    )
    lint = best([py, "-m", "rdrkit", "lint", str(PAPER)], args.repeat)
    check = best([py, "-m", "rdrkit", "check", str(PAPER)], args.repeat)
    print(row(f"lint {PAPER.name}", lint, 0.25, base, check))
    with tempfile.TemporaryDirectory() as tmp:
        for nodes, shape, target in ((args.nodes, "balanced", 3.0), (3000, "chain", None)):
            path = make(nodes, shape, Path(tmp))
            repeat = max(1, args.repeat // 2)
            lint = best([py, "-m", "rdrkit", "lint", str(path), "--format", "json"], repeat)
            check = best([py, "-m", "rdrkit", "check", str(path)], repeat)
            print(row(f"lint {nodes} rules ({shape})", lint, target, base, check))
        for cornerstones, path in zip((True, False), make_taught(2000, Path(tmp)), strict=False):
            lint = best([py, "-m", "rdrkit", "lint", str(path), "--format", "json"], max(1, args.repeat // 2))
            check = best([py, "-m", "rdrkit", "check", str(path)], max(1, args.repeat // 2))
            label = "taught 2000 rules" + ("" if cornerstones else ", no cornerstones")
            print(row(label, lint, None, base, check))
    return 0


if __name__ == "__main__":
    sys.exit(main())
