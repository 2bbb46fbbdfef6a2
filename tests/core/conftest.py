"""Shared fixtures for the core tests: paths of the repository and its scenarios."""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def default_scenario():
    from mmlab.scenarios import load_file

    return load_file(SCENARIOS / "base_circle.yaml")
