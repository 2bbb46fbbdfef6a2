"""The core must run on Python 3.8 (the bundled Pyodide 0.17.1): vermin checks every file."""
import pathlib
import subprocess
import sys

from conftest import ROOT

VERMIN = str(pathlib.Path(sys.executable).parent / "vermin")


def vermin(path):
    return subprocess.run([VERMIN, "--target=3.8-", "--violations", "--no-tips", "--eval-annotations",
                           "--backport", "typing", str(path)], capture_output=True, text=True)


def test_core_needs_nothing_newer_than_python_3_8():
    result = vermin(ROOT / "py_core" / "mmlab")
    assert result.returncode == 0, result.stdout + result.stderr


def test_exercises_need_nothing_newer_than_python_3_8():
    """Checks, starters and solutions run in the page's worker too."""
    result = vermin(ROOT / "exercises")
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_check_catches_newer_code(tmp_path):
    newer = tmp_path / "newer.py"
    newer.write_text("import zoneinfo\nfrom functools import cache\n")
    assert vermin(newer).returncode != 0
