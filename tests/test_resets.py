"""Episode starts: a batch's resets together (MountBatch.reset_many) are its resets one at a
time, bit for bit; the compiled excitation is the NumPy reference's; the mounts' numbers are
computed once per mount (docs/environments.md, Speed)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from reference_scenarios import numpy_realise

from mount_env.envs.config import EnvConfig
from mount_env.envs.core import Episode, MountBatch
from mount_env.errors import ConfigError
from mount_env.params import MountParams, NonlinearParams
from mount_env.plant import MountMatrices, _mount_column, mount_column
from mount_env.scenarios import draw, load_scenario, realise, realise_into, scenario_names

CONFIGS = {
    "randomised": dict(randomize="sigma", randomize_nonlinear=2.0, randomize_actuator=0.1),
    "joint": dict(observer="joint", preroll_command=0.25),
    "scenarios": dict(scenario=["idle", "runup", "road", "idle-load", "idle-random"]),
}
#: envs of a batch of 70 (five blocks of 16, the last short; 64 or more: the parallel paths),
#: spread over the blocks, some blocks with one, the last block's last env included
ENVS = [0, 3, 15, 16, 17, 40, 63, 64, 69]


def _arrays(b: MountBatch) -> dict[str, np.ndarray]:
    """Every number a batch's episodes are made of."""
    out = {}
    for bundle in ("drive", "matrices", "plant", "state"):
        for name, v in getattr(b, bundle)._asdict().items():
            if isinstance(v, np.ndarray):
                out[f"{bundle}.{name}"] = v.copy()
    if b.joint is not None:
        for name in ("xi", "P", "resets"):
            out[f"joint.{name}"] = getattr(b.joint, name).copy()
    out["rpm"], out["current"] = b.rpm.copy(), b.current.copy()
    return out


def _assert_same(a: dict, b: dict) -> None:
    for k in a:
        assert a[k].shape == b[k].shape and np.array_equal(a[k], b[k], equal_nan=True), k


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_resets_together_are_the_resets_one_at_a_time(name):
    cfg = EnvConfig(**CONFIGS[name])
    together, alone = MountBatch(cfg, 70), MountBatch(cfg, 70)
    together.reset_many(ENVS, [np.random.default_rng(100 + i) for i in ENVS])
    for i in ENVS:
        alone.reset_one(i, np.random.default_rng(100 + i))
    _assert_same(_arrays(alone), _arrays(together))
    assert together.drawn == alone.drawn
    # and the batches step on alike: the pre-rolled states are the start of the same episodes
    acts = np.random.default_rng(1).uniform(-1.0, 1.0, (70, together.actions.shape[1]))
    move = np.isin(np.arange(70), ENVS)
    a, b = together.step(acts, move).obs.copy(), alone.step(acts, move).obs.copy()
    assert np.array_equal(a, b)


def test_resets_together_take_the_episodes_they_are_given():
    cfg = EnvConfig(**CONFIGS["scenarios"])
    plant = MountParams.from_yaml("nominal")
    eps = [Episode(scenario=k % 5, plant=plant if k % 2 else None) for k in range(len(ENVS))]
    together, alone = MountBatch(cfg, 70), MountBatch(cfg, 70)
    together.reset_many(ENVS, [np.random.default_rng(i) for i in ENVS], episodes=eps)
    for i, ep in zip(ENVS, eps, strict=True):
        alone.reset_one(i, np.random.default_rng(i), episode=ep)
    _assert_same(_arrays(alone), _arrays(together))
    assert [int(together.current[i]) for i in ENVS] == [k % 5 for k in range(len(ENVS))]


@pytest.mark.parametrize(
    "envs, n_rngs, why",
    [
        ([1, 1], 2, "distinct"),
        ([-1], 1, "distinct"),
        ([70], 1, "distinct"),
        ([0, 1], 1, "one of each"),
        ([0, 1], 3, "one of each"),
    ],
)
def test_a_bad_reset_many_is_refused_and_changes_nothing(envs, n_rngs, why):
    b = MountBatch(EnvConfig(), 70)
    b.reset_many(range(70), [np.random.default_rng(i) for i in range(70)])
    before = _arrays(b)
    with pytest.raises(ValueError, match=why):
        b.reset_many(envs, [np.random.default_rng(0) for _ in range(n_rngs)])
    _assert_same(before, _arrays(b))


def test_the_pre_rolls_in_lanes_are_each_env_s_own_scalar_pre_roll():
    """The pre-rolls run together (_held_parallel: blocks of envs in SIMD lanes) give each env
    the numbers of its own pre-roll alone (_advance_held, the single env's loop)."""
    for cfg in (EnvConfig(), EnvConfig(observer="joint")):
        lanes, scalar = MountBatch(cfg, 70), MountBatch(cfg, 70)
        for b in (lanes, scalar):
            b.reset_many(range(70), [np.random.default_rng(7 + i) for i in range(70)])
        idx = np.array(ENVS)
        F = lanes._advance_held_many(idx, 0.4, 600)
        for r, i in enumerate(ENVS):
            assert np.array_equal(F[r], scalar.advance_held(i, 0.4, 600)), i
        _assert_same(_arrays(scalar), _arrays(lanes))


def test_an_episode_draws_its_excitation_then_its_noise_from_its_generator():
    """The draw order of one env's episode, pinned: the excitation's draws (scenarios.draw)
    first, then the sensor noise of x, F_T and p_a (a change of order changes every episode)."""
    cfg = EnvConfig(scenario="idle-random")
    b = MountBatch(cfg, 20)
    b.reset_many([5, 11], [np.random.default_rng(3), np.random.default_rng(4)])
    for i, seed in ((5, 3), (11, 4)):
        rng = np.random.default_rng(seed)
        sc = b.scenarios[0][1]
        d = draw(sc, rng)
        M = b.T // b.multiple
        noise = [rng.normal(0.0, s, M + 1) for s in (cfg.sensor_sigma_x, cfg.sensor_sigma_F, cfg.sensor_sigma_p)]
        one = realise(sc, b.t_sim, np.random.default_rng(seed))
        assert b.rpm[i] == d.rpm == one.rpm
        assert np.array_equal(b.drive.signals[i, :, 1], one.phase) and np.array_equal(b.drive.signals[i, :, 0], one.x)
        assert np.array_equal(b.drive.noise[i].T, np.array(noise))


@pytest.mark.parametrize(
    "envs, rngs, episodes, why",
    [
        (np.array([1.7]), [np.random.default_rng(0)], None, "integer indices"),
        (np.array([True, False]), [np.random.default_rng(0)] * 2, None, "integer indices"),
        ([0, 1, 2, 3], [np.random.default_rng(0)] * 3 + [7], None, "generator 3"),
        ([0, 1], [np.random.default_rng(0)] * 2, [None, Episode(scenario=7)], "scenario 7"),
        ([0, 1], [np.random.default_rng(0)] * 2, [None, Episode(scenario=True)], "scenario True"),
        ([0], [np.random.default_rng(0)], [Episode(plant="nominal")], "plant"),
        ([0], [np.random.default_rng(0)], [{"scenario": 0}], "an Episode"),
    ],
)
def test_a_reset_many_of_wrong_things_touches_no_env(envs, rngs, episodes, why):
    b = MountBatch(EnvConfig(scenario=["idle", "runup"]), 20)
    b.reset_many(range(20), [np.random.default_rng(i) for i in range(20)])
    before = _arrays(b)
    with pytest.raises(ValueError, match=why):
        b.reset_many(envs, rngs, episodes=episodes)
    _assert_same(before, _arrays(b))


def test_an_actuator_unit_the_batch_cannot_take_is_refused_before_any_env_changes():
    b = MountBatch(EnvConfig(), 20)
    b.reset_many(range(20), [np.random.default_rng(i) for i in range(20)])
    before = _arrays(b)
    other = b.actuator.replace(A_a=b.actuator.A_a * 2.0)  # not a unit field: needs constants of its own
    with pytest.raises(ConfigError, match="A_a"):
        b.reset_many([0, 1], [np.random.default_rng(0)] * 2, episodes=[None, Episode(actuator=other)])
    _assert_same(before, _arrays(b))


def test_no_envs_to_reset_changes_nothing():
    b = MountBatch(EnvConfig(), 3)
    before = _arrays(b)
    b.reset_many([], [])
    _assert_same(before, _arrays(b))


# ---------------------------------------------------------------- the excitation


def _variants():
    """The shipped scenarios, and each optional part of the signal model alone."""
    out = {nm: load_scenario(nm)[1] for nm in scenario_names()}
    idle = out["idle"]
    out["no-4th-no-drift"] = dataclasses.replace(idle, order4_ratio=0.0, drift_rpm=0.0)
    out["dip-only"] = dataclasses.replace(idle, load_dip_rpm=40.0, load_time_min=0.2, load_time_max=0.6)
    out["gain-only"] = dataclasses.replace(idle, load_gain=0.5, load_time_min=0.2, load_time_max=0.6)
    out["runup-drift-road"] = dataclasses.replace(out["runup"], drift_rpm=20.0, road_rms=2e-4)
    return out


def _numpy_sines_are_the_c_librarys() -> bool:
    probe = np.random.default_rng(0).uniform(-50.0, 3000.0, 4096)
    return all(np.sin(probe) == [math.sin(v) for v in probe]) and all(np.cos(probe) == [math.cos(v) for v in probe])


@pytest.mark.parametrize("name", sorted(_variants()))
def test_the_compiled_excitation_is_the_numpy_reference(name):
    """Operation for operation NumPy's arithmetic: the same bits where NumPy's sines are the
    C library's (x86-64 without AVX-512), else within their rounding."""
    p = _variants()[name]
    t = (np.arange(-1000, 3 * 5000 + 1)) * 2e-4  # the env's pre-roll and 3 s at 5 kHz
    exact = _numpy_sines_are_the_c_librarys()
    for seed in range(6):
        got, want = realise(p, t, np.random.default_rng(seed)), numpy_realise(p, t, np.random.default_rng(seed))
        assert (got.rpm, got.t_load) == (want.rpm, want.t_load)
        for field in ("x", "phase", "f2", "road"):
            a, b = getattr(got, field), getattr(want, field)
            if exact:
                assert np.array_equal(a, b), (field, float(np.max(np.abs(a - b))))
            else:
                scale = max(float(np.max(np.abs(b))), 1e-300)
                np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * scale, err_msg=field)


def test_episodes_realised_together_are_realised_alone():
    p = load_scenario("road")[1]
    t = np.arange(3000) * 2e-4
    draws = [draw(p, np.random.default_rng(s)) for s in range(5)]
    rows = np.array([4, 0, 7, 2, 5])
    outs = [np.full((8, t.size), np.nan) for _ in range(3)]
    for parallel in (False, True):
        realise_into(p, t, draws, rows, *outs, parallel=parallel)
        for k, r in enumerate(rows):
            one = realise(p, t, np.random.default_rng(k))
            for a, field in zip(outs, ("x", "phase", "f2"), strict=True):
                assert np.array_equal(a[r], getattr(one, field)), (parallel, k, field)
        assert np.all(np.isnan(outs[0][[1, 3, 6]]))  # rows not asked for are not written


@pytest.mark.parametrize(
    "change, match",
    [
        (dict(rows=np.array([0, 0])), "distinct rows"),
        (dict(rows=np.array([0, 8])), "distinct rows"),
        (dict(rows=np.array([-1, 2])), "distinct rows"),
        (dict(rows=np.array([0])), "one per draw"),
        (dict(rows=np.array([0.0, 1.0])), "integer"),
        (dict(x=np.zeros((8, 10))), "'x'"),
        (dict(phase=np.zeros((8, 100), dtype=np.float32)), "'phase'"),
        (dict(f2=[[0.0] * 100] * 8), "'f2'"),
        (dict(t=np.full(100, np.nan)), "finite"),
    ],
)
def test_realise_into_refuses_what_it_cannot_write_and_writes_nothing(change, match):
    p = load_scenario("idle")[1]
    args = dict(t=np.arange(100) * 2e-4, rows=np.array([0, 1]), x=np.zeros((8, 100)), phase=np.zeros((8, 100)),
                f2=np.zeros((8, 100)))
    args.update(change)
    draws = [draw(p, np.random.default_rng(s)) for s in range(2)]
    with pytest.raises(ValueError, match=match):
        realise_into(p, args["t"], draws, args["rows"], args["x"], args["phase"], args["f2"])
    for k in ("x", "phase", "f2"):
        if isinstance(args[k], np.ndarray):
            assert not np.any(args[k]), k


def _bad_draws():
    idle, road = load_scenario("idle")[1], load_scenario("road")[1]
    good = draw(idle, np.random.default_rng(0))
    return [
        (idle, [(0.1, 0.2, 750.0, math.inf, np.zeros(0, dtype=complex))], "EngineDraw"),
        (idle, [good._replace(phi0=math.nan)], "finite"),
        (idle, [good._replace(rpm=math.inf)], "finite"),
        (idle, [good._replace(psi="0")], "finite"),
        (idle, [good._replace(road=np.ones(3, dtype=complex))], "0 complex"),
        (road, [good], "complex coefficients"),
        (road, [draw(road, np.random.default_rng(0))._replace(road=[1j] * 15)], "list"),
    ]


@pytest.mark.parametrize("k", range(7))
def test_realise_into_refuses_a_draw_not_of_its_scenario_and_writes_nothing(k):
    p, draws, match = _bad_draws()[k]
    x, phase, f2 = (np.zeros((2, 50)) for _ in range(3))
    with pytest.raises(ValueError, match=match):
        realise_into(p, np.arange(50) * 2e-4, draws, np.arange(len(draws)), x, phase, f2)
    assert not (x.any() or phase.any() or f2.any())


def test_a_scenario_without_drift_needs_no_finite_drift_period():
    p = dataclasses.replace(load_scenario("idle")[1], drift_rpm=0.0, drift_period=math.inf)
    t = np.arange(2000) * 2e-4
    got, want = realise(p, t, np.random.default_rng(1)), numpy_realise(p, t, np.random.default_rng(1))
    np.testing.assert_allclose(got.x, want.x, rtol=0, atol=1e-12 * p.order2_amplitude)
    assert MountBatch(EnvConfig(scenario=p), 1).F_ref > 0


def test_realise_into_refuses_a_read_only_output():
    p = load_scenario("idle")[1]
    x = np.zeros((1, 10))
    x.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        realise_into(p, np.arange(10) * 1e-3, [draw(p, np.random.default_rng(0))], [0], x, np.zeros((1, 10)),
                     np.zeros((1, 10)))


# ---------------------------------------------------------------- the mounts' numbers


def test_a_mount_s_numbers_are_computed_once_and_shared_read_only():
    mount, nl = MountParams.from_yaml("nominal"), NonlinearParams(orifice_turbulence=True, rubber_stiffening=True)
    _mount_column.cache_clear()
    m = MountMatrices.zeros(20)
    for i in (0, 17):
        m.set(i, mount, nl, 2e-4)
    info = _mount_column.cache_info()
    assert (info.misses, info.hits) == (1, 1)
    col = mount_column(mount, nl, 2e-4)
    assert not col.flags.writeable
    assert np.array_equal(m.lanes[0, :, 0], col) and np.array_equal(m.lanes[1, :, 1], col)
    stiffer = mount.replace(k_r=mount.k_r * 1.5)
    m.set(3, stiffer, nl, 2e-4)
    assert not np.array_equal(m.lanes[0, :, 3], col)
    assert m.k_r_beta[3] == stiffer.k_r * nl.beta and m.c_q[3].tolist() == [nl.c_q1, nl.c_q2]
    # the unpacked copies are the column's numbers
    assert np.array_equal(m.Phi[17].ravel(), col[:16]) and np.array_equal(m.C[17], col[40:44])


@pytest.mark.parametrize(
    "args, match",
    [
        (("nominal", None, 2e-4), "expected MountParams"),
        ((None, NonlinearParams(), 2e-4), "expected MountParams"),
        ((MountParams.from_yaml("nominal"), {}, 2e-4), "expected MountParams and NonlinearParams"),
        ((MountParams.from_yaml("nominal"), NonlinearParams(), float("nan")), "'dt'"),
        ((MountParams.from_yaml("nominal"), NonlinearParams(), -1e-4), "'dt'"),
        ((MountParams.from_yaml("nominal"), NonlinearParams(), float("inf")), "'dt'"),
        ((MountParams.from_yaml("nominal"), NonlinearParams(), 0.0), "'dt'"),
    ],
)
def test_mount_column_refuses_what_is_no_mount_or_no_step(args, match):
    with pytest.raises(ConfigError, match=match):
        mount_column(*args)
