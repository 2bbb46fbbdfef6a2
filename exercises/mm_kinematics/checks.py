"""Checks of the exercise "the mobile manipulator's end effector and task Jacobian" against mmlab.model."""
import math

import numpy as np

from mmlab.grading import as_array, call_text, central_differences, check, expect, expect_close, random_inputs
from mmlab.model import dynamics, kinematics
from mmlab.params import preset

TITLE = "The mobile manipulator's end effector and task Jacobian"
FUNCTIONS = ("ee_position", "ee_jacobian", "task_jacobian", "drive_null_motion")

THESIS = preset("thesis")  # d = 0.2 m, l1..l3 from Table 8.1; platform height 0.6 m assumed by the lab
KEYS = ("arm_offset", "platform_height", "l1", "l2", "l3")
GEOMETRY = {k: getattr(THESIS, k) for k in KEYS}
PI = math.pi
STEP = 1e-6  # central differences: rad or m in q, s along a motion
ROWS = ("x_e", "y_e", "z_e")
Q_COLUMNS = ("x", "y", "theta", "q1", "q2", "q3")
NU_COLUMNS = ("v", "omega", "dq1", "dq2", "dq3")

# Named configurations: home (arm stretched forward), the base turned, the arm turned back to world +x,
# the arm raised, the sources chapter's test configuration (sources.html#robot-test-pose), the shoulder
# singularity, the arm folded behind.
POSES = [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, PI / 2, 0.0, 0.0, 0.0], [1.0, 2.0, PI / 2, -PI / 2, 0.0, 0.0],
         [0.0, 0.0, 0.0, 0.0, PI / 2, 0.0], [1.0, 2.0, PI / 2, PI / 4, PI / 6, -PI / 3],
         [-0.5, 0.3, 2.0, 0.7, PI / 4, PI / 2], [0.2, -1.0, -0.6, PI, 0.4, -2.5]]


def _params(geometry):
    return THESIS.replace(**geometry)


def _random_cases(seed, count):
    """(q, geometry): x, y in [-3, 3] m, angles in [-pi, pi]; d in [0, 0.5], h in [0, 1], l1 in [0, 0.3],
    l2, l3 in [0.05, 0.6] m; rounded to be readable in messages."""
    qs = np.round(random_inputs(seed, count, [-3.0, -3.0] + [-PI] * 4, [3.0, 3.0] + [PI] * 4), 4).tolist()
    lows, highs = [0.0, 0.0, 0.0, 0.05, 0.05], [0.5, 1.0, 0.3, 0.6, 0.6]
    geometries = np.round(random_inputs(seed + 1, count, lows, highs), 4).tolist()
    return [(q, dict(zip(KEYS, g))) for q, g in zip(qs, geometries)]


def _fixed_cases():
    return [(q, GEOMETRY) for q in POSES]


@check("ee_position: home, base turned, arm turned back, arm raised, the sources chapter's test configuration "
       "(thesis geometry)", points=2,
       hint="the arm's azimuth in the world is theta + q1; the arm base is arm_offset ahead of the axle midpoint "
            "along the heading, and z_e starts at platform_height + l1")
def ee_position_fixed(student):
    for q, geometry in _fixed_cases():
        expect_close(student.ee_position(q, geometry), kinematics.ee_position(q, THESIS),
                     call_text("ee_position", q, geometry))


@check("ee_position: 30 random configurations and geometries", points=2,
       hint="read every length from the geometry dict (arm_offset, platform_height, l1, l2, l3); none is fixed")
def ee_position_random(student):
    for q, geometry in _random_cases(111, 30):
        expect_close(student.ee_position(q, geometry), kinematics.ee_position(q, _params(geometry)),
                     call_text("ee_position", q, geometry))


@check("ee_jacobian: the named configurations and 20 random ones, against eq. 4.27", points=2,
       hint="the theta column holds both swings: -d sin(theta) - rho sin(theta + q1) in x, "
            "d cos(theta) + rho cos(theta + q1) in y; the q1 column only the arm's")
def ee_jacobian_values(student):
    for q, geometry in _fixed_cases() + _random_cases(121, 20):
        expect_close(student.ee_jacobian(q, geometry), kinematics.ee_jacobian(q, _params(geometry)),
                     call_text("ee_jacobian", q, geometry), labels=(ROWS, Q_COLUMNS))


@check("ee_jacobian: central differences of your own ee_position; no base or waist motion lifts the end effector",
       points=1, hint="column j of J_v is the derivative of ee_position along q_j; row z_e has zeros in the "
                      "x, y, theta and q1 columns")
def ee_jacobian_is_derivative(student):
    for q, geometry in [(POSES[4], GEOMETRY)] + _random_cases(131, 5):
        expect_close(student.ee_position(q, geometry), kinematics.ee_position(q, _params(geometry)),
                     "{} (the function the check differentiates)".format(call_text("ee_position", q, geometry)))
        numeric = central_differences(student.ee_position, "ee_position", q, STEP, geometry)
        call = call_text("ee_jacobian", q, geometry)
        jac = expect_close(student.ee_jacobian(q, geometry), numeric,
                           call + ", compared with central differences of your ee_position (step {:g}),".format(STEP),
                           rtol=0.0, atol=1e-6, labels=(ROWS, Q_COLUMNS))
        expect(np.all(np.abs(jac[2, :4]) <= 1e-12),
               "{} has z_e row {}; its x, y, theta and q1 entries must be 0: driving, turning the base and turning "
               "the waist never lift the end effector".format(call, np.round(jac[2], 9).tolist()))
        expect_close(jac, kinematics.ee_jacobian(q, _params(geometry)), call, rtol=0.0, atol=1e-6,
                     labels=(ROWS, Q_COLUMNS))


@check("task_jacobian: J_v S on the named configurations and 20 random ones", points=2,
       hint="S maps nu = [v, omega, dq1, dq2, dq3] to qdot: the v column of J_v S is cos(theta) times J_v's x "
            "column plus sin(theta) times its y column, the others are J_v's theta, q1, q2, q3 columns")
def task_jacobian_values(student):
    for q, geometry in _fixed_cases() + _random_cases(141, 20):
        expect_close(student.task_jacobian(q, geometry), kinematics.task_jacobian(q, _params(geometry)),
                     call_text("task_jacobian", q, geometry), labels=(ROWS, NU_COLUMNS))


@check("task_jacobian predicts the end effector's velocity when the robot drives with nu", points=1,
       hint="move the robot along qdot = S(q) nu: the end effector moves at J_v S nu; a forward speed v alone "
            "moves it along the heading, never sideways")
def task_jacobian_predicts_motion(student):
    cases = _random_cases(151, 8)
    speeds = np.round(random_inputs(152, 8, [-1.0, -2.0, -1.0, -1.0, -1.0], [1.0, 2.0, 1.0, 1.0, 1.0]), 4).tolist()
    for (q, geometry), nu in zip(cases, speeds):
        params = _params(geometry)
        qdot = dynamics.nullspace(q) @ np.asarray(nu)
        moved = (kinematics.ee_position(np.asarray(q) + STEP * qdot, params)
                 - kinematics.ee_position(np.asarray(q) - STEP * qdot, params)) / (2.0 * STEP)
        call = call_text("task_jacobian", q, geometry)
        jac = as_array(student.task_jacobian(q, geometry), (3, 5), call)
        expect_close(jac @ np.asarray(nu), moved,
                     "{} @ nu with nu = {} (the end-effector velocity it predicts)".format(call, nu),
                     rtol=0.0, atol=1e-6)


def _well_conditioned(q, geometry):
    """The arm away from both singular sets: |sin q3| > 0.3 and the reach over 10 % of l2 + l3."""
    l2, l3 = geometry["l2"], geometry["l3"]
    reach = l2 * math.cos(q[4]) + l3 * math.cos(q[4] + q[5])
    return abs(math.sin(q[5])) > 0.3 and abs(reach) > 0.1 * (l2 + l3)


@check("drive_null_motion: nu = [1, 0, ...] that the lab's task Jacobian maps to zero, on named and 12 random "
       "configurations", points=2,
       hint="driving at v = 1 m/s moves the end effector at u(theta) = (cos theta, sin theta, 0); the arm's three "
            "columns of J_v S must cancel it: solve J[:, 2:] dq = -J[:, 0]")
def drive_null_values(student):
    cases = [(q, GEOMETRY) for q in POSES if _well_conditioned(q, GEOMETRY)]
    cases += [c for c in _random_cases(161, 30) if _well_conditioned(*c)][:12]
    for q, geometry in cases:
        call = call_text("drive_null_motion", q, geometry)
        nu = as_array(student.drive_null_motion(q, geometry), (5,), call)
        expect(np.all(np.isfinite(nu)) and abs(nu[0] - 1.0) <= 1e-12 and abs(nu[1]) <= 1e-12,
               "{} returned {}; expected [1, 0, dq1, dq2, dq3]: the base drives at 1 m/s without turning".format(
                   call, np.round(nu, 9).tolist()))
        moved = kinematics.task_jacobian(q, _params(geometry)) @ nu
        expect(np.all(np.abs(moved) <= 1e-9),
               "{} returned {}; with it the lab's task Jacobian moves the end effector at {} m/s (expected "
               "zeros)".format(call, np.round(nu, 9).tolist(), np.round(moved, 9).tolist()))
