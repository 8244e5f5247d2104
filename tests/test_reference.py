"""The generated references of the documentation: every flag of every command and every key of a
configuration file is documented (a new flag without help, or a new field without a meaning or a unit,
fails here), and the documentation build inserts both."""

from __future__ import annotations

import argparse
import importlib.util
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import pytest

from humanoid_srf.cli import build_parser
from humanoid_srf.cli.reference import (
    EXIT_CODES,
    cli_reference,
    commands,
    config_keys,
    config_reference,
    documented_actions,
    spec_reference,
    undocumented_flags,
    undocumented_keys,
)
from humanoid_srf.params import PRESETS, RobotSpec, WalkingConfig, preset, schema

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def hooks() -> ModuleType:
    """``docs/hooks.py``, the MkDocs hook that inserts the references (not a package module)."""
    spec = importlib.util.spec_from_file_location("docs_hooks", ROOT / "docs" / "hooks.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _leaves(data: dict, prefix: str = "") -> set[str]:
    out = set()
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        out |= _leaves(value, path) if isinstance(value, dict) else {path}
    return out


def test_every_flag_has_help_and_is_in_the_reference() -> None:
    parser = build_parser()
    assert undocumented_flags(parser) == []
    text = cli_reference(parser)
    for name, _, sub in commands(parser):
        section = text.split(f"## `{name}`", 1)[1].split("\n## ", 1)[0]
        for action in documented_actions(sub):
            for flag in action.option_strings:
                assert f"`{flag}`" in section, (name, flag)


def test_a_flag_without_help_is_caught() -> None:
    parser = argparse.ArgumentParser(prog="x")
    sub = parser.add_subparsers().add_parser("cmd", help="a command")
    sub.add_argument("--documented", help="says what it does")
    sub.add_argument("--silent")
    assert undocumented_flags(parser) == ["cmd --silent"]


def test_every_exit_code_is_listed() -> None:
    assert [code for code, _ in EXIT_CODES] == [0, 1, 2, 3, 130, 141, 143]
    text = cli_reference()
    assert all(f"| {code} |" in text for code, _ in EXIT_CODES)


def test_every_key_of_a_robot_spec_is_documented() -> None:
    keys = config_keys(RobotSpec)
    assert undocumented_keys(keys) == []
    assert "source" not in {k.path for k in keys}  # not a key of the file
    text = spec_reference()
    for key in keys:
        shown = f"`[{key.path}]`" if key.kind == "table" else f"`{key.path.rpartition('.')[2]}`"
        assert shown in text, key.path
    assert "<!-- generated: spec-reference -->" in (ROOT / "docs" / "robots.md").read_text()


def test_every_configuration_key_is_documented() -> None:
    keys = config_keys()
    leaves = {k.path for k in keys if k.kind != "table"}
    assert leaves == _leaves(schema(WalkingConfig))
    written = set().union(*(_leaves(preset(name).to_dict()) for name in PRESETS))
    assert written <= leaves and {"disturbance.by_sample.x", "disturbance.switch.x"} <= leaves
    assert undocumented_keys(keys) == []
    text = config_reference()
    for key in keys:
        name = key.path.rpartition(".")[2]
        assert (f"## `[{key.path}]`" if key.kind == "table" else f"| `{name}` |") in text
    assert all(f"`{name}`" in text for name in PRESETS)


def test_a_key_without_meaning_or_unit_is_caught() -> None:
    @dataclass(frozen=True)
    class Table:
        """A table.

        Attributes:
            length: a length, but no unit.
        """

        length: float
        width: float

    assert undocumented_keys(config_keys(Table)) == [
        "length: no unit (a bracketed unit in its description, [-] for none)",
        "width: no meaning (an entry of its dataclass's Attributes section)",
    ]


def test_the_docs_build_inserts_the_references(hooks: ModuleType) -> None:
    for page, marker, expected in (
        ("reference/cli.md", hooks.CLI_MARKER, "## `walk`"),
        ("reference/configuration.md", hooks.CONFIG_MARKER, "## `[mpc]`"),
    ):
        source = (ROOT / "docs" / page).read_text()
        assert marker in source
        assert expected in hooks.on_page_markdown(source, page=None, config=None, files=None)


def test_every_module_is_on_an_api_page(hooks: ModuleType) -> None:
    modules = hooks.package_modules()
    assert "humanoid_srf.walking.loop" in modules and "humanoid_srf.progress" in modules
    documented: list[str] = []
    for page in sorted((ROOT / "docs" / "reference" / "api").glob("*.md")):
        for match in hooks.API_MARKER.finditer(page.read_text()):
            documented += hooks.modules_of(match.group("prefixes").split(), modules)
    assert sorted(documented) == modules  # each module on exactly one page


def test_sphinx_roles_render_as_code(hooks: ModuleType) -> None:
    html = "see :func:<code>humanoid_srf.walking.loop.walk</code> and :class:<code>~a.b.Box</code>"
    assert hooks.on_page_content(html, None, None, None) == (
        "see <code>humanoid_srf.walking.loop.walk</code> and <code>Box</code>"
    )
