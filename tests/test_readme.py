"""The README's two commands are real: CI runs exactly its test command."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _bash_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"```bash\n(.*?)\n```", text, flags=re.S)


def _steps(block: str) -> list[str]:
    """The commands of a block written as one `&&` chain over `\\`-continued lines."""
    lines = block.splitlines()
    # One command: every line but the last continues onto the next.
    assert all(ln.endswith("\\") for ln in lines[:-1]), block
    assert not lines[-1].endswith("\\"), block
    joined = " ".join(ln[:-1] if ln.endswith("\\") else ln for ln in lines)
    return [s.strip() for s in joined.split("&&")]


def _ci_commands() -> list[str]:
    """The commands of .ci/run (comments, the shell options and the cd left out)."""
    lines = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()]
    return [ln for ln in lines if ln and not ln.startswith("#") and not ln.startswith(("set ", "cd "))]


INSTALL = [
    "python3 -m venv .venv",
    ". .venv/bin/activate",
    "python -m pip install torch==2.13.0",  # torch's local CPU build first ...
    'python -m pip install -e ".[rl,test,ray,zoo]"',  # ... then the package with its extras
]


def test_readme_gives_two_commands_that_set_up_from_scratch():
    blocks = _bash_blocks()
    assert len(blocks) >= 2
    main_job, tests = (_steps(b) for b in blocks[:2])
    assert main_job[:4] == INSTALL and len(main_job) == 5
    assert main_job[4].startswith("mount-env benchmark ")
    assert tests[:4] == INSTALL and len(tests) == 5


def test_ci_runs_exactly_the_readme_test_command():
    steps = _steps(_bash_blocks()[1])
    ci = _ci_commands()
    # .ci/run is the README's test command, step for step, and then the soak run.
    assert ci[: len(steps)] == steps
    assert steps[-1] == "python -m pytest -q"
    assert ci[len(steps) :] == ["python benchmarks/soak_envs.py"]
