"""Residual policies (agents.rl.residual): a policy's correction added to a classical controller."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from agents.fxlms import FxLMSController
from agents.modulator import OnOffController
from agents.rl.residual import Residual, ResidualSpec, ResidualVectorEnv
from mount_env.envs.observation import OBS_ACTION
from mount_env.errors import ConfigError
from mount_env.scenarios import load_scenario
from tests.cli_run import run

#: the continuous env's observation: the rows up to the previous action, and that action
OBS_DIM = OBS_ACTION + 1

#: a short idle, so that two episodes of each sub-env run in a few seconds
SHORT = load_scenario("idle")[1].replace(duration=0.15, score_from=0.05)
ENV = "mount_env/HydroMount-v0"


def _single_fxlms_episodes(seed: int, episodes: int, env_id: str = ENV) -> list[tuple[np.ndarray, np.ndarray]]:
    """(FxLMS's actions, F_T per step) of consecutive episodes of one env (seeded once); on the
    on/off valve FxLMS through the sigma-delta modulator (``fxlms-onoff``), its actions 0/1."""
    env = gym.make(env_id, scenario=SHORT)
    out = []
    for k in range(episodes):
        obs, info = env.reset(seed=seed if k == 0 else None)
        ctrl = FxLMSController() if env_id == ENV else OnOffController(FxLMSController())
        ctrl.reset(env.unwrapped, info)
        acts, forces, done = [], [], False
        while not done:
            a = ctrl.act(obs, info)
            obs, _, term, trunc, info = env.step(a)
            acts.append(a if env_id != ENV else a[0]), forces.append(info["F_T"].copy())
            done = term or trunc
        out.append((np.array(acts), np.array(forces)))
    return out


def test_a_zero_policy_plays_fxlms_exactly_across_an_autoreset():
    """With the policy's action 0 the batched residual env is FxLMS in every sub-env: its last
    observation row is FxLMS's action and the force is FxLMS's, bit for bit, in the second
    episode too (a SAME_STEP autoreset resets the base)."""
    venv = ResidualVectorEnv(gym.make_vec(ENV, num_envs=2, vectorization_mode="vector_entry_point",
                                          autoreset_mode=AutoresetMode.SAME_STEP, scenario=SHORT).unwrapped,
                             ResidualSpec("fxlms", 0.5))
    assert venv.single_observation_space.shape == (OBS_DIM + 1,)
    obs, _ = venv.reset(seed=[3, 4])
    n = int(venv.env.unwrapped.n_steps)
    rows = {0: [], 1: []}
    forces = {0: [], 1: []}
    for _ in range(2 * n):
        for i in range(2):
            rows[i].append(obs[i, -1])
        obs, _, term, trunc, info = venv.step(np.zeros((2, 1), np.float32))
        for i in range(2):
            forces[i].append(info["F_T"][i, : info["n_sub"][i]].copy())
        if (term | trunc).any():
            assert "final_obs" in info and info["final_obs"].shape == (2, OBS_DIM + 1)
    for i, seed in enumerate((3, 4)):
        want = _single_fxlms_episodes(seed, 2)
        assert np.array_equal(np.array(rows[i]), np.concatenate([a for a, _ in want]))
        assert np.array_equal(np.array(forces[i]), np.concatenate([f for _, f in want]))
    assert np.ptp(np.array(rows[0])) > 0.1  # FxLMS moved the valve: the test has something to compare


def test_the_policy_s_action_is_scaled_added_and_clipped():
    env = gym.make(ENV, scenario=SHORT)
    obs, info = env.reset(seed=0)
    r = Residual(ResidualSpec("fxlms", 0.5), env.action_space)
    with pytest.raises(RuntimeError, match="before observe"):
        r.act(np.zeros(1))
    r.reset(env.unwrapped, info)
    seen = r.observe(obs, info)
    b = seen[-1]
    assert seen.shape == (OBS_DIM + 1,) and np.array_equal(seen[:-1], obs)
    assert r.act(np.array([0.0], np.float32))[0] == pytest.approx(b)
    assert r.act(np.array([0.4], np.float32))[0] == pytest.approx(min(b + 0.2, 1.0))
    assert r.act(np.array([-9.0], np.float32))[0] == pytest.approx(max(b - 0.5, -1.0))  # the policy's clipped first
    assert r.act(np.array([1.0], np.float32))[0] <= 1.0 and r.act(np.array([-1.0], np.float32))[0] >= -1.0


@pytest.mark.parametrize("value, fragment", [
    ("fxlms", "expected a mapping"), ([1, 2], "expected a mapping"), ({"bse": "fxlms"}, "unknown key 'bse'"),
    ({"base": "pid"}, "'residual.base': got 'pid'"), ({"base": 3}, "'residual.base': got 3"),
    ({"base": ""}, "'residual.base'"), ({"scale": 0.5}, "no 'base'"),
    *[({"base": "fxlms", "scale": v}, "residual.scale")
      for v in (0, -1, float("nan"), float("inf"), 1e300, "abc", True, [0.5])],
])
def test_a_bad_residual_is_refused_naming_the_key(value, fragment):
    with pytest.raises(ConfigError, match=None) as e:
        ResidualSpec.of(value, "here")
    assert fragment in str(e.value) and "\n" not in str(e.value)


def test_no_residual_and_the_defaults():
    assert ResidualSpec.of(None, "x") is None and ResidualSpec.of(False, "x") is None
    assert ResidualSpec.of({"base": "fxlms"}, "x") == ResidualSpec("fxlms", 0.5)
    with pytest.raises(ConfigError, match="no 'base'"):
        ResidualSpec.of({"scale": 0.5}, "x")
    assert ResidualSpec.of({"base": "phase", "scale": np.float32(2.0)}, "x") == ResidualSpec("phase", 2.0)


def test_train_refuses_a_bad_residual_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "run"
    for bad in ("residual=dict(base='pid')", "residual=dict(scale=0)", "residual=5",
                "residual=dict(base='fxlms', x=1)"):
        code, stdout, err = run(["train", "--timesteps", "64", "--n-envs", "2", "--hyperparams", bad,
                                 "--out", out], capsys)
        assert code == 2 and not stdout and len(err.strip().splitlines()) == 1 and "residual" in err, (bad, err)
    code, _, err = run(["train", "--env", "mount_env/HydroMountCycle-v0", "--timesteps", "64", "--n-envs", "2",
                        "--hyperparams", "residual=dict(base='phase')", "--out", out], capsys)  # no per-step command
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Box(-1, 1, (1,))" in err, err
    assert not out.exists()


def test_over_fxlms_on_the_on_off_valve_a_zero_policy_plays_fxlms_onoff_exactly():
    """HydroMountOnOff-v0 with the fxlms base: the corrected command goes through the sigma-delta
    modulator, so a zero policy is ``fxlms-onoff`` bit for bit (valve states and force) across a
    SAME_STEP autoreset (the modulator is reset with the base); a positive correction opens the
    valve for longer."""
    onoff = "mount_env/HydroMountOnOff-v0"
    venv = ResidualVectorEnv(gym.make_vec(onoff, num_envs=2, vectorization_mode="vector_entry_point",
                                          autoreset_mode=AutoresetMode.SAME_STEP, scenario=SHORT).unwrapped,
                             ResidualSpec("fxlms", 0.5))
    assert venv.single_action_space.shape == (1,)
    venv.reset(seed=[7, 8])
    n = int(venv.env.unwrapped.n_steps)
    forces, commands = [], []
    for _ in range(2 * n):
        _, _, _, _, info = venv.step(np.array([[0.0], [0.8]], np.float32))
        forces.append(info["F_T"][0, : info["n_sub"][0]].copy()), commands.append(info["u"].copy())
    commands = np.array(commands)
    want = _single_fxlms_episodes(7, 2, onoff)
    assert np.array_equal(commands[:, 0], np.concatenate([a for a, _ in want]).astype(float))
    assert np.array_equal(np.array(forces), np.concatenate([f for _, f in want]))
    assert set(np.unique(commands)) == {0.0, 1.0} and 0.2 < commands[:, 0].mean() < 0.8  # it switches
    assert commands[:, 1].mean() > commands[:, 0].mean() + 0.15  # + 0.4 on the action is + 0.2 on u


def test_on_the_on_off_valve_the_policy_corrects_phase_switching_s_pulse():
    """HydroMountOnOff-v0 with the phase base: a zero action plays phase switching exactly (the
    single on/off env given phase's decisions); a duty correction lengthens the pulses."""
    from agents.phase import PhaseController

    onoff = "mount_env/HydroMountOnOff-v0"
    venv = ResidualVectorEnv(gym.make_vec(onoff, num_envs=2, vectorization_mode="vector_entry_point",
                                          autoreset_mode=AutoresetMode.SAME_STEP, scenario=SHORT).unwrapped,
                             ResidualSpec("phase", 0.5))
    assert venv.single_action_space.shape == (2,)
    obs, _ = venv.reset(seed=[5, 6])
    valves, commands = [], []
    for _ in range(int(venv.env.unwrapped.n_steps)):
        obs, _, _, _, info = venv.step(np.array([[0.0, 0.0], [0.6, 0.0]], np.float32))  # phase, longer pulses
        valves.append(info["valve"].copy()), commands.append(info["u"].copy())
    valves, commands = np.array(valves), np.array(commands)
    env = gym.make(onoff, scenario=SHORT)
    o, info = env.reset(seed=5)
    ctrl = PhaseController()
    ctrl.reset(env.unwrapped, info)
    want, done = [], False
    while not done:
        o, _, term, trunc, info = env.step(int(ctrl.act(o, info)[0] > 0))
        want.append(info["valve"])
        done = term or trunc
    assert np.array_equal(valves[:, 0], np.array(want))
    assert np.ptp(valves[:, 0]) > 0.5  # the valve (its position, lagging) moved: the comparison sees something
    assert commands[:, 1].mean() > commands[:, 0].mean() + 0.2  # duty + 0.3 of a period


def test_a_trained_residual_policy_replays_its_recorded_evaluation(tmp_path, capsys):
    """Training (the batched env with FxLMS in every sub-env) and playing (RLController with
    its own FxLMS, one env at a time) run the same controller: replaying the kept policy on
    the evaluation's episodes gives run.yaml's eval_reward; evaluate and the benchmark play it."""
    import json

    from agents.rl import RLController
    from mount_env.params import load_yaml_mapping

    out = tmp_path / "run"
    code, _, err = run(["train", "--timesteps", "512", "--n-envs", "4", "--eval-every", "256", "--eval-episodes", "2",
                        "--hyperparams", "n_steps=64", "batch_size=128", "residual=dict(base='fxlms', scale=0.5)",
                        "--out", out], capsys)
    assert code == 0, err
    meta = load_yaml_mapping(out / "run.yaml")
    assert meta["residual"] == {"base": "fxlms", "scale": 0.5} and meta["observation_shape"] == [OBS_DIM + 1]
    total = []
    for seed in (10_000, 10_001):
        ctrl = RLController(out)
        env = gym.make(meta["env_id"], scenario=meta["scenario"], **meta["env_kwargs"])
        obs, info = env.reset(seed=seed)
        ctrl.reset(env.unwrapped, info)
        s, done = 0.0, False
        while not done:
            obs, r, term, trunc, info = env.step(ctrl.act(obs, info))
            s += r
            done = term or trunc
        total.append(s)
    assert np.mean(total) == pytest.approx(meta["eval_reward"], rel=1e-6)
    code, _, err = run(["evaluate", out, "--episodes", "1"], capsys)
    assert code == 0, err
    res = tmp_path / "b.json"
    code, _, err = run(["benchmark", "--controllers", f"{out},fxlms", "--scenarios", "idle", "--seeds", "1",
                        "--workers", "1", "--json", res], capsys)
    assert code == 0, err
    rows = {r["controller"]: r for r in json.loads(res.read_text())["results"]}
    assert set(rows) == {str(out), "fxlms"}


def test_a_damaged_residual_in_run_yaml_is_one_line(tmp_path, capsys):
    import shutil

    folder = tmp_path / "run"
    from agents.benchmark import POLICIES

    shutil.copytree(POLICIES / "ppo-idle", folder)
    with open(folder / "run.yaml", "a") as f:
        f.write("residual: {base: lms}\n")
    code, stdout, err = run(["evaluate", folder, "--episodes", "1"], capsys)
    assert code == 2 and not stdout and err.count("\n") == 1 and "residual.base" in err and "run.yaml" in err
    # a known base, but not the one the policy's actions were trained for (one number over FxLMS, two over phase)
    shutil.rmtree(folder)
    shutil.copytree(POLICIES / "ppo-suite", folder)
    (folder / "run.yaml").write_text((folder / "run.yaml").read_text().replace("base: fxlms", "base: phase"))
    code, stdout, err = run(["evaluate", folder, "--episodes", "1"], capsys)
    assert code == 2 and not stdout and err.count("\n") == 1, err
    assert "residual: base 'phase' takes 2 action(s), but the model gives 1" in err


def test_init_from_refuses_a_run_with_another_residual(tmp_path, capsys):
    """A plain policy's action is the valve command, a residual's a correction: one cannot
    start the other."""
    from agents.benchmark import POLICIES

    for init, extra in ((POLICIES / "ppo-idle", ["residual=dict(base='fxlms')"]), (POLICIES / "ppo-suite", [])):
        code, stdout, err = run(["train", "--timesteps", "64", "--n-envs", "2", "--eval-every", "0", "--init-from",
                                 init, "--hyperparams", "n_steps=16", "batch_size=32", *extra,
                                 "--out", tmp_path / "r"], capsys)
        assert code == 2 and err.count("\n") == 1 and "--init-from" in err and "residual" in err, err
        assert not (tmp_path / "r").exists()
