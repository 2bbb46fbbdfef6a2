"""The lab's planar dynamics (lab issue 12, the ``lab`` engine): one robot's M(q), h and E, the closed chain's
multipliers, and the same world run in the lab engine and in pymunk.

Bounds are measured (the figure next to each) and stated with a margin of about 3x.
"""
import math

import numpy as np
import pytest

from mmlab.model import planar_dynamics as dyn
from mmlab.model import planar_manipulator as planar
from mmlab.model.actuation import input_matrix as spatial_input_matrix
from mmlab.model.base import track_rates_from_body_velocity
from mmlab.params import preset
from mmlab.sim.pair_lab_engine import LabPairWorld
from mmlab.sim.pymunk_world import default_config

from conftest import pymunk_world_class

# the moderate asymmetric run of tests/core/test_pymunk_world.py
ASYMMETRIC = np.array([[0.6, 0.4, 0.05, -0.03], [0.5, 0.55, -0.02, 0.04]])
DURATION = 3.0  # s, the cross-engine run
CONFIG = default_config()
MODEL = dyn.mass_model(CONFIG)
RNG_QS = np.random.RandomState(12).uniform(-2.0, 2.0, (5, 5))


@pytest.fixture(scope="module")
def lab_run():
    return LabPairWorld().run(ASYMMETRIC, DURATION)


# --- one robot ----------------------------------------------------------------------------------------------------

def _kinetic_energy_from_body_motion(q, qdot, eps=1e-6):
    """T computed without M: the mass centres from planar_manipulator.arm_points (the arm base, the elbow, the
    end effector; rods' centres at mid-length), their velocities by central differences of those positions
    along qdot, each body's yaw rate summed from the angles it turns with."""
    def centres(qq):
        base, elbow, tip = planar.arm_points(qq, MODEL)
        return np.array([base, base, 0.5 * (base + elbow), 0.5 * (elbow + tip)])

    v = (centres(q + eps * qdot) - centres(q - eps * qdot)) / (2.0 * eps)
    masses = [CONFIG["m_base"], CONFIG["m_waist"], CONFIG["m_a"], CONFIG["m_b"]]
    rates = [qdot[2], qdot[2] + qdot[3], qdot[2] + qdot[3], qdot[2] + qdot[3] + qdot[4]]
    inertias = [CONFIG["I_base"], CONFIG["I_waist"], CONFIG["m_a"] * CONFIG["l_a"] ** 2 / 12.0,
                CONFIG["m_b"] * CONFIG["l_b"] ** 2 / 12.0]
    return sum(0.5 * m * float(vi @ vi) + 0.5 * i * r * r for m, vi, i, r in zip(masses, v, inertias, rates))


@pytest.mark.parametrize("q", list(RNG_QS))
def test_the_mass_matrix_is_symmetric_positive_definite_and_the_hessian_of_the_kinetic_energy(q):
    m = dyn.mass_matrix(q, MODEL)
    assert np.abs(m - m.T).max() < 1e-14
    assert np.linalg.eigvalsh(m).min() > 3e-3                 # [kg m^2] (measured 0.010 at the smallest)
    # T is quadratic in qdot, so its Hessian is read exactly from sums of unit rates (polarization)
    e = np.eye(5)
    hess = np.array([[_kinetic_energy_from_body_motion(q, e[i] + e[j]) - _kinetic_energy_from_body_motion(q, e[i])
                      - _kinetic_energy_from_body_motion(q, e[j]) if i != j else
                      2.0 * _kinetic_energy_from_body_motion(q, e[i]) for j in range(5)] for i in range(5)])
    assert np.abs(hess - m).max() < 1e-9 * np.abs(m).max()    # measured 1.6e-10 of 57 kg (differencing)


@pytest.mark.parametrize("q", list(RNG_QS))
def test_the_velocity_terms_are_mdot_qdot_minus_the_gradient_of_the_kinetic_energy(q):
    qdot = np.array([0.7, -0.4, 1.3, -0.9, 1.6])
    eps = 1e-6
    mdot = (dyn.mass_matrix(q + eps * qdot, MODEL) - dyn.mass_matrix(q - eps * qdot, MODEL)) / (2.0 * eps)
    grad = np.array([0.5 * qdot @ ((dyn.mass_matrix(q + eps * e, MODEL) - dyn.mass_matrix(q - eps * e, MODEL))
                                   / (2.0 * eps)) @ qdot for e in np.eye(5)])
    expected = mdot @ qdot - grad
    h = dyn.velocity_terms(q, qdot, MODEL)
    assert np.abs(h - expected).max() < 2e-9 * np.abs(expected).max()   # measured 5.2e-10 relative
    # its power is 1/2 qdot Mdot qdot (Mdot - 2 C skew): measured 5.6e-10 relative
    assert abs(qdot @ h - 0.5 * qdot @ mdot @ qdot) < 2e-9 * np.abs(expected).max()


def test_the_input_matrix_is_the_base_models_and_the_power_at_the_actuators():
    q, nu, tau = RNG_QS[0], np.array([0.3, -0.7, 0.4, 1.1]), np.array([0.6, -0.2, 0.3, -0.5])
    e = dyn.input_matrix(q, MODEL)
    spatial = spatial_input_matrix(np.concatenate((q, [0.0])), preset("thesis"))
    assert np.abs(e[:3, :2] - spatial[:3, :2]).max() < 1e-15   # the tracks' rows: the lab's base model
    assert np.array_equal(e[3:, 2:], np.eye(2)) and not e[3:, :2].any() and not e[:3, 2:].any()
    rates = np.concatenate((track_rates_from_body_velocity(nu[:2], CONFIG["wheel_radius"], CONFIG["track_width"]),
                            nu[2:]))
    qdot = planar.nullspace(q) @ nu
    assert abs((e @ tau) @ qdot - tau @ rates) < 1e-12


def test_the_reduced_models_arm_block_is_the_hand_computed_arm_inertia():
    """Mbar's arm block (dq1, dq2) is tests/core/test_pymunk_world.py's hand-computed 2x2 inertia of the arm on a
    held base (link a a rod about joint 1 plus the waist, link b a rod l_b / 2 out); at rest hbar is zero."""
    q = np.array([0.0, 0.0, 0.3, 0.4, 0.9])
    red = dyn.reduced(q, np.zeros(4), MODEL)
    ma, la, mb, lb = CONFIG["m_a"], CONFIG["l_a"], CONFIG["m_b"], CONFIG["l_b"]
    c = mb * la * lb / 2.0 * math.cos(q[4])
    ib = mb * lb ** 2 / 12.0 + mb * lb ** 2 / 4.0
    arm = [[ma * la ** 2 / 3.0 + CONFIG["I_waist"] + ib + mb * la ** 2 + 2.0 * c, ib + c], [ib + c, ib]]
    assert np.abs(red.mass[2:, 2:] - arm).max() < 1e-14
    assert not red.bias.any()


# --- the closed chain ---------------------------------------------------------------------------------------------

def test_energy_is_conserved_in_the_closed_chain_with_zero_torques():
    world = LabPairWorld()
    world.set_velocity(np.random.RandomState(3).uniform(-0.5, 0.5, 11))
    out = world.run(np.zeros((2, 4)), 1.5)
    energy = out["energy"]
    assert energy[0] > 1.0                                     # 4.8 J of motion
    assert np.abs(out["nu"][-1] - out["nu"][0]).max() > 0.1    # and it redistributes
    # RK4 at 5 ms with Baumgarte's terms (5 rad/s): measured 4.0e-12 of E0 over 1.5 s
    assert np.abs(energy - energy[0]).max() < 1.2e-11 * energy[0]
    assert np.abs(out["grasp_residual"]).max() < 1e-10         # [m, rad] (measured 3.3e-11)


def test_the_multipliers_are_the_wrench_newtons_law_needs_on_the_beam(lab_run):
    """The beam's m_o a_o and I_o alpha_o equal the sum of the grasp wrenches turned onto it (third law, moments
    carried to its centre): at each state (the KKT solve) and over the run (accelerations by differences of the
    beam's velocity, against the reported step averages)."""
    out, beam = lab_run, dyn.beam_mass(CONFIG)
    world = LabPairWorld()
    inertia = np.array([beam.mass, beam.mass, beam.inertia])
    worst, scale = 0.0, 0.0
    for i in range(0, len(out["t"]), 60):
        z = planar.chain_coordinates(list(out["q"][i]), out["beam"][i])
        w = np.concatenate((out["nu"][i].reshape(-1), out["beam_velocity"][i]))
        acc = dyn.chain_accelerations(z, w, ASYMMETRIC, world.grasps, world.model, beam)
        wrench = dyn.beam_wrench_from_grasps(out["beam"][i], acc.wrenches, world.grasps)
        worst = max(worst, np.abs(inertia * acc.w_dot[8:] - wrench).max())
        scale = max(scale, np.abs(wrench).max())
    assert scale > 0.1 and worst < 1e-13                      # [N, N m] rounding (measured 9e-17 of 0.59 N)
    # over the run: the step's velocity change over dt against the step's average wrench; the forces agree to
    # rounding, the moment to the lever arm's change over the step (taken at the midpoint pose)
    mid = 0.5 * (out["beam"][1:] + out["beam"][:-1])
    wrench = dyn.beam_wrench_from_grasps(mid, out["wrench_world"][1:], world.grasps)
    newton = inertia * np.diff(out["beam_velocity"], axis=0) / world.dt
    assert np.abs(newton - wrench)[:, :2].max() < 1e-12           # [N] (measured 2.2e-14)
    assert np.abs(newton - wrench)[:, 2].max() < 1.2e-6           # [N m] (measured 4.1e-7 of 0.59)


def test_the_grasps_hold_in_the_lab_engine(lab_run):
    assert np.abs(lab_run["grasp_residual"]).max() < 1.5e-10  # [m, rad] (measured 4.7e-11 m)
    assert np.abs(lab_run["beam"][-1, :2] - lab_run["beam"][0, :2]).max() > 1.0


# --- the same world in both engines -------------------------------------------------------------------------------

def test_the_lab_engine_and_pymunk_agree_on_the_beams_path_and_the_grasp_wrenches(lab_run):
    """pymunk_world's default world and the lab engine from the same config, the same torques for 3 s.

    The lab engine is RK4 at 5 ms (halving its step changes the beam's path by 5e-10 m); pymunk is semi-implicit
    Euler at 1 ms substeps with 10 Gauss-Seidel iterations.  The differences are pymunk's: halving its substep
    halves them (3.6e-4 -> 1.8e-4 m, 1.6e-3 -> 8e-4 N); the first steps' wrench gap is its solver starting
    cold from rest (30 iterations remove it).
    """
    PymunkPairWorld = pymunk_world_class()

    lab, pm = lab_run, PymunkPairWorld(CONFIG).run(ASYMMETRIC, DURATION)
    assert np.allclose(lab["t"], pm["t"]) and np.abs(lab["q"][0] - pm["q"][0]).max() < 1e-12   # the same start
    travel = np.hypot(*(lab["beam"][-1, :2] - lab["beam"][0, :2]))
    assert travel > 1.0                                                        # measured 1.30 m
    gap = lab["beam"] - pm["beam"]
    assert np.hypot(gap[:, 0], gap[:, 1]).max() < 1.2e-3                       # [m] (measured 3.6e-4)
    assert np.abs(gap[:, 2]).max() < 4e-4                                      # [rad] (measured 1.2e-4)
    assert np.abs(lab["nu"] - pm["nu"]).max() < 3e-3                           # (measured 1.0e-3 rad/s on dq1)

    wl, wp = lab["wrench_world"][1:], pm["wrench_world"][1:]
    scale = np.abs(wp).max()
    assert scale > 1.0                                                         # measured 1.18 N
    diff = np.abs(wl - wp)
    assert diff[5:, :, :2].max() < 5e-3                                        # [N] (measured 1.6e-3)
    assert diff[5:, :, 2].max() < 1.2e-3                                       # [N m] (measured 3.9e-4)
    assert diff[:5].max() < 0.2                                                # the cold start (measured 0.059 N)
    wrist = np.abs(lab["wrench_wrist"][6:] - pm["wrench_wrist"][6:])
    assert wrist[..., :2].max() < 5e-3 and wrist[..., 2].max() < 1.2e-3       # (measured 1.6e-3 N, 3.9e-4 N m)


def test_both_engines_build_the_same_bodies_from_the_config():
    """pymunk_world's bodies (link a carries the waist) against the lab model's, each about a point they share."""
    PymunkPairWorld = pymunk_world_class()

    world = PymunkPairWorld(CONFIG)
    rob = world.robots[0]
    m, inertia = dyn.body_masses(MODEL), dyn.body_inertias(MODEL)
    q = world.state()["q"][0]
    centres = dyn.body_positions(q, MODEL)
    base, elbow, _ = planar.arm_points(q, MODEL)

    def about(body, point):   # a pymunk body's mass and its inertia about a world point
        c = np.array(body.local_to_world(body.center_of_gravity))
        return body.mass, body.moment + body.mass * float((c - point) @ (c - point))

    def lab_about(which, point):
        r = centres[which] - point
        return m[which].sum(), float((inertia[which] + m[which] * np.einsum("bi,bi->b", r, r)).sum())

    for body, which, point in ((rob.base, [0], base), (rob.link_a, [1, 2], base), (rob.link_b, [3], elbow)):
        assert np.allclose(about(body, point), lab_about(which, point), rtol=1e-12, atol=0.0)
    assert abs(world.beam.moment - dyn.beam_mass(CONFIG).inertia) < 1e-15
    assert world.beam.mass == dyn.beam_mass(CONFIG).mass
