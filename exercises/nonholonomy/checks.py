"""Checks of the exercise "nonholonomy: the Lie bracket and parallel parking" against mmlab.model.base."""
import math

import numpy as np

from mmlab.grading import as_array, call_text, central_differences, check, expect, expect_close, random_inputs
from mmlab.model import base
from mmlab.params import preset

TITLE = "Nonholonomy: the Lie bracket and parallel parking"
FUNCTIONS = ("track_fields", "track_bracket", "parking_manoeuvre", "parking_step")

THESIS = preset("thesis")  # wheel radius 0.06 m, track width 0.3 m (thesis Table 8.1)
R, W = THESIS.wheel_radius, THESIS.track_width
PI = math.pi
STEP = 1e-6  # rad or m: central differences of the fields
ROWS, TRACKS = ("x", "y", "theta"), ("g_R", "g_L")
SEGMENT_TIMES = (0.2, 0.1, 0.05, 0.025)  # s: t_s, each segment's duration (m driven, rad turned)



def _cases(seed, count):
    """(pose, wheel radius, track width): the thesis's base at named headings, then random poses and geometries."""
    cases = [([0.0, 0.0, 0.0], R, W), ([1.0, -2.0, PI / 2], R, W), ([0.5, 0.5, PI], R, W), ([0.0, 0.0, -2.0], R, W)]
    draws = random_inputs(seed, count, [-3.0, -3.0, -PI, 0.02, 0.1], [3.0, 3.0, PI, 0.2, 1.0], decimals=4).tolist()
    return cases + [(row[0:3], row[3], row[4]) for row in draws]


def _lab_fields(pose, radius, width):
    """The lab's [g_R, g_L]: S(q) (mmlab.model.base.base_nullspace) times the track-rate map."""
    return base.base_nullspace(pose) @ base.track_rate_matrix(radius, width)


def _field_jacobian(fields, pose, column):
    """d(column of fields)/dq at pose by central differences: 3x3."""
    out = np.zeros((3, 3))
    for j in range(3):
        ahead, behind = list(pose), list(pose)
        ahead[j] += STEP
        behind[j] -= STEP
        out[:, j] = (np.asarray(fields(ahead))[:, column] - np.asarray(fields(behind))[:, column]) / (2.0 * STEP)
    return out


def _bracket(fields, pose, first, second):
    """[g_first, g_second] = D g_second g_first - D g_first g_second of a 3x2 field function, numerically."""
    values = np.asarray(fields(pose))
    return (_field_jacobian(fields, pose, second) @ values[:, first]
            - _field_jacobian(fields, pose, first) @ values[:, second])


def _lab_track_bracket(pose, radius, width):
    return _bracket(lambda p: _lab_fields(p, radius, width), pose, 0, 1)


def _drive(pose, segments):
    """The pose after the segments [v, omega, duration], each on the lab's exact arc (mmlab.model.base.arc_step)."""
    for v, omega, duration in segments:
        pose = base.arc_step(pose, v, omega, duration)
    return pose


def _in_start_frame(start, end):
    """(along, left, turned): the displacement from start to end in the start pose's frame."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    c, s = math.cos(start[2]), math.sin(start[2])
    return c * dx + s * dy, -s * dx + c * dy, end[2] - start[2]


def _segments(student, epsilon):
    """The student's manoeuvre for t_s = epsilon, held to its form: 4 segments, pure drives and turns at unit rates."""
    call = call_text("parking_manoeuvre", epsilon)
    segments = as_array(student.parking_manoeuvre(epsilon), (4, 3), call)
    expect(np.all(np.isfinite(segments)), "{} returned {}, which is not finite".format(call, segments.tolist()))
    for k, (v, omega, duration) in enumerate(segments.tolist()):
        drive = abs(abs(v) - 1.0) <= 1e-12 and abs(omega) <= 1e-12
        turn = abs(v) <= 1e-12 and abs(abs(omega) - 1.0) <= 1e-12
        expect((drive or turn) and abs(duration - epsilon) <= 1e-12,
               "{} returned segment {} = {}; every segment must be [+-1, 0, t_s] (a drive) or [0, +-1, t_s] "
               "(a turn in place), held for t_s = {:g} s".format(call, k, [v, omega, duration], epsilon))
    expect(sum(1 for v, _, _ in segments.tolist() if abs(v) > 0.5) == 2,
           "{} returned {}; expected two drives and two turns".format(call, segments.tolist()))
    return segments.tolist(), call


@check("track_fields: S(q) times the track-rate map, on named headings and 20 random poses and geometries", points=1,
       hint="one sprocket alone at 1 rad/s gives v = r / 2 and omega = +r / W (right) or -r / W (left); then "
            "xdot = v cos(theta), ydot = v sin(theta), thetadot = omega")
def fields_values(student):
    for pose, radius, width in _cases(211, 20):
        call = call_text("track_fields", pose, radius, width)
        got = expect_close(student.track_fields(pose, radius, width), _lab_fields(pose, radius, width), call,
                           labels=(ROWS, TRACKS))
        slip = base.base_constraint_matrix(pose)[0] @ got
        expect(np.all(np.abs(slip) <= 1e-12), "{} returned fields that slide sideways: A(q) [g_R, g_L] = {} (expected "
               "zeros)".format(call, np.round(slip, 9).tolist()))


@check("track_bracket: the lab's [g_R, g_L] (central differences of its fields) on named headings and 20 random cases",
       points=2,
       hint="both fields depend on theta only, and d g_R / d theta = d g_L / d theta = (r / 2) (-sin theta, cos theta, "
            "0); the theta entries of the fields, +r / W and -r / W, pick those columns")
def bracket_values(student):
    for pose, radius, width in _cases(221, 20):
        call = call_text("track_bracket", pose, radius, width)
        expect_close(student.track_bracket(pose, radius, width), _lab_track_bracket(pose, radius, width), call,
                     rtol=1e-6, atol=1e-9)


@check("track_bracket agrees with central differences of your own track_fields, and with them spans all three "
       "directions", points=1,
       hint="(d g_L / dq) g_R - (d g_R / dq) g_L, with d g / dq the 3x3 Jacobian (rows x, y, theta; columns x, y, "
            "theta); the bracket is sideways, so det [g_R, g_L, bracket] is not zero")
def bracket_is_derivative(student):
    for pose, radius, width in _cases(231, 6)[2:]:
        lab = _lab_track_bracket(pose, radius, width)
        fields_call = call_text("track_fields", pose, radius, width)
        fields = expect_close(student.track_fields(pose, radius, width), _lab_fields(pose, radius, width),
                              fields_call + " (the function the check differentiates)", labels=(ROWS, TRACKS))
        jacobians = central_differences(student.track_fields, "track_fields", pose, STEP, radius, width)  # (3, 2, 3)
        numeric = jacobians[:, 1, :] @ fields[:, 0] - jacobians[:, 0, :] @ fields[:, 1]
        call = call_text("track_bracket", pose, radius, width)
        got = expect_close(student.track_bracket(pose, radius, width), numeric,
                           "{}, compared with central differences of your track_fields (step {:g}),".format(call, STEP),
                           rtol=0.0, atol=1e-8)
        expect_close(got, lab, call, rtol=1e-6, atol=1e-9)
        volume = float(np.linalg.det(np.column_stack((fields, got))))
        expect(abs(volume) > 1e-3 * abs(float(np.linalg.det(np.column_stack((fields, lab))))),
               "{} returned {}: with your fields it spans no volume (det [g_R, g_L, bracket] = {:.3g})".format(
                   call, np.round(got, 9).tolist(), volume))


@check("parking_manoeuvre: the lab drives it from 4 poses for 4 segment times; the heading comes back and the base "
       "moves t_s^2 to its left", points=2,
       hint="the flows of g_a, g_b, -g_a, -g_b in turn displace the base by t_s^2 [g_a, g_b]; with the drive g1 and "
            "the turn g2 of chapter 1, [g1, g2] = (sin theta, -cos theta, 0) points to the right, so swap the order "
            "(or the signs)")
def manoeuvre_steps(student):
    starts = [[0.0, 0.0, 0.0]] + random_inputs(241, 3, [-3.0, -3.0, -PI], [3.0, 3.0, PI], decimals=4).tolist()
    for epsilon in SEGMENT_TIMES:
        segments, call = _segments(student, epsilon)
        for start in starts:
            along, left, turned = _in_start_frame(start, _drive(start, segments))
            where = "the lab's base driving {} = {} from {}".format(call, segments, start)
            expect(abs(turned) <= 1e-12, "{} ends turned by {:.3g} rad; the heading must come back".format(
                where, turned))
            expect(abs(left - epsilon ** 2) <= 0.2 * epsilon ** 3,
                   "{} ends {:.6g} m to the left of its start (and {:.3g} m ahead); expected t_s^2 = {:.6g} m to "
                   "the left, within 0.2 t_s^3 = {:.3g} m".format(where, left, along, epsilon ** 2,
                                                                      0.2 * epsilon ** 3))


@check("parking_manoeuvre: halving t_s quarters the step to the left; the drift along the heading is third order",
       points=1,
       hint="the bracket term is t_s^2: at half the segment time the step is a quarter; the drift along the heading "
            "comes from the next, t_s^3, term of the expansion, so it falls eight-fold")
def manoeuvre_scaling(student):
    start = [0.3, -0.2, 0.7]
    steps = []
    for epsilon in SEGMENT_TIMES:
        segments, call = _segments(student, epsilon)
        steps.append((epsilon, call) + _in_start_frame(start, _drive(start, segments))[:2])
    for eps, call, along, left in steps:
        expect(left > 0.0, "driven by the lab from {}, {} moves the base {:.6g} m to its left: the step must go to "
               "the left".format(start, call, left))
    for (eps, call, along, left), (half, half_call, half_along, half_left) in zip(steps, steps[1:]):
        expect(abs(left / half_left - 4.0) <= 0.04,
               "driven by the lab from {}, {} moves the base {:.6g} m to its left and {} {:.6g} m: a ratio of {:.4g}; "
               "a t_s^2 step has the ratio 4".format(start, call, left, half_call, half_left,
                                                          left / half_left if half_left else float("inf")))
        expect(abs(half_along) <= 1e-12 or abs(along / half_along) >= 7.5,
               "driven by the lab from {}, {} drifts {:.6g} m along the heading and {} {:.6g} m: a ratio of {:.4g}; "
               "the drift must shrink at least like t_s^3 (ratio 8)".format(
                   start, call, along, half_call, half_along, along / half_along))


@check("parking_step: t_s^2 times the lab's bracket of the turn and drive fields, and within t_s^3 of the lab's "
       "integration of the manoeuvre, from 8 poses", points=2,
       hint="your manoeuvre's step is t_s^2 times a bracket of the drive field (cos theta, sin theta, 0) and the "
            "turn field (0, 0, 1), in the order you drive them: to the base's left, (-sin theta, cos theta, 0) at "
            "heading theta")
def step_prediction(student):
    fields = lambda p: base.base_nullspace(p)  # noqa: E731  (columns: drive g1, turn g2)
    poses = [[0.0, 0.0, 0.0], [1.0, 2.0, PI / 2]] + random_inputs(251, 6, [-3.0, -3.0, -PI],
                                                                             [3.0, 3.0, PI], decimals=4).tolist()
    for k, pose in enumerate(poses):
        epsilon = SEGMENT_TIMES[k % 3]
        want = epsilon ** 2 * _bracket(fields, pose, 1, 0)  # [g2, g1]: turn, drive, turn back, back up
        call = call_text("parking_step", pose, epsilon)
        got = expect_close(student.parking_step(pose, epsilon), want, call, rtol=1e-6, atol=1e-10)
        driven = [[0.0, 1.0, epsilon], [1.0, 0.0, epsilon], [0.0, -1.0, epsilon], [-1.0, 0.0, epsilon]]
        moved = np.array(_drive(pose, driven)) - np.array(pose)
        expect(float(np.max(np.abs(got - moved))) <= epsilon ** 3,
               "{} returned {}; the lab's base driving the manoeuvre {} from {} moves by {}, more than t_s^3 = {:.3g} "
               "away".format(call, np.round(got, 9).tolist(), driven, pose, np.round(moved, 9).tolist(), epsilon ** 3))
