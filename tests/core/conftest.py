"""Shared fixtures for the core tests: paths of the repository and its scenarios."""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def default_scenario():
    from mmlab.scenarios import load_file

    return load_file(SCENARIOS / "base_circle.yaml")


_CLAIM_RUNS = []


def claim_runs():
    """One :class:`mmlab.claims.Runs` for the whole session: each scenario a claim needs runs once, whichever test
    module asks first (the claims' runs are the suite's longest: the pair's 50 s pymunk runs, the thesis's laps)."""
    if not _CLAIM_RUNS:
        from mmlab import claims

        _CLAIM_RUNS.append(claims.Runs(SCENARIOS))
    return _CLAIM_RUNS[0]


def pymunk_world_class():
    """pymunk_world's world class.  pymunk is a test dependency: under CI a missing pymunk fails, elsewhere the
    test that needs it is skipped."""
    import importlib
    import os

    if os.environ.get("CI"):
        importlib.import_module("pymunk")
    else:
        pytest.importorskip("pymunk")
    from mmlab.sim.pymunk_world import PymunkPairWorld

    return PymunkPairWorld
