"""The package's promises: a light import, environments registered in either import order."""

import subprocess
import sys


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_import_rdrkit_is_light():
    heavy = _run(
        "import sys, rdrkit, rdrkit.cli, rdrkit.engine, rdrkit.kb;"
        "print(sorted(m for m in ('numpy', 'gymnasium', 'textual', 'pymunk', 'matplotlib') if m in sys.modules))"
    )
    assert heavy == "[]"


def test_envs_registered_when_gymnasium_imported_after_rdrkit():
    ids = _run(
        "import rdrkit, gymnasium;print(sorted(k for k in gymnasium.registry if k.startswith('rdrkit/')))"
    )
    assert "rdrkit/MountainCar-v0" in ids and "rdrkit/SelfDrivingCar-v0" in ids


def test_envs_registered_when_gymnasium_imported_before_rdrkit():
    ids = _run(
        "import gymnasium, rdrkit;print(sorted(k for k in gymnasium.registry if k.startswith('rdrkit/')))"
    )
    assert "rdrkit/MountainCar-v0" in ids and "rdrkit/SelfDrivingCar-v0" in ids


def test_cli_without_command_prints_help_and_exits_2():
    out = subprocess.run([sys.executable, "-m", "rdrkit"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "check" in out.stdout and "teach" in out.stdout


def test_cli_unknown_option_is_a_usage_error():
    out = subprocess.run(
        [sys.executable, "-m", "rdrkit", "--bogus"], capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 2 and "error" in out.stderr and "Traceback" not in out.stderr


def test_version_is_the_distributions():
    from importlib.metadata import version

    import rdrkit

    assert rdrkit.__version__ == version("rdrkit")
    assert _run("import rdrkit; print(rdrkit.__version__)") == version("rdrkit")


def test_dir_shows_the_public_api_only():
    import rdrkit

    shown = {name for name in dir(rdrkit) if not name.startswith("__")}
    assert shown == set(rdrkit.__all__) - {"__version__"}
    assert "__version__" in dir(rdrkit)
    for name in rdrkit.__all__:
        assert getattr(rdrkit, name) is not None
