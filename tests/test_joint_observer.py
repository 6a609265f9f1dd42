"""The env's joint observer (``observer="joint"``): slug states and the five unknown
parameters estimated online by the identification's joint EKF, per env, in the compiled step."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

from mount_env.envs.core import JOINT_PRIOR_SIGMA
from mount_env.envs.observation import OBS_ACTION, OBS_BOUND, OBS_PARAM_NAMES, SLUG_SCALE, obs_dim, obs_params
from mount_env.errors import ConfigError
from mount_env.estimation.ekf import N_SLUG
from mount_env.params import MountParams

IDS = ["mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0", "mount_env/HydroMountCycle-v0"]
MODEL = MountParams.from_yaml("identified")
#: a plant the model does not know: k_p 30 % stiffer, c_2 30 % less damped
PLANT = MODEL.replace(k_p=MODEL.k_p * 1.3, c_2=MODEL.c_2 * 0.7)
TRUE_ROWS = np.array([getattr(PLANT, n) / getattr(MODEL, n) - 1.0 for n in OBS_PARAM_NAMES])


def _random_valve(env, seed: int, steps: int, hold: int = 10):
    """Steps of a valve command drawn uniformly in [-1, 1] and held ``hold`` control steps;
    yields what each step returns."""
    rng = np.random.default_rng(seed)
    a = np.zeros(1, dtype=np.float32)
    for k in range(steps):
        if k % hold == 0:
            a = np.array([rng.uniform(-1.0, 1.0)], dtype=np.float32)
        yield env.step(a)


@pytest.mark.parametrize("seed", [0, 1])
def test_parameter_estimates_move_to_the_plant_and_the_slug_states_follow(seed):
    """On a plant 30 % off the model in k_p and c_2, with the valve moving, one idle-random
    episode (1 s) takes the estimates of k_p and c_2 from the model's (errors 23 % and 43 %
    of the plant's values) close to the plant's: measured over seeds 0-5, the errors shrink
    by 26x at least (to 0.9 % and 1.7 % at worst); asked: 10x. The other three, where the
    model is right, stay there (measured within 0.7 %; asked 3 %). The slug-state estimate
    then errs far less than the states observer's, which holds the model's parameters
    (RMS over the second half, measured 18-29x less; asked 5x)."""
    rms = {}
    for observer in ("states", "joint"):
        env = gym.make(IDS[0], scenario="idle-random", plant=PLANT, observer=observer)
        obs, _ = env.reset(seed=seed)
        errors = []
        for obs, _, terminated, truncated, info in _random_valve(env, 100 + seed, env.unwrapped.n_steps):  # noqa: B007
            assert not terminated
            errors.append(info["ekf_error"] / SLUG_SCALE)
        assert truncated
        rms[observer] = np.sqrt(np.mean(np.square(errors[len(errors) // 2 :])))
    rows = obs[obs_params("continuous")].astype(float)
    err = np.abs(rows - TRUE_ROWS) / (1.0 + TRUE_ROWS)  # relative to the plant's value
    start = np.abs(TRUE_ROWS) / (1.0 + TRUE_ROWS)  # the model's
    assert info["observer_resets"] == 0
    kp, c2 = OBS_PARAM_NAMES.index("k_p"), OBS_PARAM_NAMES.index("c_2")
    assert err[kp] < start[kp] / 10 and err[c2] < start[c2] / 10, err
    others = [j for j in range(5) if j not in (kp, c2)]
    assert np.all(err[others] < 0.03), err
    assert rms["joint"] < rms["states"] / 5, rms


def test_with_the_valve_at_rest_the_estimates_stay_finite_and_bounded():
    """A single tone with the valve still does not determine all five parameters: the
    weakly observed ones may wander (their random walk), but within the prior's reach and
    without a restart."""
    env = gym.make(IDS[0], scenario="idle", plant=PLANT, observer="joint")
    env.reset(seed=0)
    for _ in range(env.unwrapped.n_steps):
        obs, _, terminated, _, info = env.step(np.array([-1.0], dtype=np.float32))
        assert not terminated
    rows = obs[obs_params("continuous")]
    assert info["observer_resets"] == 0 and np.all(np.abs(np.log1p(rows)) < 5 * JOINT_PRIOR_SIGMA)


def test_states_observer_is_unchanged():
    """Values captured with the code before the joint observer existed (same seeds, same
    actions, a plant off the model); the states observer runs the code it ran then."""
    env = gym.make(IDS[0], scenario="idle-random", plant=PLANT)
    env.reset(seed=5)
    rng = np.random.default_rng(7)
    total = 0.0
    for _ in range(200):
        obs, r, _, _, info = env.step(np.array([rng.uniform(-1, 1)], np.float32))
        total += r
    assert "observer_resets" not in info
    np.testing.assert_allclose(total, -397.4969075476026, rtol=1e-9)
    np.testing.assert_allclose(info["ekf_error"], [-0.007112179571258037, 0.18829116219483283,
                                                   0.0005975368093748268, 0.2743821532586361], rtol=1e-9)
    np.testing.assert_allclose(obs, [
        100.0, 0.1743009388446808, -30.380849838256836, 5.6139302253723145, -1.076385498046875,
        -1.8598809242248535, 0.3521057963371277, -0.999989926815033, -0.004494644235819578,
        0.008989197202026844, -0.9999595880508423, 0.24763907492160797, 0.07679276168346405,
    ], rtol=1e-6)


def test_the_observer_does_not_touch_the_plant():
    """Same seed, same actions: the same forces and rewards with either observer, and the
    same observation rows but the observer's."""
    runs = {}
    for observer in ("states", "joint"):
        env = gym.make(IDS[0], scenario="idle-random", plant=PLANT, observer=observer)
        env.reset(seed=3)
        runs[observer] = [(o, r, i["F_T"]) for o, r, _, _, i in _random_valve(env, 4, 100)]
    for (o_s, r_s, F_s), (o_j, r_j, F_j) in zip(runs["states"], runs["joint"], strict=True):
        assert r_s == r_j
        np.testing.assert_array_equal(F_s, F_j)
        np.testing.assert_array_equal(o_s[N_SLUG:], o_j[N_SLUG : o_s.size])


@pytest.mark.parametrize("env_id, k", [(IDS[0], 1), (IDS[1], 1), (IDS[2], 2)])
def test_observation_shape_rows_and_bounds(env_id, k):
    env = gym.make(env_id, observer="joint", plant=PLANT, scenario="runup")
    assert env.observation_space.shape == (obs_dim(env.unwrapped.config.action_type, "joint"),)
    assert env.observation_space.shape == (OBS_ACTION + k + 5,)
    assert obs_params(env.unwrapped.config.action_type) == slice(OBS_ACTION + k, OBS_ACTION + k + 5)
    obs, _ = env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(30):
        assert env.observation_space.contains(obs)
        assert np.all(np.abs(obs) <= OBS_BOUND)
        obs, *_ = env.step(env.action_space.sample())
    np.testing.assert_array_equal(obs, env.unwrapped.observation())
    venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point", observer="joint")
    assert venv.single_observation_space.shape == env.observation_space.shape
    assert venv.reset(seed=0)[0].shape == (3, OBS_ACTION + k + 5)


def test_gymnasium_checker_passes_with_the_joint_observer():
    from gymnasium.utils.env_checker import check_env

    check_env(gym.make(IDS[0], observer="joint").unwrapped)


@pytest.mark.parametrize("value", ["Joint", "state", 3, None, True])
def test_bad_observer_is_refused_naming_the_argument(value):
    with pytest.raises(ConfigError, match=r"^HydroMount: argument 'observer': got .*, expected 'states' or 'joint'"):
        gym.make(IDS[0], observer=value)
    with pytest.raises(ConfigError, match="'observer'"):
        gym.make_vec(IDS[0], num_envs=2, vectorization_mode="vector_entry_point", observer=value)


@pytest.mark.parametrize("spoil", ["covariance", "runaway"])
def test_a_diverged_joint_filter_restarts_from_the_model_and_the_episode_goes_on(spoil):
    """Non-finite covariance, or a parameter estimate beyond a factor 100 of the model's: the
    filter restarts (parameters the model's, the initial covariance; finite slug states
    kept, as uncertain as they are large), ``info["observer_resets"]`` counts it, the
    episode does not end, and the filter recovers (no second restart)."""
    env = gym.make(IDS[0], plant=PLANT, observer="joint").unwrapped
    env.reset(seed=0)
    for _ in _random_valve(env, 0, 50):
        pass
    jo = env.core.joint
    if spoil == "covariance":
        jo.P[0, 5, 5] = np.nan
    else:
        jo.xi[0, N_SLUG + 4] = np.log(150.0)  # k_p 150 times the model's
    obs, reward, terminated, truncated, info = env.step(np.array([0.0], dtype=np.float32))
    assert not terminated and not truncated and info["observer_resets"] == 1
    assert "fault" not in info and np.isfinite(reward) and np.all(np.isfinite(obs))
    np.testing.assert_array_equal(jo.xi[0, N_SLUG:], 0.0)
    P, P0 = jo.P[0], jo.P0
    off = ~np.eye(9, dtype=bool)
    np.testing.assert_array_equal(P[off], P0[off])
    np.testing.assert_array_equal(np.diag(P)[N_SLUG:], np.diag(P0)[N_SLUG:])
    slugs = jo.xi[0, :N_SLUG]
    np.testing.assert_array_equal(np.diag(P)[:N_SLUG], np.maximum(np.diag(P0)[:N_SLUG], slugs**2))
    np.testing.assert_array_equal(obs[obs_params("continuous")], 0.0)
    assert np.all(np.isfinite(slugs)) and (spoil == "covariance" or np.all(slugs != 0.0))
    for _, _, terminated, _, info in _random_valve(env, 1, 100):  # noqa: B007 - read after the loop
        assert not terminated
    assert info["observer_resets"] == 1  # it recovered
    env.reset(seed=1)
    assert jo.resets[0] == 0 and env.step(np.array([0.0], dtype=np.float32))[-1]["observer_resets"] == 0


def test_a_diverged_states_observer_still_ends_the_episode():
    env = gym.make(IDS[0]).unwrapped
    env.reset(seed=0)
    env.core.state.z_hat[0, 1] = np.inf
    *_, terminated, _, info = env.step(np.array([0.0], dtype=np.float32))
    assert terminated and info["fault"] == "observer diverged"


def test_joint_env_clones_and_pickles_mid_episode():
    env = gym.make(IDS[0], plant=PLANT, observer="joint").unwrapped
    env.reset(seed=2)
    for _ in _random_valve(env, 2, 30):
        pass
    copies = [env.clone(), pickle.loads(pickle.dumps(env))]
    a = np.array([0.4], dtype=np.float32)
    for _ in range(20):
        o = env.step(a)[0]
        for c in copies:
            np.testing.assert_array_equal(c.step(a)[0], o)
