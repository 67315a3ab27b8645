"""The results directory: finished chunks of runs on disk, and what may be reused on resume.

``DIR/manifest.json`` records which experiments (and which engine) the directory belongs
to; ``DIR/runs/<name>/runs-AAAAA-BBBBB.npz`` holds the arrays of runs AAAAA..BBBBB. Chunks
are written atomically, so an interrupted run leaves only whole chunks, and a chunk is
reused only when its spec hash (every field but ``runs``, plus a fingerprint of the
engine's source) matches: results never depend on how runs were split into chunks.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import re
import shutil
from pathlib import Path
from typing import Any

from rdrkit.errors import RdrkitError

__all__ = [
    "ManifestError",
    "OutputConflictError",
    "ResultStore",
    "check_name",
    "inside",
    "engine_fingerprint",
    "spec_hash",
    "write_atomic_bytes",
    "write_atomic_text",
]

FORMAT = 1
MANIFEST = "manifest.json"
# The code whose changes change results: hashed so that chunks of an older engine are not reused.
# The knowledge bases and the grammar are rdrkit/NAME in a wheel, ../NAME in a checkout.
_ENGINE_PARTS = (
    "agents",
    "envs",
    "syntax",
    "knowledge_bases",
    "../knowledge_bases",
    "grammars",
    "../grammars",
    "classifier",
    "engine.py",
    "kb.py",
    "conditions.py",
)


class OutputConflictError(RdrkitError, FileExistsError):
    """The output directory holds other results than the ones asked for (use ``--force``)."""


class ManifestError(RdrkitError, ValueError):
    """A results directory's manifest that cannot be trusted, located as ``FILE:LINE:COL``."""

    def __init__(self, file: Path, line: int, column: int, message: str) -> None:
        self.location = f"{file}:{line}:{column}"
        super().__init__(f"{self.location}: error: {message}")


# A name read back from a results directory becomes a path under it: a plain file name only.
_PLAIN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,127}$")


def check_name(name: object, file: Path, text: str = "") -> str:
    """``name`` if it is a plain file name (no ``/``, ``..``, absolute path); else a located error."""
    if isinstance(name, str) and _PLAIN.match(name) and ".." not in name:
        return name
    line, column = _find(text, json.dumps(name) if isinstance(name, str) else repr(name))
    raise ManifestError(
        file,
        line,
        column,
        f"{name!r} is not a plain name (letters, digits, '.', '_', '-'); rdrkit reads and writes "
        "only inside the results directory, so it refuses this one: delete the file or choose another --out",
    )


def _find(text: str, needle: str) -> tuple[int, int]:
    at = text.find(needle)
    if at < 0:
        return 1, 1
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


def inside(out: Path, *parts: str) -> Path:
    """``out/parts...``, refusing a symbolic link on the way (it could lead out of ``out``)."""
    path = Path(out)
    for part in parts:
        if part in ("", ".", "..") or "/" in part or "\\" in part:
            raise OutputConflictError(f"{part!r} is not a plain name under {out}")
        path = path / part
        if path.is_symlink():
            raise OutputConflictError(
                f"{path} is a symbolic link; rdrkit writes only inside {out} and does not follow "
                "links out of it: remove the link or choose another --out"
            )
    return path


def write_atomic_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` atomically through the one writer (``rdrkit.fileio``), making its directory.

    Temporary files a killed run left beside it are removed by the next write, as for every
    file rdrkit writes.
    """
    from rdrkit.fileio import write_atomic_bytes as write

    path.parent.mkdir(parents=True, exist_ok=True)
    write(path, data)


def write_atomic_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8, ``\\n`` line ends) atomically, making its directory if need be."""
    write_atomic_bytes(path, text.encode("utf-8"))


def engine_fingerprint(engine: str = "rdrkit.agents") -> str:
    """A hash of the source of everything that decides an experiment's numbers.

    For rdrkit's own engine that is the agents, environments and core model; for another
    engine module (as tests use) it is that module's file.
    """
    root = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    if engine != "rdrkit.agents":
        import importlib.util

        spec = importlib.util.find_spec(engine)
        origin = Path(spec.origin) if spec is not None and spec.origin else None
        digest.update(engine.encode() + b"\0" + (origin.read_bytes() if origin and origin.is_file() else b""))
        return digest.hexdigest()[:16]
    for part in _ENGINE_PARTS:
        base = root / part
        files = (
            sorted(p for p in base.rglob("*") if p.suffix in (".py", ".rdr", ".lark"))
            if base.is_dir()
            else [base]
        )
        for file in files:
            if file.is_file():
                # named relative to its part, so a checkout and a wheel give the same hash
                name = f"{Path(part).name}/{file.relative_to(base).as_posix()}" if base.is_dir() else part
                digest.update(name.encode() + b"\0" + file.read_bytes())
    return digest.hexdigest()[:16]


def _read(path: Path, limit: int | None = None) -> bytes:
    """A file of the results directory, through the bounded regular-file check (a FIFO is refused)."""
    from rdrkit.fileio import read_bytes

    return read_bytes(path, max_bytes=limit)


def spec_hash(spec: Any, engine: str) -> str:
    """The identity of a spec's per-run results: all fields but ``runs``, and the engine."""
    fields = {k: v for k, v in dataclasses.asdict(spec).items() if k != "runs"}
    user = spec.user or ""
    kb = Path(user[len("rules:") :]) if user.startswith("rules:") and user.endswith(".rdr") else None
    # A user's own knowledge base decides the numbers too: an edited file makes new chunks.
    kb_digest = hashlib.sha256(_read(kb)).hexdigest() if kb is not None and kb.is_file() else None
    text = json.dumps({"format": FORMAT, "engine": engine, "spec": fields, "kb": kb_digest}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class ResultStore:
    """Chunks of one output directory for a fixed list of specs."""

    def __init__(self, out: Path, specs: tuple[Any, ...], engine: str = "rdrkit.agents") -> None:
        self.out = Path(out)
        self.specs = {spec.name: spec for spec in specs}
        self.engine = engine_fingerprint(engine)
        self.hashes = {name: spec_hash(spec, self.engine) for name, spec in self.specs.items()}

    # -- the directory as a whole ---------------------------------------------------------
    def manifest(self) -> dict[str, Any]:
        """What ``manifest.json`` says for these specs."""
        return {
            "format": FORMAT,
            "engine": self.engine,
            "experiments": {
                name: {"hash": self.hashes[name], "spec": dataclasses.asdict(spec)}
                for name, spec in self.specs.items()
            },
        }

    def prepare(self, force: bool = False) -> list[str]:
        """Claim the directory; returns what changed. Refuses other results unless ``force``."""
        if self.out.exists() and not self.out.is_dir():
            raise OutputConflictError(f"{self.out} exists and is not a directory")
        old = self._read_manifest()
        changes: list[str] = []
        if old is None and self.out.is_dir() and any(self.out.iterdir()):
            changes.append(f"{self.out} is not empty and holds no rdrkit results")
        elif old is not None:
            changes = self._differences(old)
        if changes and not force:
            listing = "".join(f"\n  - {c}" for c in changes)
            raise OutputConflictError(
                f"{self.out} holds different results:{listing}\n"
                "  re-run with --force to replace them (finished runs that still match are kept), "
                "or choose another --out"
            )
        if old is not None:
            for name, entry in old.get("experiments", {}).items():
                if self.hashes.get(name) != entry.get("hash"):
                    stale = inside(self.out, "runs", name)
                    if stale.is_dir():
                        shutil.rmtree(stale)
        self.out.mkdir(parents=True, exist_ok=True)
        self._clean_temporaries()
        write_atomic_text(
            inside(self.out, MANIFEST), json.dumps(self.manifest(), indent=2, sort_keys=True) + "\n"
        )
        return changes

    def _clean_temporaries(self) -> None:
        """Remove the half-written files a killed run left (under names a resume may not reuse)."""
        from rdrkit.writer import clean_stale_folder

        clean_stale_folder(self.out)
        runs = inside(self.out, "runs")
        for name in self.specs:
            folder = inside(runs, name)
            if folder.is_dir():
                clean_stale_folder(folder)

    def _read_manifest(self) -> dict[str, Any] | None:
        """The manifest, checked: every name a plain name, every entry a table with a hash."""
        path = inside(self.out, MANIFEST)
        try:
            text = _read(path).decode("utf-8")
        except FileNotFoundError:
            return None
        except UnicodeDecodeError as exc:
            raise ManifestError(path, 1, exc.start + 1, "not UTF-8 text") from None
        try:
            data = json.loads(text)
        except ValueError as exc:
            line, column = getattr(exc, "lineno", 1), getattr(exc, "colno", 1)
            raise ManifestError(path, line, column, f"not valid JSON: {getattr(exc, 'msg', exc)}") from None
        experiments = data.get("experiments") if isinstance(data, dict) else None
        if not isinstance(experiments, dict):
            raise ManifestError(path, 1, 1, 'expected an object with an "experiments" object')
        for name, entry in experiments.items():
            check_name(name, path, text)
            if not isinstance(entry, dict) or not isinstance(entry.get("hash"), str):
                line, column = _find(text, json.dumps(name))
                raise ManifestError(
                    path, line, column, f'experiment {name!r}: expected an object with a "hash"'
                )
            if not isinstance(entry.get("spec", {}), dict):
                line, column = _find(text, json.dumps(name))
                raise ManifestError(path, line, column, f'experiment {name!r}: "spec" must be an object')
        return data

    def _differences(self, old: dict[str, Any]) -> list[str]:
        changes = []
        if old.get("engine") != self.engine:
            changes.append("they were computed by another version of rdrkit's engine")
        before = old.get("experiments", {})
        for name in before.keys() - self.specs.keys():
            changes.append(f"{name}: not in this configuration")
        for name, spec in self.specs.items():
            if name not in before:
                changes.append(f"{name}: not in the earlier configuration")
                continue
            was = before[name].get("spec", {})
            for key, value in dataclasses.asdict(spec).items():
                if was.get(key) != value:
                    changes.append(f"{name}: {key} was {was.get(key)!r}, now {value!r}")
        return sorted(set(changes))

    # -- chunks ---------------------------------------------------------------------------
    def chunk_path(self, name: str, runs: tuple[int, ...]) -> Path:
        """Where the chunk of ``runs`` (contiguous) of experiment ``name`` is stored."""
        return inside(self.out, "runs", name, f"runs-{runs[0]:05d}-{runs[-1]:05d}.npz")

    def finished(self, name: str) -> dict[int, tuple[Path, int]]:
        """Run index -> (chunk file, row) for every stored run of ``name`` that may be reused."""
        import numpy as np

        found: dict[int, tuple[Path, int]] = {}
        for path in sorted(inside(self.out, "runs", name).glob("runs-*.npz")):
            if path.is_symlink():
                continue  # not ours: never read through a link
            try:
                with np.load(io.BytesIO(_read(path, self._chunk_limit(name)))) as data:
                    if str(data["hash"]) != self.hashes[name]:
                        continue
                    runs = [int(r) for r in data["runs"]]
            except (OSError, ValueError, KeyError):
                continue  # unreadable: treat as not done, it will be recomputed
            for row, run in enumerate(runs):
                found.setdefault(run, (path, row))
        return found

    def _chunk_limit(self, name: str) -> int:
        """The largest chunk ``name`` can have: three int64 arrays of all its runs, and room to spare."""
        spec = self.specs[name]
        return 3 * 8 * max(1, int(spec.runs)) * max(1, int(getattr(spec, "episodes", 1))) + (1 << 20)

    def reusable(self, name: str) -> dict[int, tuple[Path, int]]:
        """The finished runs of ``name`` that a resume reuses: those among its 0..runs-1."""
        wanted = self.specs[name].runs
        return {run: where for run, where in self.finished(name).items() if 0 <= run < wanted}

    def reusable_runs(self) -> int:
        """How many runs of all the specs a resume would reuse (what an interruption reports)."""
        return sum(len(self.reusable(name)) for name in self.specs)

    def save(self, name: str, results: Any) -> Path:
        """Store ``results`` (a RunResults) of ``name`` atomically; returns the file."""
        import numpy as np

        buffer = io.BytesIO()
        np.savez(
            buffer,
            hash=np.array(self.hashes[name]),
            runs=np.asarray(results.runs, dtype=np.int64),
            steps=results.steps,
            reward=results.reward,
            interactions=results.interactions,
        )
        path = self.chunk_path(name, tuple(results.runs))
        write_atomic_bytes(path, buffer.getvalue())
        return path

    def load(self, name: str) -> Any:
        """All runs of ``name`` (0..runs-1) as one RunResults; every run must be finished."""
        import numpy as np

        from rdrkit.agents import RunResults

        where = self.finished(name)
        wanted = range(self.specs[name].runs)
        missing = [r for r in wanted if r not in where]
        if missing:
            raise RdrkitError(f"{name}: runs {missing[:5]} are not finished")
        columns: dict[str, list] = {"steps": [], "reward": [], "interactions": []}
        cache: dict[Path, Any] = {}
        for run in wanted:
            path, row = where[run]
            if path not in cache:
                with np.load(io.BytesIO(_read(path, self._chunk_limit(name)))) as data:
                    cache[path] = {k: data[k] for k in columns}
            for key in columns:
                columns[key].append(cache[path][key][row])
        return RunResults(tuple(wanted), *(np.stack(columns[k]) for k in ("steps", "reward", "interactions")))
