"""The fuzzing campaign: every target of ``fuzz/targets.py``, counted, with a minimised crash corpus.

    python fuzz/campaign.py --list
    nice python fuzz/campaign.py parse --runs 1000000            # atheris (coverage-guided)
    nice python fuzz/campaign.py fix-tab-indentation --runs 100000 --engine random
    nice python fuzz/campaign.py fix --runs 100000 --engine random     # every fix kind on each input
    nice python fuzz/campaign.py all --runs 100000 --jobs 2      # one target per guarantee; counts to fuzz/results.json

Engines: ``atheris`` (libFuzzer's coverage-guided mutation of the seed corpus; used when it
is installed) and ``random`` (seeded random bytes and mutations of the seeds: no extra
package, reproducible with ``--seed``). The seed corpus is every ``knowledge_bases/*.rdr``,
every rule's documented samples and every string in ``tests/`` that holds a rule line; a
seed is given as ``\\xff`` + its text, which the structured targets read as written.

A target never stops the run: an input that breaks a guarantee is recorded, minimised
(bytes removed while the same failure persists) and written to ``tests/fuzz/corpus/`` as
``TARGET-<hash>.bin``, which ``tests/fuzz/test_corpus.py`` replays on every test run. The
counts of each run (inputs tried, inputs that exercised the guarantee, failures) are merged
into ``fuzz/results.json``; docs/reliability.md quotes them.
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import json
import random
import subprocess
import sys
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fuzz.targets import CAMPAIGN, FIX_RULES, TARGETS, stats  # noqa: E402

CORPUS = ROOT / "tests" / "fuzz" / "corpus"
RESULTS = ROOT / "fuzz" / "results.json"


def seeds() -> list[bytes]:
    """The seed corpus (see the module docstring), as ``\\xff`` + UTF-8 text, deduplicated."""
    from rdrkit.lint.rules import RULES

    texts = [p.read_text(encoding="utf-8") for p in sorted((ROOT / "knowledge_bases").glob("*.rdr"))]
    texts += [s.source for r in RULES for s in r.samples]
    for path in sorted((ROOT / "tests").rglob("*.py")):
        try:
            tree = ast.parse(path.read_text(encoding="utf-8"))
        except (SyntaxError, UnicodeDecodeError):
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and "IF " in node.value:
                texts.append(node.value)
    texts += ["position=-0.5, velocity=0.01", "front=true,velocity=1.5", '{"format": 1, "experiments": {}}']
    # Manifests naming paths outside a results directory (the store target must refuse them).
    for name in ("../victim", "/tmp", "keep/../../victim", "..", ".", "runs/../../outside.txt", "ke\u0000ep"):
        entry = json.dumps({"format": 1, "engine": "x", "experiments": {name: {"hash": "0", "spec": {}}}})
        texts.append(entry)
    return list(dict.fromkeys(b"\xff" + t.encode("utf-8") for t in texts))


def _signature(exc: BaseException) -> str:
    tb = traceback.extract_tb(exc.__traceback__)
    frame = tb[-1] if tb else None
    where = f"{Path(frame.filename).name}:{frame.lineno}" if frame else "?"
    return f"{type(exc).__name__}@{where}:{str(exc)[:60]}"


def _fails(target, data: bytes, signature: str) -> bool:
    try:
        target(data)
    except Exception as exc:
        return _signature(exc).split(":", 2)[:2] == signature.split(":", 2)[:2]
    return False


def minimise(target, data: bytes, signature: str, budget: int = 400) -> bytes:
    """``data`` with chunks removed while ``target`` still fails the same way (ddmin, bounded)."""
    chunk = max(len(data) // 2, 1)
    tries = 0
    while chunk >= 1 and tries < budget:
        i, shrunk = 0, False
        while i < len(data) and tries < budget:
            candidate = data[:i] + data[i + chunk :]
            tries += 1
            if candidate and _fails(target, candidate, signature):
                data, shrunk = candidate, True
            else:
                i += chunk
        if not shrunk:
            chunk //= 2
    return data


class Recorder:
    """Runs a target on one input, never raising; keeps the first input of each failure kind."""

    def __init__(self, name: str) -> None:
        self.name, self.target = name, TARGETS[name]
        self.inputs = self.failures = 0
        self.kinds: dict[str, str] = {}

        self.flushed = {"inputs": 0, "exercised": 0, "failures": 0}
        self.flushed_kinds: dict[str, int] = {}
        self.engine, self.start = "random", time.monotonic()
        self.limit = -1  # atheris: flush when the last of the runs is done (libFuzzer then exits)

    def flush(self) -> None:
        """Add the counts since the last flush to fuzz/results.json (libFuzzer may exit abruptly)."""
        now = self.result(self.engine, time.monotonic() - self.start)
        delta = {**now, **{k: now[k] - self.flushed[k] for k in self.flushed}}
        self.flushed = {k: now[k] for k in self.flushed}
        if "exercised_per_kind" in now:
            kinds = now["exercised_per_kind"]
            delta["exercised_per_kind"] = {k: v - self.flushed_kinds.get(k, 0) for k, v in kinds.items()}
            self.flushed_kinds = dict(kinds)
        self.start = time.monotonic()
        _merge(self.name, delta)

    def __call__(self, data: bytes) -> None:
        self.inputs += 1
        if self.inputs == self.limit or (self.inputs % 256 == 0 and time.monotonic() - self.start > 30):
            self.flush()
        try:
            self.target(data)
        except Exception as exc:
            self.failures += 1
            sig = _signature(exc)
            key = sig.split(":", 2)[0] + ":" + sig.split(":", 2)[1]
            if key not in self.kinds:
                small = minimise(self.target, data, sig)
                CORPUS.mkdir(parents=True, exist_ok=True)
                digest = hashlib.sha256(small).hexdigest()[:12]
                (CORPUS / f"{self.name}-{digest}.bin").write_bytes(small)
                self.kinds[key] = f"{sig} -> tests/fuzz/corpus/{self.name}-{digest}.bin"
                print(f"[{self.name}] new failure: {self.kinds[key]}", file=sys.stderr, flush=True)

    def result(self, engine: str, seconds: float) -> dict:
        out = {
            "inputs": self.inputs,
            "exercised": stats.get(self.name, 0),
            "failures": self.failures,
            "failure_kinds": sorted(self.kinds.values()),
            "engine": engine,
            "seconds": round(seconds, 1),
        }
        if self.name == "fix":  # every input is tried by every fix kind: what each one exercised
            out["exercised_per_kind"] = {f"fix-{n}": stats.get(f"fix-{n}", 0) for n in FIX_RULES}
        return out


def _mutate(rnd: random.Random, data: bytes) -> bytes:
    b = bytearray(data)
    for _ in range(1 + rnd.randrange(4)):
        op = rnd.randrange(4)
        pos = rnd.randrange(len(b) + 1)
        if op == 0 and b:
            del b[pos % len(b)]
        elif op == 1:
            b[pos:pos] = bytes([rnd.randrange(256)])
        elif op == 2 and b:
            b[pos % len(b)] = rnd.randrange(256)
        else:
            b[pos:pos] = rnd.choice((b"\n", b"  ", b"\t", b":", b"#", b" AND ", b"NO TRUE NODE\n", b"IF "))
    return bytes(b)


def run_random(rec: Recorder, runs: int, seed: int, corpus: list[bytes], seconds: float = 0) -> None:
    """``runs`` inputs (or as many as ``seconds`` allow): seeds, mutated seeds, random bytes."""
    rnd = random.Random(seed)
    deadline = time.monotonic() + seconds if seconds else None
    for i in range(runs):
        if deadline is not None and i % 64 == 0 and time.monotonic() > deadline:
            break
        pick = rnd.random()
        if i < len(corpus) and i < runs // 10:
            data = corpus[i]
        elif pick < 0.35 and corpus:
            data = _mutate(rnd, rnd.choice(corpus))
        else:
            data = rnd.randbytes(rnd.randrange(1, 96))
        rec(data)


def run_atheris(rec: Recorder, runs: int, seed: int, corpus: list[bytes], seconds: float = 0) -> None:
    import tempfile

    import atheris

    folder = Path(tempfile.mkdtemp(prefix=f"rdrkit-corpus-{rec.name}-"))
    for i, data in enumerate(corpus):
        (folder / f"seed-{i:05d}").write_bytes(data)
    args = [
        sys.argv[0],
        f"-runs={runs}",
        f"-seed={seed + 1}",
        "-max_len=4096",
        "-print_final_stats=1",
        str(folder),
    ]
    rec.engine, rec.limit, rec.start = "atheris", runs, time.monotonic()
    import atexit

    atexit.register(rec.flush)
    atheris.instrument_all()  # coverage of everything loaded (rdrkit included) guides the mutations
    rec.start = time.monotonic()
    atheris.Setup(args, lambda data: rec(data))
    atheris.Fuzz()


def _merge(name: str, result: dict) -> None:
    import fcntl

    with open(RESULTS.with_suffix(".lock"), "w") as lock:  # parallel targets share the file
        fcntl.flock(lock, fcntl.LOCK_EX)
        _merge_locked(name, result)


def _merge_locked(name: str, result: dict) -> None:
    data = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    old = data.get(name)
    if old:  # several runs of one target add up
        result = {
            **result,
            "inputs": old["inputs"] + result["inputs"],
            "exercised": old["exercised"] + result["exercised"],
            "failures": old["failures"] + result["failures"],
            "failure_kinds": sorted(set(old["failure_kinds"]) | set(result["failure_kinds"])),
            "seconds": round(old["seconds"] + result["seconds"], 1),
            "engine": old["engine"] if old["engine"] == result["engine"] else "mixed",
        }
        if "exercised_per_kind" in result:
            before = old.get("exercised_per_kind", {})
            result["exercised_per_kind"] = {
                k: before.get(k, 0) + v for k, v in result["exercised_per_kind"].items()
            }
    data[name] = result
    RESULTS.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")


def table(results: dict) -> str:
    """The counts as the Markdown table docs/reliability.md shows."""
    rows = [
        "| target | engine | inputs | exercised | failures | wall seconds | failure kinds (minimised input) |",
        "|---|---|---:|---:|---:|---:|---|",
    ]
    for name, r in results.items():
        kinds = "; ".join(k.replace("|", "/") for k in r["failure_kinds"]) or "-"
        rows.append(
            f"| `{name}` | {r['engine']} | {r['inputs']:,} | {r['exercised']:,} | {r['failures']} "
            f"| {r['seconds']:,.0f} | {kinds} |"
        )
    per_kind = results.get("fix", {}).get("exercised_per_kind")
    if per_kind:
        rows += [
            "",
            f"Each of the {results['fix']['inputs']:,} inputs of `fix` was tried by every fix kind:",
            "",
        ]
        rows += ["| fix kind | inputs | fix applied and held |", "|---|---:|---:|"]
        rows += [f"| `{k}` | {results['fix']['inputs']:,} | {v:,} |" for k, v in per_kind.items()]
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("target", nargs="?", help="a target name, or all")
    parser.add_argument("--runs", type=int, default=10_000, help="inputs per target")
    parser.add_argument("--seconds", type=float, default=0, help="stop after this long (0: no limit)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--engine", choices=("auto", "atheris", "random"), default="auto")
    parser.add_argument("--jobs", type=int, default=1, help="with all: targets run in parallel")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--table", action="store_true", help="print fuzz/results.json as a Markdown table")
    args = parser.parse_args(argv)
    if args.table:
        print(table(json.loads(RESULTS.read_text())))
        return 0
    if args.list or not args.target:
        print("\n".join(TARGETS))
        return 0
    if args.target == "all":
        procs: list[subprocess.Popen] = []
        for name in CAMPAIGN:
            while len(procs) >= args.jobs:
                procs = [p for p in procs if p.poll() is None]
                time.sleep(0.5)
            cmd = [sys.executable, __file__, name, "--runs", str(args.runs), "--seed", str(args.seed)]
            cmd += ["--seconds", str(args.seconds)]
            procs.append(subprocess.Popen([*cmd, "--engine", args.engine]))
        return max((p.wait() for p in procs), default=0)
    engine = args.engine
    if engine == "auto":
        try:
            import atheris  # noqa: F401

            engine = "atheris"
        except ImportError:
            engine = "random"
    rec = Recorder(args.target)
    start = time.monotonic()
    if engine == "atheris":
        run_atheris(rec, args.runs, args.seed, seeds(), args.seconds)  # does not return
    run_random(rec, args.runs, args.seed, seeds(), args.seconds)
    rec.flush()
    print(json.dumps({args.target: rec.result(engine, time.monotonic() - start)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
