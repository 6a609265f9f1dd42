"""Headroom of the default suite: the oracle's gain over the passive mount on each scenario's
own metric (docs/control.md, "Headroom"), on the identified model and on held-out plants.

    python benchmarks/headroom.py [--family N] [--family-seed S] [--seeds K] [--scenarios a,b]

prints one row per scenario and plant (dB, mean over seeds) and the time it took.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from agents.oracle import OracleController  # noqa: E402
from agents.passive import PassiveController  # noqa: E402
from agents.rollout import run_episode  # noqa: E402
from agents.signals import score_db  # noqa: E402
from mount_env.family import family  # noqa: E402
from mount_env.scenarios import DEFAULT_SUITE  # noqa: E402


def headroom(scenario: str, seed: int, **plant) -> float:
    """The oracle's score on ``scenario`` (its own metric and window) against passive, dB."""
    p = run_episode(PassiveController(), seed=seed, scenario=scenario, **plant)
    o = run_episode(OracleController(), seed=seed, scenario=scenario, **plant)
    return score_db(scenario, p.F_T, p.phase, o.F_T, o.phase, o.t)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", type=int, default=8, help="family members (mount_env.family.family)")
    ap.add_argument("--family-seed", type=int, default=0)
    ap.add_argument("--seeds", type=int, default=1, help="episode seeds 0..K-1")
    ap.add_argument("--scenarios", default=",".join(DEFAULT_SUITE))
    args = ap.parse_args(argv)
    plants = [("model", {"plant": "model"})]
    plants += [(m.name, {"plant": m.mount, "actuator": m.actuator, "nonlinear": m.nonlinear})
               for m in family(args.family, args.family_seed)] if args.family else []
    scenarios = args.scenarios.split(",")
    t0 = time.perf_counter()
    print("| plant | " + " | ".join(scenarios) + " |")
    print("|---|" + "---|" * len(scenarios))
    for label, kw in plants:
        cells = []
        for sc in scenarios:
            vals = [headroom(sc, seed, **kw) for seed in range(args.seeds)]
            cells.append(f"{sum(vals) / len(vals):.1f}")
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
