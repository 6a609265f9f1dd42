"""The project's own checks on its code: ruff with the rule set pinned in pyproject.toml
(pycodestyle, pyflakes, import order, bugbear, pyupgrade, complexity <= 15, 120 columns)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_passes():
    ruff = shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff is not installed (it comes with the [test] extra)")
    out = subprocess.run([ruff, "check", "--output-format", "concise", str(ROOT)], capture_output=True, text=True,
                         cwd=ROOT, check=False)
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_package_ships_its_type_information():
    assert (ROOT / "mount_env" / "py.typed").is_file()
    assert (ROOT / "agents" / "py.typed").is_file()
    text = (ROOT / "pyproject.toml").read_text()
    assert '"py.typed"' in text
