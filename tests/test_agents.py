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
from mount_env.params import MountParams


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

    with pytest.raises(ConfigError,
                       match="available: passive, pid, phase, fxlms, fxlms-onoff, ppo, sac, oracle, resonant"):
        make_controller("lqr")
    # the command's default is the list, spelt out in the parser
    args = build_parser().parse_args(["benchmark"])
    assert tuple(args.controllers.split(",")) == DEFAULT_CONTROLLERS


def test_benchmark_command_json_and_table(tmp_path, capsys):
    out = tmp_path / "bench.json"
    code = main(["benchmark", "--scenarios", "idle,runup", "--controllers", "passive,fxlms", "--seeds", "2",
                 "--workers", "2", "--json", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    assert len(data["results"]) == 8 and data["suite"] == {}  # no oracle: no share of it
    for r in data["results"]:
        assert {"scenario", "metric", "controller", "seed", "plant", "plant_group", "score_db", "rms_db",
                "order2_db", "pct_oracle"} <= set(r)
        assert r["plant"] == r["plant_group"] == "model"
    assert {r["metric"] for r in data["results"]} == {"rms", "orders"}
    passive = [r for r in data["results"] if r["controller"] == "passive"]
    assert all(abs(r["rms_db"]) < 1e-9 and abs(r["score_db"]) < 1e-9 for r in passive)  # against itself: 0 dB
    table = capsys.readouterr().out
    assert "| idle | fxlms |" in table


def test_benchmark_on_a_family_with_the_suite_score_and_member_files(tmp_path, capsys):
    """Designed on the model, scored on two held-out plants: one row per plant, the suite
    section per plant group, the members' files beside the JSON (each reruns its rows)."""
    out = tmp_path / "res" / "bench.json"
    code = main(["benchmark", "--scenarios", "idle", "--controllers", "passive,fxlms,oracle", "--seeds", "2",
                 "--plant", "family:2", "--json", str(out), "--plots", str(tmp_path / "plots")])
    assert code == 0
    data = json.loads(out.read_text())
    assert {r["plant"] for r in data["results"]} == {"family-00", "family-01"}
    assert set(data["suite"]) == {"family:2"}
    fx = data["suite"]["family:2"]["fxlms"]
    assert 0 < fx["score"] < 100 and fx["episodes"] == 4 and fx["ci"][0] <= fx["score"] <= fx["ci"][1]
    assert data["suite"]["family:2"]["oracle"]["score"] == pytest.approx(100.0)
    for name in ("family-00", "family-01"):
        assert MountParams.from_yaml(out.parent / "family" / f"{name}.yaml")
    assert (tmp_path / "plots" / "suite_score.png").is_file()
    assert "suite score" in capsys.readouterr().out


@pytest.mark.parametrize("argv, fragment", [
    (["--plant", "family:0"], "family:N"),
    (["--plant", "family:2"], "--json or --plots"),
    (["--plant", "no-such-mount.yaml"], "--plant"),
    (["--plant", "true", "--nonlinear", "true"], "--nonlinear"),
    (["--model", "no-such-model.yaml"], "--model"),
    (["--scenarios", ""], "--scenarios"),
    (["--scenarios", ",,,"], "--scenarios"),
    (["--controllers", ""], "--controllers"),
    (["--seeds", "1000"], "--seeds"),
])
def test_benchmark_hostile_input_exits_2_writing_nothing(argv, fragment, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(["benchmark", *argv])
    except SystemExit as exc:  # argparse's own refusals exit from inside main
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and fragment in err[0], err
    assert not any(tmp_path.iterdir())


def test_benchmark_refuses_an_unwritable_output_before_running(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1",
                 "--json", str(blocker / "b.json")]) == 2
    assert "cannot write" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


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


def test_benchmark_plays_a_trained_folder_beside_the_named_controllers(tmp_path):
    """A user's own policy is benchmarked by its folder; the table labels it with the path."""
    out = tmp_path / "mine"
    assert main(["train", "--timesteps", "256", "--n-envs", "4", "--eval-every", "0", "--out", str(out)]) == 0
    results = run_benchmark(["idle"], ["passive", str(out)], 1)
    assert [r["controller"] for r in results] == ["passive", str(out)]
    assert np.isfinite(results[1]["rms_db"])
    with pytest.raises(ConfigError, match="folder of a trained policy"):
        run_benchmark(["idle"], [str(tmp_path)], 1)  # a folder with no policy in it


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
    docs/control.md (seeds 0-2) does not use. The target was set against the periodic oracle
    (one set of coefficients per episode, 42.4 dB here); the default oracle now follows the
    speed drift with time-varying weights and bounds idle at 51.0 dB, of which PPO's 35.8 dB
    are 70 % (docs/control.md, "The oracle bound")."""
    from agents.benchmark import score_episode
    from agents.oracle import OracleController

    scores = {name: score_episode(make_controller(name), 3, "idle", "identified")["rms_db"]
              for name in ("pid", "ppo", "sac")}
    scores["oracle"] = score_episode(OracleController(periodic=True), 3, "idle", "identified")["rms_db"]
    assert scores["ppo"] > scores["pid"]
    assert scores["ppo"] >= 0.8 * scores["oracle"], scores
    assert scores["sac"] > scores["pid"] + 10.0, scores  # the shipped SAC policy (docs/control.md: 25 dB)


def test_ray_sweep_equals_the_local_run():
    """The benchmark on a local Ray instance gives the local run's numbers, in job order:
    scenarios x plants (two held-out plants, their parameters travelling with the tasks) x
    controllers x seeds."""
    pytest.importorskip("ray")
    from agents.plants import resolve_plants

    args = (["idle", "road"], ["passive", "fxlms"], 2, resolve_plants("family:2"))
    local = run_benchmark(*args, workers=1)
    remote = run_benchmark(*args, ray_address="local")
    assert len(local) == 16 and {r["plant"] for r in local} == {"family-00", "family-01"}
    assert remote == local


def test_benchmark_caps_its_workers_at_the_cpu_count(tmp_path, capsys, monkeypatch):
    import os

    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    assert main(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1",
                 "--workers", "1000"]) == 0
    assert "--workers 1000: this machine has 1 CPU(s); using 1" in capsys.readouterr().err


def test_shipped_on_off_policy_beats_phase_switching_on_the_model_and_a_held_out_mount():
    """The issue's on/off target, on seed 3 (the study scored seeds 0-2) and two scenarios: the
    shipped ppo-onoff (a residual over FxLMS through the sigma-delta modulator) above phase
    switching on the model's idle and run-up and on family member 3's idle-load."""
    from agents.benchmark import score_episode
    from agents.plants import resolve_plants

    member = resolve_plants("family:8")[3]
    for scenario, plant in (("idle", "model"), ("runup", "model"), ("idle-load", member)):
        onoff, phase = (score_episode(make_controller(name), 3, scenario, plant)["score_db"]
                        for name in ("ppo-onoff", "phase"))
        assert onoff > phase + 5.0, (scenario, onoff, phase)
