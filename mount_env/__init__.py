"""mount-env: identification, simulation and control of a hydraulic engine mount.

Layers, each importing only those above it in this list:

1. :mod:`mount_env.params` (validated parameters from YAML), :mod:`mount_env.errors`
2. :mod:`mount_env.model` (paper Eqs. 1-9), :mod:`mount_env.actuator` (pneumatic actuator),
   :mod:`mount_env.excitation` (engine and rig signals)
3. :mod:`mount_env.plant` (mount + actuator + nonlinear aspects in time),
   :mod:`mount_env.linear_systems` (python-control systems of the mount and the valve path)
4. :mod:`mount_env.records` (rig records on disk), :mod:`mount_env.rig` (virtual test rig)
5. :mod:`mount_env.scenarios` (engine scenarios), :mod:`mount_env.envs` (Gymnasium
   environments, registered here at import)
6. :mod:`mount_env.cli` (the ``mount-env`` command), :mod:`mount_env.zoo` (RL Zoo's scripts with the ids registered)
"""

from .errors import ConfigError, MountEnvError, RecordError
from .params import ActuatorParams, MountParams, NonlinearParams

__version__ = "0.1.0"


def _register() -> None:
    """Register the environments (Gymnasium 1.x has no plugin auto-registration)."""
    from gymnasium.envs.registration import register, registry

    # No max_episode_steps: an episode lasts its scenario's duration (1 s idle, 3 s run-up, ...),
    # and the env itself returns truncated=True at the scenario's end, whatever the control rate
    # and action type. A registered step limit would be one number for every scenario (it cut a
    # 3 s run-up at 1 s); gym.make(..., max_episode_steps=N) still adds one where wanted.
    specs = {
        "mount_env/HydroMount-v0": "continuous",
        "mount_env/HydroMountOnOff-v0": "onoff",
        "mount_env/HydroMountCycle-v0": "cycle",
    }
    for env_id, action_type in specs.items():
        if env_id in registry:
            continue
        register(
            id=env_id,
            entry_point="mount_env.envs.hydromount:HydroMountEnv",
            vector_entry_point="mount_env.envs.vector:HydroMountVectorEnv",
            max_episode_steps=None,
            kwargs={"action_type": action_type},
        )


_register()

__all__ = [
    "ActuatorParams",
    "ConfigError",
    "MountEnvError",
    "MountParams",
    "NonlinearParams",
    "RecordError",
    "__version__",
]
