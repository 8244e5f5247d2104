"""Output files written atomically, and checked before the work that produces them.

Every output of the package (certificate JSON, ``.npz`` exports, sweep tables, walk summaries,
recordings, the certificate cache) is written to a temporary file next to its target and renamed over
the target once complete (:func:`atomic_open`, :func:`atomic_write_text`, :class:`PendingFile`), so a
reader never sees a half-written file: a failure or an interrupt (``KeyboardInterrupt`` included)
removes the temporary file and leaves the target as it was.  A new output *directory* is filled under
a temporary name and renamed into place when complete (:func:`atomic_directory`).

:func:`check_output_file` and :func:`check_output_directory` tell, before any work starts, whether an
output can be written there (not a directory where a file is expected, the directory exists, a file
can be created in it), raising :class:`OutputPathError` with a one-line reason otherwise.

**Nothing is replaced that is not an output file.**  An existing special file (``/dev/stdout``,
``/dev/null``, a FIFO, a device) is written *in place*, never replaced: a rename over it would replace
the device node or the pipe itself.  :func:`atomic_open` writes it directly (a reader of a pipe sees
the output as it is written); a :class:`PendingFile` (a writer that needs a path) fills a temporary
file in the system's temporary directory and copies it into the special file when committed.

**Symbolic links are followed**, as the shell's ``>`` does: the file a link points to (through any
chain of links) is the output.  When that file is a regular file, it is replaced atomically and the
link is kept; when it is a special file it is written in place (above); when it is a directory the
output is refused; when the link dangles, the file it names is created (its directory must exist).

A write that fails once the work is done (a full disk, ``/dev/full``) raises :class:`OutputWriteError`,
whose message names the path.

:func:`locked_directory` holds an exclusive lock on an output directory for a run that fills it over
time (a campaign appending rows): a second run into the same directory is refused at once
(:class:`OutputBusyError`) instead of mixing its files with the first one's.

Bottom layer: imports nothing of the package but the error root.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from humanoid_srf.errors import HumanoidSRFError, PathError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: output directories are not locked
    fcntl = None  # type: ignore[assignment]

#: Suffix of the temporary files and directories (``.<name>.<random>.partial``).
PARTIAL_SUFFIX = ".partial"
#: The lock file of a directory held by :func:`locked_directory` (it holds the holder's process id).
LOCK_NAME = ".lock"


class OutputPathError(PathError, ValueError):
    """An output path that cannot be written; the message says why (and names the path)."""


class OutputBusyError(OutputPathError):
    """An output directory locked by another running process (:func:`locked_directory`)."""


class OutputWriteError(HumanoidSRFError, OSError):
    """Writing an output failed (a full disk, a device that refuses the bytes); the message names the
    path and the reason."""

    def __init__(self, path: str | Path, error: OSError) -> None:
        reason = error.strerror or str(error)
        super().__init__(f"cannot write {str(path)!r}: {reason}")
        self.path = Path(path)
        self.errno = error.errno


def _write_error(path: str | Path, error: OSError, *ours: str | Path) -> OSError:
    """``error`` as an :class:`OutputWriteError` naming ``path`` when it comes from writing ``path``
    (or one of ``ours``, its temporary file): no file name, or one of these.  A closed pipe stays a
    ``BrokenPipeError`` (the reader went away: the command stops quietly)."""
    if isinstance(error, OutputWriteError | BrokenPipeError):
        return error
    name = error.filename
    if name is not None and str(name) not in {str(path), *map(str, ours)} and PARTIAL_SUFFIX not in str(name):
        return error
    return OutputWriteError(path, error)


def _target(path: str | Path) -> Path:
    """The file actually written for ``path``: the target of a symbolic link, else ``path``."""
    path = Path(path)
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _is_special(path: Path) -> bool:
    """An existing file that is neither a regular file nor a directory (device, pipe, socket)."""
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def _directory_of(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


def _probe(directory: Path, shown: str | Path) -> None:
    """Create and remove a temporary file in ``directory``: the test that an output can be written."""
    try:
        fd, name = tempfile.mkstemp(dir=directory, prefix=".write-test.", suffix=PARTIAL_SUFFIX)
    except OSError as error:
        reason = error.strerror or str(error)
        raise OutputPathError(shown, f"cannot write in directory {str(directory)!r}: {reason}") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(name)


def check_output_file(path: str | Path) -> None:
    """Raise :class:`OutputPathError` unless a file can be written at ``path`` (atomically, or directly
    for an existing special file such as ``/dev/stdout``)."""
    shown = str(path)
    target = _target(path)
    if target.is_dir():
        raise OutputPathError(path, f"{shown!r} is a directory, not a file")
    if _is_special(target):
        if not os.access(target, os.W_OK):
            raise OutputPathError(path, f"{shown!r} is a special file that cannot be written")
        return
    directory = _directory_of(target)
    if not directory.exists():
        raise OutputPathError(path, f"directory {str(directory)!r} does not exist")
    if not directory.is_dir():
        raise OutputPathError(path, f"{str(directory)!r} is not a directory")
    if target.exists() and not os.access(target, os.W_OK):
        raise OutputPathError(path, f"{shown!r} is read-only")
    _probe(directory, path)


def check_output_directory(path: str | Path) -> None:
    """Raise :class:`OutputPathError` unless files can be written in the directory ``path`` (an
    existing directory, or one that can be created: its nearest existing ancestor is writable)."""
    shown = str(path)
    directory = _target(path)
    if directory.exists():
        if not directory.is_dir():
            raise OutputPathError(path, f"{shown!r} exists and is not a directory")
        _probe(directory, path)
        return
    ancestor = directory.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise OutputPathError(path, f"cannot create {shown!r}: {str(ancestor)!r} is not a directory")
    _probe(ancestor, path)


def _umask() -> int:
    """The process umask (read by setting it and putting it back)."""
    umask = os.umask(0)
    os.umask(umask)
    return umask


def _new_file_mode(target: Path) -> int:
    """Permissions for the renamed file: those of the file it replaces, else ``0o666`` minus the umask."""
    with contextlib.suppress(OSError):
        return stat.S_IMODE(target.stat().st_mode)
    return 0o666 & ~_umask()


class PendingFile:
    """A temporary file for a writer that needs a *path* (a Rerun recording), committed to ``target``.

    :meth:`commit` renames it over the target (a regular file, or none yet) or copies it into the
    target when that is a special file (a FIFO, ``/dev/null``: the module docstring), then the
    temporary file is gone; :meth:`discard` removes it (a no-op once committed).  The temporary file
    lies next to the target, or in the system's temporary directory for a special target (``/dev`` is
    no place for it).  Used as a context manager it commits on a normal exit and discards on an
    exception.

    Raises (:meth:`commit`):
        OutputWriteError: the target could not be written (the message names it).
    """

    def __init__(self, target: str | Path) -> None:
        self.target = Path(target)
        real = _target(self.target)
        suffix = "".join(real.suffixes[-1:])
        directory = None if _is_special(real) else _directory_of(real)
        try:
            fd, name = tempfile.mkstemp(
                dir=directory, prefix=f".{real.name}.", suffix=f"{PARTIAL_SUFFIX}{suffix}"
            )
        except OSError as error:
            raise _write_error(self.target, error, real) from None
        os.close(fd)
        self._real = real
        self.path = Path(name)
        self.committed = False

    def commit(self) -> Path:
        """Put the temporary file's content at the target (module docstring); returns the target."""
        if self.committed:
            return self.target
        try:
            if _is_special(self._real):
                with open(self.path, "rb") as source, open(self._real, "wb") as sink:
                    shutil.copyfileobj(source, sink)
                os.unlink(self.path)
            else:
                os.chmod(self.path, _new_file_mode(self._real))
                os.replace(self.path, self._real)
        except OSError as error:
            raise _write_error(self.target, error, self._real, self.path) from None
        self.committed = True
        return self.target

    def discard(self) -> None:
        """Remove the temporary file unless it was committed."""
        if not self.committed:
            with contextlib.suppress(OSError):
                os.unlink(self.path)

    def __enter__(self) -> PendingFile:
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w", **kwargs: Any) -> Iterator[IO[Any]]:
    """``open(path, mode)`` (``"w"`` or ``"wb"``) that writes a temporary file and renames it over
    ``path`` when the block ends normally; on an exception the temporary file is removed and ``path``
    is untouched.  An existing special file (``/dev/stdout``, a FIFO) is written directly; a symbolic
    link is followed (module docstring).

    Raises:
        OutputWriteError: writing failed (a full disk); the message names ``path``.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open writes with mode 'w' or 'wb', got {mode!r}")
    if "b" not in mode:
        kwargs.setdefault("encoding", "utf-8")
    target = _target(path)
    try:
        if _is_special(target):
            with open(target, mode, **kwargs) as fh:
                yield fh
            return
        with PendingFile(path) as pending, open(pending.path, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
    except OSError as error:
        raise _write_error(path, error, target) from None


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_open`)."""
    with atomic_open(path, "w") as fh:
        fh.write(text)


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_open`)."""
    with atomic_open(path, "wb") as fh:
        fh.write(data)


@contextlib.contextmanager
def atomic_directory(path: str | Path) -> Iterator[Path]:
    """The directory to write the files of ``path`` into.

    A directory that does not exist yet is filled under a temporary name next to it and renamed into
    place when the block ends normally (on an exception it is removed: no half-filled directory is
    left).  An existing directory is written in place; write each file with :func:`atomic_open`.
    """
    directory = _target(path)
    if directory.is_dir():
        yield directory
        return
    directory.parent.mkdir(parents=True, exist_ok=True)
    prefix = f".{directory.name}."
    staging = Path(tempfile.mkdtemp(dir=directory.parent, prefix=prefix, suffix=PARTIAL_SUFFIX))
    try:
        yield staging
        os.chmod(staging, 0o777 & ~_umask())
        os.rename(staging, directory)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def _lock_holder(path: Path) -> str:
    """``" (process 1234)"``: who holds the lock file ``path``, as it says ("" when unreadable)."""
    try:
        holder = path.read_text(encoding="ascii", errors="replace").strip()
    except OSError:
        return ""
    return f" (process {holder})" if holder.isdigit() else ""


def _take_lock(directory: Path) -> int:
    """The open lock file of ``directory``, exclusively locked (``flock``: the kernel releases it when
    the process ends, however it ends); :class:`OutputBusyError` when another process holds it."""
    path = directory / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o666 & ~_umask())
    except OSError as error:
        raise OutputPathError(directory, f"cannot lock {str(path)!r}: {error.strerror or error}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise OutputBusyError(
            directory,
            f"{str(directory)!r} is in use by another run{_lock_holder(path)}: wait for it to end, "
            "or choose another directory",
        ) from None
    os.ftruncate(fd, 0)
    os.write(fd, f"{os.getpid()}\n".encode())
    return fd


@contextlib.contextmanager
def locked_directory(path: str | Path) -> Iterator[Path]:
    """Hold an exclusive lock on the output directory ``path`` (created when missing) while the block
    runs: a second process asking for it meanwhile gets :class:`OutputBusyError` at once, naming the
    holder's process id.  The lock is the file :data:`LOCK_NAME` in the directory (left there; the
    lock itself dies with the process).  A directory this call created and the block left empty is
    removed again.  Without ``fcntl`` (not POSIX) the directory is not locked.
    """
    directory = _target(path)
    created = not directory.exists()
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputPathError(path, f"cannot create {str(path)!r}: {error.strerror or error}") from None
    fd = _take_lock(directory) if fcntl is not None else None
    try:
        yield directory
    finally:
        with contextlib.suppress(OSError):  # the directory may be gone already
            if created and {p.name for p in directory.iterdir()} <= {LOCK_NAME}:
                os.unlink(directory / LOCK_NAME)
                os.rmdir(directory)
        if fd is not None:
            os.close(fd)


__all__ = [
    "LOCK_NAME",
    "PARTIAL_SUFFIX",
    "OutputBusyError",
    "OutputPathError",
    "OutputWriteError",
    "PendingFile",
    "atomic_directory",
    "atomic_open",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_output_directory",
    "check_output_file",
    "locked_directory",
]
