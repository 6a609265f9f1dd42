"""Writing output files safely: a file appears whole, or not at all.

Every file the package writes (records, parameter files, figures) goes through
:func:`atomic_path`: written to a temporary file in the target folder, then renamed into
place, so an error or an interrupt never leaves a half-written file under the final name.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from .errors import MountEnvError

__all__ = ["atomic_path", "write_text_atomic", "default_file_mode", "read_text", "check_writable", "outputs_together"]


def default_file_mode() -> int:
    """The mode a plain ``open(..., "w")`` would give a new file (0o666 less the umask).

    ``tempfile.mkstemp`` creates files 0o600; files renamed into place get this instead.
    """
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    On an exception the temporary file is removed and ``path`` is left as it was.
    """
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    except OSError as exc:  # name the file the user asked for, not the temporary one
        raise OSError(exc.errno, f"cannot write ({exc.strerror})", str(p)) from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, default_file_mode())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write text to ``path`` atomically (see :func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def read_text(path: str | os.PathLike, error: type[MountEnvError]) -> str:
    """Read a UTF-8 text file; a missing or unreadable file raises ``error`` naming it."""
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{p}: file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(f"{p}: cannot read file ({exc})") from None


def check_writable(path: str | os.PathLike, folder: bool = False) -> None:
    """Refuse, before any work, an output path that cannot be written: a file target that is
    a folder, a folder target that is a file, or no writable folder to create it in.

    Raises:
        OSError: naming ``path``.
    """
    p = Path(path)
    if not folder and p.is_dir():
        raise OSError(21, "cannot write (a folder, expected a file)", str(p))
    if folder and p.exists() and not p.is_dir():
        raise OSError(20, "cannot write (a file, expected a folder)", str(p))
    probe = p if p.is_dir() else p.parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
        raise OSError(13, "cannot write (no writable folder)", str(p))


class _Kept:
    def __init__(self) -> None:
        self.paths: list[Path] = []

    def __call__(self, *paths: str | os.PathLike) -> None:
        self.paths.extend(Path(q) for q in paths)


@contextlib.contextmanager
def outputs_together() -> Iterator[_Kept]:
    """A command's outputs appear together or not at all: files written inside the block are
    registered with ``keep(path, ...)``; if the block fails, they are removed again (each was
    written whole by :func:`atomic_path`), so a failed command leaves none of them."""
    kept = _Kept()
    try:
        yield kept
    except BaseException:
        for q in kept.paths:
            with contextlib.suppress(OSError):
                q.unlink()
        raise

