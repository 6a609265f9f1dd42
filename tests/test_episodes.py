"""What an episode plays: scenario lists, reset options, domain randomisation of the plant.

Equivalences are bit for bit where the same numbers take the same path (a scenario or a
plant fixed through ``reset(options=...)`` against an env made with it), and to a tight
tolerance where the path differs (an actuator unit scaled per env against one built so).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

from mount_env.envs.config import SCENARIOS_MAX
from mount_env.envs.sb3 import make_sb3_vec_env
from mount_env.errors import ConfigError
from mount_env.params import ActuatorParams, MountParams, NonlinearParams

ID = "mount_env/HydroMount-v0"


def _play(env, seed: int, options: dict | None = None, steps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Rewards and forces of one episode under a fixed random action sequence."""
    env.reset(seed=seed, options=options)
    rng = np.random.default_rng(seed + 100)
    rewards, forces, done, k = [], [], False, 0
    while not done and (steps is None or k < steps):
        _, r, term, trunc, info = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        rewards.append(r)
        forces.append(info["F_T"])
        done, k = term or trunc, k + 1
    return np.array(rewards), np.concatenate(forces)


def _vec(n: int, **kw):
    return gym.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point", **kw)


# ---------------------------------------------------------------------------- scenario lists


def test_a_scenario_list_draws_each_episode_s_scenario_and_ends_it_at_its_own_length():
    env = gym.make(ID, scenario="idle,idle-load,runup")
    lengths = {"idle": 1000, "idle-load": 2000, "runup": 3000}
    refs = {s: gym.make(ID, scenario=s).unwrapped.core.F_ref for s in lengths}
    seen = set()
    for seed in range(16):
        _, info = env.reset(seed=seed)
        name = info["scenario"]
        seen.add(name)
        assert env.unwrapped.n_steps == lengths[name] and env.unwrapped.scenario_name == name
        assert info["F_ref"] == refs[name]  # each scenario's own passive reference
        rewards, _ = _play(env, seed)
        assert rewards.size == lengths[name]
    assert seen == set(lengths)  # 16 draws of 3: all seen with these seeds


def test_a_scenario_fixed_by_reset_options_plays_what_an_env_made_with_it_plays():
    """Same seed, same actions: bit for bit (the list's longest scenario sets the buffers,
    runup is the longest here, so the excitation is realised over the same times)."""
    listed = gym.make(ID, scenario=["idle", "runup"])
    alone = gym.make(ID, scenario="runup")
    r1, f1 = _play(listed, 3, {"scenario": "runup"})
    r2, f2 = _play(alone, 3)
    assert np.array_equal(r1, r2) and np.array_equal(f1, f2)


def test_an_env_grows_for_a_longer_scenario_given_at_reset_and_goes_back_to_its_own():
    env = gym.make(ID, scenario="idle")
    assert _play(env, 0, {"scenario": "runup"})[0].size == 3000
    _, info = env.reset(seed=0)
    assert info["scenario"] == "idle" and env.unwrapped.n_steps == 1000
    assert _play(env, 0)[0].size == 1000


@pytest.mark.parametrize(
    "bad, match",
    [
        ([], "got 0 scenarios"),
        (["idle", 3], "item 1 is 3"),
        ("idle,bogus", "item 1 .'bogus'."),
        (["idle"] * (SCENARIOS_MAX + 1), f"got {SCENARIOS_MAX + 1} scenarios"),
        (["idle", ""], "item 1 is ''"),
    ],
)
def test_a_bad_scenario_list_is_refused_naming_the_item(bad, match):
    with pytest.raises(ConfigError, match=match):
        gym.make(ID, scenario=bad)


# ---------------------------------------------------------------------------- plants per episode


def test_a_plant_given_at_reset_equals_an_env_made_with_that_plant():
    """The force bit for bit; the reward's scale F_ref stays the configured plant's (as under
    domain randomisation), so the rewards differ by it."""
    base = MountParams.from_yaml("identified")
    changed = {"k_p": base.k_p * 1.2, "c_2": base.c_2 * 0.8}
    env = gym.make(ID)
    r1, f1 = _play(env, 5, {"plant": changed})
    made = gym.make(ID, plant=base.replace(**changed))
    r2, f2 = _play(made, 5)
    assert np.array_equal(f1, f2) and not np.array_equal(r1, r2)
    assert env.unwrapped.core.F_ref == gym.make(ID).unwrapped.core.F_ref != made.unwrapped.core.F_ref


def test_nonlinear_aspects_given_at_reset_equal_an_env_made_with_them():
    f1 = _play(gym.make(ID), 2, {"nonlinear": "true"}, steps=300)[1]
    f2 = _play(gym.make(ID, nonlinear="true"), 2, steps=300)[1]
    assert np.array_equal(f1, f2)


def test_an_actuator_unit_given_at_reset_equals_an_env_made_with_that_actuator():
    """p_vac and tau_v enter as the unit's own; C and V_a as the chamber rate's factor
    C V_a0 / (C_0 V_a) on backward Euler's step: the same equation, rounded otherwise."""
    a = ActuatorParams.from_yaml("pneumatic")
    unit = {"p_vac": a.p_vac * 1.1, "V_a": a.V_a * 0.9, "C": a.C * 1.15, "tau_v": a.tau_v * 1.2}
    r1, f1 = _play(gym.make(ID), 1, {"actuator": unit}, steps=400)
    r2, f2 = _play(gym.make(ID, actuator=a.replace(**unit)), 1, steps=400)
    np.testing.assert_allclose(f1, f2, rtol=0, atol=1e-9 * np.abs(f2).max())
    nominal = _play(gym.make(ID), 1, steps=400)[1]
    assert np.abs(f1 - nominal).max() > 1e-3 * np.abs(nominal).max()  # the unit does change the force


def test_batched_reset_options_per_sub_env_equal_single_envs_given_the_same():
    base = MountParams.from_yaml("identified")
    plants = [None, {"k_p": base.k_p * 1.3}, None, {"k_1": base.k_1 * 0.7}]
    scen = ["runup", None, "idle", "idle"]
    venv = _vec(4, scenario="idle,runup")
    venv.reset(seed=10, options={"plant": plants, "scenario": scen})
    single = []
    for i in range(4):
        e = gym.make(ID, scenario="idle,runup")
        opts = {k: v for k, v in (("plant", plants[i]), ("scenario", scen[i])) if v is not None}
        e.reset(seed=10 + i, options=opts)
        single.append(e)
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = rng.uniform(-1, 1, (4, 1)).astype(np.float32)
        _, rv, *_ = venv.step(a)
        rs = [e.step(a[i])[1] for i, e in enumerate(single)]
        assert np.array_equal(rv, rs)


def test_sb3_set_options_reaches_the_batched_env():
    venv = make_sb3_vec_env(ID, n_envs=2, seed=0, scenario="idle,runup")
    venv.set_options([{"scenario": "runup"}, {"scenario": "idle"}])
    venv.reset()
    assert list(venv.venv.venv.scenario_names()) == ["runup", "idle"]


@pytest.mark.parametrize(
    "options, match",
    [
        ({"bogus": 1}, "unknown key.*'bogus'"),
        ({"plant": {"k_p": math.nan}}, "reset option 'plant'"),
        ({"plant": {"no_such": 1.0}}, "reset option 'plant'"),
        ({"plant": "no/such/file.yaml"}, "reset option 'plant'"),
        ({"actuator": {"A_a": 1e-3}}, "A_a differ"),
        ({"actuator": 3}, "reset option 'actuator'"),
        ({"nonlinear": {"beta": -1.0}}, "reset option 'nonlinear'"),
        ({"scenario": "bogus"}, "reset option 'scenario'"),
        ({"scenario": ["idle", "idle", "idle"]}, "list of 3, expected one value or 1"),
        ("idle", "expected a mapping"),
    ],
)
def test_bad_reset_options_are_refused_naming_them_and_the_env_still_works(options, match):
    env = gym.make(ID)
    with pytest.raises(ConfigError, match=match):
        env.reset(seed=0, options=options)
    _, info = env.reset(seed=0)
    assert info["scenario"] == "idle" and env.unwrapped.n_steps == 1000


# ---------------------------------------------------------------------------- randomisation


def test_nonlinear_randomisation_draws_strengths_log_uniformly_within_the_spread():
    f = 2.0
    env = gym.make(ID, randomize_nonlinear=f)
    true = NonlinearParams.from_yaml("true")
    ratios = []
    for seed in range(40):
        drawn = env.reset(seed=seed)[1]["params"]
        ratios.append([drawn[k] / getattr(true, k) for k in ("c_q1", "c_q2", "beta")])
    logs = np.log(ratios)
    assert np.all(np.abs(logs) <= math.log(f)) and logs.min() < -0.5 * math.log(f) < 0.5 * math.log(f) < logs.max()
    off = gym.make(ID).reset(seed=0)[1]["params"]
    assert off == {}  # switched off by default: nothing drawn


def test_actuator_randomisation_draws_each_unit_field_within_its_half_range():
    h = 0.15
    env = gym.make(ID, randomize_actuator=h)
    a = ActuatorParams.from_yaml("pneumatic")
    rel = np.array([[env.reset(seed=s)[1]["params"][k] / getattr(a, k) - 1 for k in ("p_vac", "V_a", "C", "tau_v")]
                    for s in range(40)])
    assert np.all(np.abs(rel) <= h) and rel.min() < -h / 2 and rel.max() > h / 2


def test_randomised_episodes_are_deterministic_in_their_seed():
    kw = {"scenario": "idle,runup", "randomize": "sigma", "randomize_nonlinear": 3.0, "randomize_actuator": 0.2}
    r1, f1 = _play(gym.make(ID, **kw), 7, steps=300)
    r2, f2 = _play(gym.make(ID, **kw), 7, steps=300)
    assert np.array_equal(r1, r2) and np.array_equal(f1, f2)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"randomize_nonlinear": 0.5}, "randomize_nonlinear.*expected 0 .off. or a spread factor"),
        ({"randomize_nonlinear": math.nan}, "randomize_nonlinear"),
        ({"randomize_nonlinear": 1e300}, "randomize_nonlinear"),
        ({"randomize_nonlinear": "2"}, "randomize_nonlinear"),
        ({"randomize_actuator": 0.6}, "randomize_actuator"),
        ({"randomize_actuator": -0.1}, "randomize_actuator"),
        ({"randomize_actuator": math.inf}, "randomize_actuator"),
    ],
)
def test_bad_randomisation_arguments_are_refused_naming_them(kw, match):
    with pytest.raises(ConfigError, match=match):
        gym.make(ID, **kw)
