"""FxLMS on plants it was not designed on (issue 10): the online secondary-path estimate."""

from __future__ import annotations

import numpy as np
import pytest

from agents.fxlms import FxLMSController
from agents.passive import PassiveController
from agents.rollout import run_episode
from agents.signals import order_db, rms_db
from mount_env.family import family
from mount_env.params import ActuatorParams


class Watched(FxLMSController):
    """FxLMS that keeps the largest weight sum it reached."""

    def reset(self, env, info):
        super().reset(env, info)
        self.peak = 0.0

    def act(self, obs, info):
        action = super().act(obs, info)
        self.peak = max(self.peak, float(np.abs(self.W).sum()))
        return action


def _scores(ctrl, seed=0, **env_kwargs):
    passive = run_episode(PassiveController(), seed=seed, **env_kwargs)
    ep = run_episode(ctrl, seed=seed, **env_kwargs)
    h = passive.F_T.size // 2
    assert np.all((ep.u >= 0.0) & (ep.u <= 1.0))
    return (rms_db(passive.F_T[h:], ep.F_T[h:]),
            order_db(passive.F_T[h:], passive.phase[h:], ep.F_T[h:], ep.phase[h:]))


def _bounded(ctrl):
    assert np.all(np.isfinite(ctrl.W)) and np.all(np.isfinite(ctrl.G))
    assert ctrl.peak <= 0.5 + 1e-9  # the valve's range about u0 = 0.5


@pytest.mark.parametrize("member", family(8, seed=0), ids=lambda m: m.name)
def test_fxlms_holds_on_held_out_plants(member):
    """Every member of the family: below passive, weights bounded (benchmarks/fxlms_family.py has the table)."""
    ctrl = Watched()
    rms, _ = _scores(ctrl, scenario="idle", plant=member.mount, actuator=member.actuator,
                     nonlinear=member.nonlinear)
    assert rms > 0.0
    _bounded(ctrl)


def test_fxlms_keeps_its_performance_on_the_model():
    ctrl = Watched()
    rms, order2 = _scores(ctrl, scenario="idle")
    assert rms >= 30.0  # the offline FxLMS: 39.7 dB on this seed
    assert order2 >= 30.0
    _bounded(ctrl)
    assert abs(ctrl.G[0] - 1.0) < 0.3  # the model's path was right: G stays near 1


def test_fxlms_does_not_diverge_across_idle_speeds():
    ctrl = Watched()
    rms, _ = _scores(ctrl, seed=1, scenario="idle-random")
    assert rms > 10.0
    _bounded(ctrl)


def test_fxlms_turns_with_a_secondary_path_turned_by_180_degrees():
    """A valve 20 ms slower than the model's turns the 2nd order's path by 180 degrees: the
    offline FxLMS climbs the error, the online estimate finds the turn and cancels."""
    slow = ActuatorParams.from_yaml("pneumatic").replace(dead_time=0.02)
    offline, _ = _scores(FxLMSController(online=False), scenario="idle", actuator=slow)
    ctrl = Watched()
    rms, order2 = _scores(ctrl, scenario="idle", actuator=slow)
    assert offline < 0.0
    assert rms > 20.0 and order2 > 20.0
    assert abs(np.degrees(np.angle(ctrl.G[0]))) > 150.0
    _bounded(ctrl)


def test_fxlms_cancels_the_orders_under_road_input():
    """On ``road`` the error's high-pass keeps the road's low-frequency force out of the update
    and the path estimate: 31 dB on the orders on seed 1 (main's raw-error FxLMS: -0.8 dB)."""
    from agents.benchmark import score_episode

    ctrl = FxLMSController()
    row = score_episode(ctrl, 1, "road")
    assert row["score_db"] >= 25.0
    assert abs(ctrl.G[0] - 1.0) < 0.3  # the road no longer pulls the path estimate away
