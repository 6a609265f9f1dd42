"""The batched env against Gymnasium's SyncVectorEnv: the same API where it means something."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from mount_env.errors import ConfigError, ConfigTypeError

ID = "mount_env/HydroMount-v0"


def _pair(n: int = 3, **kw):
    batched = gym.make_vec(ID, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    sync = gym.make_vec(ID, num_envs=n, vectorization_mode="sync", **kw)
    return batched, sync


def test_info_has_the_sync_env_s_keys_masks_and_values():
    batched, sync = _pair(randomize="ranges", randomize_ranges={"k_p": 0.1})
    ob, ib = batched.reset(seed=4)
    os_, is_ = sync.reset(seed=4)
    np.testing.assert_array_equal(ob, os_)
    np.testing.assert_array_equal(ib["params"]["k_p"], is_["params"]["k_p"])
    assert ib["params"]["_k_p"].all() and ib["_params"].all() and ib["_rpm"].all()
    assert set(ib) == set(is_)
    a = np.full((3, 1), 0.3, dtype=np.float32)
    _, rb, *_, ib = batched.step(a)
    _, rs, *_, is_ = sync.step(a)
    np.testing.assert_array_equal(rb, rs)
    for key in ("z_true", "ekf_error", "u", "valve", "p_a", "F_T"):
        np.testing.assert_array_equal(ib[key], is_[key], err_msg=key)
        assert ib["_" + key].all() and is_["_" + key].all()
    assert set(is_) <= set(ib)  # and n_sub, F_T's valid samples per row


def test_call_and_get_attr_give_one_value_per_sub_env():
    batched, sync = _pair(scenario="idle,runup")
    batched.reset(seed=0)
    sync.reset(seed=0)
    assert batched.get_attr("n_steps") == sync.get_attr("n_steps")
    assert batched.call("scenario_name") == sync.call("scenario_name")
    assert batched.get_attr("control_rate") == sync.get_attr("control_rate") == (1000.0,) * 3
    np.testing.assert_array_equal(np.stack(batched.call("observation")), np.stack(sync.call("observation")))
    with pytest.raises(AttributeError, match="'bogus' is not a sub-env attribute"):
        batched.get_attr("bogus")
    with pytest.raises(AttributeError, match="set_attr.*share one compiled configuration"):
        batched.set_attr("reward_lambda", 0.5)


def test_reset_mask_resets_only_the_masked_sub_envs_as_sync_does():
    batched, sync = _pair()
    a = np.full((3, 1), -0.2, dtype=np.float32)
    for env in (batched, sync):
        env.reset(seed=1)
        for _ in range(5):
            env.step(a)
    mask = np.array([True, False, True])
    ob, ib = batched.reset(seed=7, options={"reset_mask": mask})
    os_, is_ = sync.reset(seed=7, options={"reset_mask": mask})
    np.testing.assert_array_equal(ob, os_)
    np.testing.assert_array_equal(ib["_rpm"], mask)
    for _ in range(3):
        rb = batched.step(a)[1]
        rs = sync.step(a)[1]
        np.testing.assert_array_equal(rb, rs)


@pytest.mark.parametrize(
    "mask, error",
    [([True, False, True], TypeError), (np.ones(2, dtype=bool), ValueError), (np.ones(3), TypeError)],
)
def test_a_bad_reset_mask_is_refused_as_sync_refuses_it(mask, error):
    batched, sync = _pair()
    with pytest.raises(error):
        batched.reset(options={"reset_mask": mask})
    with pytest.raises(error):
        sync.reset(options={"reset_mask": mask})


# ---------------------------------------------------- found by the held-out re-attack (round r5)


@pytest.mark.parametrize(
    "mask, kind, fragment",
    [
        (np.array([True, False]), ValueError, "must have shape `(3,)`, got (2,)"),
        (np.ones((3, 1), dtype=bool), ValueError, "must have shape `(3,)`, got (3, 1)"),
        (np.array([1, 0, 1]), TypeError, "must have `dtype=np.bool_`, got int64"),
        ("all", TypeError, "must be a numpy array, got <class 'str'>"),
    ],
)
def test_a_bad_reset_mask_is_a_config_error_with_sync_s_wording_and_type(mask, kind, fragment):
    batched, sync = _pair()
    batched.reset(seed=0)
    with pytest.raises(ConfigError) as got:
        batched.reset(options={"reset_mask": mask})
    assert isinstance(got.value, kind) and (kind is ValueError or isinstance(got.value, ConfigTypeError))
    message = str(got.value)
    assert "\n" not in message and message.startswith("`options['reset_mask']` ") and fragment in message
    with pytest.raises(kind) as sync_got:
        sync.reset(options={"reset_mask": mask})
    assert str(sync_got.value) == message  # Gymnasium's own words


def test_a_step_before_every_sub_env_was_reset_needs_a_reset():
    venv = gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point")
    a = np.zeros((2, 1), dtype=np.float32)
    with pytest.raises(gym.error.ResetNeeded, match=r"^HydroMountVector: step\(\) was called before reset\(\)"):
        venv.step(a)
    obs = venv.reset(options={"reset_mask": np.array([True, False])})[0]  # sub-env 1 never reset
    assert np.all(obs[1] == 0.0) and np.any(obs[0] != 0.0)  # no observation yet: zeros, as SyncVectorEnv's
    with pytest.raises(gym.error.ResetNeeded, match=r"before reset\(\) of sub-env\(s\) 1: never reset"):
        venv.step(a)
    venv.reset(options={"reset_mask": np.array([False, True])})  # now both have been
    assert venv.step(a)[0].shape == (2, 13)
    fresh = gym.make_vec(ID, num_envs=3, vectorization_mode="vector_entry_point")
    fresh.reset(options={"reset_mask": np.zeros(3, dtype=bool)})  # accepted, as by SyncVectorEnv
    with pytest.raises(gym.error.ResetNeeded, match=r"sub-env\(s\) 0, 1, 2: never reset") as got:
        fresh.step(np.zeros((3, 1), dtype=np.float32))
    assert "\n" not in str(got.value)
    fresh.reset(seed=0)
    fresh.step(np.zeros((3, 1), dtype=np.float32))


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_after_a_full_reset_partial_masks_and_autoresets_step_as_before(mode):
    venv = gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point", autoreset_mode=mode,
                        max_episode_steps=3)
    venv.reset(seed=0)
    a = np.zeros((2, 1), dtype=np.float32)
    for _ in range(7):  # through two autoresets of each sub-env
        last = venv.step(a)[0]
    obs = venv.reset(options={"reset_mask": np.array([False, True])})[0]
    np.testing.assert_array_equal(obs[0], last[0])  # the sub-env left out keeps its observation
    assert not np.array_equal(obs[1], last[1])
    venv.step(a)


def test_rgb_array_through_make_vec_gives_a_frame_per_sub_env():
    env = gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.zeros((2, 1), dtype=np.float32))
    frames = env.render()
    assert len(frames) == 2 and all(f.ndim == 3 and f.shape[2] == 3 and f.dtype == np.uint8 for f in frames)
    with pytest.raises(ConfigError, match="render_mode"):
        gym.make_vec(ID, num_envs=2, vectorization_mode="vector_entry_point", render_mode="human")


@pytest.mark.parametrize("env_id", ["mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0",
                                    "mount_env/HydroMountCycle-v0"])
def test_every_id_steps_under_gymnasium_s_sync_vector_env_with_one_info_length(env_id):
    """The cycle type's step is one engine period, of varying length: its info arrays have
    the longest period's length all along (zeros past ``n_sub``), as Gymnasium stacks them."""
    env = gym.make_vec(env_id, num_envs=2, vectorization_mode="sync", scenario="idle-random")
    env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(30):
        *_, info = env.step(env.action_space.sample())
        n = info["n_sub"]
        for i in np.nonzero(info["_F_T"])[0]:  # (a NEXT_STEP autoreset step has no F_T)
            assert n[i] > 0 and np.all(info["F_T"][i, : n[i]] != 0) and np.all(info["F_T"][i, n[i]:] == 0)
    single = gym.make(env_id, scenario="idle-random")
    single.reset(seed=0)
    widths = set()
    for _ in range(60):
        *_, term, trunc, info = single.step(single.action_space.sample())
        widths.add(info["F_T"].size)
        if term or trunc:
            single.reset()
    assert len(widths) == 1


def test_a_numpy_integer_seed_seeds_as_the_python_int_does():
    """NumPy scalars are valid input (the re-attack's r2-seed-np-int-valid): Gymnasium's own
    seeding takes Python ints only, so the envs hand it the int."""
    a, _ = gym.make("mount_env/HydroMount-v0").reset(seed=np.int64(3))
    b, _ = gym.make("mount_env/HydroMount-v0").reset(seed=3)
    np.testing.assert_array_equal(a, b)
    for seed in (np.uint32(5), [np.int64(5), np.int16(6)]):
        v = gym.make_vec("mount_env/HydroMount-v0", num_envs=2, vectorization_mode="vector_entry_point")
        w = gym.make_vec("mount_env/HydroMount-v0", num_envs=2, vectorization_mode="vector_entry_point")
        np.testing.assert_array_equal(v.reset(seed=seed)[0], w.reset(seed=[5, 6])[0])


def test_the_step_s_samples_are_numpy_s_gathers():
    """The per-sample arrays of ``info`` (written by the compiled step) are what NumPy's
    gathers over the episode buffers give: the force zeroed past each env's samples, the time
    and the phase of the samples after the step's first (clamped at the buffers' end), ``t``
    the time of the step's last; across episodes of different lengths (idle and runup)."""
    venv = gym.make_vec("mount_env/HydroMountCycle-v0", num_envs=3, vectorization_mode="vector_entry_point",
                        scenario="idle,runup").unwrapped
    venv.reset(seed=1)
    c = venv.core
    rng = np.random.default_rng(0)
    uneven = 0
    for _ in range(40):
        k0 = c.state.k_sim.copy()
        out = c.step(rng.uniform(-1, 1, (3, 2)))  # (no autoreset: past an episode's end the buffers' last sample)
        info = venv._info(out, out.terminated)
        n_sub = info["n_sub"]
        width = int(n_sub.max())
        valid = np.arange(width)[None, :] < n_sub[:, None]
        samples = np.minimum(k0[:, None] + 1 + np.arange(width)[None, :], c.T)
        assert info["F_T"].shape == info["t_sim"].shape == info["phase_sim"].shape == (3, width)
        assert np.array_equal(info["F_T"], np.where(valid, c.out.F[:, :width], 0.0))
        assert np.all(info["F_T"][valid] != 0.0)
        assert np.array_equal(info["t_sim"], c.t_sim[samples])
        assert np.array_equal(info["phase_sim"], np.take_along_axis(c.drive.phase, samples, axis=1))
        assert np.array_equal(info["t"], c.t_sim[k0 + n_sub])
        uneven += len(set(n_sub.tolist())) > 1
    assert uneven > 5  # the envs' steps had different lengths: the zeroing was exercised


def test_a_batch_too_large_names_num_envs():
    """Found by round r8: vec(10**9) was refused by a limit whose message named no argument."""
    with pytest.raises(ConfigError, match=r"argument 'num_envs': 1000000000 envs of .* expected at most"):
        gym.make_vec("mount_env/HydroMount-v0", num_envs=10**9, vectorization_mode="vector_entry_point")


def test_what_a_step_hands_out_no_later_step_writes():
    """The observation, reward and ``info`` arrays of a step are its own: the batched env hands
    out the kernel's arrays of that step, without copies, and the next steps write new ones."""
    venv = gym.make_vec(ID, num_envs=3, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    kept = venv.step(rng.uniform(-1, 1, (3, 1)).astype(np.float32))
    copies = [np.copy(kept[0]), np.copy(kept[1]), {k: np.copy(v) for k, v in kept[4].items()}]
    for _ in range(3):
        later = venv.step(rng.uniform(-1, 1, (3, 1)).astype(np.float32))
        assert not np.array_equal(later[0], copies[0])
    np.testing.assert_array_equal(kept[0], copies[0])
    np.testing.assert_array_equal(kept[1], copies[1])
    for k, v in copies[2].items():
        np.testing.assert_array_equal(kept[4][k], v, err_msg=k)


@pytest.mark.parametrize("env_id, k", [(ID, 1), ("mount_env/HydroMountCycle-v0", 2)])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.float16])
def test_a_non_finite_batched_action_is_refused_and_changes_nothing(env_id, k, bad, dtype):
    """A policy's batch (a float array of the space's shape) takes a quick path: one bad number
    anywhere is refused as elsewhere, and the env steps on as one that never saw it."""
    refused, clean = (gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point") for _ in range(2))
    for env in (refused, clean):
        env.reset(seed=4)
    good = np.full((3, k), 0.25, dtype=dtype)
    actions = good.copy()
    actions[1, k - 1] = bad
    with pytest.raises(ValueError, match="finite"):
        refused.step(actions)
    for _ in range(2):
        a, b = refused.step(good), clean.step(good)
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_array_equal(a[1], b[1])
