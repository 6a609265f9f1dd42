"""The README's two commands are real: CI runs exactly its test command."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _bash_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"```bash\n(.*?)\n```", text, flags=re.S)


def test_readme_gives_two_commands_that_set_up_from_scratch():
    blocks = _bash_blocks()
    assert len(blocks) >= 2
    for cmd in blocks[:2]:
        assert cmd.startswith("python3 -m venv .venv && . .venv/bin/activate && ")
        # torch's local CPU build first, then the package with its extras.
        steps = cmd.split(" && ")
        assert steps.index("python -m pip install torch==2.13.0") < steps.index(
            'python -m pip install -e ".[rl,test,ray,zoo]"'
        )


def test_ci_runs_exactly_the_readme_test_command():
    test_cmd = _bash_blocks()[1]
    ci_lines = [
        ln.strip()
        for ln in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
        if ln.strip() and not ln.strip().startswith("#")
    ]
    steps = test_cmd.split(" && ")
    # Every step of the README's command is a line of .ci/run, in the same order.
    positions = [ci_lines.index(s) for s in steps]
    assert positions == sorted(positions)
    assert "pytest" in steps[-1]
