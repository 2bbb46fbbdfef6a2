"""Checks of the exercise "the reduced mass matrix of the mobile manipulator" against mmlab.model.dynamics."""
import math

import numpy as np

from mmlab.grading import as_array, check, expect, expect_close, finite_number, random_inputs
from mmlab.grading.protocol import short
from mmlab.model import dynamics, kinematics
from mmlab.params import preset

TITLE = "The reduced mass matrix of the mobile manipulator"
FUNCTIONS = ("nullspace", "mass_matrix", "reduced_mass_matrix", "turning_inertia")

THESIS = preset("thesis")  # masses, lengths and d from thesis Table 8.1; inertias assumed by the lab (mmlab.params)
UGV = preset("thesis-ugv")  # the same base with a massless arm
USED = ("m_base", "m1", "m2", "m3", "I_base", "I1", "I2", "I3", "arm_offset", "l2", "l3")  # the keys M depends on
PI = math.pi
STEP = 1e-6  # s, central differences along a motion
Q_NAMES = ("x", "y", "theta", "q1", "q2", "q3")
NU_NAMES = ("v", "omega", "dq1", "dq2", "dq3")
# Named configurations: home, the sources chapter's test configuration (sources.html#robot-test-pose), arm
# raised over a turned base, arm folded back.
POSES = [[0.0] * 6, [1.0, 2.0, PI / 2, PI / 4, PI / 6, -PI / 3], [-0.5, 0.3, 2.0, 0.7, PI / 2, 0.0],
         [0.2, -1.0, -0.6, PI, 0.4, -2.5]]


def _student_params(params):
    """The dict the student receives: every parameter of the set, as plain floats."""
    return {k: float(v) for k, v in params.as_dict().items()}


def _describe(params):
    if params.name in ("thesis", "thesis-ugv"):
        return "params = preset '{}'".format(params.name)
    return "params = {{{}}} (the other keys as in preset 'thesis')".format(
        ", ".join("'{}': {:g}".format(k, getattr(params, k)) for k in USED))


def _call(name, q, params=None):
    if params is None:
        return "{}({})".format(name, short(q, 300))
    return "{}({}, params) with {}".format(name, short(q, 300), _describe(params))


def _random_q(seed, count):
    return np.round(random_inputs(seed, count, [-3.0, -3.0] + [-PI] * 4, [3.0, 3.0] + [PI] * 4), 4).tolist()


def _random_params(seed, count):
    """Random parameter sets (not the thesis's): masses, inertias and lengths over wide ranges, rounded."""
    lows = [10.0, 0.5, 0.5, 0.5, 0.5, 0.001, 0.001, 0.001, 0.0, 0.05, 0.05]
    highs = [100.0, 5.0, 5.0, 5.0, 5.0, 0.05, 0.05, 0.05, 0.5, 0.6, 0.6]
    draws = np.round(random_inputs(seed, count, lows, highs), 4)
    return [THESIS.replace(**dict(zip(USED, (float(x) for x in row)))) for row in draws]


def _matrix(student, name, q, params, shape):
    call = _call(name, q, params)
    if params is None:
        got = getattr(student, name)(q)
    else:
        got = getattr(student, name)(q, _student_params(params))
    return as_array(got, shape, call), call


def _kinetic_energy(q, nu, params):
    """T of the lab's robot moving at qdot = S(q) nu, from the speeds of the mass points and the turning rates.

    The points are the origins of the lab's frames (mmlab.model.kinematics.world_frames): the arm base (m_base),
    link 1 (m1, on the waist axis at height l1), link 2 (m2, the elbow), link 3 (m3, the end effector).  Their
    velocities are central differences along the motion; the inertias follow eq. 5.43 (sources.html#kinetic-energy).
    """
    q = np.asarray(q, dtype=float)
    qdot = dynamics.nullspace(q) @ np.asarray(nu, dtype=float)
    ahead = kinematics.world_frames(q + STEP * qdot, params)[1:, :3, 3]
    behind = kinematics.world_frames(q - STEP * qdot, params)[1:, :3, 3]
    speeds = np.sum(((ahead - behind) / (2.0 * STEP)) ** 2, axis=-1)
    masses = np.array([params.m_base, params.m1, params.m2, params.m3])
    yaw, yaw_links, pitch2, pitch3 = qdot[2], qdot[2] + qdot[3], qdot[4], qdot[4] + qdot[5]
    rotation = (params.I_base * yaw ** 2 + params.I1 * yaw_links ** 2 + params.I2 * (yaw_links ** 2 + pitch2 ** 2)
                + params.I3 * (yaw_links ** 2 + pitch3 ** 2))
    return 0.5 * float(np.dot(masses, speeds)) + 0.5 * rotation


@check("nullspace: S(q) on the named and 20 random configurations; A(q) S(q) = 0", points=1,
       hint="qdot = S nu with nu = [v, omega, dq1, dq2, dq3]: xdot = v cos(theta), ydot = v sin(theta), "
            "thetadot = omega, and the joint rates pass through; the track rates do not appear")
def nullspace_values(student):
    for q in POSES + _random_q(161, 20):
        got, call = _matrix(student, "nullspace", q, None, (6, 5))
        expect_close(got, dynamics.nullspace(q), call, labels=(Q_NAMES, NU_NAMES))
        slip = dynamics.constraint_matrix(q) @ got
        expect(np.all(np.abs(slip) <= 1e-12), "{} returned a matrix whose columns slide sideways: A(q) S = {} "
               "(expected zeros)".format(call, np.round(slip, 9).tolist()))


@check("mass_matrix: the named configurations with the preset 'thesis', and with the base-only preset",
       points=2, hint="M = sum_i m_i J_i^T J_i + M_rot with m_base and m1 at the arm base (arm_offset ahead of the "
                      "axle), m2 at the elbow, m3 at the end effector; keep the vertical velocities of m2 and m3 "
                      "(eq. 5.48 drops them in M55, M56, M66)")
def mass_matrix_fixed(student):
    for params in (THESIS, UGV):
        for q in POSES:
            got, call = _matrix(student, "mass_matrix", q, params, (6, 6))
            expect_close(got, dynamics.mass_matrix(q, params), call, labels=(Q_NAMES, Q_NAMES))


@check("mass_matrix: 20 random configurations and parameter sets", points=2,
       hint="read every mass, inertia and length from params; the link-1 inertia I1 turns with theta + q1 only, "
            "I2 also with q2, I3 also with q2 + q3")
def mass_matrix_random(student):
    for q, params in zip(_random_q(171, 20), _random_params(172, 20)):
        got, call = _matrix(student, "mass_matrix", q, params, (6, 6))
        expect_close(got, dynamics.mass_matrix(q, params), call, labels=(Q_NAMES, Q_NAMES))


@check("reduced_mass_matrix: S^T M S on the named configurations (both presets) and 20 random cases", points=2,
       hint="Mbar = S^T M S is 5x5 in nu = [v, omega, dq1, dq2, dq3]: its v row and column come from "
            "cos(theta) times M's x entries plus sin(theta) times its y entries; Mbar[0][0] is the total mass")
def reduced_values(student):
    zero = np.zeros(5)
    cases = [(q, p) for p in (THESIS, UGV) for q in POSES] + list(zip(_random_q(181, 20), _random_params(182, 20)))
    for q, params in cases:
        got, call = _matrix(student, "reduced_mass_matrix", q, params, (5, 5))
        expect_close(got, dynamics.reduced(q, zero, params)[0], call, labels=(NU_NAMES, NU_NAMES))


@check("reduced_mass_matrix: symmetric, positive definite, and nu^T Mbar nu / 2 is the robot's kinetic energy",
       points=2, hint="T = sum_i m_i |v_i|^2 / 2 plus the rotational terms; with qdot = S nu this is "
                      "nu^T (S^T M S) nu / 2: check that each mass's velocity is J_i S nu, vertical part included")
def reduced_energy(student):
    cases = [(POSES[1], THESIS), (POSES[3], THESIS)] + list(zip(_random_q(191, 6), _random_params(192, 6)))
    speeds = np.round(random_inputs(193, len(cases), [-1.0, -2.0, -2.0, -2.0, -2.0], [1.0, 2.0, 2.0, 2.0, 2.0]), 4)
    for (q, params), nu in zip(cases, speeds):
        got, call = _matrix(student, "reduced_mass_matrix", q, params, (5, 5))
        asymmetry = float(np.max(np.abs(got - got.T)))
        expect(asymmetry <= 1e-9 * max(1.0, float(np.max(np.abs(got)))),
               "{} returned a matrix that is not symmetric (largest |Mbar - Mbar^T| = {:.3g})".format(call, asymmetry))
        lowest = float(np.min(np.linalg.eigvalsh(0.5 * (got + got.T))))
        expect(lowest > 0.0, "{} returned a matrix that is not positive definite (smallest eigenvalue {:.6g}): "
               "some motion would have no kinetic energy".format(call, lowest))
        energy = _kinetic_energy(q, nu, params)
        mine = 0.5 * float(nu @ got @ nu)
        expect(abs(mine - energy) <= 1e-6 * energy,
               "{}: nu^T Mbar nu / 2 = {:.9g} J for nu = {}, but the robot moving with that nu has a kinetic energy "
               "of {:.9g} J".format(call, mine, nu.tolist(), energy))


@check("reduced_mass_matrix does not depend on where the base stands or which way it faces", points=1,
       hint="M(q) changes with theta, but S^T M S does not: in nu the base's motion is described in its own frame")
def reduced_is_invariant(student):
    arms = np.round(random_inputs(201, 3, [-PI] * 3, [PI] * 3), 4).tolist()
    places = np.round(random_inputs(202, 4, [-3.0, -3.0, -PI], [3.0, 3.0, PI]), 4).tolist()
    for joints, params in zip(arms, [THESIS] + _random_params(203, 2)):
        q_ref = [0.0, 0.0, 0.0] + joints
        first, first_call = _matrix(student, "reduced_mass_matrix", q_ref, params, (5, 5))
        expect_close(first, dynamics.reduced(q_ref, np.zeros(5), params)[0], first_call, labels=(NU_NAMES, NU_NAMES))
        for place in places:
            q = place + joints
            got, call = _matrix(student, "reduced_mass_matrix", q, params, (5, 5))
            expect_close(got, first, "{} (compared with your {})".format(call, first_call.split(" with ")[0]),
                         labels=(NU_NAMES, NU_NAMES))


@check("turning_inertia: Mbar's omega entry on the named configurations (both presets) and 12 random cases; the lab's "
       "robot turning in place at 1 rad/s has the kinetic energy it predicts", points=2,
       hint="turning in place, each mass m_i runs on a circle about the axle midpoint: sum m_i r_i^2 with r_i its "
            "horizontal distance from there (d for the arm base, |d u(theta) + rho_i u(psi)| for the elbow and the "
            "end effector), plus every inertia, I_base + I1 + I2 + I3; heights do not enter")
def turning_inertia_values(student):
    cases = [(q, p) for p in (THESIS, UGV) for q in POSES] + list(zip(_random_q(211, 12), _random_params(212, 12)))
    turn = np.array([0.0, 1.0, 0.0, 0.0, 0.0])
    for q, params in cases:
        call = _call("turning_inertia", q, params)
        got = finite_number(student.turning_inertia(q, _student_params(params)), call)
        expect_close(got, dynamics.reduced(q, np.zeros(5), params)[0][1, 1], call)
        energy = _kinetic_energy(q, turn, params)
        expect(abs(0.5 * got - energy) <= 1e-6 * energy,
               "{} returned {:.9g} kg m^2: turning in place at 1 rad/s would have a kinetic energy of {:.9g} J, but "
               "the lab's robot doing so has {:.9g} J".format(call, got, 0.5 * got, energy))
