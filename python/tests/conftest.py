"""Shared fixtures: the repository's root, worlds written to a temporary folder, the CLI."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

import quadsim

REPO = Path(__file__).resolve().parents[2]


def quadsim_cli() -> str:
    """The command-line tool built by the test script (``QUADSIM_BIN``), else from ``target``."""
    for candidate in (
        os.environ.get("QUADSIM_BIN"),
        REPO / "target" / "debug" / "quadsim",
        REPO / "target" / "release" / "quadsim",
    ):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    found = shutil.which("quadsim")
    if found is None:
        pytest.fail("the quadsim binary: build it (cargo build -p quadsim-cli) or set QUADSIM_BIN")
    return found


def run_cli(*args: str) -> str:
    return subprocess.run(
        [quadsim_cli(), *args], check=True, capture_output=True, text=True, cwd=REPO
    ).stdout


@pytest.fixture
def short_world(tmp_path: Path):
    """``write(name, duration_s, extra)``: a packaged world shortened (and amended), as a file."""

    def write(name: str = "hover", duration_s: float = 0.05, replace: dict | None = None) -> Path:
        text = Path(quadsim.world_path(name)).read_text()
        text = text.replace(
            '"../models/paper_quad.urdf"',
            repr(str(Path(quadsim.__file__).parent / "models" / "paper_quad.urdf")).replace("'", '"'),
        )
        lines = text.splitlines()
        out = []
        in_run = False
        for line in lines:
            if line.strip().startswith("["):
                in_run = line.strip() == "[run]"
            if in_run and line.strip().startswith("duration_s"):
                line = f"duration_s = {duration_s}"
            out.append(line)
        text = "\n".join(out) + "\n"
        for old, new in (replace or {}).items():
            assert old in text, old
            text = text.replace(old, new)
        path = tmp_path / f"{name}_short.toml"
        path.write_text(text)
        return path

    return write
