"""The README's Python examples run as written (from the repository root, as a user would)."""

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def test_readme_python_examples_run(monkeypatch, capsys):
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)
    assert len(blocks) >= 2  # the mass-properties and the dynamics examples
    monkeypatch.chdir(REPO)
    namespace: dict = {}
    for block in blocks:  # later examples build on earlier ones, as in the README
        exec(compile(block, "README.md", "exec"), namespace)
    out = capsys.readouterr().out
    assert "Ixx at CoG 0.299" in out and "True" in out
    assert namespace["sim"].flips == 5
    assert namespace["sim"].flip_interval == pytest.approx(3.8424, abs=1e-3)
