"""The built wheel carries the grammar and the paper's knowledge bases: installed (not
editable) in a fresh virtual environment, it parses a bundled knowledge base from outside the
checkout. Builds with ``pip wheel`` (hatchling comes from the package index when it is not
installed); skipped, with the reason, when the wheel cannot be built here."""

import os
import subprocess
import sys
import sysconfig
import textwrap
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CHECK = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    import rdrkit
    from rdrkit.syntax import BUNDLED, bundled_kb, parse
    from rdrkit.syntax.parser import grammar_text
    from importlib import resources
    where = Path(rdrkit.__file__).resolve()
    assert Path(sys.prefix).resolve() in where.parents, where   # the installed copy, not the checkout
    assert resources.files("rdrkit").joinpath("grammars", "rdr.lark").is_file()
    assert grammar_text() == resources.files("rdrkit").joinpath("grammars", "rdr.lark").read_text()
    sizes = [len(bundled_kb(name)) for name in BUNDLED]
    kb = parse("IF 1==1: EXPLORE\\n  IF velocity > 0: GO RIGHT\\n")
    from rdrkit.experiments.verdicts import guide_path
    guide = guide_path()   # what the closing lines of reproduce point to
    assert guide is not None and guide == where.parent / "REPRODUCTION.md", guide
    assert guide.read_text().startswith("# Reproducing"), guide
    print(sizes, len(kb))
    """
)


def test_wheel_installs_and_parses_outside_the_checkout(tmp_path):
    dist = tmp_path / "dist"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(dist), str(ROOT)],
        capture_output=True,
        text=True,
        timeout=180,
    )
    if build.returncode != 0:
        pytest.skip(
            f"cannot build the wheel here (no hatchling, no package index?): {build.stderr.strip()[-300:]}"
        )
    (wheel,) = dist.glob("rdrkit-*.whl")
    env_dir = tmp_path / "venv"
    # Not system_site_packages: inside a venv that inherits the *base* interpreter's packages,
    # not this environment's. The dependencies come from this interpreter's site-packages
    # through a .pth file instead; rdrkit itself only from the wheel.
    venv.create(env_dir, with_pip=False)
    python = env_dir / "bin" / "python"
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    ours = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    Path(site, "_rdrkit_test_deps.pth").write_text("\n".join(sorted(ours)) + "\n")
    install = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q", str(wheel)],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert install.returncode == 0, install.stderr
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    # Without PYTHONPATH: one that names the checkout (as a shell set up for the checkout has)
    # would put the checkout's rdrkit before the installed copy.
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run = subprocess.run(
        [str(python), "-c", CHECK], capture_output=True, text=True, cwd=outside, timeout=120, env=clean
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[3, 4, 4, 4, 3] 2"
    cli = subprocess.run(
        [str(python), "-m", "rdrkit", "check", str(ROOT / "knowledge_bases" / "mc_half.rdr")],
        capture_output=True,
        text=True,
        cwd=outside,
        timeout=120,
        env=clean,
    )
    assert cli.returncode == 0 and ": ok (4 rules" in cli.stdout, cli.stderr
