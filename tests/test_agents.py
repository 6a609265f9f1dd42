"""Controllers and the benchmark: scoring, the secondary path, the issue's dB targets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from agents.base import engine_order, u_to_action
from agents.benchmark import make_controller, markdown_table, run_benchmark
from agents.fxlms import FxLMSController
from agents.passive import PassiveController
from agents.phase import PhaseController
from agents.rollout import run_episode
from agents.secondary_path import _Probe, fixed_rpm_scenario, secondary_path
from agents.signals import order_amplitude, order_db, rms_db
from mount_env.cli import main
from mount_env.errors import ConfigError


def test_order_amplitude_and_db_closed_forms():
    t = np.arange(10_000) * 1e-4
    phase = 2 * np.pi * 25 * t + 0.3
    F = 3.0 * np.sin(phase) - 4.0 * np.cos(phase) + 2.0 * np.sin(2 * phase) + 7.0
    assert order_amplitude(F, phase) == pytest.approx(complex(3.0, -4.0), abs=1e-9)
    assert abs(order_amplitude(F, phase, order=2)) == pytest.approx(2.0, abs=1e-9)
    assert rms_db(F, 0.1 * (F - 7.0)) == pytest.approx(20.0, abs=1e-9)
    assert order_db(F, phase, 0.5 * F, phase) == pytest.approx(20 * np.log10(2), abs=1e-9)


def test_u_to_action_maps_the_command_range():
    np.testing.assert_array_equal(u_to_action(0.0), [-1.0])
    np.testing.assert_array_equal(u_to_action(1.0), [1.0])
    np.testing.assert_array_equal(u_to_action(7.0), [1.0])


def test_secondary_path_predicts_the_cancelling_command():
    """Open loop, W = -A_passive / S cuts the 2nd order by > 20 dB: S is the path's gain and
    the actuator is linear enough about u0 for the 0.3 amplitude it needs."""
    S = secondary_path(25.0)
    scenario = fixed_rpm_scenario("idle", 750.0)
    passive = run_episode(PassiveController(), seed=0, scenario=scenario)
    half = passive.F_T.size // 2
    A_p = order_amplitude(passive.F_T[half:], passive.phase[half:])
    W = -A_p / S

    class OpenLoop(_Probe):
        def act(self, obs, info):
            ph, _ = engine_order(obs, 1.0 / 1000.0)
            return u_to_action(0.5 + W.real * np.sin(ph) + W.imag * np.cos(ph))

    ep = run_episode(OpenLoop(0.5, 0.0, "const"), seed=0, scenario=scenario)
    assert abs(W) < 0.5  # within the valve's range around 0.5
    assert order_db(passive.F_T[half:], passive.phase[half:], ep.F_T[half:], ep.phase[half:]) > 20.0


@pytest.mark.parametrize("controller", [FxLMSController, PhaseController])
def test_feedforward_cuts_the_2nd_order_by_20_db_at_idle(controller):
    """The issue's target on the identified plant (published feedforward figure: 20 dB)."""
    passive = run_episode(PassiveController(), seed=5)
    ep = run_episode(controller(), seed=5)
    h = passive.F_T.size // 2
    assert order_db(passive.F_T[h:], passive.phase[h:], ep.F_T[h:], ep.phase[h:]) >= 20.0
    assert rms_db(passive.F_T[h:], ep.F_T[h:]) > 3.0


def test_unknown_controllers_are_refused_with_the_valid_names():
    from agents.benchmark import DEFAULT_CONTROLLERS
    from mount_env.cli import build_parser

    with pytest.raises(ConfigError, match="available: passive, pid, phase, fxlms, ppo, sac, oracle"):
        make_controller("lqr")
    # the command's default is the list, spelt out in the parser
    args = build_parser().parse_args(["benchmark"])
    assert tuple(args.controllers.split(",")) == DEFAULT_CONTROLLERS


def test_benchmark_command_json_and_table(tmp_path, capsys):
    out = tmp_path / "bench.json"
    code = main(["benchmark", "--controllers", "passive,fxlms", "--seeds", "2", "--workers", "2", "--json", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    assert len(data["results"]) == 4
    for r in data["results"]:
        assert {"scenario", "controller", "seed", "rms_db", "order2_db"} <= set(r)
    passive = [r for r in data["results"] if r["controller"] == "passive"]
    assert all(abs(r["rms_db"]) < 1e-9 for r in passive)  # passive against itself: 0 dB
    table = capsys.readouterr().out
    assert "| idle | fxlms |" in table


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--controllers", "nonsense"], "available: passive"),
        (["--scenarios", "moon"], "available: idle"),
    ],
)
def test_benchmark_bad_names_exit_2(argv, fragment, capsys):
    assert main(["benchmark", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err


def test_markdown_table_mean_and_std():
    rows = [{"scenario": "idle", "controller": "fxlms", "seed": s, "rms_db": v, "order2_db": 2 * v, "duty": 0.5}
            for s, v in enumerate((10.0, 12.0))]
    table = markdown_table(rows)
    assert "| idle | fxlms | 11.0 +/- 1.0 | 22.0 +/- 2.0 | 0.50 |" in table


def test_benchmark_refuses_a_bad_plant():
    with pytest.raises(ConfigError, match="--plant"):
        run_benchmark(["idle"], ["passive"], 1, plant="imaginary")


def test_train_saves_a_run_that_evaluate_and_the_controller_load(tmp_path, capsys):
    from agents.rl import RLController, load_hyperparams

    hp = load_hyperparams("ppo", "mount_env/HydroMount-v0")
    assert hp["policy_kwargs"]["net_arch"] == [64, 64]  # RL-Zoo "dict(...)" strings are read
    out = tmp_path / "run"
    assert main(["train", "--algo", "ppo", "--timesteps", "512", "--n-envs", "4", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"model.zip", "vecnormalize.pkl", "run.yaml"}
    err = capsys.readouterr().err
    assert "[train] [####################] 100%" in err and "[train] [#" in err
    ctrl = RLController(out)
    ep = run_episode(ctrl, seed=0)
    assert ep.steps == 1000 and np.all(np.isfinite(ep.F_T))
    assert main(["evaluate", str(out), "--episodes", "1"]) == 0
    assert "RMS" in capsys.readouterr().out


def test_train_logs_to_tensorboard_when_it_is_installed(tmp_path, capsys):
    pytest.importorskip("tensorboard")
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--out", str(out)]) == 0
    assert f"TensorBoard logs in {out / 'tb'}" in capsys.readouterr().err
    events = list((out / "tb").rglob("events.out.tfevents.*"))
    assert events and events[0].stat().st_size > 0


def test_sac_trains_with_overridden_hyperparameters_and_evaluate_loads_it(tmp_path, capsys):
    """SAC through the same command; --hyperparams replaces YAML keys (RL Zoo's -params) and
    run.yaml records what was used."""
    from stable_baselines3 import SAC

    from mount_env.params import load_yaml_mapping

    out = tmp_path / "sac"
    args = ["train", "--algo", "sac", "--timesteps", "400", "--n-envs", "2", "--out", str(out),
            "--hyperparams", "learning_starts=100", "batch_size=32", "policy_kwargs=dict(net_arch=[16])"]
    assert main(args) == 0
    run = load_yaml_mapping(out / "run.yaml")
    assert run["algo"] == "sac" and run["hyperparams"]["learning_starts"] == 100
    assert run["hyperparams"]["policy_kwargs"] == {"net_arch": [16]}
    model = SAC.load(out / "model.zip", device="cpu")
    assert model._n_updates > 0  # it learned, not only collected
    assert main(["evaluate", str(out), "--episodes", "1"]) == 0
    assert "sac from" in capsys.readouterr().out


def test_train_keeps_the_best_evaluated_policy_with_its_normalisation(tmp_path, capsys, monkeypatch):
    """The folder holds the best of the periodic evaluations (and the final one); replaying
    its model with its saved statistics on the evaluation episodes gives the recorded reward.
    The first evaluation is made to win (later ones are marked down), so the files must be
    the ones of step 512, not the final ones."""
    import re

    import gymnasium as gym

    from agents import rl
    from agents.rl import RLController
    from mount_env.params import load_yaml_mapping

    real_play, played = rl._Evaluator.play, []

    def first_wins(self, model):
        played.append(real_play(self, model))
        return played[-1] - (1000.0 if len(played) > 1 else 0.0)

    monkeypatch.setattr(rl._Evaluator, "play", first_wins)
    out = tmp_path / "run"
    args = ["train", "--timesteps", "2048", "--n-envs", "4", "--eval-every", "512", "--eval-episodes", "2",
            "--hyperparams", "n_steps=128", "batch_size=256", "--out", str(out)]
    assert main(args) == 0
    err = capsys.readouterr().err
    scores = [float(v) for v in re.findall(r"(?:evaluation|final policy) at step [\d,]+: mean episode reward (-?[\d.]+)", err)]
    assert len(scores) == 5 == len(played)  # at 512, 1024, 1536, 2048 and the final policy
    run = load_yaml_mapping(out / "run.yaml")
    assert run["selected_at_step"] == 512 and run["eval_reward"] == pytest.approx(played[0])
    assert len(set(played)) > 1  # the policy did change after step 512
    ctrl = RLController(out)
    venv = gym.make_vec(run["env_id"], num_envs=2, vectorization_mode="vector_entry_point", scenario="idle",
                        **run["env_kwargs"])
    obs, _ = venv.reset(seed=[10_000, 10_001])
    total = np.zeros(2)
    for _ in range(1000):
        obs, r, *_ = venv.step(np.stack([ctrl.act(o, {}) for o in obs]))
        total += r
    assert total.mean() == pytest.approx(played[0], rel=1e-6)


def test_train_keeps_the_final_policy_when_no_evaluation_is_finite(tmp_path, capsys, monkeypatch):
    from agents import rl
    from mount_env.params import load_yaml_mapping

    monkeypatch.setattr(rl._Evaluator, "play", lambda self, model: float("nan"))
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--out", str(out)]) == 0
    assert "kept the final policy" in capsys.readouterr().err
    assert (out / "model.zip").is_file() and load_yaml_mapping(out / "run.yaml")["eval_reward"] is None


def test_rl_zoo_literals_are_read_without_eval():
    import torch

    from agents.rl import _literal, parse_overrides

    got = _literal("dict(net_arch=dict(pi=[], vf=[64, 64]), activation_fn=nn.Tanh, x=(1, 2))", "f.yml", "k")
    assert got == {"net_arch": {"pi": [], "vf": [64, 64]}, "activation_fn": torch.nn.Tanh, "x": (1, 2)}
    from mount_env.params import yaml_text

    assert "activation_fn: torch.nn.modules.activation.Tanh" in yaml_text(got)  # as run.yaml records it
    assert _literal("{'norm_obs': True, 'gamma': 0.99}", "f.yml", "k") == {"norm_obs": True, "gamma": 0.99}
    for bad in ('__import__("os").system("true")', "nn.functional", "dict(**x)", "dict(**{'a': 1})",
                "{[1]: 2}", "open('f')"):
        with pytest.raises(ConfigError, match="cannot read"):
            _literal(bad, "f.yml", "k")
    assert parse_overrides(["gamma=0.99", "policy=MlpPolicy"]) == {"gamma": 0.99, "policy": "MlpPolicy"}
    from agents.rl import _schedule

    lin = _schedule("lin_3e-4", "learning_rate")  # RL Zoo's linear schedule
    assert lin(1.0) == pytest.approx(3e-4) and lin(0.25) == pytest.approx(7.5e-5)
    with pytest.raises(ConfigError, match="lin_<number>"):
        _schedule("cos_3e-4", "learning_rate")


def test_train_refuses_a_bad_hyperparameter_naming_it(tmp_path, capsys):
    assert main(["train", "--timesteps", "64", "--out", str(tmp_path / "x"), "--hyperparams", "gama=0.9"]) == 2
    assert "gama" in capsys.readouterr().err
    assert main(["train", "--timesteps", "64", "--out", str(tmp_path / "x"), "--hyperparams", "gamma"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err
    for override, fragment in (("env_kwargs={'bogus': 1}", "bogus"), ("n_envs=abc", "'n_envs'"),
                               ("env_kwargs=ab", "'env_kwargs'"), ("normalize={'bogus': 1}", "bogus")):
        assert main(["train", "--timesteps", "64", "--out", str(tmp_path / "x"), "--hyperparams", override]) == 2
        assert fragment in capsys.readouterr().err
    assert not (tmp_path / "x" / "model.zip").exists()


def test_rl_zoo_trains_on_the_env_with_our_yaml_and_evaluate_plays_its_run(tmp_path, capsys):
    """The issue's RL Zoo command, with --conf-file pointing at our YAML (without it RL Zoo
    reads its own hyperparameter file, which has no entry for these envs, and falls back
    to its 'default' entry)."""
    import subprocess
    import sys

    pytest.importorskip("rl_zoo3")
    from mount_env.params import config_dir

    conf = config_dir() / "hyperparams" / "ppo.yml"
    cmd = [
        sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "mount_env/HydroMount-v0",
        "--gym-packages", "mount_env", "--conf-file", str(conf), "-n", "512", "-f", str(tmp_path),
        "--seed", "0", "--hyperparams", "n_envs:2", "batch_size:128",
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=tmp_path, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    assert f"Loading hyperparameters from: {conf}" in out.stdout
    assert "('gamma', 0.98)" in out.stdout and "log_std_init=-1.0" in out.stdout  # our entry
    run = tmp_path / "ppo" / "mount_env-HydroMount-v0_1"
    assert (run / "mount_env-HydroMount-v0" / "vecnormalize.pkl").is_file()  # our normalize key
    assert main(["evaluate", str(run), "--episodes", "1"]) == 0
    assert f"ppo from {run}" in capsys.readouterr().out
    from agents.rl import RLController

    assert RLController(run).trained_env_kwargs == {"preroll_command": 0.5}  # from RL Zoo's config.yml


def test_benchmark_plays_a_trained_folder_beside_the_named_controllers(tmp_path):
    """A user's own policy is benchmarked by its folder; the table labels it with the path."""
    out = tmp_path / "mine"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--out", str(out)]) == 0
    results = run_benchmark(["idle"], ["passive", str(out)], 1)
    assert [r["controller"] for r in results] == ["passive", str(out)]
    assert np.isfinite(results[1]["rms_db"])
    with pytest.raises(ConfigError, match="folder of a trained policy"):
        run_benchmark(["idle"], [str(tmp_path)], 1)  # a folder with no policy in it


def test_a_model_for_other_spaces_is_refused_with_both_shapes(tmp_path):
    import gymnasium as gym

    from agents.rl import RLController

    out = tmp_path / "run"
    assert main(["train", "--algo", "ppo", "--timesteps", "256", "--n-envs", "4", "--out", str(out)]) == 0
    ctrl = RLController(out)
    other = gym.make("mount_env/HydroMountCycle-v0").unwrapped
    with pytest.raises(ConfigError, match=r"\(13,\).*\(14,\)"):
        ctrl.reset(other, {})


def test_train_bad_names_list_the_valid_ones(tmp_path, capsys):
    assert main(["train", "--algo", "dqn", "--out", str(tmp_path / "x")]) == 2
    assert "available: ppo, sac" in capsys.readouterr().err
    assert main(["train", "--algo", "sac", "--env", "mount_env/HydroMountOnOff-v0", "--out", str(tmp_path / "y")]) == 2
    assert "HydroMountOnOff-v0" in capsys.readouterr().err


def test_oracle_bounds_the_classical_controllers():
    """With the episode known in advance the periodic command beats every controller here."""
    from agents.benchmark import score_episode
    from agents.oracle import OracleController

    oracle = score_episode(OracleController(), 2, "idle", "identified")
    fxlms = score_episode(FxLMSController(), 2, "idle", "identified")
    assert oracle["rms_db"] >= fxlms["rms_db"]
    assert oracle["order2_db"] >= fxlms["order2_db"]
    # FxLMS on the 2nd order alone is capped by the 4th order, which the oracle cancels
    lone = score_episode(FxLMSController(orders=(1,)), 2, "idle", "identified")
    assert oracle["rms_db"] > lone["rms_db"] + 10.0


def test_shipped_ppo_beats_pid_and_reaches_80_percent_of_the_oracle():
    """The issue's RL target (idle, identified plant) on seed 3, which the benchmark table of
    docs/control.md (seeds 0-2) does not use."""
    from agents.benchmark import score_episode

    scores = {name: score_episode(make_controller(name), 3, "idle", "identified")["rms_db"]
              for name in ("pid", "ppo", "sac", "oracle")}
    assert scores["ppo"] > scores["pid"]
    assert scores["ppo"] >= 0.8 * scores["oracle"], scores
    assert scores["sac"] > scores["pid"] + 10.0, scores  # the shipped SAC policy (docs/control.md: 25 dB)


def test_ray_sweep_equals_the_local_run():
    """The benchmark on a local Ray instance gives the local run's numbers, in job order."""
    pytest.importorskip("ray")
    args = (["idle"], ["passive", "fxlms"], 2)
    local = run_benchmark(*args, workers=1)
    remote = run_benchmark(*args, ray_address="local")
    assert remote == local
