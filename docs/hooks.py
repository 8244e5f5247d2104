"""MkDocs hook of the documentation site: inserts the generated references into their pages.

* ``<!-- generated: cli-reference -->`` (``docs/reference/cli.md``) becomes
  :func:`humanoid_srf.cli.reference.cli_reference`, from the command's parsers;
* ``<!-- generated: config-reference -->`` (``docs/reference/configuration.md``) becomes
  :func:`humanoid_srf.cli.reference.config_reference`, from the parameter dataclasses;
* ``<!-- generated: spec-reference -->`` (``docs/robots.md``) becomes
  :func:`humanoid_srf.cli.reference.spec_reference`, from the robot spec's dataclasses;
* ``<!-- generated: api PREFIX ... -->`` (``docs/reference/api/*.md``) becomes one mkdocstrings
  ``::: module`` block per module of the package under each prefix (``=NAME``: that module alone),
  found on disk, so a new module appears without editing the page;
* the docstrings' Sphinx roles (``:func:`x```, ``:class:`~a.B```), which the Google-style renderer
  leaves as text, become plain code in the rendered pages (``x``, ``B``).

The references are rebuilt at every build and cannot drift from the code.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from humanoid_srf.cli.reference import cli_reference, config_reference, spec_reference

#: The marker of the command-line reference.
CLI_MARKER = "<!-- generated: cli-reference -->"
#: The marker of the configuration reference.
CONFIG_MARKER = "<!-- generated: config-reference -->"
#: The marker of the robot spec reference.
SPEC_MARKER = "<!-- generated: spec-reference -->"
#: The marker of an API page: the module prefixes it documents.
API_MARKER = re.compile(r"<!-- generated: api (?P<prefixes>[^>]*?) -->")
#: A Sphinx role before inline code in the rendered HTML (``:func:<code>~a.b</code>``).
SPHINX_ROLE = re.compile(r":(?:func|meth|class|mod|data|attr|exc|obj|const):<code>(~?)([^<]*)</code>")
#: The package whose modules the API pages document.
PACKAGE = Path(__file__).resolve().parent.parent / "humanoid_srf"


def package_modules(package: Path = PACKAGE) -> list[str]:
    """Every module of the package, dotted (``humanoid_srf.walking.loop``), packages as their name."""
    names = []
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        if parts[-1] == "__main__":
            continue
        names.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return sorted(names)


def modules_of(prefixes: list[str], modules: list[str]) -> list[str]:
    """The modules under each prefix (``=NAME``: exactly that module), in order, each once."""
    chosen: list[str] = []
    for prefix in prefixes:
        exact = prefix.startswith("=")
        name = prefix.lstrip("=")
        chosen += [
            m for m in modules if (m == name or (not exact and m.startswith(name + "."))) and m not in chosen
        ]
    return chosen


def _api_blocks(match: re.Match[str]) -> str:
    modules = modules_of(match.group("prefixes").split(), package_modules())
    return "\n\n".join(f"::: {module}" for module in modules) + "\n"


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """The page's Markdown with each marker replaced by what it stands for."""
    if CLI_MARKER in markdown:
        markdown = markdown.replace(CLI_MARKER, cli_reference())
    if CONFIG_MARKER in markdown:
        markdown = markdown.replace(CONFIG_MARKER, config_reference())
    if SPEC_MARKER in markdown:
        markdown = markdown.replace(SPEC_MARKER, spec_reference())
    return API_MARKER.sub(_api_blocks, markdown)


def _plain_role(match: re.Match[str]) -> str:
    tilde, target = match.groups()
    return f"<code>{target.rsplit('.', 1)[-1] if tilde else target}</code>"


def on_page_content(html: str, page: Any, config: Any, files: Any) -> str:
    """The page's HTML with the docstrings' Sphinx roles shown as plain code."""
    return SPHINX_ROLE.sub(_plain_role, html)
