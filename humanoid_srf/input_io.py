"""Input files read with a bound: the one reader of the files a user hands the package.

Configurations, command timelines, the Monte Carlo campaign's own files and the certificate cache's
entries are read through :func:`read_bytes` / :func:`read_text` (whole files, at most ``limit``
bytes) or :func:`read_lines` (one line at a time, each at most ``limit`` bytes), so that no input is
read whole whatever its size: a 200 MB file costs its first ``limit + 1`` bytes, then is refused.
Every way a file cannot be read is one :class:`InputFileError` naming the file and the reason:
missing, a directory, unreadable, larger than its limit (named, e.g. ``1 MiB``), not UTF-8 text.

A UTF-8 byte-order mark (what spreadsheet programs and some editors write first) is not text:
:func:`decode_text` drops it.

Bottom layer: imports nothing of the package but the error root.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from humanoid_srf.errors import PathError

#: The UTF-8 byte-order mark.
BOM = b"\xef\xbb\xbf"
#: Bytes read at a time while skipping the rest of a line longer than its limit.
_CHUNK = 1 << 16


class InputFileError(PathError, ValueError):
    """An input file that cannot be read as asked; ``reason`` says why and names the file."""


class InputTooLargeError(InputFileError):
    """An input file larger than the limit it is read with (:func:`read_bytes`)."""


def size_text(limit: int) -> str:
    """``1 MiB``, ``512 KiB``, ``100 bytes``: a limit as the messages name it."""
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if limit >= size and limit % size == 0:
            return f"{limit // size} {unit}"
    return f"{limit} bytes"


def read_bytes(path: str | Path, limit: int) -> bytes:
    """The content of ``path``, at most ``limit`` bytes (a pipe or a device is read like a file).

    Raises:
        InputFileError: ``path`` does not exist, is a directory, or cannot be read.
        InputTooLargeError: it holds more than ``limit`` bytes (only ``limit + 1`` of them are read
            to tell).
    """
    shown = str(path)
    path = Path(path)
    if not path.exists():
        raise InputFileError(path, f"file {shown!r} does not exist")
    if path.is_dir():
        raise InputFileError(path, f"{shown!r} is a directory, not a file")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as error:
        raise InputFileError(path, f"cannot read {shown!r}: {error.strerror or error}") from None
    if len(raw) > limit:
        raise InputTooLargeError(path, f"{shown!r} is larger than {size_text(limit)}, the most read of it")
    return raw


def decode_text(raw: bytes, shown: str | Path) -> str:
    """``raw`` as UTF-8 text without a leading byte-order mark.

    Raises:
        InputFileError: ``raw`` is not UTF-8 (the message gives the first bad byte and its offset).
    """
    body = raw[len(BOM) :] if raw.startswith(BOM) else raw
    try:
        return body.decode("utf-8")
    except UnicodeDecodeError as error:
        offset = error.start + len(raw) - len(body)
        raise InputFileError(
            shown, f"{str(shown)!r} is not UTF-8 text (byte 0x{raw[offset]:02x} at offset {offset})"
        ) from None


def read_text(path: str | Path, limit: int) -> str:
    """:func:`read_bytes` decoded by :func:`decode_text`."""
    return decode_text(read_bytes(path, limit), path)


@dataclass(frozen=True)
class Line:
    """One line of :func:`read_lines`.

    Attributes:
        number: its line number (1 for the first).
        data: its bytes with the end of line, ``None`` when it is longer than the limit.
        ended: it ends with a newline (False: the last line of a file cut short).
    """

    number: int
    data: bytes | None
    ended: bool


def read_lines(path: str | Path, limit: int) -> Iterator[Line]:
    """The lines of ``path`` one at a time, each read to at most ``limit`` bytes (a longer line is
    yielded with ``data=None`` and skipped to its end, never held whole).

    Raises:
        InputFileError: ``path`` is a directory or cannot be read (a missing file has no line).
    """
    shown = str(path)
    path = Path(path)
    if not path.exists():
        return
    if path.is_dir():
        raise InputFileError(path, f"{shown!r} is a directory, not a file")
    try:
        with open(path, "rb") as fh:
            number = 0
            while data := fh.readline(limit + 1):
                number += 1
                if len(data) > limit and not data.endswith(b"\n"):
                    while (rest := fh.readline(_CHUNK)) and not rest.endswith(b"\n"):
                        pass
                    yield Line(number, None, bool(rest))
                else:
                    yield Line(number, data, data.endswith(b"\n"))
    except OSError as error:
        raise InputFileError(path, f"cannot read {shown!r}: {error.strerror or error}") from None


__all__ = [
    "BOM",
    "InputFileError",
    "InputTooLargeError",
    "Line",
    "decode_text",
    "read_bytes",
    "read_lines",
    "read_text",
    "size_text",
]
