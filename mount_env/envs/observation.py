"""The rows of the environments' observation, by name, with their scales.

Controllers read observation rows through these names (never literal numbers); the table is
:class:`~mount_env.envs.hydromount.HydroMountEnv`'s "Observation Space".

====  ==============  ======================================================  ==================
row   name            observation                                             scale
====  ==============  ======================================================  ==================
0-3   ``OBS_SLUGS``   EKF estimate of ``x_1, x_1', x_2, x_2'``                ``SLUG_SCALE``
4     ``OBS_X``       measured engine displacement ``x`` (dynamic)            ``X_SCALE``
5     ``OBS_F_T``     measured transmitted force ``F_T`` (dynamic)            ``F_ref``
6     ``OBS_P``       measured chamber pressure, -1 at vacuum, +1 at atm.     (p_atm - p_vac)/2
7, 8  ``OBS_SIN2``,   sin, cos of the 2nd-order engine phase                  1
      ``OBS_COS2``
9, 10 ``OBS_SIN4``,   sin, cos of the 4th-order engine phase                  1
      ``OBS_COS4``
11    ``OBS_F2``      2nd-order engine frequency                              ``F2_SCALE``
12-   ``OBS_ACTION``  previous action (one row per action component)          1
13-   ``obs_params``  ``observer="joint"`` only, 5 rows after the action      1 (relative)
                      rows (13-17; 14-18 for the cycle type): estimates of
                      ``c_1, k_1, c_2, k_2, k_p`` as ``p_hat / p_model - 1``
====  ==============  ======================================================  ==================

The parameter rows start after the action rows, so where depends on the action type:
:func:`obs_params` gives their slice; :data:`OBS_PARAM_NAMES` their order.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "OBS_SLUGS", "OBS_X", "OBS_F_T", "OBS_P", "OBS_SIN2", "OBS_COS2", "OBS_SIN4", "OBS_COS4", "OBS_F2",
    "OBS_ACTION", "OBS_PARAM_NAMES", "OBS_BOUND", "SLUG_SCALE", "X_SCALE", "F2_SCALE", "OBSERVERS",
    "action_size", "param_rows", "obs_params", "obs_dim",
]

OBS_SLUGS = slice(0, 4)
OBS_X, OBS_F_T, OBS_P = 4, 5, 6
OBS_SIN2, OBS_COS2, OBS_SIN4, OBS_COS4 = 7, 8, 9, 10
OBS_F2 = 11
OBS_ACTION = 12
#: The joint observer's parameter rows, in this order (that of the joint EKF's state).
OBS_PARAM_NAMES = ("c_1", "k_1", "c_2", "k_2", "k_p")
#: The env's observers (``EnvConfig.observer``).
OBSERVERS = ("states", "joint")
#: Observations are clipped to [-OBS_BOUND, OBS_BOUND].
OBS_BOUND = 100.0
#: Scales of the slug-state estimate: m, m/s, m, m/s.
SLUG_SCALE = np.array([1e-3, 0.1, 1e-3, 0.1])
#: Scale of the engine displacement, m.
X_SCALE = 1e-4
#: Scale of the engine-order frequency, Hz.
F2_SCALE = 100.0


def action_size(action_type: str) -> int:
    """Rows of the previous action: 2 for the cycle type (duty, phase), else 1."""
    return 2 if action_type == "cycle" else 1


def param_rows(observer: str) -> int:
    """Rows of parameter estimates: 5 for the joint observer, 0 for the states observer."""
    if observer not in OBSERVERS:
        raise ValueError(f"observer: got {observer!r}, expected one of {OBSERVERS}")
    return len(OBS_PARAM_NAMES) if observer == "joint" else 0


def obs_params(action_type: str) -> slice:
    """The joint observer's parameter rows (:data:`OBS_PARAM_NAMES` order), after the action rows."""
    start = OBS_ACTION + action_size(action_type)
    return slice(start, start + len(OBS_PARAM_NAMES))


def obs_dim(action_type: str, observer: str = "states") -> int:
    """Length of the observation of ``action_type``'s env with ``observer``."""
    return OBS_ACTION + action_size(action_type) + param_rows(observer)
