"""RL Zoo's corners: record_video through mount_env.zoo (record_video has no --gym-packages),
and the [zoo] extra holding what `rl_zoo3.train -optimize` needs."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from mount_env import zoo

ROOT = Path(__file__).resolve().parents[1]


def _requirement_names(extra: str) -> set[str]:
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    import re

    return {re.split(r"[<>=!~\[; ]", r, maxsplit=1)[0].lower().replace("_", "-")
            for r in project["optional-dependencies"][extra]}


def test_the_zoo_extra_brings_what_optimize_needs():
    """`rl_zoo3.train -optimize` samples with optuna and, after the last trial, writes its
    report with optuna's trials_dataframe(), which needs pandas (rl_zoo3 lists pandas only in
    its [plots] extra): without it the search dies at its very end."""
    assert {"rl-zoo3", "optuna", "pandas"} <= _requirement_names("zoo")


def test_the_control_extra_and_the_test_extra_bring_python_control():
    assert "control" in _requirement_names("control") and "control" in _requirement_names("test")


def _ffmpeg() -> str | None:
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:  # not installed, or no binary for this platform
        return shutil.which("ffmpeg")


def _env(tmp_path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    env["SB3_LOGDIR"] = str(tmp_path / "sb3-log")  # (else SB3's logger makes a /tmp/SB3-<date> folder)
    return env


def test_record_video_plays_an_rl_zoo_run_through_mount_env_zoo(tmp_path):
    """The command of docs/control.md: train a few steps with rl_zoo3.train, then record a short
    video of the run with rl_zoo3.record_video started by mount_env.zoo."""
    pytest.importorskip("rl_zoo3")
    pytest.importorskip("moviepy", reason="record_video writes its video with moviepy")
    if _ffmpeg() is None:
        pytest.skip("no ffmpeg binary (moviepy needs one: imageio-ffmpeg's or the system's)")
    from mount_env.params import config_dir

    conf = config_dir() / "hyperparams" / "ppo.yml"
    train = [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "mount_env/HydroMount-v0",
             "--gym-packages", "mount_env", "--conf-file", str(conf), "-n", "64", "-f", "logs", "--seed", "0",
             "--hyperparams", "n_envs:1", "n_steps:64", "batch_size:64", "n_epochs:1"]
    env = _env(tmp_path)
    out = subprocess.run(train, capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    record = [sys.executable, "-m", "mount_env.zoo", "record_video", "--algo", "ppo", "--env",
              "mount_env/HydroMount-v0", "-f", "logs", "-n", "10", "-o", "videos"]
    out = subprocess.run(record, capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    (video,) = (tmp_path / "videos").glob("*.mp4")
    assert video.name.startswith("final-model-ppo-mount_env-HydroMount-v0") and video.stat().st_size > 1000


def test_mount_env_zoo_refuses_a_missing_or_unknown_script(capsys, monkeypatch):
    assert zoo.main([]) == 2
    assert "usage: python -m mount_env.zoo SCRIPT" in capsys.readouterr().err
    assert zoo.main(["--help"]) == 0
    assert "record_video" in capsys.readouterr().out
    for bad in ("record-video", "os", "../train", ""):
        assert zoo.main([bad, "--algo", "ppo"]) == 2
        err = capsys.readouterr().err
        assert f"script {bad!r} unknown" in err and "record_video, record_training, enjoy, train" in err
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "rl_zoo3" else real(name, *a))
    assert zoo.main(["record_video"]) == 2
    assert "pip install 'mount-env[zoo]'" in capsys.readouterr().err


def test_mount_env_zoo_passes_the_arguments_and_the_exit_status_on(monkeypatch):
    """The script sees its own arguments, as under python -m rl_zoo3.SCRIPT, and its
    SystemExit (argparse's status 2 on a bad option) passes through."""
    pytest.importorskip("rl_zoo3")
    seen = {}

    def fake_run_module(name, run_name, alter_sys):
        seen.update(name=name, run_name=run_name, argv=list(sys.argv))
        raise SystemExit(2)

    monkeypatch.setattr(zoo.runpy, "run_module", fake_run_module)
    argv = sys.argv
    with pytest.raises(SystemExit) as exc:
        zoo.main(["record_video", "--algo", "ppo", "-n", "5"])
    assert exc.value.code == 2 and sys.argv is argv
    assert seen == {"name": "rl_zoo3.record_video", "run_name": "__main__",
                    "argv": ["rl_zoo3.record_video", "--algo", "ppo", "-n", "5"]}
