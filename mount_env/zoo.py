"""RL Zoo's scripts with this package's environment ids registered.

``python -m rl_zoo3.train`` and ``rl_zoo3.enjoy`` take ``--gym-packages mount_env``, which
imports the package (and so registers the ids) before the script looks them up. Other scripts
have no such option: ``rl_zoo3.record_video`` looks the id up in Gymnasium's registry
(``gym.envs.registry[id]``, then ``gym.spec(id)``) in a process that never imported
``mount_env``, and fails on ``KeyError: 'mount_env/HydroMount-v0'``; the module-prefixed id
``mount_env:...`` does not help there, since a registry lookup imports nothing. This module
imports the package and runs the script as ``python -m rl_zoo3.SCRIPT`` would::

    python -m mount_env.zoo record_video --algo ppo --env mount_env/HydroMount-v0 -f logs -n 1000

Every argument after the script's name goes to the script unchanged.
"""

from __future__ import annotations

import importlib.util
import runpy
import sys
from collections.abc import Sequence

import mount_env  # noqa: F401 - registers the ids (running this module imports the package anyway)

__all__ = ["SCRIPTS", "main"]

#: the RL Zoo scripts (modules of rl_zoo3 run as ``__main__``) this runner starts
SCRIPTS = ("record_video", "record_training", "enjoy", "train")

USAGE = (
    "usage: python -m mount_env.zoo SCRIPT [ARGS ...]\n"
    f"runs rl_zoo3.SCRIPT with the mount_env ids registered; SCRIPT: {', '.join(SCRIPTS)}"
)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``rl_zoo3.<argv[0]>`` as ``__main__`` with ``argv[1:]`` as its arguments.

    Returns:
        0 after the script returns, 2 (with one line on stderr) for a missing or unknown script
        name or a missing rl_zoo3. The script's own exit status (``SystemExit``) passes through.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ("-h", "--help"):
        print(USAGE, file=sys.stdout if args else sys.stderr)
        return 0 if args else 2
    script = args[0]
    if script not in SCRIPTS:
        print(f"mount_env.zoo: error: script {script!r} unknown; expected one of {', '.join(SCRIPTS)}",
              file=sys.stderr)
        return 2
    if importlib.util.find_spec("rl_zoo3") is None:
        print("mount_env.zoo: error: RL Zoo is not installed: pip install 'mount-env[zoo]'", file=sys.stderr)
        return 2
    module = f"rl_zoo3.{script}"
    saved = sys.argv
    sys.argv = [module, *args[1:]]
    try:
        runpy.run_module(module, run_name="__main__", alter_sys=True)
    finally:
        sys.argv = saved
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
