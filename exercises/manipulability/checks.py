"""Checks of the exercise "manipulability and singularities of the arm" against mmlab.model.arm."""
import math

import numpy as np

from mmlab.grading import as_array, check, expect, expect_close, finite_number, random_inputs
from mmlab.grading.protocol import short
from mmlab.model import arm
from mmlab.params import preset

TITLE = "Manipulability and singularities of the arm"
FUNCTIONS = ("manipulability", "singularity", "max_manipulability", "lost_direction")

THESIS = preset("thesis")  # l1 = 0.06 m, l2 = l3 = 0.2 m (thesis Table 8.1)
LENGTHS = [THESIS.l1, THESIS.l2, THESIS.l3]
PI = math.pi
KINDS = ("none", "elbow", "shoulder", "both")
# |det J| is exact to ~1e-17 m^3; sqrt(|det(J J^T)|) only to ~1e-8 m^3 at a singular pose (the rounding of det)
W_ATOL = 2e-8  # m^3


def _call(name, *args):
    """How a function was called, for messages: like call_text, without cutting the arguments short."""
    return "{}({})".format(name, ", ".join(short(a, 300) for a in args))


def _params(lengths):
    return THESIS.replace(l1=lengths[0], l2=lengths[1], l3=lengths[2])


def _random_lengths(seed, count):
    """[l1, l2, l3] with l1 in [0, 0.3] m and l2, l3 in [0.05, 0.6] m, rounded to be readable in messages."""
    return np.round(random_inputs(seed, count, [0.0, 0.05, 0.05], [0.3, 0.6, 0.6]), 4).tolist()


def _random_angles(seed, count):
    return np.round(random_inputs(seed, count, [-PI] * 3, [PI] * 3), 4).tolist()


def _shoulder_singular_q2(q3, lengths):
    """A shoulder angle that puts the end effector on the waist axis: l2 cos q2 + l3 cos(q2 + q3) = 0."""
    l2, l3 = lengths[1], lengths[2]
    return PI / 2 - math.atan2(l3 * math.sin(q3), l2 + l3 * math.cos(q3))


def _kind(angles, lengths, tolerance):
    """The lab's answer for singularity(), from mmlab.model.arm.arm_singularity_margins."""
    elbow, reach = arm.arm_singularity_margins(angles, _params(lengths))
    at_elbow, at_shoulder = elbow <= tolerance, reach <= tolerance * (lengths[1] + lengths[2])
    return KINDS[int(at_elbow) + 2 * int(at_shoulder)]


def _w(student, angles, lengths):
    call = _call("manipulability", angles, lengths)
    return finite_number(student.manipulability(angles, lengths), call), call


@check("manipulability: the sources chapter's test poses, the stretched and folded arm, and a pose where the printed "
       "formula fails", points=2,
       hint="w = |det J| = l2 l3 |sin q3| |l2 cos q2 + l3 cos(q2 + q3)|: sin q3, not the cos q3 the thesis prints; "
            "if you take sqrt(det(J J^T)), clip the determinant at 0 (it rounds below 0 at singular poses)")
def manipulability_fixed(student):
    _, q3_best, q2_best = arm.manipulability_max(THESIS.l2, THESIS.l3)  # note the order: (w, q3, q2)
    poses = [[PI / 4, PI / 6, -PI / 3],  # sources.html#arm-test-poses: det J = 0.012 m^3
             [0.0, 0.0, PI / 2],  # sources.html#arm-test-poses: det J = -0.008 m^3; the printed formula gives 0
             [0.0, 0.0, 0.0], [1.0, 0.5, PI],  # stretched, folded
             [0.0, PI / 2, 0.0],  # pointing straight up: both singularities
             [0.0, PI / 4, PI / 2],  # end effector on the waist axis
             [0.4, 1.2, -2.0], [0.0, q2_best, q3_best]]
    for pose in poses:
        got, call = _w(student, pose, LENGTHS)
        expect_close(got, arm.manipulability(pose, THESIS), call, rtol=1e-9, atol=W_ATOL)


@check("manipulability: 40 random configurations and link lengths", points=1,
       hint="use l2 and l3 from link_lengths (l1 does not enter), and return one number, not the Jacobian")
def manipulability_random(student):
    for angles, lengths in zip(_random_angles(71, 40), _random_lengths(72, 40)):
        got, call = _w(student, angles, lengths)
        expect_close(got, arm.manipulability(angles, _params(lengths)), call, rtol=1e-9, atol=W_ATOL)


@check("manipulability vanishes on the elbow and the shoulder singular sets, and nowhere else; the waist "
       "angle does not change it", points=2,
       hint="w has two factors: sin q3 (zero when the arm is stretched or folded) and the reach "
            "l2 cos q2 + l3 cos(q2 + q3) (zero when the end effector is on the waist axis); q1 enters neither")
def zero_exactly_on_singular_sets(student):
    lengths_list = [LENGTHS] + _random_lengths(81, 7)
    angles_list = _random_angles(82, 8)
    for k, (lengths, angles) in enumerate(zip(lengths_list, angles_list)):
        scale = arm.manipulability_max(lengths[1], lengths[2])[0]
        q1, q2, q3 = angles
        elbow = [q1, q2, PI if k % 2 else 0.0]
        shoulder = [q1, _shoulder_singular_q2(q3, lengths) + (PI if k % 3 == 0 else 0.0), q3]
        for pose, where in ((elbow, "the elbow singularity (sin q3 = 0)"),
                            (shoulder, "the shoulder singularity (l2 cos q2 + l3 cos(q2 + q3) = 0)")):
            got, call = _w(student, pose, lengths)
            expect(abs(got) <= 1e-6 * scale, "{} returned {}; this configuration is at {}, so w must be 0 "
                   "(within {:.2g} m^3)".format(call, short(got), where, 1e-6 * scale))
        want = float(arm.manipulability(angles, _params(lengths)))
        elbow_margin, reach = arm.arm_singularity_margins(angles, _params(lengths))
        if elbow_margin > 0.1 and reach > 0.1 * (lengths[1] + lengths[2]):
            for waist in (q1, q1 + 2.0, -1.3):
                pose = [waist, q2, q3]
                got, call = _w(student, pose, lengths)
                expect(got > 1e-3 * scale and abs(got - want) <= 1e-9 * want + W_ATOL,
                       "{} returned {}; away from both singular sets w is {:.9g} m^3, and the waist angle q1 "
                       "does not change it".format(call, short(got), want))


@check("singularity: stretched, folded, pointing up, end effector on the waist axis, and near misses", points=2,
       hint="elbow: |sin q3| <= tolerance; shoulder: |l2 cos q2 + l3 cos(q2 + q3)| <= tolerance (l2 + l3); "
            "'both' when both hold (a folded arm with l2 = l3 puts the end effector on the waist axis too)")
def singularity_fixed(student):
    cases = [([0.0, 0.0, 0.0], LENGTHS, 1e-9),  # stretched: elbow
             ([0.3, 0.2, PI], [0.06, 0.2, 0.3], 1e-9),  # folded, l2 != l3: elbow
             ([0.3, 0.2, PI], LENGTHS, 1e-9),  # folded, l2 = l3: both
             ([0.0, PI / 2, 0.0], LENGTHS, 1e-9),  # pointing up: both
             ([0.0, PI / 4, PI / 2], LENGTHS, 1e-9),  # end effector on the waist axis: shoulder
             ([0.0, 0.0, PI / 2], LENGTHS, 1e-9),  # well conditioned: none
             ([0.5, 0.3, 1e-3], LENGTHS, 1e-6),  # nearly stretched, tight tolerance: none
             ([0.5, 0.3, 1e-3], LENGTHS, 1e-2),  # ... a looser tolerance: elbow
             ([0.0, PI / 4 + 0.02, PI / 2], LENGTHS, 1e-2),  # 5.7 mm = 1.4 % of the full reach off the axis: none
             ([0.0, PI / 4 + 0.02, PI / 2], LENGTHS, 2e-2),  # ... within 2 %: shoulder
             ([0.3, 1.1192, 1.0], [0.1, 0.8, 0.7], 1.2e-2)]  # a long arm, 15.8 mm = 1.05 % off the axis: shoulder
    for angles, lengths, tolerance in cases:
        _expect_kind(student, angles, lengths, tolerance)


def _expect_kind(student, angles, lengths, tolerance):
    want = _kind(angles, lengths, tolerance)
    call = _call("singularity", angles, lengths, tolerance)
    got = student.singularity(angles, lengths, tolerance)
    expect(isinstance(got, str) and got in KINDS, "{} returned {}; expected one of the strings {}".format(
        call, short(got), ", ".join('"{}"'.format(k) for k in KINDS)))
    expect(got == want, '{} returned "{}"; expected "{}"'.format(call, got, want))


@check("singularity: 40 configurations near and away from the singular sets, at two tolerances", points=1,
       hint="compare |sin q3| with the tolerance itself, but the reach with tolerance (l2 + l3): it is a length")
def singularity_random(student):
    angles_list, lengths_list = _random_angles(91, 40), _random_lengths(92, 40)
    offsets = np.round(random_inputs(93, 40, [-0.08], [0.08]), 4)[:, 0].tolist()
    for k, (angles, lengths, offset) in enumerate(zip(angles_list, lengths_list, offsets)):
        q1, q2, q3 = angles
        if k % 3 == 1:  # near the elbow set
            angles = [q1, q2, round((PI if k % 2 else 0.0) + offset, 6)]
        elif k % 3 == 2:  # near the shoulder set
            angles = [q1, round(_shoulder_singular_q2(q3, lengths) + offset, 6), q3]
        tolerance = 0.05 if k % 2 else 0.02
        elbow, reach = arm.arm_singularity_margins(angles, _params(lengths))
        reach = reach / (lengths[1] + lengths[2])
        if min(abs(elbow - tolerance), abs(reach - tolerance)) < 1e-6:
            continue  # too close to the threshold to judge fairly
        _expect_kind(student, angles, lengths, tolerance)


@check("max_manipulability: the largest w, and a configuration where the lab's w reaches it", points=2,
       hint="at the best q2 the reach is sqrt(l2^2 + l3^2 + 2 l2 l3 c) with c = cos q3; maximise "
            "(1 - c^2)(l2^2 + l3^2 + 2 l2 l3 c) over c, then choose q2 so that the reach is that long")
def max_manipulability_values(student):
    for lengths in [LENGTHS, [0.06, 0.3, 0.15], [0.1, 0.12, 0.45]] + _random_lengths(101, 4):
        call = _call("max_manipulability", lengths)
        got = student.max_manipulability(lengths)
        try:
            w_got, q2, q3 = [float(x) for x in got]
        except (TypeError, ValueError):
            expect(False, "{} returned {}; expected [w_max, q2, q3], three numbers".format(call, short(got)))
        want = arm.manipulability_max(lengths[1], lengths[2])[0]
        expect_close(w_got, want, call + " (its w_max)", rtol=1e-6, atol=0.0)
        expect(0.0 < q3 < PI, "{} returned q3 = {!r}; expected 0 < q3 < pi".format(call, q3))
        reached = float(arm.manipulability([0.0, q2, q3], _params(lengths)))
        expect(abs(reached - want) <= 1e-6 * want,
               "{} returned (q2, q3) = ({!r}, {!r}), where w = {:.9g} m^3; the largest w is {:.9g} m^3".format(
                   call, q2, q3, reached, want))


def _lost_direction_cases():
    """(angles, lengths, where) on exactly one singular set: stretched, folded (l2 != l3), on the waist axis."""
    cases = [([0.0, 0.0, 0.0], LENGTHS, "stretched"), ([0.7, 0.4, 0.0], LENGTHS, "stretched"),
             ([0.3, 0.2, PI], [0.06, 0.2, 0.3], "folded"), ([0.0, PI / 4, PI / 2], LENGTHS, "on the waist axis")]
    for k, (angles, lengths) in enumerate(zip(_random_angles(111, 9), _random_lengths(112, 9))):
        q1, q2, q3 = angles
        if k % 3 == 0:
            cases.append(([q1, q2, 0.0], lengths, "stretched"))
        elif k % 3 == 1:
            if abs(lengths[1] - lengths[2]) < 0.05:
                lengths = [lengths[0], lengths[1], lengths[1] + 0.1]
            cases.append(([q1, q2, PI], lengths, "folded"))
        else:
            q3 = q3 if abs(math.sin(q3)) > 0.3 else q3 + 1.0
            cases.append(([q1, _shoulder_singular_q2(q3, lengths), q3], lengths, "on the waist axis"))
    return [(a, l, w) for a, l, w in cases
            if abs(float(np.cos(a[1]))) > 0.1 or w == "on the waist axis"]  # a stretched arm pointing up is both


@check("lost_direction: a unit vector the lab's J^T sends to zero, stretched, folded and on the waist axis",
       points=2,
       hint="stretched or folded, the tip cannot move along the line from the shoulder to the end effector; on the "
            "waist axis it cannot move horizontally across the arm's vertical plane, (-sin q1, cos q1, 0)")
def lost_direction_values(student):
    for angles, lengths, where in _lost_direction_cases():
        call = _call("lost_direction", angles, lengths)
        u = as_array(student.lost_direction(angles, lengths), (3,), call)
        expect(np.all(np.isfinite(u)) and abs(float(np.linalg.norm(u)) - 1.0) <= 1e-9,
               "{} returned {}, of length {:.9g}; expected a unit vector".format(
                   call, np.round(u, 9).tolist(), float(np.linalg.norm(u))))
        served = np.asarray(arm.arm_jacobian(angles, _params(lengths))).T @ u
        expect(np.all(np.abs(served) <= 1e-9 * (lengths[1] + lengths[2])),
               "{} returned {}; the configuration is {} and the lab's J^T u is {} m/rad (expected zeros: no joint "
               "may move the end effector along u)".format(call, np.round(u, 9).tolist(), where,
                                                          np.round(served, 9).tolist()))
