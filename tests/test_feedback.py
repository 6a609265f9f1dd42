"""The feedback baselines (issue 10): PID tuned by optimisation on the model, and the
resonant (internal-model) feedback at the engine orders."""

from __future__ import annotations

import itertools

import gymnasium as gym
import numpy as np
import pytest

from agents.base import design_items
from agents.benchmark import make_controller, score_episode
from agents.passive import PassiveController
from agents.pid import PIDController, pid_score, tune_pid
from agents.resonant import ResonantController
from agents.rollout import run_episode
from agents.signals import rms_db
from mount_env.family import family


@pytest.fixture(scope="module")
def model_items() -> tuple:
    env = gym.make("mount_env/HydroMount-v0", scenario="idle", plant="identified")
    items = design_items(env.unwrapped)
    env.close()
    return items


def test_tuned_pid_gains_are_a_local_optimum(model_items):
    """No +-20 % perturbation of the tuned gains (each alone, and all eight joint sign
    patterns) improves the tuning objective by more than 0.3 dB."""
    gains = np.array(tune_pid(model_items))
    best = pid_score(tuple(gains), model_items)
    factors = [f for i in range(3) for s in (0.8, 1.2) for f in [np.where(np.arange(3) == i, s, 1.0)]]
    factors += [np.array(p) for p in itertools.product((0.8, 1.2), repeat=3)]
    gained = {tuple(f): pid_score(tuple(gains * f), model_items) - best for f in factors}
    assert max(gained.values()) <= 0.3, gained


def test_tuned_pid_reaches_4_5_db_at_idle():
    """Scored on a seed the tuning never saw (it tunes on seed 0)."""
    assert score_episode(PIDController(), 3, "idle", "identified")["rms_db"] >= 4.5


def test_resonant_beats_the_tuned_pid_at_idle():
    pid = score_episode(PIDController(), 4, "idle", "identified")
    resonant = score_episode(make_controller("resonant"), 4, "idle", "identified")
    assert resonant["rms_db"] > pid["rms_db"] + 20.0, (resonant, pid)
    assert resonant["order2_db"] > 40.0


def test_resonant_stays_bounded_across_speeds_and_on_a_family_plant():
    """Designed on the model, it converges (no divergence: less force than passive) over
    600-900 rpm and on a held-out plant."""
    for seed in (1, 2):
        assert score_episode(ResonantController(), seed, "idle-random", "identified")["rms_db"] > 10.0
    m = family(2, seed=0)[1]
    kw = {"plant": m.mount, "actuator": m.actuator, "nonlinear": m.nonlinear}
    for scenario, seed in (("idle", 1), ("idle-random", 2)):
        passive = run_episode(PassiveController(), seed=seed, scenario=scenario, **kw)
        ep = run_episode(ResonantController(), seed=seed, scenario=scenario, **kw)
        h = ep.F_T.size // 2
        assert np.all(np.isfinite(ep.F_T))
        assert rms_db(passive.F_T[h:], ep.F_T[h:]) > 10.0
        # the last quarter is no larger than the third: settled, not growing
        q = ep.F_T.size // 4
        assert np.std(ep.F_T[3 * q :]) <= 1.2 * np.std(ep.F_T[2 * q : 3 * q])
