"""FxLMS, offline and with its secondary path re-estimated online, on the model and on held-out
plants (docs/control.md, "FxLMS on plants it was not designed on").

    python benchmarks/fxlms_family.py [--seeds 1] [--members 8] [--no-oracle]
    python benchmarks/fxlms_family.py --suite [--old FILE] [--pick 1,3,6] [--seeds 2]

For each scenario (idle, idle-random), plant (the model; each member of
``mount_env.family.family(members, seed=0)``; a valve 20 ms slower than the model's) and seed:
RMS and 2nd-order reductions [dB] against the passive mount on the same plant and seed, over
the second half of the episode, of the offline FxLMS (``online=False``), the online one (the
default) and the oracle. Prints a markdown table (means over seeds).

``--suite``: the benchmark's score (:func:`agents.benchmark.score_episode`, each scenario's
metric) on the five scenarios, on the model and on the family members ``--pick`` of
``family:8``: FxLMS as it is, the oracle and, with ``--old FILE``, the FxLMS of another
checkout's ``agents/fxlms.py`` (e.g. main's: the before column).
"""

from __future__ import annotations

import argparse
import importlib.util
import time

import numpy as np

from agents.fxlms import FxLMSController
from agents.oracle import OracleController
from agents.passive import PassiveController
from agents.rollout import run_episode
from agents.signals import order_db, rms_db
from mount_env.family import family
from mount_env.params import ActuatorParams


def plants(members: int) -> list[tuple[str, dict]]:
    """(label, env kwargs) of the plants scored."""
    out = [("model", {})]
    for m in family(members, seed=0):
        out.append((m.name, {"plant": m.mount, "actuator": m.actuator, "nonlinear": m.nonlinear}))
    slow = ActuatorParams.from_yaml("pneumatic").replace(dead_time=0.02)
    out.append(("valve +20 ms", {"actuator": slow}))
    return out


def score(ctrl, passive, seed: int, **kw) -> tuple[float, float]:
    """(RMS dB, 2nd-order dB) of ``ctrl`` against the passive episode ``passive``."""
    ep = run_episode(ctrl, seed=seed, **kw)
    h = passive.F_T.size // 2
    Fp, Pp, Fc, Pc = passive.F_T[h:], passive.phase[h:], ep.F_T[h:], ep.phase[h:]
    return rms_db(Fp, Fc), order_db(Fp, Pp, Fc, Pc)


SUITE = ("idle", "idle-random", "idle-load", "runup", "road")


def suite(seeds: int, pick: list[int], old: str | None) -> None:
    """Print the suite table (``--suite``)."""
    from agents.benchmark import score_episode
    from agents.plants import resolve_plants

    makers = {}
    if old:
        spec = importlib.util.spec_from_file_location("agents._fxlms_old", old)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        makers["before"] = mod.FxLMSController
    makers |= {"fxlms": FxLMSController, "oracle": OracleController}
    family8 = resolve_plants("family:8")
    print("| scenario | plant | " + " | ".join(makers) + " |")
    print("|---|---|" + "---|" * len(makers))
    for plant in resolve_plants("model") + [family8[i] for i in pick]:
        for scenario in SUITE:
            cells = [np.mean([score_episode(make(), s, scenario, plant=plant)["score_db"] for s in range(seeds)])
                     for make in makers.values()]
            print(f"| {scenario} | {plant.label} | " + " | ".join(f"{c:.1f}" for c in cells) + " |", flush=True)


def main(argv: list[str] | None = None) -> None:
    """Print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--members", type=int, default=8)
    ap.add_argument("--no-oracle", action="store_true")
    ap.add_argument("--suite", action="store_true", help="the benchmark's scores on the five scenarios")
    ap.add_argument("--old", help="with --suite: another checkout's agents/fxlms.py, scored as 'before'")
    ap.add_argument("--pick", default="1,3,6", help="with --suite: family:8 members scored")
    args = ap.parse_args(argv)
    if args.suite:
        suite(args.seeds, [int(i) for i in args.pick.split(",") if i], args.old)
        return
    ctrls = {"offline": FxLMSController(online=False), "online": FxLMSController()}
    if not args.no_oracle:
        ctrls["oracle"] = OracleController()
    t0 = time.perf_counter()
    head = " | ".join(f"{c}: RMS | {c}: 2nd" for c in ctrls)
    print(f"| scenario | plant | {head} |")
    print("|---|---|" + "---|---|" * len(ctrls))
    for scenario in ("idle", "idle-random"):
        for label, kw in plants(args.members):
            res = {c: [] for c in ctrls}
            for seed in range(args.seeds):
                passive = run_episode(PassiveController(), seed=seed, scenario=scenario, **kw)
                for c, ctrl in ctrls.items():
                    res[c].append(score(ctrl, passive, seed, scenario=scenario, **kw))
            cells = " | ".join(f"{np.mean([r[0] for r in v]):.1f} | {np.mean([r[1] for r in v]):.1f}"
                               for v in res.values())
            print(f"| {scenario} | {label} | {cells} |", flush=True)
    print(f"\n{args.seeds} seed(s) per row, dB against passive over the second half; "
          f"{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
