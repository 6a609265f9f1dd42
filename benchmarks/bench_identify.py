"""Speed of identification: the compiled joint EKF against the filterpy-based one.

Makes a 50,000-sample virtual-rig record (multisine, 5 s at 10 kHz, 40 dB) and identifies it
with the joint method, alternately with each implementation of the same filter (compiled,
and the reference on filterpy), ``--repeat`` times each, all in this run. Each
identification is split into its stages by the progress messages it prints anyway:

- ``filter``: the joint EKF over the record (burn-in, then all states and parameters);
  the only stage where the two implementations differ;
- ``total``: the whole identification, which adds the input cleaning and the output-error
  refinement (Gauss-Newton, the same code for both).

Printed: best-of-N seconds and microseconds per sample of each, and the ratios
filterpy/fast. The target (issue 9) is a filter ratio of at least 15; the exit status is 1
below it. The total ratio is printed for what a user waits for: the refinement, shared by
both, bounds it (with a filter of zero cost it would be filterpy's total over the
refinement alone). The two identified parameter sets agree (the filters are equal to
rounding), which is printed too. Nothing is cached between runs: every run filters and
refines the record from scratch.

    python benchmarks/bench_identify.py [--samples N] [--repeat N]

The first call of the compiled filter in a fresh environment includes numba's compilation
(cached afterwards); a warm-up on a short record keeps it out of the timing.

The BLAS thread count (``OPENBLAS_NUM_THREADS``, printed) is the environment's; the
identification no longer makes a large BLAS call, and it measured the same with 1 and 2.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from mount_env.estimation.identify import identify_joint
from mount_env.params import ActuatorParams, MountParams
from mount_env.records import Record
from mount_env.rig import RigSettings, run_rig

TARGET = 15.0
IMPLS = ("fast", "filterpy")


def timed_identification(record: Record, guess: MountParams, impl: str):
    """One identification; returns (result, seconds in the filter, seconds in all)."""
    marks: dict[str, float] = {}

    def progress(msg: str) -> None:
        for stage in ("joint EKF", "output-error"):
            if msg.startswith(stage):
                marks[stage] = time.perf_counter()

    t0 = time.perf_counter()
    result = identify_joint(record, guess, progress=progress, filter_impl=impl)
    total = time.perf_counter() - t0
    return result, marks["output-error"] - marks["joint EKF"], total


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=50_000)
    ap.add_argument("--repeat", type=int, default=3, help="runs of each implementation (best is kept)")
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

    best = {impl: {"filter": float("inf"), "total": float("inf")} for impl in IMPLS}
    results = {}
    for _ in range(args.repeat):
        for impl in IMPLS:  # alternately, so a load on a shared machine hits both alike
            results[impl], t_filter, t_total = timed_identification(record, guess, impl)
            best[impl]["filter"] = min(best[impl]["filter"], t_filter)
            best[impl]["total"] = min(best[impl]["total"], t_total)
    n = len(record)
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    print(f"record: {n} samples; best of {args.repeat} runs of each; BLAS threads: {threads}")
    print(f"{'':<10} {'filter s':>9} {'us/sample':>10} {'total s':>9} {'us/sample':>10}")
    for impl, t in best.items():
        f, a = t["filter"], t["total"]
        print(f"{impl:<10} {f:9.3f} {f / n * 1e6:10.2f} {a:9.3f} {a / n * 1e6:10.2f}")
    ratio = best["filterpy"]["filter"] / best["fast"]["filter"]
    ratio_total = best["filterpy"]["total"] / best["fast"]["total"]
    print(f"ratio filterpy/fast, filter: {ratio:.1f}x (target >= {TARGET:g}x)")
    print(f"ratio filterpy/fast, whole identification: {ratio_total:.1f}x "
          f"(cleaning and refinement, the same code for both, take "
          f"{best['fast']['total'] - best['fast']['filter']:.3f} s of the fast one)")
    worst = max(
        abs(getattr(results["fast"].mount, p) / getattr(results["filterpy"].mount, p) - 1)
        for p in results["fast"].sigma
    )
    print(f"largest relative difference between the two identified parameter sets: {worst:.2e}")
    return 0 if ratio >= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
