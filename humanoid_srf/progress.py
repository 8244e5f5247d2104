"""Progress of long work on stderr: a bar with rate and ETA on a terminal, plain lines elsewhere.

:class:`Progress` is the one reporter the long commands use (``sweep``, ``pushes``, ``campaign``,
``walk``, ``verify``).  It counts units of work (transitions, cases, simulated seconds) towards a total
and shows them:

* on a terminal (the stream's ``isatty()``): a ``tqdm`` bar with the count, the rate and the ETA,
  redrawn in place; :meth:`Progress.note` prints a message above it;
* elsewhere (a pipe, a file, a CI log): no bar and no control characters, but a plain line with the
  same count, rate and ETA at most every :data:`PLAIN_PERIOD` seconds, and one when the work ends;
  notes are printed as lines;
* ``quiet``: nothing at all (the command's report and its errors still print).

Bottom layer: imports nothing of the package.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from typing import Any, TextIO

#: Seconds between two plain progress lines (when the stream is not a terminal).
PLAIN_PERIOD = 10.0
#: The size of a terminal that reports none (tqdm draws nothing on a terminal of 0 columns or rows).
FALLBACK_SIZE = {"ncols": 100, "nrows": 24}
#: Indentation of every line the reporter prints (the commands' progress lines are indented).
INDENT = "  "


def format_duration(seconds: float) -> str:
    """``"1:02:03"``, ``"2:03"`` or ``"?"`` for an unknown duration (the ETA before any progress)."""
    if not math.isfinite(seconds) or seconds < 0.0:
        return "?"
    total = round(seconds)
    hours, rest = divmod(total, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def _is_terminal(stream: TextIO) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty and isatty())
    except ValueError:  # a closed stream
        return False


def _terminal_width(stream: TextIO) -> int:
    """The columns of the terminal ``stream`` writes to (0 when it reports none)."""
    try:
        return os.get_terminal_size(stream.fileno()).columns
    except (AttributeError, OSError, ValueError):
        return 0


class Progress:
    """A count of ``unit`` towards ``total``, shown on ``stream`` (default ``sys.stderr``).

    Use it as a context manager (the bar or the last line is closed at the end, also on an exception)
    and call :meth:`update` (``n`` more units) or :meth:`advance_to` (the count reached).  ``total``
    may be 0 or None when it is not known (no percentage, no ETA).  ``terminal`` forces the bar
    (True) or the plain lines (False); by default it is the stream's ``isatty()``.
    """

    def __init__(
        self,
        total: float | None,
        description: str,
        unit: str = "it",
        *,
        quiet: bool = False,
        stream: TextIO | None = None,
        terminal: bool | None = None,
        period: float = PLAIN_PERIOD,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.total = total or None
        self.description = description
        self.unit = unit
        self.quiet = quiet
        self.count: float = 0
        self._stream = stream
        self._period = period
        self._clock = clock
        self._start = clock()
        self._last_line = self._start
        self._closed = False
        use_bar = _is_terminal(self.stream) if terminal is None else terminal
        self._bar = None if quiet or not use_bar else self._make_bar()

    @property
    def stream(self) -> TextIO:
        """Where the reporter writes (``sys.stderr`` looked up when it writes, as pytest replaces it)."""
        return self._stream if self._stream is not None else sys.stderr

    @property
    def is_bar(self) -> bool:
        """True when a terminal bar is drawn (not quiet, the stream a terminal)."""
        return self._bar is not None

    def _make_bar(self) -> Any:
        from tqdm import tqdm  # only when a terminal shows it

        count = "{n:.1f}/{total:.1f}" if isinstance(self.total, float) else "{n_fmt}/{total_fmt}"
        # A terminal that reports no size (a pseudo-terminal without one) gets a fixed one.
        width = {"dynamic_ncols": True} if _terminal_width(self.stream) else FALLBACK_SIZE
        return tqdm(
            total=self.total,
            desc=f"{INDENT}{self.description}",
            unit=self.unit,
            file=self.stream,
            leave=True,
            **width,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| " + count + " {unit} [{elapsed}<{remaining}, "
            "{rate_fmt}]",
        )

    # ----------------------------------------------------------------------------------------- counting

    def update(self, n: float = 1) -> None:
        """``n`` more units done."""
        self.advance_to(self.count + n)

    def advance_to(self, count: float) -> None:
        """The count reached (a walk's simulated seconds); never moves back."""
        if count <= self.count or self._closed:
            return
        step, self.count = count - self.count, count
        if self._bar is not None:
            self._bar.update(step)
        elif not self.quiet and self._clock() - self._last_line >= self._period:
            self._plain_line()

    def rate(self) -> float:
        """Units per second of wall time since the reporter was made (0 before any)."""
        elapsed = self._clock() - self._start
        return self.count / elapsed if elapsed > 0.0 else 0.0

    def eta(self) -> float:
        """Seconds left at the rate so far (``inf`` without a total or a rate)."""
        rate = self.rate()
        if self.total is None or rate <= 0.0:
            return math.inf
        return max(self.total - self.count, 0.0) / rate

    def _count_text(self) -> str:
        return f"{self.count:g}" if float(self.count).is_integer() else f"{self.count:.1f}"

    def status(self) -> str:
        """``"walk: 4.0/20 s (20 %), 5.88 s/s, ETA 0:03"``: what a plain line says."""
        count = self._count_text()
        done = f"{count}/{self.total:g} {self.unit}" if self.total else f"{count} {self.unit}"
        percent = f" ({100.0 * self.count / self.total:.0f} %)" if self.total else ""
        return (
            f"{self.description}: {done}{percent}, {self.rate():.3g} {self.unit}/s, "
            f"ETA {format_duration(self.eta())}"
        )

    def _plain_line(self) -> None:
        self._last_line = self._clock()
        print(f"{INDENT}{self.status()}", file=self.stream, flush=True)

    # ------------------------------------------------------------------------------------------ messages

    def note(self, message: str, *, indent: bool = True) -> None:
        """Print ``message`` as one line, indented unless ``indent`` is False (above the bar on a
        terminal); nothing when quiet."""
        if self.quiet:
            return
        line = f"{INDENT}{message}" if indent else message
        if self._bar is not None:
            self._bar.write(line, file=self.stream)
        else:
            print(line, file=self.stream, flush=True)

    def close(self) -> None:
        """End the bar (left on screen), or print the last plain line when work was counted."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif not self.quiet and self.count > 0:
            elapsed = self._clock() - self._start
            print(
                f"{INDENT}{self.description}: {self._count_text()} {self.unit} in {format_duration(elapsed)} "
                f"({self.rate():.3g} {self.unit}/s)",
                file=self.stream,
                flush=True,
            )

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


__all__ = ["FALLBACK_SIZE", "INDENT", "PLAIN_PERIOD", "Progress", "format_duration"]
