"""Speed of identification: the compiled joint EKF against the filterpy-based one.

Makes a 50,000-sample virtual-rig record (multisine, 5 s at 10 kHz, 40 dB), identifies it
with the joint method twice in this run, once with each implementation of the same filter,
and prints both times and their ratio. The issue's target is a ratio of at least 10. The
two results agree (the filters are equal to rounding), which is printed too.

    python benchmarks/bench_identify.py [--samples N]

The first call of the compiled filter in a fresh environment includes numba's compilation
(cached afterwards); a warm-up on a short record keeps it out of the timing.
"""

from __future__ import annotations

import argparse
import sys
import time

from mount_env.estimation.identify import identify_joint
from mount_env.params import ActuatorParams, MountParams
from mount_env.records import Record
from mount_env.rig import RigSettings, run_rig


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=50_000)
    args = ap.parse_args()
    true = MountParams.from_yaml("nominal")
    guess = true.replace(k_p=1.3 * true.k_p, c_1=0.7 * true.c_1, k_2=1.3 * true.k_2)
    rate = 10_000.0
    rec = run_rig(
        RigSettings(excitation="multisine", duration=args.samples / rate, rate=rate, seed=0),
        true,
        ActuatorParams.from_yaml("pneumatic"),
    )
    record = Record("bench.csv", dict(rec.columns), 1.0 / rate)
    warm = Record("warm.csv", {k: v[:2000] for k, v in rec.columns.items()}, 1.0 / rate)
    identify_joint(warm, guess)  # compile / load the numba cache outside the timing

    times, results = {}, {}
    for impl in ("fast", "filterpy"):
        t0 = time.perf_counter()
        results[impl] = identify_joint(record, guess, filter_impl=impl)
        times[impl] = time.perf_counter() - t0
    ratio = times["filterpy"] / times["fast"]
    n = len(record)
    print(f"record: {n} samples")
    print(f"{'filter':<10} {'seconds':>9} {'us/sample':>10}")
    for impl, sec in times.items():
        print(f"{impl:<10} {sec:9.3f} {sec / n * 1e6:10.2f}")
    print(f"ratio filterpy/fast: {ratio:.1f}x (target >= 10x)")
    worst = max(
        abs(getattr(results["fast"].mount, p) / getattr(results["filterpy"].mount, p) - 1)
        for p in results["fast"].sigma
    )
    print(f"largest relative difference between the two identified parameter sets: {worst:.2e}")
    return 0 if ratio >= 10.0 else 1


if __name__ == "__main__":
    sys.exit(main())
