"""The Gymnasium environments: registration, API contracts, physics, batching, bad input."""

from __future__ import annotations

import dataclasses
import pickle
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest

from mount_env.envs.core import PARALLEL_MIN_ENVS
from mount_env.envs.hydromount import HydroMountEnv
from mount_env.errors import ConfigError
from mount_env.params import ActuatorParams, MountParams
from mount_env.plant import Plant
from mount_env.scenarios import scenario_names

IDS = ["mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0", "mount_env/HydroMountCycle-v0"]
SCENARIOS = scenario_names()


def _actions(env_id: str, n: int, seed: int = 0, batch: int | None = None):
    space = gym.make(env_id).action_space
    space.seed(seed)
    if batch is None:
        return [space.sample() for _ in range(n)]
    return [np.stack([space.sample() for _ in range(batch)]) for _ in range(n)]


def test_ids_are_registered_at_import_and_by_module_prefix():
    for env_id in IDS:
        assert env_id in gym.registry
    env = gym.make("mount_env:mount_env/HydroMount-v0")
    assert env.spec.max_episode_steps is None  # the scenario ends the episode, not a step count
    assert env.unwrapped.n_steps == 1000


def _episode_length(env, action) -> tuple[int, list]:
    """Steps until the end of an episode, and the truncation flags seen on the way."""
    env.reset(seed=0)
    flags, done = [], False
    while not done:
        _, _, terminated, truncated, info = env.step(action)
        assert not terminated
        flags.append(truncated)
        done = truncated
    return len(flags), flags


def test_episodes_last_their_scenario_duration_and_end_truncated():
    """3 s run-up: 3000 control steps (a registered 1000-step limit cut it at 1 s); the cycle
    type truncates at the same end; a limit passed to gym.make still applies."""
    for scenario, steps in (("idle", 1000), ("idle-load", 2000), ("runup", 3000)):
        env = gym.make(IDS[0], scenario=scenario)
        n, flags = _episode_length(env, np.array([0.0], dtype=np.float32))
        assert n == steps == env.unwrapped.n_steps and flags[-1] and not any(flags[:-1])
        assert env.unwrapped.core.t_sim[-1] == pytest.approx(steps / 1000.0)
    cyc = gym.make(IDS[2], scenario="runup")
    n, flags = _episode_length(cyc, np.array([0.0, -1.0], dtype=np.float32))
    # whole 2nd-order periods of a 20 -> 40 Hz sweep over 3 s: about 90 cycles
    assert 88 <= n <= 92 and flags[-1] and not any(flags[:-1])
    capped = gym.make(IDS[0], scenario="runup", max_episode_steps=500)
    assert _episode_length(capped, np.array([0.0], dtype=np.float32))[0] == 500


def test_vector_env_and_sb3_adapter_truncate_at_the_scenario_end():
    from mount_env.envs.sb3 import make_sb3_vec_env

    venv = gym.make_vec(IDS[0], num_envs=3, vectorization_mode="vector_entry_point", scenario="idle-load")
    assert getattr(venv.unwrapped, "max_episode_steps", None) is None
    venv.reset(seed=0)
    for k in range(2000):
        _, _, terminated, truncated, _ = venv.step(np.zeros((3, 1), dtype=np.float32))
        assert not terminated.any()
        assert truncated.all() == (k == 1999) and truncated.any() == (k == 1999)
    sb3 = make_sb3_vec_env(IDS[0], n_envs=2, seed=0, monitor=False, scenario="idle-load")
    sb3.reset()
    for k in range(2000):  # noqa: B007 - k is read after the loop
        _, _, dones, infos = sb3.step(np.zeros((2, 1), dtype=np.float32))
        if dones.any():
            break
    assert k == 1999 and dones.all()
    assert all(info["TimeLimit.truncated"] for info in infos)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_gymnasium_and_sb3_checkers_pass_without_space_warnings(env_id, scenario):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id, scenario=scenario).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
        sb3_check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory_different_seed_differs(env_id):
    acts = _actions(env_id, 20)  # the cycle type ends after ~25 steps

    def run(seed):
        env = gym.make(env_id, scenario="idle-random")
        obs, _ = env.reset(seed=seed)
        out = [obs]
        rewards = []
        for a in acts:
            obs, r, *_ = env.step(a)
            out.append(obs)
            rewards.append(r)
        return np.array(out), np.array(rewards)

    o1, r1 = run(7)
    o2, r2 = run(7)
    o3, _ = run(8)
    np.testing.assert_array_equal(o1, o2)
    np.testing.assert_array_equal(r1, r2)
    assert not np.array_equal(o1, o3)


def test_passive_mount_earns_about_minus_one_per_step():
    env = gym.make("mount_env/HydroMount-v0")
    env.reset(seed=0)
    rewards = []
    truncated = False
    while not truncated:
        _, r, terminated, truncated, _ = env.step(np.array([-1.0], dtype=np.float32))
        assert not terminated
        rewards.append(r)
    assert len(rewards) == 1000
    assert np.mean(rewards) == pytest.approx(-1.0, abs=0.05)


def _reward_run(u: float, **kwargs):
    """Rewards and per-step forces of one idle episode with the valve command held at u."""
    env = gym.make("mount_env/HydroMount-v0", **kwargs)
    env.reset(seed=1)
    env.unwrapped.m0 = float(env.unwrapped.core.state.F_mean[0])  # the running mean at t = 0
    rewards, forces, truncated = [], [], False
    while not truncated:
        _, r, _, truncated, info = env.step(np.array([2 * u - 1], dtype=np.float32))
        rewards.append(r)
        forces.append(info["F_T"].copy())
    return np.array(rewards), forces, env.unwrapped


def test_reward_is_the_force_less_its_running_mean_and_ignores_a_static_load():
    """The vibration term equals -((F - m)/F_ref)^2 with m the first-order running mean of F
    (recomputed here from info["F_T"]); a valve held half open shifts the static load by
    about one F_ref, which the default reward does not count and reward_tau=0 does."""
    r, forces, raw = _reward_run(0.5)
    core = raw.core
    beta = -np.expm1(-core.dt_sim / 0.1)
    assert abs(raw.m0) < 0.05 * core.F_ref  # the passive pre-roll's mean force: about 0
    m, expected = raw.m0, []
    for k, F in enumerate(forces):
        e2 = []
        for f in F:
            e2.append((f - m) ** 2)
            m += beta * (f - m)
        du = 0.5 * ((2 * 0.5 - 1) - (-1.0)) if k == 0 else 0.0
        expected.append(-np.mean(e2) / core.F_ref**2 - 0.1 * du**2)
    np.testing.assert_allclose(r, expected, rtol=1e-10, atol=1e-12)
    shift = np.mean(np.concatenate(forces[500:])) / core.F_ref
    assert abs(shift) > 0.5  # the static load does move
    r_raw, *_ = _reward_run(0.5, reward_tau=0.0)
    r_passive, *_ = _reward_run(0.0)
    assert np.mean(r[500:]) == pytest.approx(np.mean(r_passive[500:]), rel=0.05)
    assert np.mean(r_raw[500:]) < np.mean(r_passive[500:]) - shift**2 / 2


def test_preroll_command_starts_the_episode_with_the_valve_held_there():
    """Pre-rolled at u = 0.5 and held there, an episode pays no static-load step (its reward
    is the passive one from the first step); F_ref is still the passive mount's."""
    r_held, _, raw = _reward_run(0.5, preroll_command=0.5)
    r_passive, _, raw0 = _reward_run(0.0)
    assert raw.core.F_ref == raw0.core.F_ref
    assert np.mean(r_held[:100]) == pytest.approx(np.mean(r_passive[:100]), rel=0.05)
    r_step, *_ = _reward_run(0.5)  # from rest: the step costs in the first 0.1 s
    assert np.mean(r_step[:100]) < np.mean(r_passive[:100]) - 0.3
    obs, _ = gym.make(IDS[0], preroll_command=0.5).reset(seed=0)
    assert obs[-1] == 0.0  # the previous action is the held command's, 2 u - 1
    with pytest.raises(ConfigError, match="preroll_command"):
        gym.make(IDS[1], preroll_command=1.0)


def test_zero_valve_activity_reproduces_the_foundation_simulator():
    """With the valve at rest the env's force is Plant.simulate's passive output for the
    same excitation (same discretisation, one kernel)."""
    env = gym.make("mount_env/HydroMount-v0", plant="true").unwrapped
    env.reset(seed=3)
    core = env.core
    F_env = []
    for _ in range(200):
        *_, info = env.step(np.array([-1.0], dtype=np.float32))
        F_env.append(info["F_T"])
    F_env = np.concatenate(F_env)
    x = core.drive.x[0]  # the excitation the env used, from the start of its pre-roll
    plant = Plant(
        MountParams.from_yaml("nominal"), core.dt_sim,
        actuator=ActuatorParams.from_yaml("pneumatic"), nonlinear=core.nonlinear,
    )
    n_pre = core.n_pre_ctrl * core.multiple
    traj = plant.simulate(x[: n_pre + F_env.size + 1])
    F_ref = traj.F_T[n_pre + 1 : n_pre + 1 + F_env.size]
    assert np.max(np.abs(F_env - F_ref)) <= 1e-9 * np.max(np.abs(F_ref))


@pytest.mark.parametrize("observer", ["states", "joint"])
@pytest.mark.parametrize("n", [4, PARALLEL_MIN_ENVS])
@pytest.mark.parametrize("env_id", IDS)
def test_batched_env_equals_single_envs_with_the_same_seeds(env_id, n, observer):
    """Bit for bit, on one core (small N) and on all cores (the parallel kernel, N >= 64),
    with either observer (the joint one: its covariance and scratch per env)."""
    kw = {"scenario": "idle-random", "observer": observer}
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    acts = _actions(env_id, 20, batch=n)
    obs_v, _ = venv.reset(seed=11)
    obs_all, R = [obs_v], []
    for a in acts:
        o, r, *_ = venv.step(a)
        obs_all.append(o)
        R.append(r)
    for i in sorted({0, 1, n // 2, n - 1}):
        env = gym.make(env_id, **kw)
        o, _ = env.reset(seed=11 + i)
        np.testing.assert_array_equal(o, obs_all[0][i])
        for k, a in enumerate(acts):
            o, r, *_ = env.step(a[i])
            np.testing.assert_array_equal(o, obs_all[k + 1][i])
            assert r == R[k][i]


def test_batched_env_autoresets_on_the_next_step():
    venv = gym.make_vec("mount_env/HydroMount-v0", num_envs=2, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    a = np.zeros((2, 1), dtype=np.float32)
    for _ in range(999):
        _, _, term, trunc, _ = venv.step(a)
        assert not (term.any() or trunc.any())
    _, _, term, trunc, _ = venv.step(a)
    assert trunc.all() and not term.any()
    obs, r, term, trunc, _ = venv.step(a)  # the reset step
    assert np.all(r == 0) and not (term.any() or trunc.any())


def test_env_pickles_and_runs_under_sb3_subproc_and_gymnasium_async():
    from stable_baselines3.common.vec_env import SubprocVecEnv

    env = gym.make("mount_env/HydroMount-v0")
    env.reset(seed=1)
    clone = pickle.loads(pickle.dumps(env))
    a = np.array([0.3], dtype=np.float32)
    np.testing.assert_array_equal(env.step(a)[0], clone.step(a)[0])

    def make():
        # module-prefixed: AsyncVectorEnv's default start method is forkserver from Python 3.14
        return gym.make("mount_env:mount_env/HydroMount-v0")

    sub = SubprocVecEnv([make, make], start_method="fork")
    try:
        sub.seed(0)
        obs = sub.reset()
        assert obs.shape == (2, 13)
        obs, rew, done, _ = sub.step(np.zeros((2, 1), dtype=np.float32))
        assert np.all(np.isfinite(obs)) and rew.shape == (2,)
    finally:
        sub.close()
    asy = gym.vector.AsyncVectorEnv([make, make])
    try:
        obs, _ = asy.reset(seed=0)
        obs2, *_ = asy.step(np.zeros((2, 1), dtype=np.float32))
        assert obs2.shape == (2, 13)
    finally:
        asy.close()


@pytest.mark.parametrize(
    "env_id, action, fragment",
    [
        (IDS[0], np.array([np.nan], dtype=np.float32), "finite"),
        (IDS[0], np.array([0.1, 0.2], dtype=np.float32), "shape"),
        (IDS[1], 2, "0 (valve"),
        (IDS[1], "open", "{0, 1}"),
        (IDS[0], "0.5", "real numbers"),
        (IDS[0], np.array(["0.5"]), "real numbers"),
        (IDS[0], np.array([0.5 + 0.1j]), "real numbers"),
        (IDS[2], np.array([0.5 + 0j, 0.1]), "real numbers"),
        (IDS[1], 1 + 0j, "{0, 1}"),
        (IDS[2], np.array([0.5], dtype=np.float32), "shape"),
        # as many numbers in another shape: the batched layout handed to one env is refused
        (IDS[0], np.array([[0.5]]), "got shape (1, 1), expected (1,)"),
        (IDS[1], np.array([[1]]), "got shape (1, 1), expected (1,)"),
        (IDS[2], np.array([[0.5, 0.2]]), "got shape (1, 2), expected (2,)"),
        (IDS[2], 0.5, "got shape (), expected (2,)"),
    ],
)
def test_bad_actions_raise(env_id, action, fragment):
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=re.escape(fragment)):
        env.step(action)


def test_out_of_bounds_continuous_actions_are_clipped():
    a, b = gym.make(IDS[0]).unwrapped, gym.make(IDS[0]).unwrapped
    a.reset(seed=0)
    b.reset(seed=0)
    oa = a.step(np.array([7.0], dtype=np.float32))[0]
    ob = b.step(np.array([1.0], dtype=np.float32))[0]
    np.testing.assert_array_equal(oa[:-1], ob[:-1])


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"plant": "real"}, "'plant'"),
        ({"scenario": "nonsense"}, "nonsense"),
        ({"control_rate": -5.0}, "'control_rate'"),
        ({"sim_multiple": 2.5}, "'sim_multiple'"),
        ({"reward_lambda": float("nan")}, "'reward_lambda'"),
        ({"reward_tau": -1.0}, "'reward_tau'"),
        ({"preroll_command": 1.5}, "'preroll_command'"),
        ({"randomize": "everything"}, "'randomize'"),
        ({"randomize": "ranges", "randomize_ranges": {"k_q": 0.1}}, "k_q"),
        ({"render_mode": "ascii"}, "'render_mode'"),
        ({"params": "missing.yaml"}, "missing.yaml"),
    ],
)
@pytest.mark.filterwarnings("ignore::UserWarning")  # gymnasium warns of the bad render_mode first
def test_bad_kwargs_fail_at_construction_naming_them(kwargs, fragment):
    with pytest.raises(ConfigError, match=fragment):
        gym.make(IDS[0], **kwargs)


def test_domain_randomisation_draws_parameters_per_episode():
    env = gym.make(IDS[0], randomize="sigma", randomize_scale=3.0)
    _, info1 = env.reset(seed=1)
    _, info2 = env.reset(seed=2)
    assert set(info1["params"]) == set(MountParams.UNKNOWN)
    assert info1["params"] != info2["params"]
    ident = MountParams.from_yaml("identified")
    for k, v in info1["params"].items():
        assert abs(v / getattr(ident, k) - 1) < 0.2
    env = gym.make(IDS[0], randomize="ranges", randomize_ranges={"k_p": 0.1})
    _, info = env.reset(seed=4)
    assert set(info["params"]) == {"k_p"}
    assert abs(info["params"]["k_p"] / ident.k_p - 1) <= 0.1


def test_observation_has_no_privileged_state_and_info_has_it():
    env = gym.make(IDS[0])
    obs, _ = env.reset(seed=0)
    obs, _, _, _, info = env.step(np.array([0.0], dtype=np.float32))
    assert obs.dtype == np.float32 and obs.shape == (13,)
    from mount_env.envs.observation import OBS_COS2, OBS_COS4, OBS_SIN2, OBS_SIN4

    s2, c2 = float(obs[OBS_SIN2]), float(obs[OBS_COS2])  # the 4th order is twice the 2nd's phase
    assert float(obs[OBS_SIN4]) == pytest.approx(2 * s2 * c2, abs=1e-6)
    assert float(obs[OBS_COS4]) == pytest.approx(c2 * c2 - s2 * s2, abs=1e-6)
    for key in ("z_true", "ekf_error", "F_T", "valve", "p_a", "F_ref"):
        assert key in info
    # The observer tracks the slugs: its error is small against their motion.
    errs, truth = [], []
    for _ in range(300):
        *_, info = env.step(np.array([0.0], dtype=np.float32))
        errs.append(info["ekf_error"])
        truth.append(info["z_true"])
    errs, truth = np.array(errs), np.array(truth)
    assert np.all(np.std(errs, axis=0) < 0.2 * np.std(truth, axis=0))


def test_valve_action_changes_the_force():
    """The actuator has authority: a 25 Hz valve pattern changes the transmitted force."""
    env = gym.make(IDS[0])
    env.reset(seed=0)
    passive = []
    for _ in range(200):
        passive.append(env.step(np.array([-1.0], dtype=np.float32))[1])
    env.reset(seed=0)
    active = []
    for k in range(200):
        a = 1.0 if (k // 20) % 2 else -1.0
        active.append(env.step(np.array([a], dtype=np.float32))[1])
    assert abs(np.mean(active) - np.mean(passive)) > 0.1


def test_render_rgb_array_returns_a_frame():
    env = gym.make(IDS[0], render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(env.action_space.sample())
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.std() > 0


def test_cycle_env_acts_once_per_period_of_the_2nd_order():
    env = gym.make(IDS[2]).unwrapped
    env.reset(seed=0)
    n = 0
    truncated = False
    while not truncated:
        *_, truncated, info = env.step(np.array([0.0, -1.0], dtype=np.float32))
        n += 1
    assert 24 <= n <= 27  # 1 s of 25 Hz (idle drifts +/- 15 rpm)
    # After the first step (which runs to the next cycle boundary) a step is one period.
    env.reset(seed=0)
    env.step(np.array([0.0, -1.0], dtype=np.float32))
    *_, info = env.step(np.array([0.0, -1.0], dtype=np.float32))
    assert info["F_T"].size == pytest.approx(5000 / 25, rel=0.05)


def test_sb3_adapter_same_step_reset_and_ppo_learns_a_few_steps():
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger

    from mount_env.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("mount_env/HydroMount-v0", n_envs=4, seed=0, monitor=False)
    obs = venv.reset()
    assert obs.shape == (4, 13)
    for k in range(1000):  # noqa: B007 - k is read after the loop
        obs, rew, dones, infos = venv.step(np.zeros((4, 1), dtype=np.float32))
        if dones.any():
            break
    assert k == 999 and dones.all()  # 1 s episodes at 1 kHz
    assert all(info["TimeLimit.truncated"] for info in infos)
    assert all(info["terminal_observation"].shape == (13,) for info in infos)
    assert not np.array_equal(obs[0], infos[0]["terminal_observation"])  # obs is the reset one
    venv = make_sb3_vec_env("mount_env/HydroMountOnOff-v0", n_envs=4, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=1)
    model.set_logger(Logger(folder=None, output_formats=[]))  # (SB3's default makes a /tmp/SB3-<date> folder)
    model.learn(256)


def test_numerical_fault_terminates_and_says_which():
    env = gym.make(IDS[0]).unwrapped
    env.reset(seed=0)
    core = env.core
    core.drive.x[0, core.state.k_sim[0] + 3 :] = np.inf  # the excitation blows up mid-step
    obs, reward, terminated, truncated, info = env.step(np.array([0.0], dtype=np.float32))
    assert terminated and not truncated
    assert info["fault"] == "non-finite plant state"
    assert np.all(np.isfinite(obs)) and np.isfinite(reward)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0.0], dtype=np.float32))


def test_make_with_module_prefix_works_in_a_fresh_interpreter():
    """``gym.make("mount_env:...")`` imports the package itself: no prior import needed."""
    import subprocess
    import sys

    code = (
        "import gymnasium as gym, sys\n"
        "assert 'mount_env' not in sys.modules\n"
        "env = gym.make('mount_env:mount_env/HydroMount-v0')\n"
        "obs, _ = env.reset(seed=0)\n"
        "print(obs.shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "(13,)"


@pytest.mark.parametrize("dead_time", [0.0, 1.4e-3])
@pytest.mark.parametrize("command", ["random", "periodic"])
def test_env_and_plant_give_the_same_force_with_a_moving_valve(command, dead_time, tmp_path):
    """The env and Plant.simulate drive the same compiled step: with the same excitation and
    the same moving valve command (random or periodic, with and without a valve dead time)
    they give the same F_T to 1e-12, on the nonlinear "true" plant."""
    from mount_env.params import write_yaml_atomic

    actuator = ActuatorParams.from_yaml("pneumatic").replace(dead_time=dead_time)
    path = tmp_path / "actuator.yaml"
    write_yaml_atomic(path, actuator.to_dict())
    env = gym.make(IDS[0], plant="true", actuator=str(path)).unwrapped
    env.reset(seed=2)
    rng = np.random.default_rng(5)
    F_env, u_env = [], []
    for k in range(400):
        a = rng.uniform(-1, 1) if command == "random" else 0.8 * np.sin(2 * np.pi * 25.0 * k / env.control_rate)
        *_, info = env.step(np.array([a], dtype=np.float32))
        F_env.append(info["F_T"])
        u_env.append(np.full(info["F_T"].size, info["u"]))
    F_env, u_env = np.concatenate(F_env), np.concatenate(u_env)
    assert np.ptp(u_env) > 0.5  # the valve really moves
    core = env.core
    n_pre = core.n_pre_ctrl * core.multiple
    x = core.drive.x[0, : n_pre + F_env.size + 1]
    u = np.concatenate([np.zeros(n_pre), u_env, [0.0]])
    plant = Plant(MountParams.from_yaml("nominal"), core.dt_sim, actuator=actuator, nonlinear=core.nonlinear)
    assert plant.actuator_consts.delay_steps == round(dead_time / core.dt_sim)
    F_plant = plant.simulate(x, u).F_T[n_pre + 1 :]
    assert np.max(np.abs(F_env - F_plant)) <= 1e-12 * np.max(np.abs(F_plant))


def test_the_observer_knows_the_model_not_the_plant():
    """On the "true" plant the observer is the identified model's: the same gains and
    measurement noise as in the env whose plant is the identified model."""
    true = gym.make(IDS[0], plant="true").unwrapped.core.observer
    model = gym.make(IDS[0], plant="identified").unwrapped.core.observer
    for a, b in zip(true, model, strict=True):
        np.testing.assert_array_equal(a, b)


def test_controllers_use_only_the_public_env_surface():
    """No file under agents/ reads the env's engine room (``.core``) or a private attribute
    of an env; the observation rows come from mount_env.envs.observation."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "agents"
    private = re.compile(r"\b(?:env|venv|raw|e|unwrapped|inner|vec_env)\._\w+|\.unwrapped\._\w+")
    for path in sorted(root.rglob("*.py")):
        text = path.read_text()
        assert not re.search(r"(?<!numpy)\.core\b", text), f"{path.name} reads the env's internals (.core)"
        assert not private.search(text), f"{path.name}: {private.search(text).group(0)}"
        assert "envs.core" not in text, path.name


def test_scenarios_pass_as_objects():
    """A scenario object works where a name does: the same episode as its file."""
    from mount_env.scenarios import load_scenario

    _, idle = load_scenario("idle")
    a = gym.make(IDS[0], scenario=idle)
    b = gym.make(IDS[0], scenario="idle")
    oa, _ = a.reset(seed=4)
    ob, _ = b.reset(seed=4)
    np.testing.assert_array_equal(oa, ob)
    fixed = idle.at_fixed_rpm(900.0)
    env = gym.make(IDS[0], scenario=fixed)
    _, info = env.reset(seed=0)
    assert info["rpm"] == 900.0
    *_, info = env.step(np.array([0.0], dtype=np.float32))
    assert info["f2"] == pytest.approx(30.0)
    assert np.all(np.diff(info["t_sim"]) > 0) and info["t_sim"].shape == info["F_T"].shape == info["phase_sim"].shape


def test_clone_plays_the_same_episode_on():
    env = gym.make(IDS[0]).unwrapped
    env.reset(seed=7)
    for _ in range(10):
        env.step(np.array([0.3], dtype=np.float32))
    twin = env.clone()
    np.testing.assert_array_equal(twin.observation(), env.observation())
    for _ in range(20):
        a = np.array([np.random.default_rng(1).uniform(-1, 1)], dtype=np.float32)
        o1, r1, *_ , i1 = env.step(a)
        o2, r2, *_ , i2 = twin.step(a)
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(i1["F_T"], i2["F_T"])
        assert r1 == r2


def test_model_and_plant_are_separate():
    """``model`` is what the observer knows, ``plant`` what is simulated: an env designed on
    the nominal mount and run on the identified one has the nominal model's observer and the
    identified plant's force; params= (the earlier form) still means model = plant = FILE."""
    designed = gym.make(IDS[0], model="nominal", plant="identified").unwrapped
    on_model = gym.make(IDS[0], model="nominal").unwrapped
    on_identified = gym.make(IDS[0]).unwrapped
    assert designed.model == MountParams.from_yaml("nominal") == on_model.model
    for a, b in zip(designed.core.observer, on_model.core.observer, strict=True):
        np.testing.assert_array_equal(a, b)
    forces = []
    for env in (designed, on_model, on_identified):
        env.reset(seed=0)
        forces.append(env.step(np.array([0.2], dtype=np.float32))[-1]["F_T"])
    np.testing.assert_array_equal(forces[0], forces[2])  # the same plant, the same force
    assert not np.array_equal(forces[0], forces[1])
    legacy = gym.make(IDS[0], params="nominal").unwrapped
    assert legacy.model == legacy.core.mount == MountParams.from_yaml("nominal")
    obj = gym.make(IDS[0], plant=MountParams.from_yaml("nominal")).unwrapped
    assert obj.core.mount == MountParams.from_yaml("nominal")
    with pytest.raises(ConfigError, match="'params'.*beside model"):
        gym.make(IDS[0], params="nominal", model="nominal")
    with pytest.raises(ConfigError, match="argument 'model'"):
        gym.make(IDS[0], model="no-such-mount.yaml")


def test_family_members_are_reproducible_within_their_ranges_and_load_as_plants(tmp_path):
    from mount_env.family import ACTUATOR_SPREAD, MOUNT_SPREAD, family, parse_family, write_family
    from mount_env.params import NonlinearParams

    small, large = family(4, seed=3), family(40, seed=3)
    assert small[3] == large[3]  # each member from its own stream
    assert family(4, seed=4)[3] != small[3]
    nominal, act = MountParams.from_yaml("nominal"), ActuatorParams.from_yaml("pneumatic")
    for m in large:
        for k in MountParams.UNKNOWN:
            assert 1 / MOUNT_SPREAD <= getattr(m.mount, k) / getattr(nominal, k) <= MOUNT_SPREAD
        for k in MountParams.KNOWN:
            assert getattr(m.mount, k) == getattr(nominal, k)
        assert abs(m.actuator.V_a / act.V_a - 1) <= ACTUATOR_SPREAD
        assert abs(m.actuator.p_vac / act.p_vac - 1) <= ACTUATOR_SPREAD
        assert m.nonlinear.active
    paths = write_family(tmp_path, small)
    env = gym.make(IDS[0], plant=str(paths[2]), actuator=str(paths[2]), nonlinear=str(paths[2])).unwrapped
    assert env.core.mount == small[2].mount and env.core.actuator == small[2].actuator
    assert env.core.nonlinear == small[2].nonlinear == NonlinearParams.from_yaml(paths[2])
    assert env.model == MountParams.from_yaml("identified")  # designed on the model, run on the member
    as_objects = gym.make(IDS[0], plant=small[2].mount, actuator=small[2].actuator, nonlinear=small[2].nonlinear)
    o1, _ = env.reset(seed=1)
    o2, _ = as_objects.reset(seed=1)
    np.testing.assert_array_equal(o1, o2)
    assert parse_family("family:8") == 8 and parse_family("true") is None
    for bad in ("family:0", "family:-1", "family:abc", "family:", "family:1e3", "family:65"):
        with pytest.raises(ConfigError, match="family:N"):
            parse_family(bad)
    for bad_n in (0, -1, 2.5, True, 10**6):
        with pytest.raises(ConfigError, match="family"):
            family(bad_n)


def test_a_faulting_step_reports_only_the_samples_it_simulated():
    env = gym.make(IDS[0]).unwrapped
    env.reset(seed=0)
    core = env.core
    k0 = int(core.state.k_sim[0])
    core.drive.signals[0, k0 + 2, 0] = 1e308  # the excitation overflows at the step's 2nd sample
    *_, terminated, _, info = env.step(np.array([0.0], dtype=np.float32))
    assert terminated
    assert info["F_T"].shape == info["t_sim"].shape == info["phase_sim"].shape == (core.multiple,)
    n = info["n_sub"]
    assert n < core.multiple and not np.isfinite(info["F_T"][n - 1]) and np.all(info["F_T"][n:] == 0)


def test_randomisation_that_could_draw_a_non_positive_parameter_is_refused_at_construction():
    with pytest.raises(ConfigError, match="randomize_scale"):
        gym.make(IDS[0], randomize="ranges", randomize_ranges={"k_p": 0.9}, randomize_scale=2.0)
    env = gym.make(IDS[0], randomize="ranges", randomize_ranges={"k_p": 0.9}, randomize_scale=1.0)
    env.reset(seed=3)  # 0.9 x 1: every draw stays positive


@pytest.mark.parametrize("kwargs", [
    {"control_rate": 1e12}, {"sim_multiple": 10**9}, {"control_rate": 1e6, "sim_multiple": 100},
])
def test_sizes_that_cannot_fit_are_refused_naming_them(kwargs):
    with pytest.raises(ConfigError, match="samples, expected at most"):
        gym.make(IDS[0], **kwargs)


def test_a_batch_too_large_for_memory_is_refused():
    with pytest.raises(ConfigError, match="envs of"):
        gym.make_vec(IDS[0], num_envs=100_000, vectorization_mode="vector_entry_point")


def test_a_boolean_is_a_valid_on_off_action():
    env = gym.make(IDS[1])
    env.reset(seed=0)
    assert env.action_space.contains(True)
    for a in (True, np.bool_(False), 1, np.int64(0)):
        env.step(a)



def test_step_before_the_first_reset_says_so():
    env = HydroMountEnv()
    with pytest.raises(RuntimeError, match="before the first reset"):
        env.step(np.array([0.0], dtype=np.float32))
    env.reset(seed=0)
    env.step(np.array([0.0], dtype=np.float32))


# dataclasses.replace builds a MountParams without a file's checks (a mount file refuses values
# beyond 1e-9 ... 1e9): the env's own guard is for such objects, made in code
@pytest.mark.parametrize("kwargs, fragment", [
    ({"plant": dataclasses.replace(MountParams.from_yaml("nominal"), k_r=1e300)}, "overflow the simulation"),
    ({"randomize": "sigma", "randomize_scale": 1e6}, "randomize_scale"),
    ({"plant": dataclasses.replace(MountParams.from_yaml("nominal"), m_1=1e-300)}, "no transmitted force"),
])
def test_parameters_that_would_overflow_are_refused_at_construction(kwargs, fragment):
    """One ConfigError line, never an OverflowError at construction or a -inf reward later."""
    with pytest.raises(ConfigError, match=fragment) as info:
        gym.make(IDS[0], **kwargs)
    assert "\n" not in str(info.value)


def test_an_actuator_pressure_beyond_any_supply_is_refused():
    with pytest.raises(ConfigError, match="'p_atm': got 1e.300, expected a finite number in .0, 1e.07.") as info:
        ActuatorParams.from_yaml("pneumatic").replace(p_atm=1e300)
    assert "\n" not in str(info.value)


def test_an_unknown_argument_is_a_config_error_listing_the_known():
    for make in (lambda: gym.make(IDS[0], bogus=1),
                 lambda: gym.make_vec(IDS[0], num_envs=2, vectorization_mode="vector_entry_point", bogus=1)):
        with pytest.raises(ConfigError, match="unknown argument.*'bogus'; known: scenario, model"):
            make()


@pytest.mark.parametrize("env_id", IDS)
def test_actions_come_in_their_space_s_shape_or_without_axes_of_one(env_id):
    """One env takes its space's shape (and a number for one component); a vector env its
    space's shape: (n, k) of a Box (a continuous batch's (n,) is refused, as the docs say of
    a wrong shape), (n,) of the on/off MultiDiscrete (an (n, 1) column is refused); n = 1
    included; a transposed batch is refused."""
    env = gym.make(env_id)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    k = 2 if "Cycle" in env_id else 1
    if k == 1:  # a number, a NumPy scalar, a 0-d array (round r10 took the last for a wrong shape: docs say so now)
        env.step(1)
        env.step(np.float32(0.0))
        env.step(np.array(0.0, dtype=np.float32))
    else:
        with pytest.raises(ValueError, match=re.escape("action: got shape (), expected (2,)")):
            env.step(np.array(0.0, dtype=np.float32))
    for n in (1, 3):
        venv = gym.make_vec(env_id, n, vectorization_mode="vector_entry_point")
        venv.reset(seed=0)
        venv.step(venv.action_space.sample())
        if "OnOff" in env_id:  # held-out re-attack r6: a column for the MultiDiscrete (n,) was taken
            venv.step(np.ones(n, dtype=int))
            with pytest.raises(ValueError, match=re.escape(f"action: got shape {(n, 1)}, expected {(n,)}")):
                venv.step(np.ones((n, 1), dtype=int))
        else:
            venv.step(np.ones((n, k)))  # held-out re-attack r5: a flat batch for a Box (n, k) was taken
            with pytest.raises(ValueError, match=re.escape(f"action: got shape {(n,)}, expected {(n, k)}")):
                venv.step(np.ones(n, dtype=np.float32))
        with pytest.raises(ValueError, match="got shape"):
            venv.step(np.ones((k, n, 1)))
        venv.close()
