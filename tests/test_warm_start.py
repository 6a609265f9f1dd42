"""Starting a training from a run (agents.rl.warm_start): a network that sees more frames or
more observation rows starts out acting as the run's did, on what the run saw."""

from __future__ import annotations

import numpy as np
import pytest

from mount_env.cli import main

pytest.importorskip("stable_baselines3")


def _ppo(frames: int, **env_kwargs):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecFrameStack

    from mount_env.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env("mount_env/HydroMount-v0", n_envs=2, seed=0, **env_kwargs)
    if frames > 1:
        venv = VecFrameStack(venv, frames)
    return PPO("MlpPolicy", venv, n_steps=16, batch_size=32, seed=0, device="cpu",
               policy_kwargs=dict(net_arch=[16, 16]))


def _act(model, obs):
    import torch

    with torch.no_grad():
        t = torch.as_tensor(obs, dtype=torch.float32)
        action = model.policy.get_distribution(t).mode()
        value = model.policy.predict_values(t)
    return action.numpy(), value.numpy()


@pytest.mark.parametrize("frames, observer", [(3, "states"), (1, "joint"), (4, "joint")])
def test_a_widened_network_acts_as_the_run_s_whatever_the_extra_inputs_hold(frames, observer):
    from agents.rl.warm_start import widen_input

    old, new = _ppo(1), _ppo(frames, observer=observer)
    rows_old = old.observation_space.shape[0]
    rows_new = new.observation_space.shape[0] // frames
    assert rows_new == rows_old + (5 if observer == "joint" else 0)
    new.policy.load_state_dict(widen_input(old.policy.state_dict(), new.policy.state_dict(),
                                           (1, rows_old), (frames, rows_new)))
    rng = np.random.default_rng(0)
    seen = rng.normal(size=(8, rows_old))
    extra = rng.normal(scale=10.0, size=(8, frames * rows_new))  # older frames, new rows: anything
    stacked = extra.copy()
    stacked[:, (frames - 1) * rows_new:(frames - 1) * rows_new + rows_old] = seen
    (a_old, v_old), (a_new, v_new) = _act(old, seen), _act(new, stacked)
    np.testing.assert_allclose(a_new, a_old, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(v_new, v_old, rtol=1e-5, atol=1e-6)
    # and the extra inputs are not ignored by construction: a second layer, once trained, can read them
    assert not np.allclose(_act(_ppo(frames, observer=observer), stacked)[0], a_old)


def test_widen_input_refuses_another_hidden_layer_naming_it():
    from agents.rl.warm_start import widen_input

    old, new = _ppo(1), _ppo(1)
    state = new.policy.state_dict()
    key = "mlp_extractor.policy_net.2.weight"
    state[key] = state[key].new_zeros((8, 16))
    with pytest.raises(ValueError, match="policy_net.2.weight"):
        widen_input(old.policy.state_dict(), state, (1, 13), (1, 13))


def test_init_from_a_run_of_fewer_frames_and_rows_trains_and_refuses_the_reverse(tmp_path, capsys):
    """Through the command: a frame-stacked joint-observer training starts from a states run
    (its weights in the newest frame's known rows, zero elsewhere; the statistics widened, the
    added rows' measured); a
    training of fewer frames than the run, or fewer rows, is refused in one line, nothing written."""
    from agents.rl import RLController

    tiny = ["--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--hyperparams", "n_steps=64",
            "batch_size=128"]
    first = tmp_path / "first"
    assert main(["train", *tiny, "--out", str(first)]) == 0
    second = tmp_path / "second"
    assert main(["train", *tiny, "learning_rate=1e-30", "frame_stack=2",
                 "env_kwargs=dict(observer='joint', preroll_command=0.5)",
                 "--init-from", str(first), "--out", str(second)]) == 0
    assert "starting from the policy and normalisation of" in capsys.readouterr().err
    a, b = RLController(first).model.policy.state_dict(), RLController(second).model.policy.state_dict()
    for name in ("mlp_extractor.policy_net.0.weight", "mlp_extractor.value_net.0.weight"):
        assert a[name].shape == (64, 13) and b[name].shape == (64, 36)
        np.testing.assert_allclose(b[name][:, 18:31].numpy(), a[name].numpy(), atol=1e-12)
        assert b[name][:, :18].abs().max() < 1e-20 and b[name][:, 31:].abs().max() < 1e-20  # zero, + 1e-30 steps
    norm_a, norm_b = RLController(first)._norm, RLController(second)._norm
    assert norm_b.obs_rms.mean.shape == (18,)
    # the run's count went on, by this run's samples (as many as the first run's)
    assert norm_b.obs_rms.count - norm_a.obs_rms.count == pytest.approx(norm_a.obs_rms.count, abs=1e-3)
    assert np.all(norm_b.obs_rms.var[13:] != 1.0)  # the added rows' statistics were measured
    for args, fragment in (
        (["frame_stack=1", "--init-from", str(second)], "saw 2 frames; this training sees 1"),
        (["--init-from", str(second)], "saw 2 frames"),
        (["frame_stack=2", "--init-from", str(second)], "observation has 18 rows, this training's 13"),
    ):
        out = tmp_path / "bad"
        assert main(["train", *tiny, *args, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1 and not out.exists(), err
