"""The sigma-delta modulator (agents.modulator): the on/off valve follows a continuous command."""

from __future__ import annotations

import numpy as np
import pytest

from agents.benchmark import make_controller, score_episode
from agents.modulator import SigmaDelta


def test_the_valve_s_running_sum_tracks_the_command_s_within_half_a_step():
    rng = np.random.default_rng(0)
    u = rng.uniform(-0.2, 1.2, 5000)  # outside [0, 1] is clipped first
    m = SigmaDelta()
    y = np.array([m.step(v) for v in u])
    assert set(np.unique(y)) == {0, 1}
    gap = np.cumsum(np.clip(u, 0.0, 1.0)) - np.cumsum(y)
    assert np.abs(gap).max() <= 0.5 + 1e-12


@pytest.mark.parametrize("u, ones", [(0.0, 0), (1.0, 10), (0.3, 3), (0.5, 5), (0.75, 7)])
def test_a_constant_command_gives_its_duty(u, ones):
    m = SigmaDelta()
    assert sum(m.step(u) for _ in range(10)) in (ones, ones + 1)


def test_reset_forgets_the_error_and_a_non_finite_command_is_refused():
    m = SigmaDelta()
    first = [m.step(0.3) for _ in range(7)]
    m.reset()
    assert [m.step(0.3) for _ in range(7)] == first
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError, match="finite"):
            m.step(bad)


def test_fxlms_on_the_on_off_valve_beats_phase_switching_at_idle():
    """Switching at the control rate, the on/off valve plays FxLMS's command: far more reduction
    than one pulse per period (measured 24 dB against 4 dB at idle on the model)."""
    onoff = score_episode(make_controller("fxlms-onoff"), 0, "idle")
    phase = score_episode(make_controller("phase"), 0, "idle")
    assert onoff["controller"] == "fxlms-onoff"
    assert onoff["score_db"] > 18.0 and onoff["score_db"] > phase["score_db"] + 10.0
    assert 0.3 < onoff["duty"] < 0.7
