"""The public entry points' docstring examples run, and print what they say (doctest)."""
import doctest
import importlib

import pytest

# The modules whose docstrings show examples (a new example in another module: add it here).
MODULES = ["mmlab.kinematics", "mmlab.dynamics", "mmlab.params", "mmlab.model.base", "mmlab.model.arm",
           "mmlab.model.actuation", "mmlab.model.kinematics", "mmlab.control.backstepping", "mmlab.sim.reference",
           "mmlab.model.planar_manipulator", "mmlab.viz.topdown", "mmlab.sim._kernel", "mmlab.control.delay",
           "mmlab.control.consensus", "mmlab.control.adaptation", "mmlab.control.team_transport",
           "mmlab.scenarios.graph", "mmlab.model.master_arm", "mmlab.control.teleoperation",
           "mmlab.control.estimation", "mmlab.model.planar_dynamics", "mmlab.sim.pymunk_world",
           "mmlab.viz.master", "mmlab.figures.teleoperation", "mmlab.viz.quote", "mmlab.viz.results",
           "mmlab.viz.viser_scene", "mmlab.model.wheeled_arm",
           "mmlab.control.computed_torque"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS, verbose=False)
    assert result.failed == 0, "{}: {} of {} examples failed (run python -m doctest -v on it)".format(
        name, result.failed, result.attempted)


def test_the_listed_modules_have_examples():
    """A module listed above whose examples were all removed is a list to fix, not a silent pass."""
    empty = [name for name in MODULES if doctest.testmod(importlib.import_module(name), verbose=False).attempted == 0]
    assert not empty, empty
