"""Training studies (agents.rl.study, ``mount-env train --seeds``): seeds, statistics over
seeds, the same study locally and on Ray, the Ray connection's time limit, hostile input."""

from __future__ import annotations

import json
import shutil
import socket
import time

import numpy as np
import pytest
from cli_run import run

from agents import ray_cluster
from agents.benchmark import POLICIES
from agents.rl import study
from agents.rl.study import iqm, over_seeds, parse_seeds, run_study
from mount_env.errors import ConfigError

ENV = "mount_env/HydroMount-v0"
# A tiny training: two PPO updates of 4 envs x 64 steps, no evaluation during training.
TINY = ["--timesteps", "512", "--n-envs", "4", "--eval-every", "0", "--hyperparams", "n_steps=64", "batch_size=128"]
TINY_KW = {"timesteps": 512, "n_envs": 4, "eval_every": 0, "overrides": {"n_steps": 64, "batch_size": 128}}


def closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# --------------------------------------------------------------------------- seeds


@pytest.mark.parametrize("text, seeds", [
    ("0-4", [0, 1, 2, 3, 4]), ("3", [3]), ("0,2,5", [0, 2, 5]), ("0-2,7", [0, 1, 2, 7]), (" 1 - 3 , 9 ", [1, 2, 3, 9]),
    ("7,0-1", [7, 0, 1]), ("4-4", [4]), ("0-99", list(range(100))), ("4294967295", [4294967295]),
])
def test_parse_seeds_reads_ranges_lists_and_mixes(text, seeds):
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize("text, fragment", [
    ("", "no seed"), ("  ", "no seed"), (",", "is not a seed"), ("0,", "is not a seed"), ("0,,2", "is not a seed"),
    ("5-2", "runs backwards"), ("-1", "negative"), ("-1-3", "is not a seed"), ("1.5", "is not a seed"),
    ("a", "is not a seed"), ("1e3", "is not a seed"), ("0x10", "is not a seed"), ("\u0663", "is not a seed"),
    ("3,3", "seed 3 twice"), ("0-2,2", "seed 2 twice"), ("0-100", "more than 100"), ("0-999999999", "more than 100"),
    ("4294967296", "past 2**32"), ("0-4294967296", "past 2**32"), ("9" * 5000, "past 2**32"), ("0--2", "is not a seed"),
])
def test_parse_seeds_refuses_hostile_text_in_one_line_naming_the_option(text, fragment):
    with pytest.raises(ConfigError) as exc:
        parse_seeds(text)
    msg = str(exc.value)
    assert msg.startswith("--seeds: ") and fragment in msg and "\n" not in msg, msg


def test_run_study_refuses_bad_seed_lists_and_what_it_sets_itself(tmp_path):
    for seeds, fragment in (([], "no seed"), ([1, 1], "twice"), ([-1], "not a seed"), ([True], "not a seed"),
                            ([2**32], "not a seed"), (list(range(101)), "more than 100")):
        with pytest.raises(ConfigError, match=f"--seeds: .*{fragment}"):
            run_study("ppo", ENV, seeds, tmp_path / "s")
    with pytest.raises(TypeError, match="seed is set per seed"):
        run_study("ppo", ENV, [0], tmp_path / "s", seed=3)
    for kwargs, fragment in (({"scenarios": []}, "scenarios: got no scenario"), ({"scenarios": ["moon"]}, "'moon'"),
                             ({"workers": 0}, "--workers"), ({"workers": 1.5}, "--workers"),
                             ({"eval_seeds": True}, "--eval-seeds"), ({"plant": "family:x"}, "--plant")):
        with pytest.raises(ConfigError, match=fragment):
            run_study("ppo", ENV, [0], tmp_path / "s", **kwargs)
    assert not (tmp_path / "s").exists()


# --------------------------------------------------------------------------- statistics


def test_statistics_over_seeds_have_their_closed_form_values():
    s = over_seeds([1.0, 2.0, 3.0, 4.0, 100.0])
    assert (s["n"], s["median"], s["iqm"], s["mean"], s["min"], s["max"]) == (5, 3.0, 3.0, 22.0, 1.0, 100.0)
    assert iqm([1, 2, 3, 4]) == 2.5  # the middle half: 2 and 3
    assert iqm(range(8)) == 3.5  # 2, 3, 4, 5
    assert iqm([10.0, 0.0, 5.0]) == 5.0  # int(0.75) = 0 cut at each end: the mean
    assert iqm([3.0, 1.0, 2.0, 100.0, -50.0, 4.0, 5.0, 6.0]) == 3.5  # sorted first: 2, 3, 4, 5
    lo, hi = s["iqm_ci"]
    assert lo <= s["iqm"] <= hi and s["mean_ci"][0] <= s["mean"] <= s["mean_ci"][1]
    assert over_seeds([1.0, 2.0, 3.0, 4.0, 100.0]) == s  # a fixed random state: the same interval
    from agents.suite import interval

    assert s["mean_ci"] == pytest.approx(list(interval([np.array([1.0, 2.0, 3.0, 4.0, 100.0])])))
    assert over_seeds([5.0, 5.0, 5.0])["iqm_ci"] == [5.0, 5.0]
    one = over_seeds([7.0, None])  # a seed without a score is left out
    assert one["n"] == 1 and one["median"] == 7.0 and one["mean_ci"] == [None, None]
    assert over_seeds([None])["median"] is None


def test_iqm_is_rliables():
    metrics = pytest.importorskip("rliable.metrics")
    rng = np.random.default_rng(3)
    for n in (4, 5, 7, 10):
        x = rng.normal(size=n)
        assert iqm(x) == pytest.approx(metrics.aggregate_iqm(x), abs=1e-12)


# --------------------------------------------------------------------------- the study


def test_a_study_gives_the_same_summary_locally_and_on_ray(tmp_path, capsys, monkeypatch):
    """Two seeds through the command (one local worker process, as many as the CPUs: more
    asked), and the same study as two parallel Ray tasks on a local instance: every seed's
    policy scores the same to 1e-9, as does FxLMS. Scored on idle, one episode (the suite is
    cut for speed; two local workers are tried where they fail, below)."""
    import os
    import sys

    pytest.importorskip("ray")
    monkeypatch.setattr(study, "DEFAULT_SUITE", ("idle",))
    monkeypatch.setattr(os, "cpu_count", lambda: 1)
    monkeypatch.setattr(sys, "argv", ["/usr/bin/mount-env", "train", "--seeds", "0-1"])  # as the command runs
    local = tmp_path / "local"
    code, out, err = run(["train", *TINY, "--seeds", "0-1", "--workers", "8", "--eval-seeds", "1", "--out", local],
                         capsys)
    assert code == 0, err
    assert "--workers 8: this machine has 1 CPU(s); using 1" in err
    assert "seed 0: training starts" in err and "seed 1: trained in" in err and "scoring:" in err
    assert ".partial" not in err  # the folders are named as they end up
    assert sorted(p.name for p in local.iterdir()) == ["seed-0", "seed-1", "summary.json", "summary.md"]
    a = json.loads((local / "summary.json").read_text())
    assert out == (local / "summary.md").read_text()
    assert "| **IQM** |" in out and "| fxlms |" in out
    from mount_env.params import load_yaml_mapping

    for p in a["seeds"]:
        assert load_yaml_mapping(local / p["folder"] / "run.yaml")["seed"] == p["seed"]
        assert p["timesteps"] == 512 and p["wall_time_s"] > 0 and set(p["per_scenario"]) == {"idle"}
    assert a["study"]["train_kwargs"]["overrides"] == {"n_steps": 64, "batch_size": 128}
    assert (a["study"]["eval_seeds"], a["study"]["plant"], a["study"]["scenarios"]) == (1, "model", ["idle"])
    assert {r["controller"] for r in a["results"]} == {"seed-0", "seed-1", "fxlms", "oracle"}

    lines = []
    remote = tmp_path / "ray"
    b = run_study("ppo", ENV, [0, 1], remote, ray_address="local", eval_seeds=1, scenarios=["idle"],
                  progress=lines.append, scenario="idle", **TINY_KW)
    assert json.loads((remote / "summary.json").read_text())["seeds"] == b["seeds"]
    assert any(ln.startswith("Ray: ") for ln in lines) and "seed 1: trained in" in " ".join(lines)
    scores = {p["seed"]: p["suite_score"] for p in a["seeds"]}
    assert scores[0] != scores[1]  # two seeds, two policies
    for p in b["seeds"]:
        assert p["suite_score"] == pytest.approx(scores[p["seed"]], abs=1e-9)
        assert p["ratio_to_reference"] == pytest.approx(p["suite_score"] / b["reference"]["suite_score"])
    assert b["reference"]["suite_score"] == pytest.approx(a["reference"]["suite_score"], abs=1e-9)
    assert b["over_seeds"]["suite_score"]["median"] == pytest.approx(np.median(list(scores.values())), abs=1e-9)
    for s in (0, 1):  # the same record, the study's command too (in a Ray worker as in a local one)
        run_a, run_b = (load_yaml_mapping(d / f"seed-{s}" / "run.yaml") for d in (local, remote))
        assert run_a == run_b and run_a["command"] == "mount-env train --seeds 0-1"
    assert a["study"]["command"] == b["study"]["command"] == "mount-env train --seeds 0-1"

    # --resume: seed 0's complete run is kept (scored, not trained), seed 1 trained; the same scores
    import shutil

    resumed = tmp_path / "resumed"
    shutil.copytree(local / "seed-0", resumed / "seed-0")
    code, _, err = run(["train", *TINY, "--seeds", "0-1", "--eval-seeds", "1", "--resume", "--out", resumed], capsys)
    assert code == 0, err
    assert "keeping the runs of seed(s) 0" in err and "seeds 1, into" in err
    c = json.loads((resumed / "summary.json").read_text())
    assert c["study"]["resumed_seeds"] == [0] and c["seeds"][0]["wall_time_s"] is None
    for p in c["seeds"]:
        assert p["suite_score"] == pytest.approx(scores[p["seed"]], abs=1e-9)


# --------------------------------------------------------------------------- Ray's time limit


def test_a_ray_address_that_does_not_answer_is_refused_in_time(tmp_path, monkeypatch):
    pytest.importorskip("ray")
    monkeypatch.setattr(ray_cluster, "RAY_CONNECT_TIMEOUT", 1.0)
    address = f"127.0.0.1:{closed_port()}"
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=f"--ray: no Ray cluster at '{address}'"):
        run_study("ppo", ENV, [0], tmp_path / "s", ray_address=address)
    with socket.socket() as silent:  # a port that takes the connection and says nothing
        silent.bind(("0.0.0.0", 0))
        silent.listen(8)
        address = f"127.0.0.1:{silent.getsockname()[1]}"
        with pytest.raises(ConfigError, match=f"--ray: .*'{address}'") as exc:  # Ray retries it for minutes
            run_study("ppo", ENV, [0], tmp_path / "s", ray_address=address)
        assert "\n" not in str(exc.value)
        # whatever Ray says there (it may refuse at once, without an authentication token), a
        # connection that hangs is given up when the time is up
        monkeypatch.setattr(ray_cluster, "_RAY_PROBE", "import time; time.sleep(60)")
        with pytest.raises(ConfigError, match=rf"--ray: no Ray cluster answered at '{address}' within 1 s"):
            run_study("ppo", ENV, [0], tmp_path / "s", ray_address=address)
    assert time.perf_counter() - t0 < 15.0
    assert not (tmp_path / "s").exists()


# --------------------------------------------------------------------------- hostile input


STUDY = ["train", *TINY, "--seeds", "0-1"]


@pytest.mark.parametrize("argv, fragment", [
    (["train", "--seeds", "5-2"], "--seeds"),
    (["train", "--seeds", ""], "--seeds"),
    (["train", "--seeds", "0,0"], "--seeds"),
    (["train", "--seeds", "0-1", "--seed", "3"], "--seed"),
    ([*STUDY, "--workers", "0"], "--workers"),
    ([*STUDY, "--workers", "two"], "--workers"),
    ([*STUDY, "--eval-seeds", "0"], "--eval-seeds"),
    ([*STUDY, "--eval-seeds", "1000"], "--eval-seeds"),
    ([*STUDY, "--plant", "imaginary"], "--plant"),
    ([*STUDY, "--plant", "family:0"], "--plant"),
    ([*STUDY, "--ray", "local", "--workers", "2"], "--workers"),
    ([*STUDY, "--algo", "dqn"], "--algo"),
    ([*STUDY, "--hyperparams", "gamma=abc"], "'gamma'"),
    ([*STUDY, "--n-envs", "100000000"], "--n-envs"),
    (["train", *TINY, "--workers", "2"], "--workers"),  # the study's options without --seeds
    (["train", *TINY, "--ray", "local"], "--ray"),
    (["train", *TINY, "--eval-seeds", "2"], "--eval-seeds"),
    (["train", *TINY, "--plant", "true"], "--plant"),
])
def test_a_bad_study_is_refused_in_one_line_writing_nothing(argv, fragment, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "study"
    code, stdout, err = run([*argv, "--out", out], capsys)
    assert code == 2 and stdout == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0] and "Traceback" not in err, err
    assert not out.exists() and not any(tmp_path.iterdir())


def test_a_study_refuses_an_unwritable_out_or_a_seed_folder_in_use(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for out in (blocker, blocker / "study"):
        code, _, err = run([*STUDY, "--out", out], capsys)
        assert code == 2 and err.count("\n") == 1 and "--out" in err and str(out) in err and "cannot write" in err
    used = tmp_path / "used"
    (used / "seed-1").mkdir(parents=True)
    (used / "seed-1" / "notes.txt").write_text("someone's")
    (used / "seed-0").mkdir()  # an empty folder is taken
    code, _, err = run([*STUDY, "--out", used], capsys)
    assert code == 2 and err.count("\n") == 1 and f"--out: {used / 'seed-1'} exists and is not an empty folder" in err
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*")) == [
        "file", "used", "used/seed-0", "used/seed-1", "used/seed-1/notes.txt"]


def test_resume_refuses_a_seed_folder_that_is_not_a_complete_run_of_the_same_env(tmp_path, capsys):
    """A run folder from another env id, or a folder that is not a complete run: one line
    naming it, exit 2, nothing written; --resume without --seeds is refused too."""
    out = tmp_path / "study"
    (out / "seed-0").mkdir(parents=True)
    (out / "seed-0" / "model.zip").write_bytes(b"x")
    (out / "seed-0" / "run.yaml").write_text("algo: ppo\nenv_id: mount_env/HydroMountOnOff-v0\n")
    (out / "seed-1").mkdir()
    (out / "seed-1" / "notes.txt").write_text("x")
    before = sorted(out.rglob("*"))
    code, _, err = run([*STUDY, "--resume", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "holds a run of 'ppo' on 'mount_env/HydroMountOnOff-v0', not 'ppo' on 'mount_env/HydroMount-v0'" in err
    (out / "seed-0" / "run.yaml").write_text(f"algo: ppo\nenv_id: {ENV}\n")
    code, _, err = run([*STUDY, "--resume", "--out", out], capsys)  # loaded as its scoring would load it
    assert code == 2 and err.count("\n") == 1 and "--resume: " in err and "not a ppo model this package can load" in err
    assert sorted(out.rglob("*")) == before
    for name in ("model.zip", "vecnormalize.pkl", "run.yaml"):  # a real run of this env
        shutil.copy(POLICIES / "ppo-idle" / name, out / "seed-0" / name)
    code, _, err = run([*STUDY, "--resume", "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and f"{out / 'seed-1'} is not a complete run folder" in err
    code, _, err = run(["train", *TINY, "--resume", "--out", tmp_path / "one"], capsys)
    assert code == 2 and "--resume: applies to a training study over seeds" in err


def test_a_seed_that_fails_in_its_worker_is_one_line_and_leaves_nothing(tmp_path, capsys):
    """An unknown algorithm argument is refused when the model is built, in the two worker
    processes; the study folder it had made goes again."""
    out = tmp_path / "deep" / "study"
    code, _, err = run([*STUDY, "--workers", "2", "--hyperparams", "gama=0.9", "--out", out], capsys)
    assert code == 2 and "gama" in err.strip().splitlines()[-1] and "Traceback" not in err, err
    assert err.strip().splitlines()[-1].startswith("mount-env train: error:")
    assert list(tmp_path.iterdir()) == []


def test_the_benchmark_refuses_a_ray_address_that_does_not_answer(tmp_path, capsys):
    """benchmark --ray goes through the same session (agents.ray_cluster): one line, exit 2,
    no results file."""
    pytest.importorskip("ray")
    address = f"127.0.0.1:{closed_port()}"
    out = tmp_path / "b.json"
    t0 = time.monotonic()
    code, _, err = run(["benchmark", "--ray", address, "--controllers", "passive", "--scenarios", "idle",
                        "--seeds", "1", "--json", out], capsys)
    assert code == 2 and err.count("\n") == 1 and f"--ray: no Ray cluster at {address!r}" in err
    assert time.monotonic() - t0 < 30 and not out.exists()


@pytest.mark.parametrize("name", ["summary.json", "summary.md"])
def test_a_study_refuses_a_summary_path_that_is_a_folder_before_training(name, tmp_path, capsys):
    """The summary is written after every seed is trained and scored: a folder in its place must
    be refused up front, not after the training (the re-attack's r2-study-summary-is-folder)."""
    out = tmp_path / "study"
    (out / name).mkdir(parents=True)
    code, _, err = run([*STUDY, "--out", out], capsys)
    assert code == 2 and err.count("\n") == 1 and f"--out: {out / name} exists and is not a file" in err, err
    assert sorted(p.name for p in out.rglob("*")) == [name]
