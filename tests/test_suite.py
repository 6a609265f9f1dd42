"""The suite score (agents/suite.py) and the plants a benchmark scores on (agents/plants.py)."""

from __future__ import annotations

import numpy as np
import pytest

from agents.plants import resolve_plants
from agents.suite import add_percent_of_oracle, suite_scores, suite_table
from mount_env.errors import ConfigError
from mount_env.params import MountParams


def _rows(values: dict[str, dict[str, list[float]]], plant: str = "model") -> list[dict]:
    """values[scenario][controller] = score_db per seed."""
    return [
        {"scenario": s, "controller": c, "seed": k, "plant": plant, "score_db": v}
        for s, per in values.items() for c, vs in per.items() for k, v in enumerate(vs)
    ]


def test_percent_of_the_oracle_on_the_same_episode():
    rows = add_percent_of_oracle(_rows({"idle": {"oracle": [40.0, 20.0], "pid": [10.0, 10.0]}}))
    pct = {(r["controller"], r["seed"]): r["pct_oracle"] for r in rows}
    assert pct[("pid", 0)] == pytest.approx(25.0) and pct[("pid", 1)] == pytest.approx(50.0)
    assert pct[("oracle", 0)] == pytest.approx(100.0)
    none = add_percent_of_oracle(_rows({"idle": {"oracle": [0.0], "pid": [1.0]}}))
    assert all(r["pct_oracle"] is None for r in none)  # nothing to divide by


def test_suite_score_weighs_scenarios_equally_and_its_interval_holds_it():
    rng = np.random.default_rng(0)
    values = {
        "idle": {"oracle": list(30 + rng.normal(0, 1, 5)), "pid": list(15 + rng.normal(0, 1, 5))},
        "runup": {"oracle": list(30 + rng.normal(0, 1, 2)), "pid": list(3 + rng.normal(0, 1, 2))},
    }
    rows = add_percent_of_oracle(_rows(values))
    s = suite_scores(rows)["model"]["pid"]
    per = {sc: np.mean([r["pct_oracle"] for r in rows if r["scenario"] == sc and r["controller"] == "pid"])
           for sc in values}
    assert s["score"] == pytest.approx(np.mean(list(per.values())))  # not the mean over 7 episodes
    lo, hi = s["ci"]
    assert lo < s["score"] < hi and hi - lo < 40
    again = suite_scores(rows)["model"]["pid"]
    assert again["ci"] == s["ci"]  # a fixed random state: the same results, the same interval
    table = suite_table(rows, suite_scores(rows), ["pid", "oracle"])
    assert "suite score" in table and f"{s['score']:.0f} %" in table


def test_one_episode_per_scenario_gives_no_interval():
    rows = add_percent_of_oracle(_rows({"idle": {"oracle": [30.0], "pid": [10.0]}}))
    s = suite_scores(rows)["model"]["pid"]
    assert s["score"] == pytest.approx(100 / 3) and s["ci"] == [None, None]


def test_plant_specs(tmp_path):
    from agents.plants import write_member_files

    assert [p.label for p in resolve_plants("true")] == ["true"]
    assert resolve_plants("model")[0].env_kwargs == {"plant": "model"}
    members = resolve_plants("family:3")
    assert [p.label for p in members] == ["family-00", "family-01", "family-02"]
    assert {p.group for p in members} == {"family:3"}
    assert not any(tmp_path.iterdir())  # nothing written by resolving
    paths = write_member_files(members, tmp_path / "fam")
    for p, path in zip(members, paths, strict=True):
        assert MountParams.from_yaml(path) == p.env_kwargs["plant"]  # the file reruns the row
    f = resolve_plants("nominal", nonlinear="true")[0]
    assert f.label == "nominal" and f.env_kwargs["nonlinear"] == "true"


@pytest.mark.parametrize("spec, nonlinear, fragment", [
    ("family:0", None, "family:N"), ("family:x", None, "family:N"), ("family:1000", None, "family:N"),
    ("", None, "--plant"), ("no-such-mount.yaml", None, "--plant"), ("imaginary", None, "--plant"),
    ("true", "true", "--nonlinear"), ("nominal", "no-such.yaml", "--plant"),
])
def test_bad_plant_specs_are_refused_naming_them(spec, nonlinear, fragment):
    with pytest.raises(ConfigError, match=fragment):
        resolve_plants(spec, nonlinear=nonlinear)


def test_a_family_members_file_reruns_it_with_its_actuator_and_nonlinear_aspects(tmp_path):
    from agents.plants import write_member_files

    member = resolve_plants("family:2")[1]
    path = write_member_files([member], tmp_path)[0]
    again = resolve_plants(str(path))[0]
    assert again.env_kwargs == {"plant": str(path.resolve()), "actuator": str(path.resolve()),
                                "nonlinear": str(path.resolve())}


def test_check_writable_tells_files_from_folders(tmp_path):
    from mount_env.files import check_writable

    folder, file = tmp_path / "d", tmp_path / "f"
    folder.mkdir()
    file.write_text("x")
    check_writable(tmp_path / "new" / "out.json")
    check_writable(tmp_path / "plots", folder=True)
    with pytest.raises(OSError, match="a folder, expected a file"):
        check_writable(folder)
    with pytest.raises(OSError, match="a file, expected a folder"):
        check_writable(file, folder=True)
    with pytest.raises(OSError, match="cannot write"):
        check_writable(file / "sub" / "out.json")
