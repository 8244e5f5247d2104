"""The progress reporter: a bar with rate and ETA on a terminal, plain periodic lines elsewhere (a CI
log shows no bar), nothing with ``--quiet``; and the long commands that use it."""

from __future__ import annotations

import io

import pytest

from humanoid_srf import progress as progress_module
from humanoid_srf.cli import build_parser, main
from humanoid_srf.progress import Progress, format_duration


class FakeClock:
    """A wall clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_durations_read_as_a_clock() -> None:
    assert format_duration(5) == "0:05"
    assert format_duration(125.4) == "2:05"
    assert format_duration(3723) == "1:02:03"
    assert format_duration(float("inf")) == "?"


def test_plain_lines_are_periodic_with_rate_and_eta() -> None:
    stream, clock = io.StringIO(), FakeClock()
    with Progress(20.0, "walk", "s", stream=stream, terminal=False, period=10.0, clock=clock) as bar:
        clock.now += 5.0
        bar.advance_to(5.0)  # 5 s since the start: no line yet
        clock.now += 5.0
        bar.advance_to(10.0)  # 10 s: a line, 1 s/s, 10 s left
        bar.note("weight shifted")
    lines = stream.getvalue().splitlines()
    assert lines[0] == "  walk: 10/20 s (50 %), 1 s/s, ETA 0:10"
    assert lines[1] == "  weight shifted"
    assert lines[2] == "  walk: 10 s in 0:10 (1 s/s)"
    assert "\r" not in stream.getvalue() and "\x1b" not in stream.getvalue()


def test_quiet_prints_nothing() -> None:
    stream = io.StringIO()
    with Progress(3, "sweep", "combinations", stream=stream, quiet=True, period=0.0) as bar:
        bar.note("sweeping 3 combinations")
        bar.update()
        bar.update(2)
    assert bar.count == 3
    assert stream.getvalue() == ""


def test_a_terminal_gets_a_bar_with_rate_and_eta() -> None:
    stream = io.StringIO()
    with Progress(4, "pushes", "cases", stream=stream, terminal=True) as bar:
        assert bar.is_bar
        bar.note("[1/4] forward: survives 35 N s")
        bar.update()
    text = stream.getvalue()
    assert "pushes:" in text and "%|" in text and "1/4 cases" in text
    assert "<" in text and "cases/s" in text  # elapsed<remaining, rate
    assert "[1/4] forward: survives 35 N s" in text


def test_an_unknown_total_has_no_eta() -> None:
    bar = Progress(None, "work", stream=io.StringIO(), terminal=False)
    bar.update()
    assert bar.eta() == float("inf") and "ETA ?" in bar.status()


@pytest.mark.parametrize("command", ["sweep", "pushes", "campaign --cases 1", "walk"])
def test_every_long_command_takes_quiet(command: str) -> None:
    args = build_parser().parse_args([*command.split(), "--quiet"])
    assert args.quiet is True


_SWEEP = ["sweep", "--preset", "hrp2", "--terminal", "rest", "--horizon", "16", "--steps", "1,2"]
_SWEEP += ["--step-duration", "0.8", "--workers", "1"]


def test_sweep_reports_progress_as_lines_off_a_terminal(tmp_path, capsys) -> None:
    assert main([*_SWEEP, "--out", str(tmp_path / "sweep")]) == 0
    err = capsys.readouterr().err
    assert "sweeping 2 combinations on 1 worker(s)" in err
    assert "  sweep: 2 combinations in " in err  # the closing line
    assert "\r" not in err
    assert (tmp_path / "sweep" / "sweep.json").exists()


def test_sweep_quiet_prints_only_its_report(capsys) -> None:
    assert main([*_SWEEP, "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert "holds" in captured.out


def test_sweep_on_a_terminal_draws_a_bar(monkeypatch, capsys) -> None:
    monkeypatch.setattr(progress_module, "_is_terminal", lambda stream: True)
    assert main(_SWEEP) == 0
    err = capsys.readouterr().err
    assert "sweep: 100%|" in err and "2/2 combinations" in err
