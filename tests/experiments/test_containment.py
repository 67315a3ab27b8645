"""Output stays inside --out: hostile manifests, symbolic links and malformed files are refused."""

from __future__ import annotations

import io
import json

import pytest

from rdrkit.cli import main
from rdrkit.experiments import OutputConflictError, run_experiments
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.store import ManifestError
from tests.experiments.conftest import FAKE_ENGINE, tiny_specs


def _run(specs, out, **kw):
    return run_experiments(
        specs, out, engine=FAKE_ENGINE, progress=PlainProgress(io.StringIO()), jobs=1, chunk_runs=2, **kw
    )


def _victim(tmp_path):
    victim = tmp_path / "victim"
    (victim / "keep").mkdir(parents=True)
    (victim / "keep" / "data.txt").write_text("precious")
    return victim


@pytest.mark.parametrize("hostile", ["../../victim", "ABSOLUTE", ""])
def test_a_hostile_manifest_name_is_a_located_error_and_nothing_is_deleted(tmp_path, engine_log, hostile):
    victim = _victim(tmp_path)
    out = tmp_path / "a" / "out"
    _run(tiny_specs(), out)
    name = str(victim / "keep") if hostile == "ABSOLUTE" else hostile
    manifest = json.loads((out / "manifest.json").read_text())
    manifest["experiments"][name] = {"hash": "0", "spec": {}}
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2))
    with pytest.raises(ManifestError) as caught:
        _run(tiny_specs(), out, force=True)
    message = str(caught.value)
    assert message.startswith(f"{out / 'manifest.json'}:") and ": error: " in message
    line = int(message.split(":")[1])
    assert json.dumps(name) in (out / "manifest.json").read_text().splitlines()[line - 1]
    assert (victim / "keep" / "data.txt").read_text() == "precious"


@pytest.mark.parametrize(
    "text", ["{not json", "[]", '{"experiments": 3}', '{"experiments": {"UQL": {"spec": {}}}}', b"\xff\xfe"]
)
def test_a_malformed_manifest_is_a_located_error_on_the_command_line(tmp_path, capsys, text):
    out = tmp_path / "out"
    out.mkdir()
    path = out / "manifest.json"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    config = tmp_path / "c.toml"
    config.write_text('[experiments.UQL]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\n')
    code = main(["experiment", str(config), "--runs", "1", "--episodes", "1", "--out", str(out), "--force"])
    err = capsys.readouterr().err.splitlines()
    assert code == 2 and "internal error" not in "\n".join(err)
    assert err[0].startswith(f"{config}: 1 experiment")  # the size line, then the located error
    assert err[1:] == [next(line for line in err if line.startswith(f"{path}:"))] and ": error: " in err[1]
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json"]  # nothing written


@pytest.mark.parametrize("link", ["runs/UQL", "figures"])
def test_symbolic_links_out_of_the_directory_are_not_followed(tmp_path, engine_log, link):
    victim = _victim(tmp_path)
    out = tmp_path / "out"
    _run(tiny_specs(), out)
    target = out / link
    if target.is_dir():
        import shutil

        shutil.rmtree(target)
    else:
        target.unlink()
    target.symlink_to(victim / "keep", target_is_directory=True)
    before = sorted(p.name for p in (victim / "keep").iterdir())
    with pytest.raises(OutputConflictError, match="symbolic link"):
        _run(tiny_specs(), out, force=True)
    assert sorted(p.name for p in (victim / "keep").iterdir()) == before
    assert (victim / "keep" / "data.txt").read_text() == "precious"
