"""Fixtures of the workflow tests: each test gets its own work directory (and cache).

`synthetic_study` (the report tests' toy study on disk, for the analysis and report rules)
is the one of tests/report/conftest.py, loaded from there so that it has one definition.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from workflow_helpers import Workdir


def _report_fixtures():
    path = Path(__file__).resolve().parents[1] / "report" / "conftest.py"
    spec = importlib.util.spec_from_file_location("report_fixtures", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


synthetic_study = _report_fixtures().synthetic_study


@pytest.fixture
def workdir(tmp_path) -> Workdir:
    return Workdir(tmp_path)


@pytest.fixture
def make_workdir(tmp_path):
    """Several independent work directories in one test."""
    made = []

    def make() -> Workdir:
        root = tmp_path / f"w{len(made)}"
        root.mkdir()
        made.append(Workdir(root))
        return made[-1]

    return make
