"""The stamp on numba's cache folders: a change to any source compiled code is built from
removes the cached code, since numba checks a cached function against its own file only."""

from __future__ import annotations

from pathlib import Path

from rdrkit import _jit


def _package(tmp_path: Path) -> Path:
    root = tmp_path / "pkg"
    for name in ("agents", "classifier", "envs"):
        (root / name).mkdir(parents=True)
        (root / name / "a.py").write_text(f"# {name}\n")
    (root / "_jit.py").write_text("# jit\n")
    (root / "tui").mkdir()
    (root / "tui" / "app.py").write_text("# not compiled\n")
    return root


def test_the_digest_follows_every_compiled_source_and_nothing_else(tmp_path):
    root = _package(tmp_path)
    before = _jit.sources_digest(root)
    assert _jit.sources_digest(root) == before
    (root / "tui" / "app.py").write_text("# changed, but nothing compiled reads it\n")
    assert _jit.sources_digest(root) == before
    for changed in ("agents/a.py", "envs/a.py", "classifier/a.py", "_jit.py"):
        (root / changed).write_text("# changed\n")
        after = _jit.sources_digest(root)
        assert after != before, changed
        before = after
    (root / "agents" / "b.py").write_text("")  # a new module counts too
    assert _jit.sources_digest(root) != before


def test_a_stale_folder_loses_its_cache_files_and_a_stamped_one_keeps_them(tmp_path):
    folder = tmp_path / "__pycache__"
    folder.mkdir()
    cached = [folder / "kernel.run-219.py311.nbi", folder / "kernel.run-219.py311.1.nbc"]
    other = folder / "kernel.cpython-311.pyc"
    for path in (*cached, other):
        path.write_bytes(b"x")
    assert _jit.forget_stale(folder, "one") == 2  # no stamp yet: what is there is of unknown code
    assert not any(p.exists() for p in cached) and other.exists()
    assert (folder / _jit.STAMP).read_text() == "one"
    for path in cached:
        path.write_bytes(b"x")
    assert _jit.forget_stale(folder, "one") == 0  # the same sources: the cache stays
    assert all(p.exists() for p in cached)
    assert _jit.forget_stale(folder, "two") == 2  # the sources changed
    assert not any(p.exists() for p in cached) and (folder / _jit.STAMP).read_text() == "two"
    assert [p.name for p in folder.iterdir() if p.name.startswith(_jit.STAMP)] == [_jit.STAMP]


def test_every_compiled_function_s_folder_is_stamped_with_the_package_s_digest():
    import rdrkit.agents.kernel  # compiled functions in agents/ and envs/
    import rdrkit.classifier.programs_kernel

    assert rdrkit.agents.kernel.run and rdrkit.classifier.programs_kernel.holds
    digest = _jit.sources_digest()
    for name in ("agents", "classifier", "envs"):
        stamp = Path(_jit.__file__).parent / name / "__pycache__" / _jit.STAMP
        assert stamp.read_text() == digest, name
