"""How the simulator's cost grows with record length (it should grow linearly).

Simulates records of 10^4, 10^5 and 10^6 samples (10 kHz) of the nominal mount, passive and
with the "true" nonlinear aspects, and a shorter set with the valve switching (the actuator's
implicit step is the expensive part). Prints the time per sample and its ratio to the
shortest record measured in the same run: a ratio near 1 (well under 2) means linear cost.

    python benchmarks/bench_simulator.py [--quick]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from mount_env.params import ActuatorParams, MountParams, NonlinearParams
from mount_env.plant import Plant


def per_sample(plant: Plant, n: int, valve: bool, repeats: int = 3) -> float:
    t = np.arange(n) * plant.dt
    x = 1e-4 * np.sin(2 * np.pi * 25.0 * t)
    u = (np.mod(t * 25.0, 1.0) < 0.5).astype(float) if valve else None
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        plant.simulate(x, u)
        best = min(best, time.perf_counter() - t0)
    return best / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter records")
    args = ap.parse_args()
    mount = MountParams.from_yaml("nominal")
    actuator = ActuatorParams.from_yaml("pneumatic")
    cases = [
        ("passive, linear", NonlinearParams(), False, (10**4, 10**5, 10**6)),
        ("passive, nonlinear", NonlinearParams.from_yaml("true"), False, (10**4, 10**5, 10**6)),
        ("valve switching", NonlinearParams(), True, (10**3, 10**4, 10**5)),
    ]
    print(f"{'case':<20} {'samples':>9} {'us/sample':>10} {'ratio to shortest':>18}")
    for name, nl, valve, lengths in cases:
        if args.quick:
            lengths = lengths[:2]
        plant = Plant(mount, 1e-4, actuator=actuator, nonlinear=nl)
        base = None
        for n in lengths:
            c = per_sample(plant, n, valve, repeats=1 if n >= 10**6 else 3)
            base = base or c
            print(f"{name:<20} {n:>9} {c * 1e6:>10.2f} {c / base:>18.2f}")


if __name__ == "__main__":
    main()
