"""How a controller's score depends on the engine speed: ``idle-random`` episodes (base speed
drawn in 600-900 rpm, so the 2nd order anywhere in 20-30 Hz), each scored as the benchmark
scores it (:func:`agents.benchmark.score_episode`, RMS reduction [dB] against the passive
mount on the same episode), sorted by the episode's 2nd-order frequency
(docs/control.md, "Why the learned policies stop short").

    python benchmarks/policy_by_speed.py [--controllers ppo-suite,fxlms,oracle] [--seeds 12]

Prints a markdown table: one row per episode (its seed and 2nd-order frequency at the start),
one column per controller.
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import mount_env  # noqa: F401  (registers the ids)
from agents.benchmark import check_controller, make_controller, score_episode
from mount_env.envs.observation import F2_SCALE, OBS_F2

SCENARIO = "idle-random"


def start_frequency(seed: int) -> float:
    """The 2nd-order frequency [Hz] at the start of episode ``seed`` of the scenario."""
    env = gym.make("mount_env/HydroMount-v0", scenario=SCENARIO)
    obs, _ = env.reset(seed=seed)
    env.close()
    return float(obs[OBS_F2]) * F2_SCALE


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controllers", default="ppo-suite,fxlms,oracle")
    ap.add_argument("--seeds", type=int, default=12, help="episodes (seeds 0..N-1)")
    args = ap.parse_args(argv)
    names = [n.strip() for n in args.controllers.split(",") if n.strip()]
    if not names or not 1 <= args.seeds <= 1000:
        ap.error("--controllers: at least one name; --seeds: 1 to 1000")
    for name in names:
        check_controller(name)
    scores = {n: [score_episode(make_controller(n), s, SCENARIO)["score_db"] for s in range(args.seeds)]
              for n in names}
    rows = sorted((start_frequency(s), s) for s in range(args.seeds))
    print(f"| seed | f2 [Hz] | {' | '.join(names)} |")
    print("|---|---|" + "---|" * len(names))
    for f2, s in rows:
        print(f"| {s} | {f2:.1f} | " + " | ".join(f"{scores[n][s]:.1f}" for n in names) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
