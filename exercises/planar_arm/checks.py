"""Checks of the exercise "the planar arm's kinematics and manipulability" against mmlab.model.planar_manipulator."""
import math

import numpy as np

from mmlab.grading import (CheckFailed, as_array, call_text, central_differences, check, expect, expect_close,
                           finite_number, random_inputs)
from mmlab.model import planar_manipulator as pm
from mmlab.params import planar_preset

TITLE = "The planar arm's kinematics and manipulability"
FUNCTIONS = ("arm_position", "arm_jacobian", "manipulability", "link_frame_jacobian", "best_posture",
             "lost_direction")

PLANAR = planar_preset("planar-thesis")  # l_a = l_b = 0.2 m: the thesis's l2 and l3 (Table 8.1), re-posed
L_A, L_B = PLANAR.l_a, PLANAR.l_b
PI = math.pi
FD_STEP = 1e-6  # rad, central differences
P_ROWS, Q_COLUMNS = ("p_x", "p_y"), ("q1", "q2")

# Named poses [q1, q2]: stretched ahead, stretched to the left, the elbow at a right angle either way, folded,
# a pose where q2 and q1 + q2 differ, one where sin and cos are far apart.
POSES = [[0.0, 0.0], [PI / 2, 0.0], [0.0, PI / 2], [0.4, -PI / 2], [0.3, PI], [PI / 3, PI / 3], [-2.1, 0.7]]


def _random_cases(seed, count):
    """(q_arm, l_a, l_b): angles in [-pi, pi], lengths in [0.05, 0.6] m, rounded so messages show them whole."""
    angles = random_inputs(seed, count, [-PI, -PI], [PI, PI], decimals=4).tolist()
    lengths = random_inputs(seed + 1, count, [0.05, 0.05], [0.6, 0.6], decimals=4).tolist()
    return [(a, l[0], l[1]) for a, l in zip(angles, lengths)]


def _fixed_cases():
    return [(pose, L_A, L_B) for pose in POSES] + [(POSES[5], 0.3, 0.15), (POSES[6], 0.12, 0.45)]


def _lab_position(q_arm, l_a, l_b):
    return pm.planar_arm_position(q_arm, l_a, l_b)


def _lab_jacobian(q_arm, l_a, l_b):
    return pm.planar_arm_jacobian(q_arm, l_a, l_b)


def _rotation(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def _close(got, want, scale):
    return got.shape == np.shape(want) and bool(np.all(np.abs(got - want) <= 1e-9 * scale + 1e-12))


def _judged(got, want, call, diagnoses, scale, labels=None, atol=1e-12):
    """expect_close(got, want), and when it fails, the first diagnosis whose wrong answer ``got`` matches.

    diagnoses: (wrong answer, what it means) pairs; ``scale`` sets how close counts as a match."""
    try:
        return expect_close(got, want, call, rtol=1e-9, atol=atol, labels=labels)
    except CheckFailed as failure:
        array = np.array(got, dtype=float)
        for wrong, meaning in diagnoses:
            if _close(array, np.asarray(wrong, dtype=float), scale):
                raise CheckFailed("{}\n{}".format(failure, meaning))
        raise


def _position_diagnoses(q_arm, l_a, l_b):
    q1, q2 = q_arm
    return [([l_a * math.cos(q1) + l_b * math.cos(q2), l_a * math.sin(q1) + l_b * math.sin(q2)],
             "Link b points at q1 + q2 from the heading: q2 is its angle relative to link a, not to the heading."),
            (_lab_position([q1, q2], l_b, l_a), "You swapped the lengths: l_a is link a's (joint 1 to joint 2)."),
            (_lab_position([q1, q2], l_a, l_b)[::-1], "You swapped p_x and p_y: p_x = l_a cos q1 + l_b cos(q1 + q2).")]


def _jacobian_diagnoses(q_arm, l_a, l_b):
    want = _lab_jacobian(q_arm, l_a, l_b)
    col1, col2 = want[:, 0], want[:, 1]
    return [(want.T, "You returned J's transpose: row i is the coordinate p_i, column j the joint q_j."),
            (np.column_stack((col1, col1)), "Your Jacobian's column 2 is the derivative with respect to q1: joint 2 "
             "swings link b alone, so column 2 is [-l_b sin(q1 + q2), l_b cos(q1 + q2)]."),
            (np.column_stack((col2, col2)), "Your Jacobian's column 1 is the derivative with respect to q2: joint 1 "
             "swings the whole arm, so column 1 is p turned a quarter to the left, [-p_y, p_x]."),
            (np.column_stack((col2, col1)), "Your columns are swapped: column 1 is d p / d q1, column 2 d p / d q2."),
            (-want, "Every sign is flipped: d/dq cos(q) = -sin(q), and the angles grow counter-clockwise."),
            (np.column_stack((-col1, col2)), "Your column 1 has the wrong sign: joint 1 turning counter-clockwise "
             "moves the end effector to the left of the line from joint 1 to it, [-p_y, p_x]."),
            (np.column_stack((col1, -col2)), "Your column 2 has the wrong sign: joint 2 turning counter-clockwise "
             "moves the end effector to the left of link b, [-l_b sin(q1 + q2), l_b cos(q1 + q2)]."),
            (np.column_stack((col1, [-l_b * math.sin(q_arm[1]), l_b * math.cos(q_arm[1])])),
             "Column 2 uses q2 alone for link b's direction; link b points at q1 + q2.")]


@check("arm_position: stretched, folded, the elbow at right angles, and 30 random poses and link lengths", points=2,
       hint="p = [l_a cos q1 + l_b cos(q1 + q2), l_a sin q1 + l_b sin(q1 + q2)]: link b points at q1 + q2")
def position_values(student):
    for q_arm, l_a, l_b in _fixed_cases() + _random_cases(1201, 30):
        call = call_text("arm_position", q_arm, l_a, l_b)
        _judged(student.arm_position(q_arm, l_a, l_b), _lab_position(q_arm, l_a, l_b), call,
                _position_diagnoses(q_arm, l_a, l_b), l_a + l_b)


@check("arm_jacobian: the fixed poses and 30 random poses and link lengths", points=2,
       hint="column 1 is d p / d q1 = [-l_a sin q1 - l_b sin(q1 + q2), l_a cos q1 + l_b cos(q1 + q2)] (p turned a "
            "quarter left); column 2 is d p / d q2 = [-l_b sin(q1 + q2), l_b cos(q1 + q2)] (link b turned a quarter "
            "left)")
def jacobian_values(student):
    for q_arm, l_a, l_b in _fixed_cases() + _random_cases(1211, 30):
        call = call_text("arm_jacobian", q_arm, l_a, l_b)
        _judged(student.arm_jacobian(q_arm, l_a, l_b), _lab_jacobian(q_arm, l_a, l_b), call,
                _jacobian_diagnoses(q_arm, l_a, l_b), l_a + l_b, labels=(P_ROWS, Q_COLUMNS))


@check("arm_jacobian agrees with central differences of your own arm_position", points=2,
       hint="J[i][j] = d p_i / d q_j: compare (arm_position(q + h e_j) - arm_position(q - h e_j)) / 2h with column j")
def jacobian_is_derivative(student):
    for q_arm, l_a, l_b in [(POSES[5], L_A, L_B), (POSES[6], L_A, L_B)] + _random_cases(1221, 6):
        call = call_text("arm_position", q_arm, l_a, l_b)
        expect_close(student.arm_position(q_arm, l_a, l_b), _lab_position(q_arm, l_a, l_b),
                     call + " (the function the check differentiates)")
        numeric = central_differences(student.arm_position, "arm_position", q_arm, FD_STEP, l_a, l_b)
        call = call_text("arm_jacobian", q_arm, l_a, l_b)
        got = as_array(student.arm_jacobian(q_arm, l_a, l_b), (2, 2), call)
        where = "{}, compared with central differences of your arm_position (step {:g} rad),".format(call, FD_STEP)
        for j, name in enumerate(Q_COLUMNS):
            other = 1 - j
            if (np.all(np.abs(got[:, j] - numeric[:, j]) > 1e-6) and np.all(np.abs(got[:, j] - numeric[:, other])
                                                                            <= 1e-6)):
                raise CheckFailed("{} has column {} = {}, which is the derivative of your position with respect "
                                  "to {}, not {}".format(where, j + 1, np.round(got[:, j], 9).tolist(),
                                                         Q_COLUMNS[other], name))
            if np.any(np.abs(got[:, j] - numeric[:, j]) > 1e-6) and np.all(np.abs(got[:, j] + numeric[:, j]) <= 1e-6):
                raise CheckFailed("{} has column {} = {}: the derivative with respect to {} with its sign "
                                  "flipped".format(where, j + 1, np.round(got[:, j], 9).tolist(), name))
        jacobian = expect_close(got, numeric, where, rtol=0.0, atol=1e-6, labels=(P_ROWS, Q_COLUMNS))
        expect_close(jacobian, _lab_jacobian(q_arm, l_a, l_b), call, rtol=0.0, atol=1e-6, labels=(P_ROWS, Q_COLUMNS))


def _manipulability_diagnoses(q_arm, l_a, l_b):
    q2 = q_arm[1]
    return [(l_a * l_b * math.sin(q2), "That is det J itself, negative here; w = |det J| is never negative."),
            (l_a * l_b * abs(math.cos(q2)), "cos q2 where sin q2 belongs: w must vanish with the arm stretched "
                                            "(q2 = 0), where the columns of J are parallel."),
            (abs(float(np.linalg.det(_lab_jacobian(q_arm, l_a, l_b)))) + l_b * l_b * abs(math.sin(q2)),
             "The l_b^2 terms of det J cancel.")]


@check("manipulability: stretched, folded, at a right angle, and 30 random poses and link lengths", points=2,
       hint="w = |det J| = l_a l_b |sin q2|: zero with the arm stretched (q2 = 0) or folded (q2 = pi), largest with "
            "the links at a right angle")
def manipulability_values(student):
    for q_arm, l_a, l_b in _fixed_cases() + _random_cases(1231, 30):
        call = call_text("manipulability", q_arm, l_a, l_b)
        got = finite_number(student.manipulability(q_arm, l_a, l_b), call)
        _judged(got, float(pm.planar_manipulability(q_arm, l_a, l_b)), call,
                _manipulability_diagnoses(q_arm, l_a, l_b), l_a * l_b)


@check("manipulability: the same w for every q1 (the lab's value at each), for 8 elbow angles and link lengths",
       points=1,
       hint="joint 1 turns the whole arm rigidly: J(q1, q2) = R(q1) J(0, q2), and det R(q1) = 1")
def manipulability_ignores_q1(student):
    for q_arm, l_a, l_b in _random_cases(1241, 8):
        want = float(pm.planar_manipulability(q_arm, l_a, l_b))
        for q1 in (q_arm[0], 0.0, 1.9, -2.7):
            pose = [q1, q_arm[1]]
            call = call_text("manipulability", pose, l_a, l_b)
            got = finite_number(student.manipulability(pose, l_a, l_b), call)
            expect(abs(got - want) <= 1e-9 * want + 1e-12,
                   "{} returned {!r}; w is {:.9g} m^2 at q2 = {} for every q1 (the lab's value; turning joint 1 "
                   "turns the arm without changing its shape)".format(call, got, want, q_arm[1]))


@check("link_frame_jacobian: R(q1) K(q2) is the lab's J(q1, q2) for 4 values of q1, at 12 elbow angles and lengths",
       points=2,
       hint="K(q2) = J(0, q2) = [[-l_b sin q2, -l_b sin q2], [l_a + l_b cos q2, l_b cos q2]]: the Jacobian seen from "
            "link a, whose x axis turns with q1")
def link_frame_values(student):
    cases = [(q_arm[1], l_a, l_b) for q_arm, l_a, l_b in _fixed_cases()[2:6] + _random_cases(1251, 8)]
    for q2, l_a, l_b in cases:
        call = call_text("link_frame_jacobian", q2, l_a, l_b)
        got = as_array(student.link_frame_jacobian(q2, l_a, l_b), (2, 2), call)
        want = _lab_jacobian([0.0, q2], l_a, l_b)
        diagnoses = [(want.T, "You returned K's transpose: rows p_x, p_y (in link a's frame), columns q1, q2."),
                     (_lab_jacobian([q2, 0.0], l_a, l_b), "That is J at q1 = q2, q2 = 0; K is J with q1 = 0 and "
                                                           "this elbow angle.")]
        _judged(got, want, call, diagnoses, l_a + l_b, labels=(P_ROWS, Q_COLUMNS))
        for q1 in (0.0, 0.8, -2.0, 3.0):
            expect_close(_rotation(q1) @ got, _lab_jacobian([q1, q2], l_a, l_b),
                         "R({}) times {} (the lab's J at q_arm = [{}, {}])".format(q1, call, q1, q2),
                         rtol=0.0, atol=1e-12, labels=(P_ROWS, Q_COLUMNS))


@check("best_posture: the lab's w at your elbow angle is its largest, l_a l_b, for the thesis's lengths and 5 others",
       points=1,
       hint="w = l_a l_b |sin q2| and |sin q2| <= 1: the parallelogram of J's columns encloses the most area when it "
            "is a rectangle, the links at a right angle; the answer is in rad")
def best_posture_values(student):
    lengths = [(L_A, L_B), (0.3, 0.15), (0.1, 0.5)] + [tuple(row) for row in
                                                       random_inputs(1261, 3, [0.05, 0.05], [0.6, 0.6], 4).tolist()]
    for l_a, l_b in lengths:
        call = call_text("best_posture", l_a, l_b)
        got = as_array(student.best_posture(l_a, l_b), (2,), call)
        expect(np.all(np.isfinite(got)), "{} returned {}; expected two finite numbers".format(call, got.tolist()))
        q2, w_max = float(got[0]), float(got[1])
        peak = pm.planar_manipulability_max(l_a, l_b)
        if abs(abs(q2) - 90.0) < 1e-6:
            raise CheckFailed("{} returned q2 = {!r}: degrees; the angle is in rad ({!r})".format(call, q2, peak.q2))
        reached = float(pm.planar_manipulability([0.0, q2], l_a, l_b))
        expect(abs(reached - peak.w) <= 1e-9 * peak.w,
               "{} returned q2 = {!r} rad, where the lab's w is {:.9g} m^2; the largest w is {:.9g} m^2{}".format(
                   call, q2, reached, peak.w, " (at q2 = 0 the arm is stretched: its reach is longest there, but "
                   "w = 0)" if reached < 1e-12 else ""))
        expect_close(w_max, peak.w, call + " (its w_max)", rtol=1e-9, atol=0.0)


def _singular_cases():
    """(q_arm, l_a, l_b) with w = 0: stretched (q2 = 0, 2 pi), folded (q2 = pi, -pi), l_a = l_b and not."""
    cases = [([0.0, 0.0], L_A, L_B), ([PI / 2, 0.0], L_A, L_B), ([0.7, PI], 0.3, 0.15), ([-1.2, -PI], L_A, L_B)]
    for k, (q_arm, l_a, l_b) in enumerate(_random_cases(1271, 10)):
        cases.append(([q_arm[0], (0.0, PI, 2.0 * PI, -PI)[k % 4]], l_a, l_b))
    return cases


@check("lost_direction: a unit vector the lab's J^T sends to zero, stretched and folded, for 14 poses and lengths",
       points=2,
       hint="stretched or folded, both joints move the end effector across link a, never along it: u = +-[cos q1, "
            "sin q1], in the arm base's frame")
def lost_direction_values(student):
    for q_arm, l_a, l_b in _singular_cases():
        call = call_text("lost_direction", q_arm, l_a, l_b)
        u = as_array(student.lost_direction(q_arm, l_a, l_b), (2,), call)
        expect(np.all(np.isfinite(u)) and abs(float(np.linalg.norm(u)) - 1.0) <= 1e-9,
               "{} returned {}, of length {:.9g}; expected a unit vector".format(
                   call, np.round(u, 9).tolist(), float(np.linalg.norm(u))))
        served = _lab_jacobian(q_arm, l_a, l_b).T @ u
        if np.any(np.abs(served) > 1e-9 * (l_a + l_b)):
            across = [-math.sin(q_arm[0]), math.cos(q_arm[0])]
            note = ""
            if abs(abs(float(np.dot(u, across))) - 1.0) <= 1e-9:
                note = (" That is the one direction the end effector can still move in (both columns of J lie along "
                        "it); the lost one is perpendicular to it.")
            elif abs(abs(float(u[0])) - 1.0) <= 1e-9 and abs(math.sin(q_arm[0])) > 1e-3:
                note = " The arm base's frame does not turn with q1: the lost direction does."
            raise CheckFailed("{} returned {}; this pose is {} and the lab's J^T u is {} m/rad (expected zeros: no "
                              "joint may move the end effector along u).{}".format(
                                  call, np.round(u, 9).tolist(), pm.planar_singularity(q_arm),
                                  np.round(served, 9).tolist(), note))
