"""Connecting to a Ray cluster: a session that gives up in time, for the benchmark and the training study.

``ray.init(address=...)`` has no timeout: against an address that does not answer it retries
for minutes. :func:`ray_session` first probes the address (a closed port is refused at once),
then connects in a child process killed after :data:`RAY_CONNECT_TIMEOUT`, and only then in
this one; ``"local"`` starts a Ray instance here. Every refusal is one ConfigError line naming
``--ray`` and the address.
"""

from __future__ import annotations

import contextlib
import re
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator

from mount_env.errors import ConfigError

__all__ = ["RAY_CONNECT_TIMEOUT", "ray_session"]

#: seconds a Ray address has to answer before ``--ray`` gives up
RAY_CONNECT_TIMEOUT = 30.0


@contextlib.contextmanager
def ray_session(address: str | None, say: Callable[[str], None]) -> Iterator[None]:
    """Ray connected for the block (``None``: nothing); shut down after if it was started here."""
    if address is None:
        yield
        return
    if not address.strip():
        raise ConfigError(f"--ray: got {address!r}, expected 'local', host:port or ray://host:port")
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray: Ray is not installed; pip install -e '.[ray]'") from None
    started = not ray.is_initialized()
    if started:
        kw = {"include_dashboard": False, "log_to_driver": False}
        if address == "local":
            ray.init(**kw)
        else:
            _check_ray_reachable(address)
            ray.init(address=address, **kw)
    say(f"Ray: {int(ray.cluster_resources().get('CPU', 0))} CPUs")
    try:
        yield
    finally:
        if started:
            ray.shutdown()


#: what the child process of :func:`_check_ray_reachable` runs, the address its one argument
_RAY_PROBE = ("import sys, ray\n"
              "ray.init(address=sys.argv[1], include_dashboard=False, log_to_driver=False, logging_level='ERROR')\n"
              "ray.shutdown()\n")


def _host_port(address: str) -> tuple[str, int] | None:
    """``(host, port)`` of ``host:port`` or ``ray://host:port`` (brackets around IPv6), else None."""
    m = re.fullmatch(r"(?:ray://)?\[?([^\[\]/]+?)\]?:(\d{1,5})", address.strip())
    return (m.group(1), int(m.group(2))) if m else None


def _check_ray_reachable(address: str) -> None:
    """Refuse, within :data:`RAY_CONNECT_TIMEOUT` in all, a Ray address that does not answer.

    ``ray.init`` has no timeout (it retries a silent address for minutes), so: the address's
    port is probed first (a closed one is refused at once), then a child process connects with
    ``ray.init`` and is killed when the time is up; only then does this process connect.
    """
    deadline = time.monotonic() + RAY_CONNECT_TIMEOUT
    where = _host_port(address)
    if where is not None and not 0 < where[1] < 65536:
        raise ConfigError(f"--ray: got {address!r}, port {where[1]}; expected host:port with a port from 1 to 65535")
    if where is not None:
        try:
            socket.create_connection(where, timeout=RAY_CONNECT_TIMEOUT).close()
        except OSError as exc:
            raise ConfigError(f"--ray: no Ray cluster at {address!r} ({exc.strerror or exc})") from None
    try:
        probe = subprocess.run([sys.executable, "-c", _RAY_PROBE, address], capture_output=True, text=True,
                               timeout=max(deadline - time.monotonic(), 0.1), check=False)
    except subprocess.TimeoutExpired:
        raise ConfigError(f"--ray: no Ray cluster answered at {address!r} within {RAY_CONNECT_TIMEOUT:g} s") from None
    if probe.returncode != 0:
        last = [ln.strip() for ln in probe.stderr.splitlines() if ln.strip()]
        why = last[-1][:300] if last else f"exit status {probe.returncode}"
        raise ConfigError(f"--ray: cannot connect to a Ray cluster at {address!r} ({why})")


