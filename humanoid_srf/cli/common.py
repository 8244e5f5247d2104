"""What every ``humanoid-srf`` command shares: exit codes, errors, the configuration arguments,
output paths (checked before the work, written atomically, ``-`` for standard output), interrupts and
progress messages.

Imported by each command module; imports nothing of :mod:`humanoid_srf.cli` itself (no cycle).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from humanoid_srf.atomic_io import (
    OutputPathError,
    PendingFile,
    atomic_write_text,
    check_output_directory,
    check_output_file,
    locked_directory,
)
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.executor import RAY_EXTRA, Engine, EngineError, RayEngine, connect_ray
from humanoid_srf.params import (
    PRESETS,
    TERMINAL_CONSTRAINTS,
    ConfigError,
    LoadedConfig,
    WalkingConfig,
    YawParameters,
    preset,
    read_config,
)
from humanoid_srf.progress import Progress

if TYPE_CHECKING:
    #: The object ``ArgumentParser.add_subparsers`` returns, which each command's ``register`` fills.
    Subparsers = argparse._SubParsersAction[argparse.ArgumentParser]

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2
#: Exit code on Ctrl-C (128 + SIGINT, as a shell reports it).
EXIT_INTERRUPTED = 130
#: Exit code on SIGTERM (128 + SIGTERM).
EXIT_TERMINATED = 143
#: Exit code when standard output is closed early (``humanoid-srf config | head -1``): 128 + SIGPIPE.
EXIT_BROKEN_PIPE = 141
#: The output path meaning standard output.
STDOUT = "-"
#: Why a plot was skipped, and how to get it.
NO_MATPLOTLIB = 'matplotlib is not installed (pip install -e ".[plot]")'
#: The result of one case of a campaign (:func:`counting`).
_Case = TypeVar("_Case")


@dataclass(frozen=True)
class MPCOverride:
    """A command-line option that overrides one ``mpc`` field of the configuration."""

    flag: str
    field: str
    type: Callable[[str], Any]
    help: str
    choices: tuple[str, ...] | None = None

    @property
    def dest(self) -> str:
        """The argparse destination of :attr:`flag` (``--step-duration`` -> ``step_duration``)."""
        return self.flag.removeprefix("--").replace("-", "_")


#: The MPC overrides of :func:`add_config_arguments`, the one table the options, the configuration
#: they change (:func:`overrides_from_arguments`) and ``config --explain`` (:func:`override_flag`) read.
MPC_OVERRIDES = (
    MPCOverride("--horizon", "horizon", int, "override mpc.horizon N [samples]"),
    MPCOverride("--steps", "steps", int, "override mpc.steps m"),
    MPCOverride("--step-duration", "step_duration", float, "override mpc.step_duration t_s [s]"),
    MPCOverride("--sampling", "sampling_time", float, "override mpc.sampling_time T [s]"),
    MPCOverride(
        "--terminal",
        "terminal",
        str,
        "override mpc.terminal: the paper's (13) 'capture_point' or the invariant 'rest'",
        TERMINAL_CONSTRAINTS,
    ),
)


class CommandError(HumanoidSRFError):
    """A failure the command reports with a message and an exit code (no traceback)."""

    def __init__(self, message: str, code: int = EXIT_FAIL) -> None:
        super().__init__(message)
        self.code = code


def progress(message: str) -> None:
    """Print one indented progress line on stderr (flushed: it is interleaved with long runs)."""
    print(f"  {message}", file=sys.stderr, flush=True)


def add_progress_arguments(parser: argparse.ArgumentParser) -> None:
    """``-q/--quiet``: no progress bar and no progress lines (:func:`progress_bar`, :func:`messages`)."""
    parser.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help="no progress on stderr (bar on a terminal, periodic lines otherwise); the report still prints",
    )


def progress_bar(args: argparse.Namespace, total: float | None, description: str, unit: str) -> Progress:
    """The progress reporter of a long command: a bar with rate and ETA when stderr is a terminal,
    plain periodic lines when it is not, nothing with ``--quiet``."""
    return Progress(total, description, unit, quiet=getattr(args, "quiet", False))


def counting(bar: Progress, line: Callable[[int, int, _Case], str]) -> Callable[[int, int, _Case], None]:
    """A campaign's per-case callback ``(done, total, result)``: the case's ``line`` above the bar (a
    plain line without a terminal), then one case more on ``bar``."""

    def report(done: int, total: int, result: _Case) -> None:
        bar.note(line(done, total, result))
        bar.update()

    return report


def messages(args: argparse.Namespace) -> Callable[[str], None]:
    """The progress messages of a command: :func:`progress`, or nothing with ``--quiet``."""
    return (lambda message: None) if getattr(args, "quiet", False) else progress


def add_cache_arguments(parser: argparse.ArgumentParser, scope: str = "") -> None:
    """``--cache-dir D | --no-cache``: the walk gate's certificate cache (:func:`cache_from_arguments`);
    ``scope`` prefixes the help (e.g. ``"--turning: "``)."""
    parser.add_argument(
        "--cache-dir", type=Path, help=f"{scope}certificate cache (default ~/.cache/humanoid_srf)"
    )
    parser.add_argument(
        "--no-cache", action="store_true", help=f"{scope}neither read nor write the cache (always certify)"
    )


def cache_from_arguments(args: argparse.Namespace) -> Path | None:
    """The cache directory of :func:`add_cache_arguments` (None with ``--no-cache``)."""
    from humanoid_srf.walking.gate import default_cache_dir  # the gate loads the walking loop

    return None if args.no_cache else (args.cache_dir or default_cache_dir())


def add_engine_arguments(parser: argparse.ArgumentParser) -> None:
    """``--workers N | --ray auto|ADDRESS``: where the cases run (:func:`engine_from_arguments`)."""
    engine = parser.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=int, help="local processes (default: all cores)")
    engine.add_argument(
        "--ray",
        metavar="auto|ADDRESS",
        help="run the cases on a Ray cluster: 'auto' (RAY_ADDRESS, else the Ray started on this machine, "
        f"e.g. by `ray start --head`) or its head's HOST:PORT (needs the extra: {RAY_EXTRA})",
    )


def engine_from_arguments(args: argparse.Namespace) -> Engine:
    """The engine of ``--workers``/``--ray``, connected (``--ray``) before any work starts.

    Raises:
        ConfigError: ``--workers`` below 1; ``--ray`` empty or malformed, ray not installed, or no
            cluster answering there within seconds (exit 2: see :func:`~humanoid_srf.executor.connect_ray`).
    """
    if args.ray is not None:
        if not args.ray.strip():
            raise ConfigError("--ray", "must be 'auto' or the head's HOST:PORT, got ''")
        engine = RayEngine(args.ray.strip())
        try:
            connect_ray(engine)
        except EngineError as error:
            raise ConfigError("--ray", str(error)) from None
        return engine
    workers = os.cpu_count() or 1 if args.workers is None else args.workers
    if workers < 1:
        raise ConfigError("--workers", f"must be an integer >= 1, got {workers}")
    return workers


def describe_engine(engine: Engine) -> str:
    """``"2 worker(s)"`` or ``"Ray at auto"``, for the progress lines."""
    return str(engine) if isinstance(engine, RayEngine) else f"{engine} worker(s)"


def add_config_arguments(parser: argparse.ArgumentParser, overrides: bool = True) -> None:
    """``--preset NAME | --config FILE`` and the MPC overrides applied on top of it."""
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--preset", choices=sorted(PRESETS), help="built-in parameter set (default: talos)")
    source.add_argument("--config", type=Path, help="TOML configuration (see `humanoid-srf config`)")
    if overrides:
        for option in MPC_OVERRIDES:
            parser.add_argument(option.flag, type=option.type, choices=option.choices, help=option.help)


def loaded_from_arguments(args: argparse.Namespace, default_preset: str = "talos") -> LoadedConfig:
    """The configuration named by ``--config`` or ``--preset`` (else ``default_preset``), before the
    overrides, with where its values came from (a preset: ``base`` is its name, every value from it)."""
    if getattr(args, "config", None):
        return read_config(args.config)
    name = getattr(args, "preset", None) or default_preset
    config = preset(name)
    return LoadedConfig(config, name, tuple(_leaf_paths(config.to_dict())))


def _leaf_paths(data: dict[str, Any], prefix: str = "") -> list[str]:
    paths = []
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        paths.extend(_leaf_paths(value, path) if isinstance(value, dict) else [path])
    return paths


def overrides_from_arguments(args: argparse.Namespace) -> dict[str, Any]:
    """The ``mpc`` fields set by ``--horizon`` etc. (:func:`add_config_arguments`)."""
    return {o.field: getattr(args, o.dest) for o in MPC_OVERRIDES if getattr(args, o.dest, None) is not None}


def override_flag(field: str) -> str:
    """The option of :data:`MPC_OVERRIDES` that overrides the ``mpc`` field ``field``."""
    return next(o.flag for o in MPC_OVERRIDES if o.field == field)


def config_from_arguments(args: argparse.Namespace, default_preset: str = "talos") -> WalkingConfig:
    """The configuration named by ``--config`` or ``--preset`` (else ``default_preset``), with the
    MPC overrides of :func:`add_config_arguments` applied (and validated) on top of it."""
    config = loaded_from_arguments(args, default_preset).config
    changes = overrides_from_arguments(args)
    return config.replace_mpc(**changes) if changes else config


# ------------------------------------------------------------------------------------------- outputs


def is_stdout(path: Path | str | None) -> bool:
    """``-``: the output goes to standard output."""
    return path is not None and str(path) == STDOUT


def check_output(path: Path | None, suffix: str | None, name: str, *, stdout: bool = False) -> None:
    """Refuse (``ConfigError`` naming the option ``name``, exit 2) an output file ``path`` that does not
    end in ``suffix`` (when given), is a directory, lies in a missing directory or where no file can be
    created; ``-`` is standard output when ``stdout`` (else refused); ``None`` (no output) passes.
    Called before any work, so that a bad path never costs a certification or a walk."""
    if path is None:
        return
    if is_stdout(path):
        if stdout:
            return
        raise ConfigError(name, "cannot write to standard output ('-'): name a file")
    if not str(path):
        raise ConfigError(name, "empty path")
    if suffix is not None and path.suffix != suffix:
        raise ConfigError(name, f"must name a {suffix} file, got {str(path)!r}")
    try:
        check_output_file(path)
    except OutputPathError as error:
        raise ConfigError(name, error.reason) from None


def check_output_dir(path: Path | None, name: str) -> None:
    """Refuse (``ConfigError`` naming ``name``, exit 2) an output directory ``path`` that is a file, or
    that cannot be created or written in; ``-`` is refused (a directory of files is not a stream)."""
    if path is None:
        return
    if is_stdout(path) or not str(path):
        raise ConfigError(name, f"needs a directory (it receives several files), got {str(path)!r}")
    try:
        check_output_directory(path)
    except OutputPathError as error:
        raise ConfigError(name, error.reason) from None


@contextlib.contextmanager
def locked_output_dir(path: Path | None, name: str) -> Iterator[None]:
    """Hold the lock of the output directory ``path`` (created when missing) while the block runs, so
    that two runs never fill one directory at once (:func:`~humanoid_srf.atomic_io.locked_directory`);
    another run holding it is a ``ConfigError`` naming the option ``name`` (exit 2), before any work.
    ``None`` (no output directory) locks nothing."""
    stack = contextlib.ExitStack()
    if path is not None:
        try:
            stack.enter_context(locked_directory(path))
        except OutputPathError as error:
            raise ConfigError(name, error.reason) from None
    with stack:
        yield


def write_output(path: Path | None, text: str) -> None:
    """``text`` to standard output (``-``) or atomically to the file ``path`` (then ``wrote PATH`` on
    stderr); ``None`` writes nothing."""
    if path is None:
        return
    if is_stdout(path):
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    atomic_write_text(path, text)
    print(f"wrote {path}", file=sys.stderr)


def report_stream(*outputs: Path | None) -> contextlib.AbstractContextManager[Any]:
    """Where the command's human report goes: stdout, or stderr when one of ``outputs`` is ``-``
    (standard output then carries that output alone, e.g. ``verify --json - | jq``)."""
    if any(is_stdout(p) for p in outputs):
        return contextlib.redirect_stdout(sys.stderr)
    return contextlib.nullcontext()


def pending_output(path: Path | None) -> PendingFile | None:
    """A temporary file next to ``path`` for a writer that needs a path (a recording), renamed over
    ``path`` by :func:`finish_recording`; ``None`` when no output is asked."""
    return None if path is None else PendingFile(path)


def finish_recording(recorder: Any, pending: PendingFile | None) -> None:
    """Close ``recorder`` (its footer written) and rename its temporary file into place.  Called once
    the walk has ended: interrupts are deferred from here on (the outputs are being completed).
    Without a recorder (it was never created) the temporary file is removed."""
    signals.defer()
    if pending is None:
        return
    try:
        if recorder is not None:
            recorder.close()
            pending.commit()
            print(f"wrote {pending.target}", file=sys.stderr)
    finally:
        pending.discard()


# ---------------------------------------------------------------------------------------- interrupts


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM received (``signum``), raised as a ``KeyboardInterrupt`` so that every
    ``finally`` runs (temporary files removed, the walk stopped with its summary)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        """128 + the signal number (130 for SIGINT, 143 for SIGTERM), as a shell reports it."""
        return 128 + self.signum


class InterruptSignals:
    """While :meth:`installed`, SIGINT and SIGTERM raise :class:`Interrupted` in the main thread and
    the first one is remembered (:attr:`received`); after :meth:`defer` they are only remembered (the
    outputs are being completed).  A signal whose handler is not the default one (ignored, or set by
    the caller) is left alone; a forked worker process (``sweep``) keeps the default behaviour."""

    def __init__(self) -> None:
        self.received: int | None = None
        self._deferred = False
        self._saved: dict[int, Any] = {}
        self._pid = os.getpid()

    @contextlib.contextmanager
    def installed(self) -> Iterator[InterruptSignals]:
        self.received, self._deferred, self._pid = None, False, os.getpid()
        if threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                previous = signal.getsignal(signum)
                if previous in (signal.default_int_handler, signal.SIG_DFL):
                    self._saved[signum] = previous
                    signal.signal(signum, self._handle)
        try:
            yield self
        finally:
            for saved, previous in self._saved.items():
                signal.signal(saved, previous)
            self._saved.clear()
            self._deferred = False

    def _handle(self, signum: int, frame: Any) -> None:
        if os.getpid() != self._pid:  # a forked worker: behave as without this handler
            previous = self._saved.get(signum, signal.SIG_DFL)
            if callable(previous):
                previous(signum, frame)
                return
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        if self.received is None:
            self.received = signum
        if self._deferred:
            os.write(2, b"humanoid-srf: completing the outputs before stopping\n")
            return
        raise Interrupted(signum)

    def defer(self) -> None:
        """From now on, a signal is remembered but does not interrupt (the outputs are being written)."""
        self._deferred = True


#: The interrupt handling of the running command (installed by :func:`humanoid_srf.cli.main`).
signals = InterruptSignals()


#: What ``default`` means to a Theta option (:func:`parse_levels`), for its help.
DEFAULT_THETA_HELP = (
    "the configuration's Theta, [yaw] levels; 0,+-0.1,+-0.2,+-0.3 unless the configuration sets it"
)


def parse_levels(spec: str, flag: str, config: WalkingConfig) -> YawParameters:
    """Theta from ``spec``: ``default`` (the configuration's, ``config.yaw``, with its limits) or
    comma-separated yaw increments [rad per step], which replace the levels of ``config.yaw`` only (its
    inward and outward limits and its dither are kept); a bad list is a :class:`ConfigError` naming
    ``flag`` (exit 2)."""
    if spec.strip() == "default":
        return config.yaw
    try:
        levels = tuple(float(v) for v in spec.split(","))
    except ValueError:
        expected = "'default' or numbers like -0.2,0,0.2"
        raise ConfigError(flag, f"expected {expected}, got {spec!r}") from None
    try:
        return dataclasses.replace(config.yaw, levels=levels).validate()
    except ConfigError as error:
        raise ConfigError(flag, error.reason) from None


__all__ = [
    "DEFAULT_THETA_HELP",
    "EXIT_BAD_INPUT",
    "EXIT_BROKEN_PIPE",
    "EXIT_FAIL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_TERMINATED",
    "MPC_OVERRIDES",
    "STDOUT",
    "CommandError",
    "InterruptSignals",
    "Interrupted",
    "MPCOverride",
    "add_cache_arguments",
    "add_config_arguments",
    "add_engine_arguments",
    "add_progress_arguments",
    "cache_from_arguments",
    "check_output",
    "check_output_dir",
    "config_from_arguments",
    "counting",
    "describe_engine",
    "engine_from_arguments",
    "finish_recording",
    "is_stdout",
    "loaded_from_arguments",
    "locked_output_dir",
    "messages",
    "override_flag",
    "overrides_from_arguments",
    "parse_levels",
    "pending_output",
    "progress",
    "progress_bar",
    "report_stream",
    "signals",
    "write_output",
]
