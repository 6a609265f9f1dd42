"""Soak run: 10^6 random-action env steps over every registered id and scenario.

Domain randomisation is on (``randomize="sigma"`` at three times the identification
sigma). The steps run on the batched environment (the same kernel as the single one),
spread evenly over the 3 ids x 4 scenarios. Any terminated episode (a numerical fault),
non-finite observation or reward, or observation outside its space fails the run (exit 1).
``.ci/run`` runs it.

    python benchmarks/soak_envs.py [--steps 1000000] [--num-envs 256]
"""

from __future__ import annotations

import argparse
import sys
import time

import gymnasium as gym
import numpy as np

import mount_env  # noqa: F401  (registers the ids)
from mount_env.scenarios import scenario_names

IDS = ("mount_env/HydroMount-v0", "mount_env/HydroMountOnOff-v0", "mount_env/HydroMountCycle-v0")


def soak(env_id: str, scenario: str, steps: int, num_envs: int, seed: int) -> dict:
    venv = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="vector_entry_point",
        scenario=scenario, randomize="sigma", randomize_scale=3.0,
    )
    venv.action_space.seed(seed)
    obs, _ = venv.reset(seed=seed)
    space = venv.single_observation_space
    done = 0
    faults: list[str] = []
    bad = 0
    n_vec = max(1, -(-steps // num_envs))  # ceil: at least `steps` in all
    for _ in range(n_vec):
        obs, rew, term, trunc, info = venv.step(venv.action_space.sample())
        if not (np.all(np.isfinite(obs)) and np.all(np.isfinite(rew))):
            bad += 1
        if np.any(obs < space.low) or np.any(obs > space.high):
            bad += 1
        if term.any():
            faults += [str(f) for f in info["fault"][info["_fault"]]]
        done += int((term | trunc).sum())
    venv.close()
    return {"steps": n_vec * num_envs, "episodes": done, "faults": faults, "bad": bad}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1_000_000)
    # 64 envs: each one runs past its 1 s episode, so resets and redraws are soaked too.
    ap.add_argument("--num-envs", type=int, default=64)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    combos = [(i, s) for i in IDS for s in scenario_names()]
    per = -(-args.steps // len(combos))
    total, ok = 0, True
    t0 = time.perf_counter()
    print(f"{'id':<30} {'scenario':<12} {'steps':>9} {'episodes':>9} {'faults':>7} {'bad':>5}")
    for env_id, scenario in combos:
        r = soak(env_id, scenario, per, args.num_envs, args.seed)
        total += r["steps"]
        ok &= not r["faults"] and r["bad"] == 0
        print(
            f"{env_id:<30} {scenario:<12} {r['steps']:>9} {r['episodes']:>9} "
            f"{len(r['faults']):>7} {r['bad']:>5}", flush=True,
        )
        for f in sorted(set(r["faults"])):
            print(f"    fault: {f}")
    print(f"soak: {total} env steps in {time.perf_counter() - t0:.1f} s: {'ok' if ok else 'FAILED'}")
    return 0 if ok and total >= args.steps else 1


if __name__ == "__main__":
    sys.exit(main())
