"""Exception types raised by mount-env.

Every error a user can cause (a bad file, a bad value, a bad record) is a
:class:`MountEnvError`; the command line turns it into one line on stderr and exit
status 2. Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

__all__ = ["ConfigError", "ConfigTypeError", "MountEnvError", "RecordError"]


class MountEnvError(Exception):
    """Base class of the errors a user's input can cause."""


class ConfigError(MountEnvError, ValueError):
    """A parameter file or mapping is missing, malformed, or holds a bad value.

    The message names the file (or source), the key, the value found and what was
    expected, e.g. ``configs/mount/x.yaml: key 'k_p': got -3.0, expected a positive
    finite number (N/m)``.
    """


class ConfigTypeError(ConfigError, TypeError):
    """A :class:`ConfigError` that is also a ``TypeError``: an input of the wrong type where
    the API mirrored (Gymnasium's) raises ``TypeError``, e.g. the batched env's
    ``options["reset_mask"]`` not a NumPy array of ``dtype=np.bool_``, as ``SyncVectorEnv``
    refuses it. Code catching either ``TypeError`` (as for Gymnasium) or ``ConfigError``
    (as for every other bad input of mount-env) catches it.
    """


class RecordError(MountEnvError, ValueError):
    """A rig record (CSV) cannot be used: missing columns, bad values, bad time axis."""
