"""The five generic import names crosswind installs at the top level: exactly those in the wheel,
none of them provided by another distribution of the environment, and a shadowing module named by
the command line instead of met as a stray ImportError."""

import os
import subprocess
import sys
import zipfile
from importlib import metadata
from pathlib import Path

from pipeline.import_names import NAMES

from .conftest import ROOT


def test_a_module_that_shadows_an_import_name_is_refused_by_name(tmp_path):
    (tmp_path / "sim").mkdir()
    (tmp_path / "sim" / "__init__.py").write_text("x = 1\n")
    env = {**os.environ, "PYTHONPATH": f"{tmp_path}{os.pathsep}{ROOT}"}
    p = subprocess.run([sys.executable, "-c", "from pipeline.cli import main; main()", "--help"], cwd=tmp_path,
                       env=env, capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 2
    assert "import name 'sim' resolves to" in p.stderr and str(tmp_path / "sim") in p.stderr
    assert "Traceback" not in p.stderr


def _top_level(dist) -> set[str]:
    """The top-level import names a distribution installs (its top_level.txt, else its files)."""
    text = dist.read_text("top_level.txt")
    if text:
        return {n.strip() for n in text.splitlines() if n.strip()}
    names = set()
    for f in dist.files or ():
        first = Path(str(f)).parts[0]
        if first.endswith((".dist-info", ".egg-info", ".data", ".pth")) or first in ("..", "__pycache__"):
            continue
        names.add(first.removesuffix(".py"))
    return names


def test_no_other_distribution_of_the_environment_installs_one_of_the_names():
    clashes = {}
    for dist in metadata.distributions():
        name = dist.metadata["Name"]
        if name and name.lower() == "crosswind":
            continue
        common = _top_level(dist) & set(NAMES)
        if common:
            clashes[name] = sorted(common)
    assert clashes == {}


def test_the_wheel_installs_exactly_the_five_packages(tmp_path):
    p = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps",
                        "-q", "-w", str(tmp_path)], capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, p.stderr
    (wheel,) = tmp_path.glob("crosswind-*.whl")
    with zipfile.ZipFile(wheel) as z:
        top = {n.split("/")[0] for n in z.namelist()}
        assert {n for n in top if not n.endswith(".dist-info")} == set(NAMES)
        assert all(f"{n}/__init__.py" in z.namelist() for n in NAMES)
        assert "pipeline/import_names.py" in z.namelist()
