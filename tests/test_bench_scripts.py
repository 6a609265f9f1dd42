"""The speed benchmarks' own arguments: a bad one is one line naming it, exit 2, before any
work (the benchmarks themselves are run by hand; docs/environments.md has their figures)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_envs  # noqa: E402  (benchmarks/ is no package)


@pytest.mark.parametrize("base", ["nosuch", "", "--help", "0" * 40, "HEAD~100000", "HEAD:README.md"])
def test_a_base_that_is_no_commit_is_one_line_exit_2(base):
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_envs.py"), "--against-base",
                           f"--base={base}"], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 2, done.stderr
    assert done.stdout == "" and done.stderr.count("\n") == 1 and "argument --base" in done.stderr, done.stderr


@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="not a git checkout")
def test_a_commit_of_the_repository_is_a_base():
    assert bench_envs._is_commit("HEAD")
    assert not bench_envs._is_commit("HEAD:README.md")  # a file, not a commit


def test_without_the_default_base_the_comparison_is_skipped_not_refused(monkeypatch, capsys):
    """A shallow clone lacks the default commit: the benchmark says so in a line and goes on
    (here: the comparison alone, so nothing more runs)."""
    monkeypatch.setattr(bench_envs, "_is_commit", lambda name: False)
    monkeypatch.setattr(sys, "argv", ["bench_envs.py", "--against-base"])
    monkeypatch.setattr(bench_envs, "against_base", lambda *a: pytest.fail("compared without a base"))
    bench_envs.main()
    assert capsys.readouterr().out == f"(no comparison with {bench_envs.DEFAULT_BASE}: not in this repository, " \
                                      "e.g. a shallow clone)\n"


def test_an_episode_is_one_reset_and_all_its_steps():
    """The whole-episode figure times what training sees: a reset, then every step of the
    episode (and counts N env-steps per step)."""
    from mount_env.envs.vector import HydroMountVectorEnv

    env = HydroMountVectorEnv(num_envs=2)
    calls = {"reset": 0, "step": 0}
    reset, step = env.reset, env.step

    def counted(name, fn):
        def call(*args, **kwargs):
            calls[name] += 1
            return fn(*args, **kwargs)
        return call

    env.reset, env.step = counted("reset", reset), counted("step", step)
    rates = bench_envs.episode_rates({"one": env}, 2, rounds=1)
    n_ctrl = env.core.n_ctrl
    assert n_ctrl == 1000
    assert calls == {"reset": 2, "step": 5 + n_ctrl}  # (the warm-up: a reset and 5 steps)
    assert 0 < rates["one"] < float("inf")
