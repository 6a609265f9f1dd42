"""Writing output files safely: a file appears whole, or not at all.

Every file the package writes (records, parameter files, figures) goes through
:func:`atomic_path`: written to a temporary file in the target folder, then renamed into
place, so an error or an interrupt never leaves a half-written file under the final name.
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import os
import stat
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path

from .errors import ConfigError, MountEnvError

__all__ = [
    "atomic_path", "write_text_atomic", "default_file_mode", "read_text", "check_writable", "check_distinct",
    "file_identity", "refuse_unwritable", "check_regular",
    "outputs_together",
]


def default_file_mode() -> int:
    """The mode a plain ``open(..., "w")`` would give a new file (0o666 less the umask).

    ``tempfile.mkstemp`` creates files 0o600; files renamed into place get this instead.
    """
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


#: The open :func:`outputs_together` block, if any: the files written in it wait there, as
#: (temporary, final) pairs, until the block ends; a folder made for one is (folder, folder).
_STAGE: contextvars.ContextVar[list[tuple[Path, Path]] | None] = contextvars.ContextVar("_STAGE", default=None)


def _refuse_special(p: Path, shown: str | os.PathLike) -> None:
    """Refuse ``p`` (named ``shown``) if it is a device, pipe or socket: a rename would put a
    file where the device was."""
    if p.exists() and not p.is_file() and not p.is_dir():
        raise OSError(22, "cannot write (a device, pipe or socket, expected a regular file)", str(shown))


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    On an exception the temporary file is removed and ``path`` is left as it was. Inside an
    :func:`outputs_together` block the rename waits for the block's end.
    """
    p = Path(path)
    if p.is_symlink():  # write through the link, as open() would: replacing it would cut the link
        p = p.resolve()
    _refuse_special(p, path)
    missing = [d for d in (p.parent, *p.parent.parents) if not d.exists()]
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        stage = _STAGE.get()
        if stage is not None:  # folders made for a staged output go again if the block fails
            stage.extend((d, d) for d in missing)
        fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    except OSError as exc:  # name the file the user asked for, not the temporary one
        raise OSError(exc.errno, f"cannot write ({exc.strerror})", str(p)) from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, default_file_mode())
        if stage is None:
            os.replace(tmp, p)
        else:
            stage.append((Path(tmp), p))
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write text to ``path`` atomically (see :func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def check_regular(path: str | os.PathLike, error: type[MountEnvError]) -> None:
    """Refuse (``error`` naming it) a path that exists but is no regular file: reading a named
    pipe waits for a writer that never comes, a device may never end."""
    try:
        st = os.stat(path)
    except OSError:
        return  # missing or unreadable: the read names it
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "a named pipe" if stat.S_ISFIFO(st.st_mode) else \
            "a device or socket"
        raise error(f"{path}: {kind}, expected a regular file")


def read_text(path: str | os.PathLike, error: type[MountEnvError]) -> str:
    """Read a UTF-8 text file; a missing or unreadable file, or one that is no regular file,
    raises ``error`` naming it."""
    p = Path(path)
    check_regular(p, error)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{p}: file not found") from None
    except UnicodeDecodeError as exc:
        raise error(f"{p}: not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start:,}); "
                    "expected a UTF-8 text file") from None
    except OSError as exc:
        raise error(f"{p}: cannot read file ({exc.strerror or exc})") from None


def file_identity(path: str | os.PathLike) -> tuple[int, int] | None:
    """The file a path names (device and inode, through links), or None if there is none."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def check_distinct(inputs: dict[str, object], outputs: dict[str, object], folders: Iterable[str] = ()) -> None:
    """Refuse an output that would overwrite one of the command's inputs: the same file by any
    spelling of its path, through a symbolic link or as a hard link of it; and two outputs
    at one path, or one inside an output that is a file (every output not named in
    ``folders``). ``inputs``/``outputs`` map an option name to a path or None.

    Raises:
        OSError: naming both options.
    """
    seen = {}
    for name, path in inputs.items():
        key = None if path is None else file_identity(os.fspath(path))
        if key is not None:
            seen.setdefault(key, name)
    written: dict[Path, str] = {}
    for name, path in outputs.items():
        if path is None:
            continue
        key = file_identity(os.fspath(path))
        if key is not None and key in seen:
            raise OSError(17, f"refused: {name} is the input {seen[key]} (it would be overwritten)", str(path))
        try:
            where = Path(os.fspath(path)).resolve()
        except (RuntimeError, OSError):  # Python < 3.13 raises RuntimeError on a loop
            raise OSError(40, f"refused: {name} is a symbolic link that leads back to itself", str(path)) from None
        if where in written:
            raise OSError(17, f"refused: {name} is also {written[where]} (one path for two outputs)", str(path))
        for other, other_name in written.items():  # a file output can hold no other output inside it
            for inner, outer, outer_name in ((where, other, other_name), (other, where, name)):
                if outer_name not in folders and outer in inner.parents:
                    raise OSError(17, f"refused: {outer_name} is a file and another output lies inside it",
                                  str(outer))
        written[where] = name


def check_writable(path: str | os.PathLike, folder: bool = False) -> None:
    """Refuse, before any work, an output path that cannot be written: a file target that is
    a folder, a folder target that is a file, or no writable folder to create it in.

    Raises:
        OSError: naming ``path``.
    """
    p = Path(path)
    if p.is_symlink():  # written through (atomic_path follows it): the link's target is what must take it
        try:
            target = p.resolve()
        except (RuntimeError, OSError):  # Python < 3.13 raises RuntimeError on a loop
            raise OSError(40, "cannot write (a symbolic link that leads back to itself)", str(p)) from None
        try:
            check_writable(target, folder)
        except OSError as exc:
            raise OSError(exc.errno, f"{exc.strerror}: through its symbolic link to {target}", str(p)) from None
        return
    if not folder and p.is_dir():
        raise OSError(21, "cannot write (a folder, expected a file)", str(p))
    if not folder:
        _refuse_special(p, p)
    if not folder and os.fspath(path).endswith(("/", os.sep)):  # Path("x.png/") would drop the slash
        raise OSError(21, "cannot write (it ends in a separator: a folder's name, expected a file's)", str(path))
    if folder and p.exists() and not p.is_dir():
        raise OSError(20, "cannot write (a file, expected a folder)", str(p))
    probe = p if p.is_dir() else p.parent
    while not probe.exists():
        if probe.is_symlink():  # a link to nothing: the folder cannot be made where the link is
            raise OSError(2, f"cannot write ({probe} is a symbolic link to {os.readlink(probe)}, which does not "
                          "exist)", str(p))
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK) or not _takes_files(probe):
        raise OSError(13, "cannot write (no writable folder)", str(p))


def _takes_files(folder: Path) -> bool:
    """Whether a file can be created in ``folder``, tried: ``os.access`` says yes to root on
    ``/proc`` and on read-only mounts. An unnamed file (``O_TMPFILE``) leaves no trace, not
    even the folder's mtime; where the file system has none (``/proc``, ``/sys``, some network
    file systems) a named one is made and removed."""
    flag = getattr(os, "O_TMPFILE", 0)
    if flag:
        try:
            os.close(os.open(folder, flag | os.O_WRONLY, 0o600))
            return True
        except OSError as exc:
            if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOSPC, errno.EDQUOT):
                return False
    try:
        fd, name = tempfile.mkstemp(prefix=".mount-env-probe-", dir=folder)
    except OSError:
        return False
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(name)
    return True


def refuse_unwritable(option: str, path: str | os.PathLike | None, folder: bool = False) -> None:
    """:func:`check_writable` as a ConfigError naming the command's ``option`` (nothing for
    ``None``: an output not asked for)."""
    if path is None:
        return
    try:
        check_writable(path, folder)
    except OSError as exc:
        raise ConfigError(f"{option}: {exc.filename}: {exc.strerror}") from None


class _Kept:
    def __init__(self) -> None:
        self.paths: list[Path] = []

    def __call__(self, *paths: str | os.PathLike) -> None:
        self.paths.extend(Path(q) for q in paths)


@contextlib.contextmanager
def outputs_together() -> Iterator[_Kept]:
    """A command's outputs appear together or not at all, and a failed command changes none.

    Every file written through :func:`atomic_path` inside the block is kept as a temporary
    file beside its target until the block ends: then all are renamed into place; if the block
    fails, all are removed and every earlier file (a previous run's results) stays as it was.
    ``keep(path, ...)`` registers paths to report (``kept.paths``)."""
    kept = _Kept()
    stage: list[tuple[Path, Path]] = []
    token = _STAGE.set(stage)
    try:
        yield kept
        for tmp, final in stage:  # a rename that would fail, refused before the first one is done
            if tmp != final and final.is_dir() and not final.is_symlink():
                raise OSError(21, "cannot write (a folder, expected a file)", str(final))
    except BaseException:
        _discard(stage)
        raise
    finally:
        _STAGE.reset(token)
    for tmp, final in stage:
        if tmp != final:
            os.replace(tmp, final)


def _discard(stage: list[tuple[Path, Path]]) -> None:
    """Remove a failed block's temporary files and the folders it made."""
    for tmp, final in reversed(stage):
        if tmp == final:  # a folder the block made
            with contextlib.suppress(OSError):
                tmp.rmdir()
        else:
            tmp.unlink(missing_ok=True)
