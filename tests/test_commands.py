"""Command timelines: files (TOML, CSV), the ramp semantics, bit-exactness with the constant command,
saturation by the envelope, every bad input named, the seeded random timeline."""

from __future__ import annotations

import itertools
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from humanoid_srf.envelope import command_envelope
from humanoid_srf.params import ConfigError, talos_nominal
from humanoid_srf.walking.commands import CommandEntry, CommandTimeline, random_timeline

ENVELOPE = command_envelope(talos_nominal())
CONTROL_PERIOD = 0.01

TOML = """
# a forward walk, a turn to the left, then back
[[command]]
time = 0
vx = 0.3
vy = 0.0

[[command]]
time = 4.5
vx = 0.1
vy = 0.05
yaw_rate = 0.2

[[command]]
time = 6.0
vx = -0.1
vy = 0.0
"""

CSV = """# same timeline, columns in another order
vy, time, vx, yaw_rate

0.0, 0, 0.3, 0
0.05, 4.5, 0.1, 0.2
0.0, 6.0, -0.1, 0
"""


def _write(tmp_path, name: str, text: str):
    path = tmp_path / name
    path.write_text(text)
    return path


# ------------------------------------------------------------------------------------- semantics


@pytest.mark.parametrize("ramp", [1.0, 0.7, 0.0])
@pytest.mark.parametrize("command", [(0.3, 0.0), (-0.2, 0.15), (0.0, -0.1), (0.1234567, -0.0)])
def test_a_constant_timeline_gives_the_floats_of_the_constant_command(ramp, command):
    """Bit for bit: the walking loop computes ``min(1.0, s / ramp) * np.array([vx, vy])`` (``1.0 * v``
    for ramp 0) with ``s = t + control_period``."""
    vx, vy = command
    timeline = CommandTimeline.constant(vx, vy, ramp)
    for tick in range(2000):
        s = tick * CONTROL_PERIOD + CONTROL_PERIOD
        rise = 1.0 if ramp == 0.0 else min(1.0, s / ramp)
        assert np.array_equal(timeline.at(s), rise * np.array([vx, vy])), (tick, s)


def test_the_ramp_starts_from_the_value_in_force_even_mid_ramp():
    entries = (CommandEntry(0.0, 0.4, 0.0), CommandEntry(0.5, 0.0, 0.1), CommandEntry(3.0, 0.0, 0.1))
    timeline = CommandTimeline(entries, ramp=1.0)
    p1 = np.array([0.2, 0.0])  # half way up the first ramp when the second entry arrives
    assert np.allclose(timeline.at(0.5 - 1e-7), p1, atol=1e-6)  # continuous at the entry
    assert np.allclose(timeline.at(0.5), p1)
    assert np.allclose(timeline.at(1.0), p1 + 0.5 * (np.array([0.0, 0.1]) - p1))
    assert np.array_equal(timeline.at(1.5), np.array([0.0, 0.1]))  # reached after one ramp
    assert np.array_equal(timeline.at(2.9), np.array([0.0, 0.1]))
    assert np.array_equal(timeline.at(100.0), np.array([0.0, 0.1]))  # an entry equal to the value in force
    assert np.array_equal(timeline.at(-1.0), np.zeros(2))  # before the walk: rest
    values = np.array([timeline.at(t) for t in np.arange(0.0, 4.0, 0.01)])
    assert np.max(np.abs(np.diff(values, axis=0))) <= 0.4 * 0.01 + 1e-12  # never faster than the ramp


def test_ramp_zero_is_a_step_and_entry_times_are_in_force_from_their_tick():
    timeline = CommandTimeline((CommandEntry(0.0, 0.1, 0.0), CommandEntry(2.0, 0.2, 0.0)), ramp=0.0)
    assert np.array_equal(timeline.at(1.999), [0.1, 0.0])
    assert np.array_equal(timeline.at(2.0 - 1e-12), [0.2, 0.0])  # 2.0 reached by accumulated ticks
    assert np.array_equal(timeline.at(2.0), [0.2, 0.0])
    assert timeline.changes() == [0.0, 2.0]


# ------------------------------------------------------------------------------------------ files


def test_toml_and_csv_files_give_the_same_timeline(tmp_path):
    toml = CommandTimeline.load(_write(tmp_path, "c.toml", TOML), ramp=0.5)
    csv = CommandTimeline.load(_write(tmp_path, "c.csv", CSV), ramp=0.5)
    assert toml == csv
    assert toml.ramp == 0.5 and toml.changes() == [0.0, 4.5, 6.0]
    assert toml.entries[1] == CommandEntry(4.5, 0.1, 0.05, 0.2)
    assert toml.entries[2].yaw_rate == 0.0  # optional, default 0
    for t in (0.3, 4.7, 5.9, 6.2, 10.0):
        assert np.array_equal(toml.at(t), csv.at(t))


def test_a_file_starting_after_zero_stands_still_until_its_first_entry(tmp_path):
    timeline = CommandTimeline.load(_write(tmp_path, "late.csv", "time,vx,vy\n2.0,0.3,0\n"))
    assert timeline.entries[0] == CommandEntry(0.0, 0.0, 0.0)
    assert np.array_equal(timeline.at(1.9), np.zeros(2))
    assert np.allclose(timeline.at(2.5), [0.15, 0.0])


@pytest.mark.parametrize("suffix", [".toml", ".csv"])
def test_a_timeline_written_is_read_back_unchanged(tmp_path, suffix):
    timeline = CommandTimeline(
        (CommandEntry(0.0, 0.1, -0.02), CommandEntry(3.3, 1 / 3, 0.0, 0.1), CommandEntry(7.25, -0.2, 0.05))
    )
    text = timeline.to_toml() if suffix == ".toml" else timeline.to_csv()
    assert CommandTimeline.load(_write(tmp_path, "t" + suffix, text)) == timeline


# ------------------------------------------------------------------------------------- saturation


def test_saturation_clips_each_entry_and_the_ramps_stay_in_the_walk_polygon():
    timeline = CommandTimeline(
        (CommandEntry(0.0, 2.0, 0.0), CommandEntry(4.0, 0.2, 0.01, 0.3), CommandEntry(8.0, 0.0, -1.0))
    )
    saturated, clipped = timeline.saturated(ENVELOPE)
    assert clipped
    assert np.allclose(saturated.entries[0].velocity, [0.9 * 0.4375, 0.0])
    assert saturated.entries[1] == timeline.entries[1]  # inside: unchanged, yaw rate kept
    lateral = ENVELOPE.limits()["right"]  # talos: 0.18003 m/s, C at the samples caps it (test_envelope)
    assert lateral == pytest.approx(0.18003, abs=1e-5)
    assert np.allclose(saturated.entries[2].velocity, [0.0, -0.9 * lateral])
    assert saturated.changes() == timeline.changes() and saturated.ramp == timeline.ramp
    for t in np.arange(0.0, 12.0, 0.05):
        assert ENVELOPE.contains(saturated.at(t), ENVELOPE.walk_fraction + 1e-9), t
    inside, clipped = CommandTimeline.constant(0.3, 0.0).saturated(ENVELOPE)
    assert not clipped and inside == CommandTimeline.constant(0.3, 0.0)


# ------------------------------------------------------------------------------------- bad inputs


BAD_TOML = {
    "unsorted": (
        "[[command]]\ntime=0\nvx=0\nvy=0\n[[command]]\ntime=3\nvx=0\nvy=0\n[[command]]\ntime=2\nvx=0\nvy=0\n",
        "#3, time",
        "unsorted",
    ),
    "duplicate": (
        "[[command]]\ntime=0\nvx=0\nvy=0\n[[command]]\ntime=0\nvx=1\nvy=0\n",
        "#2, time",
        "duplicate",
    ),
    "negative time": ("[[command]]\ntime=-1\nvx=0\nvy=0\n", "#1, time", ">= 0"),
    "nan": ("[[command]]\ntime=0\nvx=nan\nvy=0\n", "#1, vx", "finite"),
    "inf": ("[[command]]\ntime=0\nvx=0\nvy=0\nyaw_rate=inf\n", "#1, yaw_rate", "finite"),
    "missing key": ("[[command]]\ntime=0\nvy=0\n", "#1, vx", "missing"),
    "unknown key": ("[[command]]\ntime=0\nvx=0\nvy=0\nspeed=1\n", "#1, speed", "unknown"),
    "string": ("[[command]]\ntime=0\nvx='fast'\nvy=0\n", "#1, vx", "number"),
    "bool": ("[[command]]\ntime=0\nvx=true\nvy=0\n", "#1, vx", "number"),
    "empty": ("# nothing\n", "c.toml", "empty"),
    "not a table array": ("command = 3\n", "command", "[[command]]"),
    "unknown top key": ("commands = []\n", "commands", "unknown"),
    "syntax": ("[[command]\ntime=0\n", "c.toml", "TOML"),
}


@pytest.mark.parametrize("case", sorted(BAD_TOML))
def test_bad_toml_names_the_file_entry_and_field(tmp_path, case):
    text, field, reason = BAD_TOML[case]
    path = _write(tmp_path, "c.toml", text)
    with pytest.raises(ConfigError) as error:
        CommandTimeline.load(path)
    assert str(path) in error.value.field and field in error.value.field, error.value
    assert reason in str(error.value)


BAD_CSV = {
    "unsorted": ("time,vx,vy\n0,0,0\n3,0,0\n2,0,0\n", "line 4, time", "unsorted"),
    "duplicate": ("time,vx,vy\n0,0,0\n0,1,0\n", "line 3, time", "duplicate"),
    "negative time": ("time,vx,vy\n-0.5,0,0\n", "line 2, time", ">= 0"),
    "nan": ("time,vx,vy\n0,nan,0\n", "line 2, vx", "finite"),
    "not a number": ("time,vx,vy\n0,0.1,abc\n", "line 2, vy", "number"),
    "missing column": ("time,vx\n0,0\n", "column 'vy'", "missing"),
    "unknown column": ("time,vx,vy,speed\n0,0,0,1\n", "column 'speed'", "unknown"),
    "repeated column": ("time,vx,vy,vx\n0,0,0,0\n", "line 1", "twice"),
    "short row": ("time,vx,vy\n0,0\n", "line 2", "2 fields"),
    "empty": ("", "c.csv", "empty"),
    "header only": ("time,vx,vy\n", "c.csv", "empty"),
}


@pytest.mark.parametrize("case", sorted(BAD_CSV))
def test_bad_csv_names_the_file_line_and_field(tmp_path, case):
    text, field, reason = BAD_CSV[case]
    path = _write(tmp_path, "c.csv", text)
    with pytest.raises(ConfigError) as error:
        CommandTimeline.load(path)
    assert str(path) in error.value.field and field in error.value.field, error.value
    assert reason in str(error.value)


def test_bad_files_and_bad_timelines(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        CommandTimeline.load(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match=r"\.toml or \.csv"):
        CommandTimeline.load(_write(tmp_path, "c.json", "{}"))
    with pytest.raises(ConfigError, match=r"commands\.ramp"):
        CommandTimeline.constant(0.1, 0.0, ramp=-1.0)
    with pytest.raises(ConfigError, match=r"commands\.ramp"):
        CommandTimeline.constant(0.1, 0.0, ramp=float("nan"))
    with pytest.raises(ConfigError, match=r"entries\[0\].time"):
        CommandTimeline((CommandEntry(1.0, 0.1, 0.0),))
    with pytest.raises(ConfigError, match=r"entries\[1\].time"):
        CommandTimeline((CommandEntry(0.0, 0.1, 0.0), CommandEntry(0.0, 0.2, 0.0)))
    with pytest.raises(ConfigError, match=r"entries\[0\].vy"):
        CommandTimeline((CommandEntry(0.0, 0.1, float("inf")),))
    with pytest.raises(ConfigError, match=r"commands\.entries"):
        CommandTimeline(())


# ---------------------------------------------------------------------------------- random timeline


def test_random_timeline_is_seeded_inside_the_walk_polygon_and_holds_3_to_5_s():
    a = random_timeline(ENVELOPE, 60.0, np.random.default_rng(7))
    b = random_timeline(ENVELOPE, 60.0, np.random.default_rng(7))
    assert a == b and a != random_timeline(ENVELOPE, 60.0, np.random.default_rng(8))
    times = a.changes()
    assert times[0] == 0.0 and times[-1] < 60.0 <= times[-1] + 5.0
    holds = np.diff(times)
    assert np.all((holds >= 3.0) & (holds <= 5.0)) and 12 <= len(times) <= 20
    assert all(ENVELOPE.contains(e.velocity, ENVELOPE.walk_fraction) for e in a.entries)
    assert a.saturated(ENVELOPE) == (a, False)
    vx = [e.vx for e in a.entries]
    assert min(vx) < 0.0 < max(vx)  # both ways: uniform in the polygon, not only forward
    for (low, high), duration in itertools.product([(0.0, 1.0), (4.0, 3.0)], [10.0]):
        with pytest.raises(ConfigError, match="hold"):
            random_timeline(ENVELOPE, duration, np.random.default_rng(0), hold=(low, high))
    with pytest.raises(ConfigError, match="duration"):
        random_timeline(ENVELOPE, 0.0, np.random.default_rng(0))


def test_a_random_timeline_turns_within_its_yaw_rate_and_keeps_its_velocities_without(tmp_path):
    """``yaw_rate``: every entry turns at a rate drawn in +-yaw_rate, both ways; without it nothing is
    drawn, the timeline of the seed is the one without the option, and a bad rate names its field."""
    plain = random_timeline(ENVELOPE, 60.0, np.random.default_rng(7))
    assert random_timeline(ENVELOPE, 60.0, np.random.default_rng(7), yaw_rate=0.0) == plain
    turning = random_timeline(ENVELOPE, 60.0, np.random.default_rng(7), yaw_rate=0.25)
    rates = [e.yaw_rate for e in turning.entries]
    assert all(abs(r) <= 0.25 for r in rates) and min(rates) < 0.0 < max(rates)
    assert all(ENVELOPE.contains(e.velocity, ENVELOPE.walk_fraction) for e in turning.entries)
    path = tmp_path / "turning.toml"
    path.write_text(turning.to_toml())
    assert CommandTimeline.load(path) == turning
    for bad in (-0.1, float("nan")):
        with pytest.raises(ConfigError, match="yaw_rate"):
            random_timeline(ENVELOPE, 10.0, np.random.default_rng(0), yaw_rate=bad)


def test_commands_import_no_simulator():
    """Pure numpy: importing the timelines (and the envelope) loads neither MuJoCo nor Pinocchio."""
    script = (
        "import sys, humanoid_srf.walking.commands\n"
        "heavy = sorted(m for m in ('mujoco', 'pinocchio') if m in sys.modules)\n"
        "assert not heavy, heavy\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def test_the_example_turning_timeline_mixes_turns_of_both_signs():
    """examples/turning_timeline.toml (the mixed-timeline walk of ``docs/turning.md``) parses, and turns
    both ways."""
    path = Path(__file__).resolve().parent.parent / "examples" / "turning_timeline.toml"
    timeline = CommandTimeline.load(path)
    rates = [e.yaw_rate for e in timeline.entries]
    assert min(rates) < 0.0 < max(rates) and rates[-1] == 0.0
