"""How many inputs per second each fuzz target checks, on the campaign's own seeded input mix.

    python benchmarks/bench_fuzz.py                          # every target, 2,000 inputs each
    python benchmarks/bench_fuzz.py --inputs 500 --targets lint,fix-tab-indentation
    python benchmarks/bench_fuzz.py --against 8396873        # and the ratio to that commit

Goal (issue 13): 10^6 inputs per target in a session on a 2-core machine, so each fix target
must check some hundreds of inputs per second. The inputs are those ``fuzz/campaign.py
--engine random --seed 0 --runs N`` feeds a target (seeds first, then mutated seeds and
random bytes). Each figure is the best of ``--rounds`` passes, in CPU seconds (steadier than
wall time on a shared machine). With ``--against REV``, the targets of commit ``REV``
(``rdrkit`` and ``fuzz`` as they were, from ``git archive``) run in this same process, in
rounds alternating with the current ones, and the ratio current/``REV`` is printed.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

Targets = dict[str, Callable[[bytes], None]]


def campaign_inputs(n: int, seed: int = 0) -> list[bytes]:
    """The first ``n`` inputs the random engine gives a target for ``--runs n --seed seed``."""
    from fuzz.campaign import run_random, seeds

    out: list[bytes] = []
    run_random(out.append, n, seed, seeds())  # type: ignore[arg-type]  # a list's append records them
    return out


def _ours(module: str) -> bool:
    return module.split(".")[0] in ("rdrkit", "fuzz")


class Version:
    """One version of ``rdrkit`` and ``fuzz`` in this process: its modules, swapped in to run."""

    def __init__(self, root: Path, modules: dict[str, object] | None = None) -> None:
        self.root, self.modules = root, modules

    def enter(self) -> None:
        """Make this version the one ``import rdrkit`` (and the targets' lazy imports) find."""
        for name in [m for m in sys.modules if _ours(m)]:
            del sys.modules[name]
        sys.path[:] = [str(self.root)] + [p for p in sys.path if Path(p or ".").resolve() != self.root]
        if self.modules is not None:
            sys.modules.update(self.modules)  # type: ignore[arg-type]  # the modules this version imported earlier

    def leave(self) -> None:
        """Keep this version's modules (those its targets imported lazily included) for later."""
        self.modules = {m: mod for m, mod in sys.modules.items() if _ours(m)}

    def targets(self) -> Targets:
        self.enter()
        from fuzz.targets import TARGETS

        self.leave()
        return dict(TARGETS)


def checkout(rev: str, folder: Path) -> Path:
    """``rdrkit``, ``fuzz`` and the files they read, as of commit ``rev``, in ``folder``."""
    paths = ["rdrkit", "fuzz", "grammars", "knowledge_bases"]
    archive = folder / "ref.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), rev, *paths], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(folder / "ref", filter="data")
    return (folder / "ref").resolve()


def rate(target: Callable[[bytes], None], inputs: list[bytes]) -> float:
    """Inputs per CPU second of one pass (a broken guarantee is counted, as the campaign does)."""
    start = time.process_time()
    for data in inputs:
        with contextlib.suppress(Exception):  # the campaign records these and goes on
            target(data)
    return len(inputs) / max(time.process_time() - start, 1e-9)


def measure(
    versions: list[tuple[Version, Targets]], name: str, inputs: list[bytes], rounds: int
) -> list[float]:
    """The best rate of each version on target ``name``, rounds alternating between versions."""
    best = [0.0] * len(versions)
    for version, targets in versions:  # warm-up: imports, lark's tables, caches
        version.enter()
        rate(targets[name], inputs[: max(len(inputs) // 20, 20)])
        version.leave()
    for _ in range(rounds):
        for i, (version, targets) in enumerate(versions):
            version.enter()
            best[i] = max(best[i], rate(targets[name], inputs))
            version.leave()
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inputs", type=int, default=2000, help="inputs per target (the campaign's first N)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--targets", default="", help="comma-separated target names (default: all)")
    ap.add_argument("--against", metavar="REV", help="also run the targets of this commit; print the ratio")
    args = ap.parse_args(argv)

    current = Version(ROOT)
    versions = [(current, current.targets())]
    names = args.targets.split(",") if args.targets else list(versions[0][1])
    current.enter()
    inputs = campaign_inputs(args.inputs)
    current.leave()
    with tempfile.TemporaryDirectory() as tmp:
        if args.against:
            ref = Version(checkout(args.against, Path(tmp)))
            versions.append((ref, ref.targets()))
        load = os.getloadavg()[0]
        print(f"{len(inputs)} campaign inputs per target, best of {args.rounds}; load {load:.1f} (1 min)")
        head = f"{'target':26s} {'inputs/s':>9s}"
        print(head + (f" {args.against[:12] + ' inputs/s':>22s} {'ratio':>6s}" if args.against else ""))
        for name in names:
            have = [(v, t) for v, t in versions if name in t]  # a target REV did not have yet
            if not have or have[0][0] is not current:
                print(f"{name:26s} (not a current target)")
                continue
            rates = measure(have, name, inputs, args.rounds)
            row = f"{name:26s} {rates[0]:9,.0f}"
            if args.against:
                row += f" {rates[1]:22,.0f} {rates[0] / rates[1]:5.2f}x" if len(rates) > 1 else f" {'-':>22s}"
            print(row, flush=True)
        current.enter()
    return 0


if __name__ == "__main__":
    sys.exit(main())
