"""The simulator's speed: against a plain NumPy plant, and how it grows with record length.

1. The rig's simulation (``Plant.simulate``, the compiled step the environments use too) with
   the valve switching, against the NumPy reference plant of ``tests/reference_plant.py``
   (one NumPy step per sample: the package's plant before the compiled step), on the same
   10^4-sample record in the same run. Target: at least 10x.
2. Records of 10^4, 10^5 and 10^6 samples (10 kHz) of the nominal mount, passive and with the
   "true" nonlinear aspects, and with the valve switching: the time per sample and its ratio
   to the shortest record measured in the same run (near 1: linear cost).

    python benchmarks/bench_simulator.py [--quick]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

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


def against_reference(mount: MountParams, actuator: ActuatorParams, n: int) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from reference_plant import simulate_reference

    dt = 1e-4
    t = np.arange(n) * dt
    x = 1e-4 * np.sin(2 * np.pi * 25.0 * t)
    u = (np.mod(t * 25.0, 1.0) < 0.5).astype(float)
    nl = NonlinearParams()
    plant = Plant(mount, dt, actuator=actuator, nonlinear=nl)
    fast = per_sample(plant, n, True)
    t0 = time.perf_counter()
    simulate_reference(mount, dt, actuator, nl, x, u)
    ref = (time.perf_counter() - t0) / n
    print("1. valve switching, 10 kHz: compiled Plant.simulate against the NumPy reference plant")
    print(f"   compiled {fast * 1e6:.3f} us/sample   NumPy reference {ref * 1e6:.1f} us/sample   "
          f"ratio {ref / fast:.0f}x (target >= 10)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter records")
    args = ap.parse_args()
    mount = MountParams.from_yaml("nominal")
    actuator = ActuatorParams.from_yaml("pneumatic")
    against_reference(mount, actuator, 2000 if args.quick else 10**4)
    print("2. cost against record length")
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
