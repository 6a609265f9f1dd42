"""The passive mount: the valve never moves (chamber at atmosphere, no air force)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Controller, u_to_action

__all__ = ["PassiveController"]


class PassiveController(Controller):
    """Valve command 0 always. The reference every dB figure is measured against."""

    name = "passive"

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return u_to_action(0.0)
