"""How much 2nd-order force the valve can make, against what the engine puts through the
passive mount, from 20 to 200 Hz (the run-up's range).

For each 2nd-order frequency the secondary path ``S`` (force per unit of valve-command
amplitude, the actuator linearised about u = 0.5, measured on the identified plant, as FxLMS
uses it) times the largest amplitude the valve has about 0.5 (0.5) is set against the passive
mount's 2nd-order force at that frequency (the run-up's 0.1 mm). Where the ratio is below 1
no controller can cancel the order: the best it can do is ``-20 log10(1 - ratio)`` dB.

    python benchmarks/actuator_authority.py
"""

from __future__ import annotations

import math

from agents.passive import PassiveController
from agents.rollout import run_episode
from agents.secondary_path import fixed_rpm_scenario, secondary_path
from agents.signals import order_amplitude


def main() -> None:
    print("| 2nd order [Hz] | valve's largest 2nd-order force [N] | passive 2nd-order force [N] | ratio "
          "| best reduction [dB] |")
    print("|---|---|---|---|---|")
    for f2 in (20.0, 25.0, 50.0, 75.0, 100.0, 150.0, 200.0):
        S = secondary_path(f2, base="runup-full")
        ep = run_episode(PassiveController(), seed=0, scenario=fixed_rpm_scenario("runup-full", 30.0 * f2))
        h = ep.F_T.size // 2
        A = abs(order_amplitude(ep.F_T[h:], ep.phase[h:], 1))
        ratio = 0.5 * abs(S) / A
        best = "cancels" if ratio >= 1 else f"{-20 * math.log10(1 - ratio):.1f}"
        print(f"| {f2:.0f} | {0.5 * abs(S):.2f} | {A:.2f} | {ratio:.3f} | {best} |")


if __name__ == "__main__":
    main()
