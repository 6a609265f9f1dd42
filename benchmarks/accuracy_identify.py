"""Accuracy of identification on virtual-rig records (the figures the README quotes).

For each excitation (multisine, chirp: 3 s at 10 kHz, 40 dB on both channels) and several
seeds, the joint method starts 40 % away from the truth in every unknown (alternating
directions) and the table gives the worst relative error per parameter over the seeds,
the worst dynamic-stiffness error over 5-200 Hz, and the share of errors within 3 of the
reported sigmas. The idle record (25 Hz only) shows the |A(25 Hz)| error and which
parameters it leaves undetermined. The paper's method is run on idle and multisine.

    python benchmarks/accuracy_identify.py [--seeds 4]
"""

from __future__ import annotations

import argparse

import numpy as np

from mount_env.estimation.ekf import PARAM_NAMES
from mount_env.estimation.identify import identify
from mount_env.model import dynamic_stiffness, transfer_A
from mount_env.params import ActuatorParams, MountParams
from mount_env.records import Record
from mount_env.rig import RigSettings, run_rig

TRUE = MountParams.from_yaml("nominal")
ACT = ActuatorParams.from_yaml("pneumatic")


def record(excitation: str, seed: int, duration: float = 3.0) -> Record:
    rec = run_rig(RigSettings(excitation=excitation, duration=duration, seed=seed), TRUE, ACT)
    return Record(f"{excitation}-{seed}", dict(rec.columns), 1e-4)


def guess(sign: float) -> MountParams:
    f = 1 + 0.4 * sign * np.array([1, -1, 1, -1, 1])
    return TRUE.replace(**{n: getattr(TRUE, n) * k for n, k in zip(PARAM_NAMES, f, strict=True)})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    args = ap.parse_args()
    f = np.linspace(5, 200, 400)
    K_true, _ = dynamic_stiffness(TRUE, f)
    print("| record | worst error over seeds: " + " | ".join(PARAM_NAMES) + " | stiffness 5-200 Hz | within 3 sigma |")
    print("|---" * (len(PARAM_NAMES) + 3) + "|")
    for exc in ("multisine", "chirp"):
        worst = dict.fromkeys(PARAM_NAMES, 0.0)
        k_err, inside, total = 0.0, 0, 0
        for seed in range(args.seeds):
            res = identify(record(exc, seed), guess(1.0 if seed % 2 == 0 else -1.0))
            for n in PARAM_NAMES:
                err = getattr(res.mount, n) / getattr(TRUE, n) - 1
                worst[n] = max(worst[n], abs(err))
                inside += abs(getattr(res.mount, n) - getattr(TRUE, n)) < 3 * res.sigma[n]
                total += 1
            K, _ = dynamic_stiffness(res.mount, f)
            k_err = max(k_err, float(np.max(np.abs(K / K_true - 1))))
        cells = " | ".join(f"{100 * worst[n]:.2f} %" for n in PARAM_NAMES)
        print(f"| {exc}, joint | {cells} | {100 * k_err:.3f} % | {inside}/{total} |")
    res = identify(record("idle", 0), guess(1.0))
    a25 = abs(transfer_A(res.mount, 25.0)) / abs(transfer_A(TRUE, 25.0)) - 1
    print(
        f"\nidle, joint: |A(25 Hz)| error {100 * a25:+.3f} %; data inform "
        f"{res.identifiability['rank']} of 5 directions; undetermined: {', '.join(res.undetermined)}"
    )
    for exc in ("idle", "multisine"):
        res = identify(record(exc, 1, duration=1.5), guess(1.0), method="paper")
        errs = ", ".join(f"{n} {100 * (getattr(res.mount, n) / getattr(TRUE, n) - 1):+.1f} %" for n in PARAM_NAMES)
        print(f"{exc}, paper's method (1.5 s): {errs}")


if __name__ == "__main__":
    main()
