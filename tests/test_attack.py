"""The re-attack (benchmarks/attack.py): its quick subset of hostile cases keeps the hardening's
promise in at least 99 % of them, and its judge fails a case that breaks the promise (so the
first test can fail)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def attack():
    spec = importlib.util.spec_from_file_location("attack", ROOT / "benchmarks" / "attack.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["attack"] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop("attack", None)


def test_the_quick_re_attack_keeps_the_promise(attack):
    cli, env = attack.select(quick=True, only=None)
    assert len(cli) >= 30 and len(env) >= 30
    assert {c.cls for c in cli} == set(attack.CLASSES) - {"env"}  # every class is attacked
    outcomes = attack.run_all(cli, env, jobs=2, say=lambda line: None)
    assert len(outcomes) == len(cli) + len(env)
    lines: list[str] = []
    rate = attack.report(outcomes, say=lines.append)
    assert rate >= attack.TARGET, "\n".join(lines)


def test_the_full_attack_has_new_cases_of_every_class(attack):
    cli, env = attack.select(quick=False, only=None)
    assert len(cli) + len(env) >= 200
    counts = {cls: sum(c.cls == cls for c in [*cli, *env]) for cls in attack.CLASSES}
    assert min(counts.values()) >= 10, counts


def test_the_judge_fails_what_breaks_the_promise(attack, tmp_path):
    case = attack.C("usage", "x", "stiffness --fmin 0", mention=["--fmin", "'0'"])
    line = "mount-env stiffness: error: argument --fmin: got '0', expected a positive finite number (Hz)\n"
    judge = attack.judge_cli
    assert judge(case, 2, "", line, []) is None
    assert "exit 1" in judge(case, 1, "", line, [])
    assert "no answer" in judge(case, None, "", "", [])
    assert "traceback" in judge(case, 1, "", "Traceback (most recent call last):\n  ...\nValueError: x\n", [])
    assert "2 stderr lines" in judge(case, 2, "", "warning: RuntimeWarning: overflow\n" + line, [])
    assert "does not name" in judge(attack.C("usage", "y", "stiffness", mention=["--fmax"]), 2, "", line, [])
    assert "files" in judge(case, 2, "", line, ["created out.png"])
    assert "stdout" in judge(case, 2, "K = nan\n", line, [])
    valid = attack.C("usage", "z", "stiffness", valid=True)
    assert judge(valid, 0, "  1.000  103.8  0.2\n", "", []) is None
    assert "non-finite" in judge(valid, 0, "  1.000  inf  nan\n", "", [])
    assert "exit 2" in judge(valid, 2, "", line, [])

    env = attack.EnvCase("e", "make(control_rate=-1)", "config", ("control_rate",))
    ok = {"error": "ConfigError", "types": ["mount_env.errors.ConfigError", "builtins.ValueError"],
          "message": "HydroMount: argument 'control_rate': got -1, expected a positive finite number (Hz)"}
    assert attack.judge_env(env, ok) is None
    assert "instead of ConfigError" in attack.judge_env(env, {**ok, "types": ["builtins.OverflowError"]})
    assert "warned" in attack.judge_env(env, {**ok, "warnings": ["RuntimeWarning: overflow"]})
    assert "lines" in attack.judge_env(env, {**ok, "message": "first\nsecond control_rate"})
    assert "accepted" in attack.judge_env(env, {**ok, "error": None})
    # Gymnasium's vector envs raise AttributeError for an attribute refused: that kind passes as such
    attr = attack.EnvCase("a", "vec(2).get_attr('k_p')", "attribute", ("k_p",))
    refused = {"error": "AttributeError", "types": ["builtins.AttributeError", "builtins.Exception"],
               "message": "HydroMountVector: call/get_attr: 'k_p' is not a sub-env attribute here"}
    assert attack.judge_env(attr, refused) is None
    assert "instead of AttributeError" in attack.judge_env(attr, ok)

    (tmp_path / "a.yaml").write_text("k: 1\n")
    before = attack.snapshot(tmp_path)
    (tmp_path / "a.yaml").write_text("k: 22\n")
    (tmp_path / "new").mkdir()
    assert sorted(attack.changes(before, attack.snapshot(tmp_path))) == ["changed a.yaml", "created new"]
