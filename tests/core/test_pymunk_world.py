"""The pymunk engine's world (lab issue 12): two planar mobile manipulators rigidly grasping one beam.

Bounds below are measured on pymunk 7.4.0 with the default world (dt 5 ms, 5 substeps, 10 solver
iterations) and stated with a margin of about 3x; the measured figure is next to each.
"""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

if os.environ.get("CI"):  # CI installs the test extra: a missing pymunk there is a broken setup, not a skip
    import pymunk  # noqa: F401
else:
    pytest.importorskip("pymunk", reason="pymunk is a test dependency of the pymunk engine: pip install 'mmlab[test]' "
                                         "(pymunk==7.4.0)")

from mmlab.sim.pymunk_world import PymunkPairWorld, default_config  # noqa: E402

# a moderate asymmetric run: the robots drive and turn unequally, the joints push a little
ASYMMETRIC = np.array([[0.6, 0.4, 0.05, -0.03], [0.5, 0.55, -0.02, 0.04]])
PUSH = np.array([[1.0, 1.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0]])


@pytest.fixture(scope="module")
def asymmetric_run():
    return PymunkPairWorld().run(ASYMMETRIC, 5.0)


@pytest.fixture(scope="module")
def push_run():
    return PymunkPairWorld().run(PUSH, 2.0)


def test_the_module_imports_without_pymunk_and_names_the_lab_engine():
    code = ("import sys; sys.modules['pymunk'] = None\n"
            "import mmlab.sim.pymunk_world as w\n"
            "assert not w.pymunk_available()\n"
            "try:\n    w.PymunkPairWorld()\nexcept w.PymunkMissing as e:\n    print(e)\n"
            "else:\n    raise SystemExit('no error')\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(ROOT / "py_core")))
    assert done.returncode == 0, done.stderr
    assert "pymunk" in done.stdout and "`lab` engine" in done.stdout


def test_the_start_holds_both_grasps_and_at_rest_nothing_moves():
    world = PymunkPairWorld()
    start = world.state()
    assert np.abs(start["grasp_residual"]).max() < 1e-12
    out = world.run(np.zeros((2, 4)), 1.0)
    assert np.abs(out["q"] - start["q"]).max() < 1e-12        # measured 0
    assert np.abs(out["beam"] - start["beam"]).max() < 1e-12
    assert np.abs(out["wrench_world"][1:]).max() < 1e-9


def test_a_symmetric_push_moves_the_beam_along_its_normal_with_mirrored_grasp_wrenches(push_run):
    beam, wrench, wrist = push_run["beam"], push_run["wrench_world"][1:], push_run["wrench_wrist"][1:]
    assert beam[-1, 1] > 0.5                                   # it moves along +y (measured 1.09 m in 2 s)
    assert np.abs(beam[:, 0]).max() < 1e-6                     # not sideways (measured 4e-8 m)
    assert np.abs(beam[:, 2]).max() < 1e-6                     # not turning (measured 1.1e-7 rad)
    scale = np.abs(wrench).max()
    # mirror image in the beam's normal (world y axis): F_x and M change sign, F_y stays.  pymunk's solver
    # (Gauss-Seidel) visits the two grasps in turn: 1.0e-3 of the peak in the first steps, 2.6e-6 at 2 s
    mirror = wrench[:, 1] * np.array([-1.0, 1.0, -1.0])
    assert np.abs(wrench[:, 0] - mirror).max() < 3e-3 * scale
    assert np.abs(wrench[-50:, 0] - mirror[-50:]).max() < 1e-5 * scale
    mirror_wrist = wrist[:, 1] * np.array([1.0, -1.0, -1.0])  # in the wrist frames: F_y and M change sign
    assert np.abs(wrist[:, 0] - mirror_wrist).max() < 3e-3 * scale
    assert scale > 0.1


def test_the_axle_midpoints_do_not_slip_sideways(asymmetric_run):
    out = asymmetric_run
    assert np.abs(out["nu"][:, :, 1]).max() > 0.05             # the bases do turn (0.13 rad/s)
    # the solver's residual: the lateral velocity after each step (measured 1.5e-15 m/s)
    assert np.nanmax(np.abs(out["slip"])) < 1e-12
    # the lateral displacement over each step along the normal of the step's mean heading, over dt: pymunk's
    # Euler position update leaves about v omega h / 2 (measured 9.5e-5 m/s at v up to 1.5 m/s)
    assert np.nanmax(np.abs(out["slip_step"])) < 3e-4


def test_momentum_changes_by_the_tracks_and_the_grounds_no_slip_force(asymmetric_run):
    """The no-slip method is external (a kinematic ground body): the system's momentum changes by the track
    forces' impulses plus the ground's lateral impulses at the axles, and nothing else."""
    out = asymmetric_run
    gap = np.abs(out["momentum"] - out["momentum"][0] - out["external_impulse"])
    assert gap[:, :2].max() < 1e-9                             # linear [N s] (measured 1.4e-12)
    # angular about the origin [N m s] (measured 3.6e-4 of 6.7: the joints' drift of 1e-4 m times their forces)
    assert gap[:, 2].max() < 2e-3
    assert np.abs(out["external_impulse"][-1, :2]).max() > 10.0


def test_the_readings_are_the_constraints_impulses_over_the_step():
    """The ground force and the grasp wrenches read from the momentum balance equal, in magnitude, pymunk's own
    impulses of the groove, the grasp pivot and the grasp gear divided by the step (one substep per step)."""
    config = default_config()
    config["dt"], config["substeps"] = 0.001, 1
    out = PymunkPairWorld(config).run(ASYMMETRIC, 2.0)
    wrench, pymunk_force = out["wrench_world"][1:], out["pymunk_force"][1:]
    assert np.abs(np.hypot(wrench[..., 0], wrench[..., 1]) - pymunk_force[..., 0]).max() < 1e-8   # 4e-11 N
    assert np.abs(np.abs(wrench[..., 2]) - pymunk_force[..., 1]).max() < 1e-8                    # 3e-12 N m
    assert np.abs(np.abs(out["ground_force"][1:]) - pymunk_force[..., 2]).max() < 1e-8           # 7e-13 N
    assert np.nanmax(out["reading_residual"]) < 1e-8           # link a's unused balance (measured 3e-11 N m)
    assert pymunk_force[..., 0].max() > 1.0


def test_the_grasps_hold_over_five_seconds(asymmetric_run):
    res = asymmetric_run["grasp_residual"]
    assert np.abs(res[..., :2]).max() < 5e-4                   # [m] (measured 1.4e-4)
    assert np.abs(res[..., 2]).max() < 5e-6                    # [rad] (measured 4.5e-7)
    assert np.abs(asymmetric_run["beam"][-1, :2] - asymmetric_run["beam"][0, :2]).max() > 1.0


def _arm_only(q1, q2):
    config = default_config()
    config["robots"] = [{"q": [0.0, 0.0, 0.3, q1, q2], "grasped": False, "base_held": True}]
    config["dt"], config["substeps"] = 1e-4, 1
    return config


@pytest.mark.parametrize("tau1, tau2", [(1.0, 0.0), (0.0, 0.5), (0.4, -0.3)])
def test_a_joint_torque_gives_the_hand_computed_angular_acceleration_with_the_base_held(tau1, tau2):
    q1, q2 = 0.4, 0.9
    config = _arm_only(q1, q2)
    world = PymunkPairWorld(config)
    out = world.step([[0.0, 0.0, tau1, tau2]])
    measured = out["nu"][0, 2:] / config["dt"]                 # from rest: ddq = dq / dt after one step
    # by hand: link a a rod m_a, l_a about joint 1 (m l^2 / 3) plus the waist's inertia on the axis; link b a rod
    # m_b, l_b with its centre l_b / 2 out; at rest no velocity terms, so M(q2) ddq = tau
    ma, la, mb, lb = config["m_a"], config["l_a"], config["m_b"], config["l_b"]
    ia = ma * la ** 2 / 3.0 + config["I_waist"]
    ib = mb * lb ** 2 / 12.0
    c = mb * la * lb / 2.0 * math.cos(q2)
    m11 = ia + ib + mb * (la ** 2 + lb ** 2 / 4.0) + 2.0 * c
    m12 = ib + mb * lb ** 2 / 4.0 + c
    m22 = ib + mb * lb ** 2 / 4.0
    expected = np.linalg.solve([[m11, m12], [m12, m22]], [tau1, tau2])
    assert np.allclose(measured, expected, rtol=1e-6, atol=1e-9), (measured, expected)   # measured 1e-12 rel
    assert np.abs(out["nu"][0, :2]).max() == 0.0               # the base did not move
