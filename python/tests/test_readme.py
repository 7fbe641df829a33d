"""The README's Python example runs as printed (from the repository's root, as the README says)."""

from __future__ import annotations

import os
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_the_readmes_python_example_runs(monkeypatch, capsys):
    text = (REPO / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README has a Python example"
    monkeypatch.chdir(REPO)
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    printed = capsys.readouterr().out
    assert printed.startswith("completed"), printed
    assert namespace["run"].recording["error"].shape[1] == 3
    assert namespace["obs"].shape == namespace["env"].observation_space.shape
    assert os.path.isdir(REPO / "worlds")
