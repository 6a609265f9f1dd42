"""CPU time of the batched env's compiled step per env-step, against an earlier kernel in the same run.

The kernel alone (``MountBatch``'s compiled step, no Gymnasium wrapper, no Python around
it), on the default config (continuous actions, idle scenario, states observer), with
random actions (a new one every step) and with one action held; N = 1024 and 4096.

- serial (one thread): ``time.thread_time()`` around each call, the CPU time of the calling
  thread, which the machine's other jobs do not inflate (only slow, on a shared machine);
- parallel (``_step_parallel`` on ``--threads`` threads): wall time (best of the rounds, so
  only indicative on a loaded machine) and process CPU time, all threads.

The comparison kernel is the package as it was at commit ``--base`` (default ``b1acecd``,
the kernel before the SIMD blocks), taken from this repository with ``git archive`` into a
temporary folder and imported beside the current one as ``mount_env_base``; both are
measured in turn in this process (alternating rounds, best of each), from the same state
(both give the same numbers bit for bit), and the ratio base / current is printed. Without
git or the commit, only the current kernel is measured.

    python benchmarks/bench_kernel.py [--quick] [--base COMMIT] [--threads 2] [--sizes 1024,4096] [--serial]
"""

from __future__ import annotations

import argparse
import importlib
import io
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

import mount_env  # noqa: F401  (registers the ids before the base copy could)

ROOT = Path(__file__).resolve().parents[1]


def load_base(commit: str, folder: Path):
    """The package at ``commit`` as the module ``mount_env_base`` (its kernel module), or None."""
    try:
        blob = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "mount_env", "configs"],
                              capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"(no base kernel: git archive {commit} failed: {e})")
        return None
    with tarfile.open(fileobj=io.BytesIO(blob)) as tar:
        tar.extractall(folder, filter="data")
    shutil.move(folder / "mount_env", folder / "mount_env_base")
    sys.path.insert(0, str(folder))
    return importlib.import_module("mount_env_base.envs.core")


class Kernel:
    """One package's batch of N envs, its compiled step, and its state to restore."""

    def __init__(self, core, N: int, parallel: bool, seed: int = 0):
        cfg = core.EnvConfig.of({})
        self.batch = b = core.MountBatch(cfg, N)
        for i in range(N):
            b.reset_one(i, np.random.default_rng(seed + i))
        self.args = (b.actions, b._move, *b._args(), b.score, b.out)
        kernel = core._step_parallel if parallel else core._step_serial
        self.step = core.compiled_entry(kernel, self.args)
        rng = np.random.default_rng(seed)
        for _ in range(300):  # valves moving, the chamber off its rest
            b.actions[:] = rng.uniform(-1.0, 1.0, b.actions.shape)
            self.step(*self.args)
        self.arrays = [a for bundle in (b.plant, b.state, b.out) for a in bundle if isinstance(a, np.ndarray)]
        self.saved = [a.copy() for a in self.arrays]

    def run(self, actions: np.ndarray, clock) -> float:
        """Seconds of ``clock`` over the steps of ``actions`` (steps, N, 1), from the saved state."""
        for a, s in zip(self.arrays, self.saved, strict=True):
            np.copyto(a, s)
        spent = 0.0
        for a in actions:
            self.batch.actions[:] = a
            t0 = clock()
            self.step(*self.args)
            spent += clock() - t0
        return spent


def measure(kernels: dict, actions: np.ndarray, clock, rounds: int) -> dict:
    """Best seconds per env-step of each kernel, the kernels in turn in every round."""
    n = actions.shape[0] * actions.shape[1]
    best = dict.fromkeys(kernels, np.inf)
    for _ in range(rounds):
        for name, k in kernels.items():
            best[name] = min(best[name], k.run(actions, clock) / n)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--base", default="b1acecd", help="commit of the kernel to compare with")
    ap.add_argument("--threads", type=int, default=2, help="threads of the parallel kernel")
    ap.add_argument("--sizes", default="1024,4096", help="batch sizes, comma-separated")
    ap.add_argument("--serial", action="store_true", help="only the serial kernel")
    args = ap.parse_args()
    from mount_env.envs import core

    folder = Path(tempfile.mkdtemp(prefix="bench_kernel_"))
    try:
        base = load_base(args.base, folder)
        cores = {"current": core} | ({"base": base} if base is not None else {})
        steps, rounds = (20, 5) if args.quick else (40, 11)
        rng = np.random.default_rng(1)
        print(f"kernel CPU time per env-step (best of {rounds} rounds of {steps} steps, alternating)")
        for parallel in (False,) if args.serial else (False, True):
            if parallel:
                numba.set_num_threads(min(args.threads, numba.config.NUMBA_NUM_THREADS))
            for N in (int(n) for n in args.sizes.split(",")):
                kernels = {name: Kernel(c, N, parallel) for name, c in cores.items()}
                for label, held in (("random actions", False), ("held action", True)):
                    acts = rng.uniform(-1.0, 1.0, (steps, N, 1))
                    if held:
                        acts[:] = 0.3
                    if not parallel:
                        t = measure(kernels, acts, time.thread_time, rounds)
                        head = f"serial, N = {N}, {label}: thread CPU"
                    else:
                        t = measure(kernels, acts, time.perf_counter, rounds)
                        cpu = measure(kernels, acts, time.process_time, max(rounds // 2, 1))
                        head = f"parallel ({numba.get_num_threads()} threads), N = {N}, {label}: wall"
                    line = f"  {head} {t['current'] * 1e9:.0f} ns"
                    if "base" in t:
                        line += f" (base {args.base} {t['base'] * 1e9:.0f} ns, ratio {t['base'] / t['current']:.2f}x)"
                    if parallel:
                        line += f"; process CPU {cpu['current'] * 1e9:.0f} ns"
                        if "base" in cpu:
                            line += f" (base {cpu['base'] * 1e9:.0f} ns)"
                        line += f"; {1 / t['current'] / 1e6:.2f} M env-steps/s"
                    print(line, flush=True)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
