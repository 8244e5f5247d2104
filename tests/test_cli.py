"""The command line: TOML round trip through `config`, exit codes on bad input, the package layout."""

import subprocess
import sys

from humanoid_srf.cli import CommandError, config_cmd, main
from humanoid_srf.errors import HumanoidSRFError
from humanoid_srf.params import load_config, preset, to_toml


def test_config_prints_a_file_that_config_accepts(tmp_path, capsys):
    assert main(["config", "--preset", "hrp2"]) == 0
    path = tmp_path / "hrp2.toml"
    path.write_text(capsys.readouterr().out)
    assert load_config(path) == preset("hrp2")
    assert main(["config", "--config", str(path), "--horizon", "12"]) == 0
    assert "horizon = 12" in capsys.readouterr().out


def test_bad_input_exits_2_with_the_field_named(tmp_path, capsys):
    assert main(["config", "--preset", "hrp2", "--step-duration", "0.75"]) == 2
    assert "mpc.step_duration" in capsys.readouterr().err
    assert main(["config", "--config", str(tmp_path / "missing.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_simulate_walks_and_stops(capsys):
    assert main(["simulate", "--preset", "talos_nominal", "--duration", "8", "--stop-at", "5"]) == 0
    out = capsys.readouterr().out
    assert "standing: True" in out


def test_verify_reports_the_verdict_in_exit_code_and_json(tmp_path, capsys):
    import json

    out = tmp_path / "cert.json"
    code = main(["verify", "--preset", "hrp2", "--json", str(out), "--export", str(tmp_path / "npz")])
    data = json.loads(out.read_text())
    assert code == (0 if data["holds"] else 1)
    assert len(data["transitions"]) == 16
    kinds = {t["kind"] for t in data["transitions"]}
    assert kinds == {"new_step", "switch", "ordinary"}
    assert all(t["holds"] for t in data["transitions"] if t["kind"] == "new_step")
    assert len(list((tmp_path / "npz").glob("*.npz"))) == 16
    assert "worst margin" in capsys.readouterr().out


def test_verify_bad_override_exits_2(capsys):
    assert main(["verify", "--preset", "hrp2", "--steps", "0"]) == 2
    assert "mpc.steps" in capsys.readouterr().err


def test_verify_exit_codes_follow_the_terminal_set(capsys):
    """Table I fails with the paper's (13) and holds with the CoM-at-rest terminal set."""
    assert main(["verify", "--preset", "hrp2"]) == 1
    assert "DOES NOT HOLD" in capsys.readouterr().out
    assert main(["verify", "--preset", "hrp2", "--terminal", "rest"]) == 0
    assert "HOLDS" in capsys.readouterr().out


# ------------------------------------------------------------------ the package: imports, entry points


def test_package_imports_stay_light_and_have_no_cycle():
    """A fresh interpreter imports each command module alone (no import cycle); neither
    ``import humanoid_srf`` nor ``humanoid-srf verify`` loads MuJoCo or Pinocchio; the lazy API resolves."""
    script = """
import importlib, sys
for name in ("common", "config_cmd", "simulate_cmd", "verify_cmd", "sweep_cmd", "walk_cmd"):
    importlib.import_module("humanoid_srf.cli." + name)
import humanoid_srf
from humanoid_srf.cli import main
try:
    main(["verify", "--help"])
except SystemExit:
    pass
heavy = sorted(m for m in ("mujoco", "pinocchio") if m in sys.modules)
assert not heavy, heavy
from humanoid_srf.walking.loop import walk
assert humanoid_srf.walk is walk
assert all(hasattr(humanoid_srf, name) for name in humanoid_srf.__all__)
"""
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr


def test_python_m_runs_the_same_command():
    result = subprocess.run(
        [sys.executable, "-m", "humanoid_srf.cli", "config", "--preset", "hrp2"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == to_toml(preset("hrp2"), base="hrp2")


def test_errors_map_to_exit_codes(monkeypatch, capsys):
    """CommandError: its code; any other HumanoidSRFError: 1; Ctrl-C: 130; one line, no traceback."""
    assert issubclass(CommandError, HumanoidSRFError)

    def raising(error: BaseException):
        def command(args) -> int:
            raise error

        return command

    cases = [
        (CommandError("refused", 7), 7, "humanoid-srf: refused"),
        (HumanoidSRFError("something failed"), 1, "humanoid-srf: something failed"),
        (KeyboardInterrupt(), 130, "humanoid-srf: interrupted"),
    ]
    for error, code, message in cases:
        monkeypatch.setattr(config_cmd, "cmd_config", raising(error))
        assert main(["config"]) == code
        assert capsys.readouterr().err.strip() == message


def test_config_explain_lists_where_each_value_comes_from(tmp_path, capsys):
    """``config --explain``: the file's values, the base preset's, the options'; the listing loads back."""
    path = tmp_path / "partial.toml"
    path.write_text('base = "talos"\n[mpc]\nhorizon = 12\n[robot.sole]\nb = [0.1, 0.1, 0.06, 0.06]\n')
    assert main(["config", "--config", str(path), "--explain", "--steps", "1"]) == 0
    out = capsys.readouterr().out
    lines = {line.split(" = ")[0]: line.split("# ")[-1] for line in out.splitlines() if " = " in line}
    assert lines["mpc.horizon"] == str(path)
    assert lines["robot.sole.b"] == str(path)
    assert lines["mpc.steps"] == "--steps"
    assert lines["mpc.weights.cop"] == "base talos"
    assert lines["robot.sole.A"] == "base talos"
    explained = tmp_path / "explained.toml"
    explained.write_text(out)
    assert load_config(explained) == load_config(path).replace_mpc(steps=1)
    assert main(["config", "--preset", "hrp2", "--explain"]) == 0
    assert all(line.endswith("# preset hrp2") for line in capsys.readouterr().out.splitlines()[3:])


def test_verify_random_method_is_evidence_not_proof(capsys):
    """'No violation found' by the random LPs exits 3, never 0; a violation found still exits 1."""
    assert (
        main(["verify", "--preset", "hrp2", "--terminal", "rest", "--method", "random", "--lps", "50"]) == 3
    )
    assert "NO VIOLATION FOUND" in capsys.readouterr().out


def test_verify_disturbance_spec_and_json(tmp_path, capsys):
    """A bad --disturbance exits 2 with one line naming the flag; a good one adds the robust table and
    the JSON fields, and the exit code follows robust SRF (hrp2 holds nominally, fails robustly)."""
    import json

    for bad in ("c=-1", "w=1", "c=1,,"):
        assert main(["verify", "--preset", "hrp2", "--disturbance", bad]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "--disturbance" in err[0]
    out = tmp_path / "cert.json"
    args = ["verify", "--preset", "hrp2", "--terminal", "rest", "--json", str(out)]
    assert main([*args, "--disturbance", "c=0.0005,v=0.005,a=0.05"]) == 1
    assert "certified radius" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["holds"] is True and data["robust_holds"] is False
    assert data["disturbance"]["y"] == {"c": 0.0005, "v": 0.005, "a": 0.05}
    assert all(0 < t["disturbance_radius"] < 1 for t in data["transitions"])
    assert main([*args, "--disturbance", "c=0"]) == 0  # D = 0 is the nominal certificate
    data = json.loads(out.read_text())
    assert data["robust_holds"] is True and data["transitions"][0]["disturbance_radius"] == "inf"
