"""The environments' construction arguments, validated once for the single and the batched env."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ConfigError
from ..params import MountParams

__all__ = ["EnvConfig"]


@dataclass(frozen=True)
class EnvConfig:
    """Validated construction arguments shared by the single and the batched environment.

    See :class:`mount_env.envs.hydromount.HydroMountEnv` for the meaning of each field.
    """

    scenario: str = "idle"
    plant: str = "identified"
    params: str | None = None
    actuator: str = "pneumatic"
    nonlinear: str | None = None
    action_type: str = "continuous"
    control_rate: float = 1000.0
    sim_multiple: int = 5
    reward_lambda: float = 0.1
    reward_tau: float = 0.1
    preroll_command: float = 0.0
    sensor_sigma_x: float = 1e-6
    sensor_sigma_F: float = 0.1
    sensor_sigma_p: float = 50.0
    randomize: str | None = None
    randomize_scale: float = 1.0
    randomize_ranges: dict | None = None

    def __post_init__(self):
        def bad(name, expected):
            raise ConfigError(f"HydroMount: argument {name!r}: got {getattr(self, name)!r}, expected {expected}")

        if self.plant not in ("identified", "true"):
            bad("plant", "'identified' or 'true'")
        if self.action_type not in ("continuous", "onoff", "cycle"):
            bad("action_type", "'continuous', 'onoff' or 'cycle'")
        expected = {
            "control_rate": "a positive rate (Hz)",
            "sensor_sigma_x": "a non-negative finite number", "sensor_sigma_F": "a non-negative finite number",
            "sensor_sigma_p": "a non-negative finite number", "randomize_scale": "a non-negative finite number",
            "reward_lambda": "a non-negative finite number",
            "reward_tau": "a non-negative finite time constant in s (0: no running mean removed)",
            "preroll_command": "a valve command in [0, 1]",
        }
        for name, text in expected.items():
            v = getattr(self, name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v >= 0
            if not ok or (name == "control_rate" and v <= 0) or (name == "preroll_command" and v > 1):
                bad(name, text)
        if not (isinstance(self.sim_multiple, int) and not isinstance(self.sim_multiple, bool) and self.sim_multiple >= 1):
            bad("sim_multiple", "a whole number >= 1 (simulation steps per control step)")
        if self.preroll_command != 0.0 and self.action_type != "continuous":
            bad("preroll_command", "0 for the on/off and cycle types (a held command needs the continuous type)")
        if self.randomize not in (None, "sigma", "ranges"):
            bad("randomize", "None, 'sigma' or 'ranges'")
        if self.randomize == "ranges":
            rr = self.randomize_ranges
            if not isinstance(rr, dict) or not rr:
                bad("randomize_ranges", "a mapping parameter -> relative half-range, e.g. {'k_p': 0.1}")
            for k, v in rr.items():
                if k not in MountParams.UNKNOWN + MountParams.KNOWN:
                    raise ConfigError(f"HydroMount: argument 'randomize_ranges': unknown parameter {k!r}")
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 <= v < 1):
                    raise ConfigError(
                        f"HydroMount: argument 'randomize_ranges': {k!r}: got {v!r}, expected a fraction in [0, 1)"
                    )
