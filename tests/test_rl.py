"""Learned controllers (agents.rl): hyperparameters, training, run folders, RLController."""

from __future__ import annotations

import re

import numpy as np
import pytest

from agents.benchmark import POLICIES
from agents.rollout import run_episode
from mount_env.cli import main
from mount_env.errors import ConfigError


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


def test_train_without_tensorboard_leaves_no_sb3_log_folder_in_the_temp_folder(tmp_path, capsys, monkeypatch):
    """SB3's default logger makes an empty ``SB3-<date>`` folder in the temp folder on every
    learn(); training gives the model its own silent logger instead."""
    import tempfile

    import agents.rl.training as training

    system_tmp = tmp_path / "system-tmp"
    system_tmp.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(system_tmp))
    monkeypatch.setattr(training, "_tensorboard_dir", lambda out: None)
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--out", str(out)]) == 0
    assert "TensorBoard not installed" in capsys.readouterr().err
    assert [p.name for p in system_tmp.iterdir() if p.name.startswith("SB3-")] == []
    assert {p.name for p in out.iterdir()} >= {"model.zip", "vecnormalize.pkl", "run.yaml"}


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
    from stable_baselines3.common import callbacks

    from agents.rl import RLController
    from mount_env.params import load_yaml_mapping

    real_play, played = callbacks.evaluate_policy, []

    def first_wins(*args, **kwargs):  # what EvalCallback plays, as episode rewards
        rewards, lengths = real_play(*args, **kwargs)
        played.append(float(np.mean(rewards)))
        return [r - (1000.0 if len(played) > 1 else 0.0) for r in rewards], lengths

    monkeypatch.setattr(callbacks, "evaluate_policy", first_wins)
    out = tmp_path / "run"
    args = ["train", "--timesteps", "2048", "--n-envs", "4", "--eval-every", "512", "--eval-episodes", "2",
            "--hyperparams", "n_steps=128", "batch_size=256", "--out", str(out)]
    assert main(args) == 0
    err = capsys.readouterr().err
    line = r"(?:evaluation|final policy) at step [\d,]+: mean episode reward (-?[\d.]+)"
    scores = [float(v) for v in re.findall(line, err)]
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
    from stable_baselines3.common import callbacks

    from mount_env.params import load_yaml_mapping

    def nan_play(model, env, n_eval_episodes, **kwargs):
        return [float("nan")] * n_eval_episodes, [1000] * n_eval_episodes

    monkeypatch.setattr(callbacks, "evaluate_policy", nan_play)
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--out", str(out)]) == 0
    assert "kept the final policy" in capsys.readouterr().err
    assert (out / "model.zip").is_file() and load_yaml_mapping(out / "run.yaml")["eval_reward"] is None


def test_rl_zoo_literals_are_read_without_eval():
    import torch

    from agents.rl import parse_overrides
    from agents.rl.hyperparams import linear_schedule, parse_literal

    got = parse_literal("dict(net_arch=dict(pi=[], vf=[64, 64]), activation_fn=nn.Tanh, x=(1, 2))", "f.yml", "k")
    assert got == {"net_arch": {"pi": [], "vf": [64, 64]}, "activation_fn": torch.nn.Tanh, "x": (1, 2)}
    from mount_env.params import yaml_text

    assert "activation_fn: torch.nn.modules.activation.Tanh" in yaml_text(got)  # as run.yaml records it
    assert parse_literal("{'norm_obs': True, 'gamma': 0.99}", "f.yml", "k") == {"norm_obs": True, "gamma": 0.99}
    for bad in ('__import__("os").system("true")', "nn.functional", "dict(**x)", "dict(**{'a': 1})",
                "{[1]: 2}", "open('f')"):
        with pytest.raises(ConfigError, match="cannot read"):
            parse_literal(bad, "f.yml", "k")
    assert parse_overrides(["gamma=0.99", "policy=MlpPolicy"]) == {"gamma": 0.99, "policy": "MlpPolicy"}
    lin = linear_schedule("lin_3e-4", "learning_rate")  # RL Zoo's linear schedule
    assert lin(1.0) == pytest.approx(3e-4) and lin(0.25) == pytest.approx(7.5e-5)
    with pytest.raises(ConfigError, match="lin_<number>"):
        linear_schedule("cos_3e-4", "learning_rate")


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
    import os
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
    env = {**os.environ, "SB3_LOGDIR": str(tmp_path / "sb3-log")}  # (else SB3's logger makes a /tmp/SB3-<date> folder)
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    assert f"Loading hyperparameters from: {conf}" in out.stdout
    assert "('gamma', 0.98)" in out.stdout and "log_std_init=-1.0" in out.stdout  # our entry
    run = tmp_path / "ppo" / "mount_env-HydroMount-v0_1"
    assert (run / "mount_env-HydroMount-v0" / "vecnormalize.pkl").is_file()  # our normalize key
    assert main(["evaluate", str(run), "--episodes", "1"]) == 0
    assert f"ppo from {run}" in capsys.readouterr().out
    from agents.rl import RLController

    assert RLController(run).trained_env_kwargs == {"preroll_command": 0.5}  # from RL Zoo's config.yml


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


def test_statistics_for_other_observations_are_refused(tmp_path):
    """VecNormalize.load checks the saved statistics against the model's observations."""
    import shutil

    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from agents.benchmark import POLICIES
    from agents.rl import RLController

    run = tmp_path / "run"
    shutil.copytree(POLICIES / "ppo-idle", run)
    VecNormalize(DummyVecEnv([lambda: gym.make("mount_env/HydroMountCycle-v0")])).save(str(run / "vecnormalize.pkl"))
    with pytest.raises(ConfigError, match=r"vecnormalize.pkl: statistics for other observations"):
        RLController(run)


def test_the_package_imports_torch_only_for_training():
    """The benchmark imports agents.rl before forking its workers, which must not inherit torch;
    ``train`` (whose module imports stable-baselines3) is imported on first use."""
    import subprocess
    import sys

    code = ("import sys, agents.benchmark, agents.rl\n"
            "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules\n"
            "from agents.rl import train\n"
            "assert 'stable_baselines3' in sys.modules and train.__module__ == 'agents.rl.training'\n")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@pytest.mark.parametrize("override, fragment", [
    ("gamma=abc", "'gamma'"), ("gamma=1e400", "'gamma'"), ("gamma=-5", "'gamma'"), ("gamma=0", "'gamma'"),
    ("learning_rate=-1", "'learning_rate'"), ("learning_rate=nan", "'learning_rate'"),
    ("batch_size=1", "'batch_size'"), ("batch_size=2.5", "'batch_size'"), ("n_epochs=-1", "'n_epochs'"),
    ("n_envs=100000000", "'n_envs'"), ("n_steps=0", "'n_steps'"), ("clip_range=0", "'clip_range'"),
    ("policy_kwargs=dict(net_arch=[-1])", "net_arch"), ("policy_kwargs=dict(net_arch='big')", "net_arch"),
    ("policy=Bogus", "'policy'"), ("n_timesteps=inf", "'n_timesteps'"),
    ("batch_size=1000000000000", "'batch_size'"), ("policy_kwargs=dict(net_arch=dict(pi=[8], qf=[8]))", "'qf'"),
    ("frame_stack='2'", "'frame_stack': got the text '2'"), ("gamma='0.9'", "'gamma': got the text '0.9'"),
])
def test_train_refuses_hostile_hyperparameters_before_anything_is_written(tmp_path, capsys, override, fragment):
    """Through the one validation mechanism: one line naming the key, exit 2, no run folder,
    no TensorBoard files."""
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "64", "--out", str(out), "--hyperparams", override]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and fragment in err[0], err
    assert not out.exists()


def test_train_refuses_too_many_envs(tmp_path, capsys):
    assert main(["train", "--timesteps", "64", "--n-envs", "100000000", "--out", str(tmp_path / "r")]) == 2
    assert "--n-envs" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_a_frame_stacked_policy_replays_its_recorded_evaluation(tmp_path, capsys):
    """frame_stack=3 (VecFrameStack over the normalised observations): the controller stacks
    the same way, newest last, from zeros at reset, so replaying the kept policy on the
    evaluation episodes gives run.yaml's eval_reward; the training drew its episodes from a
    scenario list, recorded as given."""
    import gymnasium as gym

    from agents.rl import RLController
    from mount_env.params import load_yaml_mapping

    out = tmp_path / "run"
    args = ["train", "--timesteps", "1024", "--n-envs", "4", "--eval-every", "512", "--eval-episodes", "2",
            "--scenario", "idle,idle-load", "--hyperparams", "n_steps=128", "batch_size=256", "frame_stack=3",
            "--out", str(out)]
    assert main(args) == 0
    capsys.readouterr()
    run = load_yaml_mapping(out / "run.yaml")
    assert run["frame_stack"] == 3 and run["observation_shape"] == [39] and run["scenario"] == "idle,idle-load"
    ctrls = [RLController(out) for _ in range(2)]
    venv = gym.make_vec(run["env_id"], num_envs=2, vectorization_mode="vector_entry_point",
                        scenario=run["scenario"], **run["env_kwargs"])
    obs, info = venv.reset(seed=[10_000, 10_001])
    for c in ctrls:
        c.reset(gym.make(run["env_id"]), {})
    total, alive = np.zeros(2), np.ones(2, dtype=bool)
    while alive.any():
        obs, r, term, trunc, _ = venv.step(np.stack([c.act(o, {}) for c, o in zip(ctrls, obs, strict=True)]))
        total += np.where(alive, r, 0.0)
        alive &= ~(term | trunc)
    assert total.mean() == pytest.approx(run["eval_reward"], rel=1e-6)


def test_train_refuses_an_unknown_hyperparameter_file_or_frame_stack(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "256", "--conf", "no-such", "--out", str(out)]) == 2
    assert "--conf: got 'no-such'" in capsys.readouterr().err
    for bad in ("frame_stack=0", "frame_stack=1e9", "frame_stack=abc"):
        assert main(["train", "--timesteps", "256", "--hyperparams", bad, "--out", str(out)]) == 2
        assert "frame_stack" in capsys.readouterr().err
    assert not out.exists()


def test_init_from_starts_with_the_run_s_weights_and_statistics(tmp_path, capsys):
    """--init-from: the policy begins as the run's (a learning rate of ~0 keeps it there) and
    its normalisation statistics carry over; other envs, networks and non-runs are refused in
    one line before training, nothing written."""
    import torch

    from agents.rl import RLController
    from mount_env.params import load_yaml_mapping

    first = tmp_path / "first"
    tiny = ["--timesteps", "256", "--n-envs", "4", "--eval-every", "0"]
    assert main(["train", *tiny, "--hyperparams", "n_steps=64", "batch_size=128", "--out", str(first)]) == 0
    second = tmp_path / "second"
    assert main(["train", *tiny, "--hyperparams", "n_steps=64", "batch_size=128", "learning_rate=1e-30",
                 "--init-from", str(first), "--out", str(second)]) == 0
    assert "starting from the policy and normalisation of" in capsys.readouterr().err
    a, b = RLController(first), RLController(second)
    for (name, pa), pb in zip(a.model.policy.state_dict().items(), b.model.policy.state_dict().values(), strict=True):
        assert torch.allclose(pa, pb, atol=1e-12), name
    assert b._norm.obs_rms.count > a._norm.obs_rms.count  # the statistics went on from the first run's
    assert load_yaml_mapping(second / "run.yaml")["init_from"] == str(first)
    for extra, fragment in (
        (["--env", "mount_env/HydroMountOnOff-v0"], "holds a run of 'ppo' on 'mount_env/HydroMount-v0', not"),
        (["policy_kwargs=dict(net_arch=[8])"], "its network does not fit"),
    ):
        out = tmp_path / "bad"
        assert main(["train", *tiny, "--hyperparams", "n_steps=64", "batch_size=128", *extra, "--init-from",
                     str(first), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1 and not out.exists()
    (tmp_path / "empty").mkdir()
    assert main(["train", *tiny, "--init-from", str(tmp_path / "empty"), "--out", str(tmp_path / "bad")]) == 2
    assert "--init-from: " in (err := capsys.readouterr().err) and "no model.zip" in err
    # found by round r7: a run already there was overwritten file by file
    assert main(["train", *tiny, "--hyperparams", "n_steps=64", "batch_size=128", "--out", str(first)]) == 2
    err = capsys.readouterr().err
    assert "holds a run already" in err and err.count("\n") == 1
    # found by round r7: --seed 0 is argparse's default value, so the exclusive group let it pass with --seeds
    from cli_run import run

    code, _, err = run(["train", *tiny, "--seed", "0", "--seeds", "0-1", "--out", tmp_path / "s"], capsys)
    assert code == 2 and "not allowed with argument --seed" in err and not (tmp_path / "s").exists()
    study = ["--seeds", "0-1", "--eval-seeds", "1", "--out", str(first / "study")]  # a study's folder too
    assert main(["train", *tiny, "--init-from", str(first), *study]) == 2
    err = capsys.readouterr().err
    assert "--init-from folder" in err and err.count("\n") == 1 and not (first / "study").exists()
    # found by round r10: a study began its seeds (its first lines said) before each refused the folder
    for bad, fragment in ((tmp_path / "nosuch", "--init-from: "), (tmp_path / "empty", "no model.zip")):
        study = ["--seeds", "0-1", "--eval-seeds", "1", "--out", str(tmp_path / "study")]
        assert main(["train", *tiny, "--init-from", str(bad), *study]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1 and not (tmp_path / "study").exists(), err
    for out in (first / "child", tmp_path):  # one run folder inside the other: the run read would change
        assert main(["train", *tiny, "--init-from", str(first), "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert "--init-from folder" in err and err.count("\n") == 1 and not (first / "child").exists()


def _cut_rows(norm) -> None:
    norm.obs_rms.mean, norm.obs_rms.var = norm.obs_rms.mean[:-1], norm.obs_rms.var[:-1]


#: damages to a run's VecNormalize statistics, by name
STATS_DAMAGE = {
    "clip-obs-nan": lambda norm: setattr(norm, "clip_obs", float("nan")),
    "epsilon-zero": lambda norm: setattr(norm, "epsilon", 0.0),
    "stats-rows": _cut_rows,
}


def _edit_stats(folder, edit) -> None:
    """The run's statistics with ``edit`` applied to the loaded ``VecNormalize``."""
    import pickle

    with open(folder / "vecnormalize.pkl", "rb") as f:
        norm = pickle.load(f)
    edit(norm)
    norm.venv, norm.class_attributes, norm.returns = None, {}, None  # what pickling drops (not kept by load)
    with open(folder / "vecnormalize.pkl", "wb") as f:
        pickle.dump(norm, f)


#: damage done to a run folder's run.yaml: (pattern, replacement) of a regular expression
RECORD_DAMAGE = {
    "no-algo": (r"(?m)^algo:.*\n", ""),
    "no-env-id": (r"(?m)^env_id:.*\n", ""),
    "env-kwargs-list": (r"(?ms)^env_kwargs:\n(  .*?\n)+", "env_kwargs: [1, 2]\n"),
    "env-kwargs-bad-value": (r"(?m)^env_kwargs:\n", "env_kwargs:\n  control_rate: fast\n"),
    "env-kwargs-unknown": (r"(?m)^env_kwargs:\n", "env_kwargs:\n  bogus: 1\n"),
    # found by round r10: dropped unchecked, as evaluate chooses the scenario itself
    "env-kwargs-scenario": (r"(?m)^env_kwargs:\n", "env_kwargs:\n  scenario: nosuch\n"),
}


def _damage(folder, how):
    import pickle
    import re

    run = folder / "run.yaml"
    if how in RECORD_DAMAGE:
        run.write_text(re.sub(*RECORD_DAMAGE[how], run.read_text()))
    elif how == "garbage-model":
        (folder / "model.zip").write_bytes(b"garbage")
    elif how == "empty-model":
        (folder / "model.zip").write_bytes(b"")
    elif how == "sac-under-ppo":
        (folder / "model.zip").write_bytes((POLICIES / "sac-idle" / "model.zip").read_bytes())
    elif how == "garbage-stats":
        (folder / "vecnormalize.pkl").write_bytes(b"garbage")
    elif how == "wrong-type-stats":
        (folder / "vecnormalize.pkl").write_bytes(pickle.dumps({"a": 1}))
    elif how == "record-action":
        run.write_text(re.sub(r"(?m)^action:.*$", "action: Discrete(2)", run.read_text()))
    elif how == "record-frame-stack":
        run.write_text(run.read_text().replace("  policy: MlpPolicy\n", "  policy: MlpPolicy\n  frame_stack: 4\n"))
    elif how == "record-net-arch":
        run.write_text(run.read_text().replace("net_arch:\n    - 64\n    - 64", "net_arch:\n    - 32\n    - 32"))
    elif how in STATS_DAMAGE:
        _edit_stats(folder, STATS_DAMAGE[how])


@pytest.mark.parametrize("how, fragment", [
    ("no-algo", "algorithm None is not one of ppo, sac"),
    ("no-env-id", "env id None is not a registered env"),
    ("env-kwargs-list", "key 'env_kwargs': got [1, 2]"),
    ("env-kwargs-bad-value", "run.yaml: env_kwargs: argument 'control_rate': got 'fast'"),
    ("env-kwargs-unknown", "run.yaml: env_kwargs: unknown argument(s) 'bogus'"),
    ("env-kwargs-scenario", "run.yaml: env_kwargs: argument 'scenario': nosuch: no such file"),
    ("garbage-model", "not a ppo model this package can load"),
    ("empty-model", "not a ppo model this package can load"),
    ("sac-under-ppo", "not a ppo model this package can load"),
    ("garbage-stats", "not VecNormalize statistics this package can load"),
    ("wrong-type-stats", "not VecNormalize statistics this package can load"),
    ("record-net-arch", "net_arch: got [32, 32], but the model's network is [64, 64]"),
    ("record-action", "action: got 'Discrete(2)', but the model acts in Box"),
    ("record-frame-stack", "hyperparams.frame_stack: got 4, but the record's frame_stack is 1"),
    ("stats-rows", "obs_rms.mean has shape (12,), but the policy's observation frame (13,)"),
    ("clip-obs-nan", "vecnormalize.pkl: clip_obs: got nan, expected a positive finite number"),
    ("epsilon-zero", "vecnormalize.pkl: epsilon: got 0.0"),
])
def test_a_damaged_run_folder_is_one_line_exit_2(how, fragment, tmp_path, capsys):
    """evaluate and benchmark --controllers DIR: one line naming the file, exit 2, no output."""
    import shutil

    folder = tmp_path / "run"
    shutil.copytree(POLICIES / "ppo-idle", folder)
    _damage(folder, how)
    assert main(["evaluate", str(folder), "--episodes", "1"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1
    out = tmp_path / "b.json"
    assert main(["benchmark", "--controllers", str(folder), "--scenarios", "idle", "--seeds", "1", "--workers", "1",
                 "--json", str(out)]) == 2
    err = capsys.readouterr().err  # (after the benchmark's progress lines)
    assert fragment in err.splitlines()[-1] and err.count("error:") == 1 and not out.exists()


def test_a_policy_trained_with_the_joint_observer_is_scored_with_it(tmp_path, capsys):
    """The standard env it is scored in keeps its observer (the observation's shape depends on
    it): evaluate and the benchmark play it, on the same episodes as the passive mount."""
    import json

    out = tmp_path / "joint"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--hyperparams", "n_steps=64",
                 "batch_size=128", "env_kwargs=dict(observer='joint')", "--out", str(out)]) == 0
    assert main(["evaluate", str(out), "--episodes", "1"]) == 0
    err = capsys.readouterr().err
    assert "scored in the standard env with its {'observer': 'joint'}" in err
    res = tmp_path / "b.json"
    assert main(["benchmark", "--controllers", f"{out},passive", "--scenarios", "idle", "--seeds", "1",
                 "--workers", "1", "--json", str(res)]) == 0
    rows = json.loads(res.read_text())["results"]
    assert {r["controller"] for r in rows} == {str(out), "passive"}


def test_statistics_that_name_a_callable_are_refused_without_running_it(tmp_path, monkeypatch):
    """vecnormalize.pkl is a pickle, and unpickling calls what it names: a damaged or hostile
    file naming ``os.system`` must be refused in one line before anything runs (the
    re-attack's r2-stats-pickle-exec created a file this way); the shipped statistics load."""
    import shutil

    from agents.rl import RLController

    monkeypatch.chdir(tmp_path)
    run = tmp_path / "run"
    shutil.copytree(POLICIES / "ppo-idle", run)
    (run / "vecnormalize.pkl").write_bytes(b"cos\nsystem\n(S'touch pwned'\ntR.")
    with pytest.raises(ConfigError, match=r"vecnormalize.pkl: not VecNormalize statistics .*os.system") as info:
        RLController(run)
    assert "\n" not in str(info.value) and not (tmp_path / "pwned").exists()
    for name in ("ppo-idle", "sac-idle", "ppo-onoff", "ppo-onoff-joint", "ppo-suite", "ppo-suite-joint"):
        assert RLController(POLICIES / name) is not None


def _stats_with(folder, **rms) -> None:
    """The run's statistics with ``obs_rms``'s arrays replaced."""
    import pickle

    with open(folder / "vecnormalize.pkl", "rb") as f:
        norm = pickle.load(f)
    for key, value in rms.items():
        setattr(norm.obs_rms, key, value)
    norm.venv, norm.class_attributes, norm.returns = None, {}, None  # what pickling drops (not kept by load)
    with open(folder / "vecnormalize.pkl", "wb") as f:
        pickle.dump(norm, f)


@pytest.mark.parametrize("how, fragment", [
    ("stats-missing", "vecnormalize.pkl: missing; the run was trained on normalised observations"),
    ("frame-stack-0", "frame_stack: got 0"),
    ("obs-mean-nan", "obs_rms holds non-finite means or negative variances"),
    ("obs-var-negative", "obs_rms holds non-finite means or negative variances"),
    ("observation-shape", "observation_shape: got [14], but the model's observations have shape [13]"),
])
def test_a_run_folder_that_would_score_wrongly_is_refused(how, fragment, tmp_path, capsys):
    """Found by the held-out re-attack: these scored (-0.0 dB without the statistics, or as if
    nothing were wrong) or gave a torch traceback."""
    import re
    import shutil

    folder = tmp_path / "run"
    shutil.copytree(POLICIES / "ppo-idle", folder)
    run = folder / "run.yaml"
    if how == "stats-missing":
        (folder / "vecnormalize.pkl").unlink()
    elif how == "frame-stack-0":
        text = run.read_text()
        run.write_text(re.sub(r"(?m)^frame_stack:.*$", "frame_stack: 0", text) if "frame_stack:" in text
                       else text + "frame_stack: 0\n")
    elif how == "obs-mean-nan":
        _stats_with(folder, mean=np.full(13, np.nan))
    elif how == "obs-var-negative":
        _stats_with(folder, var=-np.ones(13))
    elif how == "observation-shape":
        run.write_text(re.sub(r"(?m)^observation_shape:\n- 13$", "observation_shape:\n- 14", run.read_text()))
    assert main(["evaluate", str(folder), "--episodes", "1"]) == 2
    out, err = capsys.readouterr()
    assert fragment in err and err.count("\n") == 1 and not out, err


def test_resume_refuses_a_damaged_kept_seed_before_any_line(tmp_path, capsys):
    import shutil

    study = tmp_path / "study"
    shutil.copytree(POLICIES / "ppo-idle", study / "seed-0")
    data = (study / "seed-0" / "model.zip").read_bytes()
    (study / "seed-0" / "model.zip").write_bytes(data[: len(data) // 2])
    code = main(["train", "--timesteps", "64", "--n-envs", "2", "--eval-every", "0", "--seeds", "0", "--eval-seeds",
                 "1", "--resume", "--out", str(study), "--hyperparams", "n_steps=16", "batch_size=32"])
    out, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "--resume: " in err and "model.zip" in err, err


@pytest.mark.parametrize("line, fragment", [
    ("  gamma: &g 0.9", "YAML that a config may not use at line 12, column 10: anchors (&g)"),
    ("  gamma: 0_9", "key 'gamma': got the text '0_9'"),  # YAML 1.1's 9, text by YAML 1.2: not a number
    ("  n_steps: 2:08", "key 'n_steps': got the text '2:08'"),  # YAML 1.1's 128 (base 60)
])
def test_train_refuses_yaml_a_training_config_may_not_use(tmp_path, capsys, line, fragment):
    """A training config goes through the package's YAML loader: a lone anchor and YAML 1.1 numerals are
    refused in one line naming the file (and the line), before training, nothing written. The RL Zoo
    strings of the shipped file (normalize, policy_kwargs, lin_3e-4) still read."""
    from mount_env.params import config_dir

    shipped = (config_dir() / "hyperparams" / "ppo.yml").read_text()
    key = line.split(":")[0]
    conf = tmp_path / "c.yml"
    conf.write_text(re.sub(rf"(?m)^{key}:.*$", line, shipped, count=1))
    assert conf.read_text() != shipped
    out = tmp_path / "run"
    assert main(["train", "--timesteps", "64", "--n-envs", "2", "--eval-every", "0", "--conf", str(conf),
                 "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1, captured.err
    assert fragment in captured.err and ("c.yml" in captured.err or "hyperparameters of ppo" in captured.err)
    assert not out.exists()
