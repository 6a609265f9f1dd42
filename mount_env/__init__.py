"""mount-env: identification, simulation and control of a hydraulic engine mount.

Layers, each importing only those above it in this list:

1. :mod:`mount_env.params` (validated parameters from YAML), :mod:`mount_env.errors`
2. :mod:`mount_env.model` (paper Eqs. 1-9), :mod:`mount_env.actuator` (pneumatic actuator),
   :mod:`mount_env.excitation` (engine and rig signals)
3. :mod:`mount_env.plant` (mount + actuator + nonlinear aspects in time)
4. :mod:`mount_env.records` (rig records on disk), :mod:`mount_env.rig` (virtual test rig)
5. :mod:`mount_env.cli` (the ``mount-env`` command)
"""

from .errors import ConfigError, MountEnvError, RecordError
from .params import ActuatorParams, MountParams, NonlinearParams

__version__ = "0.1.0"

__all__ = [
    "ActuatorParams",
    "ConfigError",
    "MountEnvError",
    "MountParams",
    "NonlinearParams",
    "RecordError",
    "__version__",
]
