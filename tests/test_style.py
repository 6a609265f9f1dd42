"""The project's own checks on its code: ruff with the rule set pinned in pyproject.toml
(pycodestyle, pyflakes, import order, bugbear, pyupgrade, complexity <= 15, 120 columns)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_passes():
    if importlib.util.find_spec("ruff") is None:
        pytest.skip("ruff is not installed (it comes with the [test] extra)")
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "--output-format", "concise", str(ROOT)],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert out.returncode == 0, out.stdout + out.stderr


def test_the_package_ships_its_type_information():
    assert (ROOT / "mount_env" / "py.typed").is_file()
    assert (ROOT / "agents" / "py.typed").is_file()
    text = (ROOT / "pyproject.toml").read_text()
    assert '"py.typed"' in text


def test_public_functions_are_typed():
    """Every public function and method of mount_env/ and agents/ annotates its arguments and
    its return (private helpers and compiled kernels may stay bare)."""
    import ast

    missing = []
    for path in sorted([*ROOT.glob("mount_env/**/*.py"), *ROOT.glob("agents/**/*.py")]):
        def visit(nodes, prefix, public, path=path):
            for n in nodes:
                if isinstance(n, ast.ClassDef):
                    visit(n.body, f"{prefix}{n.name}.", public and not n.name.startswith("_"))
                elif isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef) and public and not n.name.startswith("_"):
                    args = [a for a in n.args.args + n.args.kwonlyargs if a.arg not in ("self", "cls")]
                    bare = [a.arg for a in args if a.annotation is None] + (["return"] if n.returns is None else [])
                    if bare:
                        missing.append(f"{path.relative_to(ROOT)}:{n.lineno} {prefix}{n.name} {bare}")

        visit(ast.parse(path.read_text()).body, "", True)
    assert not missing, "\n".join(missing)
