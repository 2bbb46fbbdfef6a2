"""Checks of the exercise "arm forward kinematics and Jacobian" against mmlab.model.arm."""
import math

import numpy as np

from mmlab.grading import as_array, call_text, central_differences, check, expect, expect_close, random_inputs
from mmlab.model import arm
from mmlab.params import preset

TITLE = "Arm forward kinematics and Jacobian"
FUNCTIONS = ("dh_transform", "arm_position", "arm_jacobian", "stretched_null_rates")

THESIS = preset("thesis")  # l1 = 0.06 m, l2 = l3 = 0.2 m (thesis Table 8.1)
LENGTHS = [THESIS.l1, THESIS.l2, THESIS.l3]
PI = math.pi

# Named poses [q1, q2, q3]: stretched, turned, raised, elbow bent, folded, the sources chapter's test pose
# (sources.html#arm-test-poses), a pose where cos(q3) and cos(q2 + q3) differ, the wrist on the waist axis
# (shoulder singularity).
POSES = [[0.0, 0.0, 0.0], [PI / 2, 0.0, 0.0], [0.0, PI / 2, 0.0], [0.0, 0.0, PI / 2], [0.3, 0.2, PI],
         [PI / 4, PI / 6, -PI / 3], [0.0, PI / 3, PI / 3], [-0.7, PI / 4, PI / 2]]
FD_STEP = 1e-6  # rad, central differences
P_ROWS, Q_COLUMNS, DH_INDEX = ("p_x", "p_y", "p_z"), ("q1", "q2", "q3"), ("0", "1", "2", "3")


def _params(lengths):
    """A parameter set with these link lengths [l1, l2, l3], for the reference functions."""
    return THESIS.replace(l1=lengths[0], l2=lengths[1], l3=lengths[2])


def _random_cases(seed, count):
    """(joint angles, link lengths) pairs: angles in [-pi, pi], l1 in [0, 0.3] m, l2 and l3 in [0.05, 0.6] m."""
    angles = np.round(random_inputs(seed, count, [-PI] * 3, [PI] * 3), 4)  # rounded: readable in messages
    lengths = np.round(random_inputs(seed + 1, count, [0.0, 0.05, 0.05], [0.3, 0.6, 0.6]), 4)
    return [(a.tolist(), l.tolist()) for a, l in zip(angles, lengths)]


@check("dh_transform: identity, the four elementary motions, Table 4.2 row 1 and 20 random parameter sets",
       points=2, hint="Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha): the origin is (a cos theta, a sin theta, d) "
                      "and the twist alpha rotates the second and third columns about the new x axis")
def dh_transform_values(student):
    cases = [(0.0, 0.0, 0.0, 0.0), (PI / 2, 0.0, 0.0, 0.0), (0.0, 0.3, 0.0, 0.0), (0.0, 0.0, 0.2, 0.0),
             (0.0, 0.0, 0.0, PI / 2), (0.4, THESIS.l1, 0.0, PI / 2)]
    draws = np.round(random_inputs(21, 20, [-PI, -0.5, -0.5, -PI], [PI, 0.5, 0.5, PI]), 4)
    cases += [tuple(float(x) for x in row) for row in draws]
    for theta, d, a, alpha in cases:
        expect_close(student.dh_transform(theta, d, a, alpha), arm.dh_transform(theta, d, a, alpha),
                     call_text("dh_transform", theta, d, a, alpha), labels=(DH_INDEX, DH_INDEX))


@check("arm_position: stretched, turned, raised, bent, folded and the sources chapter's test pose (thesis lengths)",
       points=2, hint="the forearm's angle to the horizontal is q2 + q3: px = cos q1 (l2 cos q2 + l3 cos(q2 + q3)) "
                      "(eq. 4.20 prints cos q3 there); pz starts at the shoulder height l1")
def arm_position_fixed(student):
    for pose in POSES:
        expect_close(student.arm_position(pose, LENGTHS), arm.arm_position(pose, THESIS),
                     call_text("arm_position", pose, LENGTHS))


@check("arm_position: 30 random configurations and link lengths", points=1,
       hint="use the link_lengths you are given, all three: l1 only shifts pz, l2 and l3 set the reach")
def arm_position_random(student):
    for angles, lengths in _random_cases(31, 30):
        expect_close(student.arm_position(angles, lengths), arm.arm_position(angles, _params(lengths)),
                     call_text("arm_position", angles, lengths))


@check("the origin of your DH chain 0T1 1T2 2T3 (Table 4.2) is your arm_position", points=1,
       hint="row 1 of Table 4.2 is (alpha, a, d, theta) = (pi/2, 0, l1, q1), rows 2 and 3 are (0, l2, 0, q2) and "
            "(0, l3, 0, q3); the last column of the product is the end-effector position")
def dh_chain_matches_position(student):
    cases = [(pose, LENGTHS) for pose in POSES[3:6]] + _random_cases(41, 5)
    for angles, lengths in cases:
        (q1, q2, q3), (l1, l2, l3) = angles, lengths
        rows = [(q1, l1, 0.0, PI / 2), (q2, 0.0, l2, 0.0), (q3, 0.0, l3, 0.0)]
        chain = np.eye(4)
        for theta, d, a, alpha in rows:
            factor = expect_close(student.dh_transform(theta, d, a, alpha), arm.dh_transform(theta, d, a, alpha),
                                  call_text("dh_transform", theta, d, a, alpha), labels=(DH_INDEX, DH_INDEX))
            chain = chain @ factor
        want = arm.arm_position(angles, _params(lengths))
        mine = expect_close(student.arm_position(angles, lengths), want, call_text("arm_position", angles, lengths))
        expect_close(chain[:3, 3], mine,
                     "the origin of your chain dh_transform(row 1) @ dh_transform(row 2) @ dh_transform(row 3) at "
                     "joint_angles={}, link_lengths={}, compared with your arm_position (the lab's position is {}),"
                     .format(angles, lengths, np.round(want, 9).tolist()))


@check("arm_jacobian: the fixed poses (stretched, shoulder-singular ...) and 20 random cases",
       points=2, hint="column 1 is d/dq1 = (-py, px, 0); column 2 is (-cos q1 zeta, -sin q1 zeta, rho) with "
                      "zeta = l2 sin q2 + l3 sin(q2 + q3), a plus sign where eq. 4.22 prints a minus")
def arm_jacobian_values(student):
    cases = [(pose, LENGTHS) for pose in POSES] + _random_cases(51, 20)
    for angles, lengths in cases:
        expect_close(student.arm_jacobian(angles, lengths), arm.arm_jacobian(angles, _params(lengths)),
                     call_text("arm_jacobian", angles, lengths), labels=(P_ROWS, Q_COLUMNS))


@check("arm_jacobian agrees with central differences of your own arm_position", points=2,
       hint="J[i][j] = d p_i / d q_j: row i is a coordinate of the position, column j a joint; compare "
            "(arm_position(q + h e_j) - arm_position(q - h e_j)) / 2h with column j")
def jacobian_is_derivative(student):
    cases = [(POSES[5], LENGTHS), (POSES[6], LENGTHS)] + _random_cases(61, 6)
    for angles, lengths in cases:
        expect_close(student.arm_position(angles, lengths), arm.arm_position(angles, _params(lengths)),
                     "{} (the function the check differentiates)".format(call_text("arm_position", angles, lengths)))
        numeric = central_differences(student.arm_position, "arm_position", angles, FD_STEP, lengths)
        call = call_text("arm_jacobian", angles, lengths)
        jacobian = expect_close(student.arm_jacobian(angles, lengths), numeric,
                                "{}, compared with central differences of your arm_position (step {:g} rad),".format(
                                    call, FD_STEP), rtol=0.0, atol=1e-6, labels=(P_ROWS, Q_COLUMNS))
        expect_close(jacobian, arm.arm_jacobian(angles, _params(lengths)), call, rtol=0.0, atol=1e-6,
                     labels=(P_ROWS, Q_COLUMNS))


@check("stretched_null_rates: a unit vector the lab's Jacobian sends to zero at stretched configurations, for the "
       "thesis lengths and 5 random ones", points=2,
       hint="stretched, the shoulder moves the tip across the arm at (l2 + l3) dq2 and the elbow at l3 dq3; the waist "
            "always moves it, so dq1 = 0; scale the vector to length 1")
def stretched_null_values(student):
    lengths_list = [LENGTHS] + [l for _, l in _random_cases(71, 5)]
    generator = np.random.RandomState(72)
    for lengths in lengths_list:
        call = call_text("stretched_null_rates", lengths)
        rates = as_array(student.stretched_null_rates(lengths), (3,), call)
        expect(np.all(np.isfinite(rates)) and abs(float(np.linalg.norm(rates)) - 1.0) <= 1e-9,
               "{} returned {}, of length {:.9g}; expected a unit vector".format(
                   call, np.round(rates, 9).tolist(), float(np.linalg.norm(rates))))
        for _ in range(4):  # stretched configurations away from q2 = +-pi/2
            q1, q2 = round(generator.uniform(-PI, PI), 4), round(generator.uniform(-1.2, 1.2), 4)
            if generator.rand() < 0.5:
                q2 = round(q2 + PI, 4)  # stretched backwards
            angles = [q1, q2, 0.0]
            moved = arm.arm_jacobian(angles, _params(lengths)) @ rates
            expect(np.all(np.abs(moved) <= 1e-9 * (lengths[1] + lengths[2])),
                   "{} returned {}; at the stretched configuration {} (lengths {}) the lab's Jacobian moves the end "
                   "effector at J dq = {} m/s with these rates (expected zeros)".format(
                       call, np.round(rates, 9).tolist(), angles, lengths, np.round(moved, 9).tolist()))
