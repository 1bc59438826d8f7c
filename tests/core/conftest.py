"""A temporary project of throwaway tasks, laid out like the real one."""

from __future__ import annotations

import shutil
import sys
import textwrap
from pathlib import Path

import pytest

HERE = Path(__file__).parent

PIPELINE = textwrap.dedent(
    """
    stages:
      source:
        task: toy_tasks:Source
        params: params/source.yaml
        outputs: [counts.json, big.bin]
      double:
        task: toy_tasks:Double
        params: params/double.yaml
        inputs: {source: source}
        outputs: [doubled.json]
      total:
        task: toy_tasks:Total
        inputs: {doubled: double}
        outputs: [total.json]
      independent:
        task: toy_tasks:Independent
        params: params/independent.yaml
        outputs: [label.txt]
      interrupted:
        task: toy_tasks:Interrupted
        params: params/interrupted.yaml
        inputs: {source: source}
        outputs: [partial.txt]
      future:
        task: toy_future.task:NotYet
        inputs: {source: source}
        outputs: [later.json]
    """
)

PARAMS = {
    "source.yaml": "n: 4\nscale: 1.0\nprofiles:\n  smoke:\n    n: 2\n",
    "double.yaml": "factor: 2\n",
    "independent.yaml": "label: hello\n",
    "interrupted.yaml": "interrupt: false\n",
}


def make_project(root: Path) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    (root / "pipeline.yaml").write_text(PIPELINE)
    (root / "params").mkdir(exist_ok=True)
    for name, text in PARAMS.items():
        (root / "params" / name).write_text(text)
    shutil.copy(HERE / "toy_tasks_template.py", root / "toy_tasks.py")
    return root


@pytest.fixture
def project(tmp_path, monkeypatch) -> Path:
    root = make_project(tmp_path / "project")
    monkeypatch.setenv("NAUSICAA_PROJECT", str(root))
    # Each test's project has its own copy of the toy tasks: import that one, not a cached one.
    monkeypatch.delitem(sys.modules, "toy_tasks", raising=False)
    monkeypatch.setattr(sys, "path", [str(root), *sys.path])
    return root


@pytest.fixture
def another_project(tmp_path) -> Path:
    """The same project laid out again in an unrelated directory."""
    return make_project(tmp_path / "elsewhere" / "clone")
