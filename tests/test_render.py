"""Rendering: the frames' size and content, determinism, the time a frame shows and advances
(the rule ``metadata["render_fps"]`` is documented with), the batched env's frames, and no
matplotlib on the ``rgb_array`` path. Its speed is measured by ``benchmarks/bench_envs.py
--render``, not here."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from mount_env.envs.render import (
    BAND_COLOUR,
    F_COLOUR,
    F_PANEL,
    HEIGHT,
    P_COLOUR,
    P_PANEL,
    WIDTH,
    WINDOW,
    EpisodeTrace,
    FrameRenderer,
)
from mount_env.envs.vector import HydroMountVectorEnv

ROOT = Path(__file__).resolve().parents[1]
ID = "mount_env/HydroMount-v0"


def _inside(frame: np.ndarray, panel: tuple[int, int, int, int]) -> np.ndarray:
    y0, y1, x0, x1 = panel
    return frame[y0:y1, x0:x1]


def _of_colour(frame: np.ndarray, panel: tuple[int, int, int, int], colour: tuple[int, int, int]) -> np.ndarray:
    """(rows, cols) mask of the panel's pixels of ``colour``."""
    return np.all(_inside(frame, panel) == np.array(colour, dtype=np.uint8), axis=-1)


def _frames(env_id: str, seed: int, n: int, **kw) -> list[np.ndarray]:
    env = gym.make(env_id, render_mode="rgb_array", **kw)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [env.render()]
    for _ in range(n):
        env.step(env.action_space.sample())
        out.append(env.render())
    return out


def test_a_frame_is_an_rgb_image_of_the_fixed_size_with_both_traces_and_the_band():
    frames = _frames(ID, 0, 60)
    for f in frames:
        assert f.shape == (HEIGHT, WIDTH, 3) == (384, 512, 3) and f.dtype == np.uint8
    first, last = frames[0], frames[-1]
    assert not _of_colour(first, F_PANEL, F_COLOUR).any() and not _of_colour(first, P_PANEL, P_COLOUR).any()
    assert _of_colour(first, F_PANEL, BAND_COLOUR).sum() > 1000  # the band is drawn from the start
    assert _of_colour(last, F_PANEL, F_COLOUR).sum() > 100
    assert _of_colour(last, P_PANEL, P_COLOUR).sum() > 50
    # every step adds to the picture
    assert all(not np.array_equal(a, b) for a, b in zip(frames[1:], frames[2:], strict=False))


@pytest.mark.parametrize("env_id", ["mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0",
                                    "mount_env/HydroMountCycle-v0"])
def test_the_same_seed_draws_the_same_frames(env_id):
    a, b = _frames(env_id, 3, 15), _frames(env_id, 3, 15)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[-1], _frames(env_id, 4, 15)[-1])


@pytest.mark.parametrize("control_rate", [1000.0, 500.0])
def test_a_frame_per_step_advances_the_picture_by_one_step_of_simulated_time(control_rate):
    """The rule the docs give render_fps with: a frame shows WINDOW seconds and each step's
    frame moves on by the step's time, 1/control_rate; a video of them at render_fps plays
    at render_fps/control_rate x real time."""
    env = gym.make(ID, render_mode="rgb_array", control_rate=control_rate)
    assert env.metadata["render_fps"] == 30
    env.reset(seed=0)
    x0, x1 = F_PANEL[2], F_PANEL[3]
    n_fill = int(round(WINDOW * control_rate))
    for n in range(1, n_fill):
        *_, info = env.step(np.array([0.0], dtype=np.float32))
        assert info["t"] == pytest.approx(n / control_rate)
        if n % 10 == 0:  # until the window is full the trace ends where the time is
            cols = np.nonzero(_of_colour(env.render(), F_PANEL, F_COLOUR).any(axis=0))[0]
            assert abs(cols.max() - n / control_rate / WINDOW * (x1 - x0)) <= 2
    renderer = FrameRenderer((4e4, 1.013e5))
    trace = env.unwrapped._trace
    for n in range(n_fill, n_fill + 5):
        env.step(np.array([0.0], dtype=np.float32))
        renderer.frame(trace, 10.0)
        assert renderer.span == pytest.approx((n / control_rate - WINDOW, n / control_rate))


def test_the_picture_scrolls_by_the_time_between_frames():
    """A pulse in the force moves left by dt / WINDOW of the panel's width per dt."""
    rate, per_step = 5000.0, 5
    trace = EpisodeTrace()
    renderer = FrameRenderer((4e4, 1.013e5))
    width = F_PANEL[3] - F_PANEL[2]

    def pulse_column() -> float:
        mask = _of_colour(renderer.frame(trace, 10.0), F_PANEL, F_COLOUR)
        top = mask[: mask.shape[0] // 4].any(axis=0)  # the pulse reaches the panel's top quarter
        return float(np.nonzero(top)[0].mean())

    k = 0
    seen = []
    for step in range(400):
        t = (k + 1 + np.arange(per_step)) / rate
        F = np.where(np.abs(t - 0.1) < 1.5e-3, 100.0, 0.0)
        k += per_step
        trace.add_step(t, F, t[-1], 9e4)
        if step + 1 in (250, 270, 290):
            seen.append((pulse_column(), renderer.span))
    (c1, s1), (c2, s2), (c3, s3) = seen
    assert s2[1] - s1[1] == pytest.approx(20 * per_step / rate)
    for a, b in ((c1, c2), (c2, c3)):
        assert a - b == pytest.approx(20 * per_step / rate / WINDOW * width, abs=1.0)


def test_the_trace_keeps_only_the_window_whatever_the_episode_s_length():
    trace = EpisodeTrace()
    rate, per_step = 5000.0, 5
    for k in range(20_000):  # 20 s
        t = (k * per_step + 1 + np.arange(per_step)) / rate
        trace.add_step(t, np.sin(t), t[-1], 1e5)
    assert trace.F.t.size <= 2 * (WINDOW * rate + 2 * per_step) + 2
    t, F = trace.F.since(trace.t_last - WINDOW)
    assert t[0] <= trace.t_last - WINDOW < t[1] and t[-1] == trace.t_last == 20.0
    np.testing.assert_array_equal(F, np.sin(t))
    assert np.all(np.diff(t) > 0)
    trace.clear()
    assert trace.t_last == 0.0


def test_a_clone_draws_the_original_s_frame_and_the_checker_accepts_rendering():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ID, render_mode="rgb_array")
    env.reset(seed=1)
    for _ in range(30):
        env.step(np.array([0.2], dtype=np.float32))
    twin = env.unwrapped.clone()
    np.testing.assert_array_equal(twin.render(), env.render())
    check_env(gym.make(ID, render_mode="rgb_array").unwrapped)


def test_the_batched_env_s_frames_are_the_single_envs_frames():
    n = 2
    venv = gym.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point", render_mode="rgb_array")
    assert venv.metadata["render_fps"] == 30
    venv.reset(seed=5)
    singles = [gym.make(ID, render_mode="rgb_array") for _ in range(n)]
    for i, e in enumerate(singles):
        e.reset(seed=5 + i)
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = rng.uniform(-1, 1, (n, 1)).astype(np.float32)
        venv.step(a)
        for i, e in enumerate(singles):
            e.step(a[i])
    for frame, e in zip(venv.render(), singles, strict=True):
        np.testing.assert_array_equal(frame, e.render())


def test_a_same_step_autoreset_starts_the_next_episode_s_picture_empty():
    venv = HydroMountVectorEnv(num_envs=2, max_episode_steps=5, autoreset_mode="SameStep", render_mode="rgb_array")
    venv.reset(seed=0)
    for _ in range(4):
        venv.step(np.zeros((2, 1), dtype=np.float32))
    assert all(_of_colour(f, F_PANEL, F_COLOUR).any() for f in venv.render())
    *_, truncated, _ = venv.step(np.zeros((2, 1), dtype=np.float32))
    assert truncated.all()
    assert not any(_of_colour(f, F_PANEL, F_COLOUR).any() for f in venv.render())


def _run(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, "PYTHONPATH": str(ROOT), **env}, check=False, timeout=300)


def test_rgb_array_rendering_imports_no_matplotlib():
    out = _run("""
        import sys
        import gymnasium as gym
        import numpy as np
        import mount_env

        env = gym.make("mount_env/HydroMount-v0", render_mode="rgb_array")
        env.reset(seed=0)
        for _ in range(5):
            env.step(np.zeros(1, dtype=np.float32))
        assert env.render().shape == (384, 512, 3)
        venv = gym.make_vec("mount_env/HydroMount-v0", num_envs=2, vectorization_mode="vector_entry_point",
                            render_mode="rgb_array")
        venv.reset(seed=0)
        venv.step(np.zeros((2, 1), dtype=np.float32))
        assert len(venv.render()) == 2
        assert "matplotlib" not in sys.modules, "matplotlib was imported"
    """)
    assert out.returncode == 0, out.stderr


def test_human_mode_shows_the_frames_in_one_window_it_reuses():
    out = _run("""
        import warnings
        warnings.simplefilter("ignore")  # (Agg is not interactive)
        import gymnasium as gym
        import matplotlib.pyplot as plt
        import numpy as np
        import mount_env

        human = gym.make("mount_env/HydroMount-v0", render_mode="human")
        rgb = gym.make("mount_env/HydroMount-v0", render_mode="rgb_array")
        for e in (human, rgb):
            e.reset(seed=0)
        for _ in range(4):
            for e in (human, rgb):
                e.step(np.array([0.5], dtype=np.float32))
            assert len(plt.get_fignums()) == 1
        assert human.render() is None
        shown = plt.gcf().axes[0].images[0].get_array()
        assert np.array_equal(np.asarray(shown), rgb.render())
        human.close()
        assert plt.get_fignums() == []
    """, MPLBACKEND="Agg")
    assert out.returncode == 0, out.stderr
