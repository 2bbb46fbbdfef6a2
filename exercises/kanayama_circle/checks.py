"""Checks of the exercise "Kanayama backstepping on a circle" against mmlab.control.backstepping."""
import math

import numpy as np

from mmlab.control import backstepping
from mmlab.grading import CheckFailed, as_array, call_text, check, expect, expect_close, finite_number, random_inputs
from mmlab.model import base
from mmlab.model.base import compose_pose
from mmlab.sim.reference import circle

TITLE = "Kanayama backstepping on a circle"
FUNCTIONS = ("tracking_error", "kanayama_command", "steady_lateral_error")

# The closed loop of scenarios/base_circle.yaml (every value "assumed" there: sources.html#circle-reference and
# #kanayama-law; the thesis gives no gains, no radius, and starts on the path).
RADIUS, ANGULAR_RATE = 1.0, 0.25           # m, rad/s: v_r = 0.25 m/s
OFFSET = [-0.2, -0.2, 0.3]                 # along [m] (behind), lateral [m] (to the right), heading [rad] (left)
GAINS = {"K1": 2.0, "K2": 4.0, "K3": 4.0}  # 1/s, 1/m^2, 1/m
# The check's own choices: a 50 Hz control loop (the scenario runs at 100 Hz), 15 s of the run, and
# the band the error must keep after 10 s (the lab's run is inside 0.7 mm and 0.8 mrad from then on).
DT, DURATION, SETTLE_FROM = 0.02, 15.0, 10.0
POSITION_TOLERANCE, HEADING_TOLERANCE = 0.002, 0.002  # m, rad
RUNAWAY = 5.0  # m: a position error this large means the loop diverged


def _shown(values):
    """Values to 6 significant digits, for messages about the loop's state (the call got them whole)."""
    return [float("{:.6g}".format(v)) for v in values]


def _gain_tuple(gains):
    return (gains["K1"], gains["K2"], gains["K3"])


def _tracking_error_cases(student, cases):
    for pose, reference_pose in cases:
        want = backstepping.tracking_error(pose, reference_pose)
        expect_close(student.tracking_error(pose, reference_pose), want,
                     call_text("tracking_error", pose, reference_pose), rtol=1e-9, atol=1e-9)


@check("tracking_error: the robot at the origin, turned a quarter turn, and heading errors to wrap", points=2,
       hint="turn (x_r - x, y_r - y) by -theta into the robot's frame: e1 = cos(theta) dx + sin(theta) dy, "
            "e2 = -sin(theta) dx + cos(theta) dy; wrap e3 = theta_r - theta to [-pi, pi], e.g. with "
            "atan2(sin(e3), cos(e3))")
def tracking_error_fixed(student):
    _tracking_error_cases(student, [
        ([0.0, 0.0, 0.0], [1.0, 2.0, 0.5]),                      # robot frame = world frame
        ([0.0, 0.0, math.pi / 2], [1.0, 0.0, math.pi / 2]),      # facing +y: a point at +x is to the right
        ([1.0, -1.0, math.pi], [0.0, -1.0, math.pi]),            # facing -x: a point at -x is ahead
        ([0.5, 0.5, -3.0], [0.5, 0.5, 3.0]),                     # 6 rad of heading error is -0.283 rad
        ([2.0, -1.0, 0.3], [2.0, -1.0, 0.4 + 2.0 * math.pi]),   # a full turn more is the same heading
    ])


@check("tracking_error: 40 random poses and reference poses", points=1,
       hint="the error is the world-frame difference turned into the frame of the robot (by theta, the "
            "robot's heading, not theta_r); e3 in [-pi, pi]")
def tracking_error_random(student):
    poses = np.round(random_inputs(21, 40, [-3.0, -3.0, -math.pi], [3.0, 3.0, math.pi]), 4)  # (readable messages)
    references = np.round(random_inputs(22, 40, [-3.0, -3.0, -3.0 * math.pi], [3.0, 3.0, 3.0 * math.pi]), 4)
    _tracking_error_cases(student, [(p.tolist(), r.tolist()) for p, r in zip(poses, references)])


def _command_cases(student, cases):
    for error, reference_velocity, gains in cases:
        want = backstepping.kanayama_command(error, reference_velocity, _gain_tuple(gains))
        expect_close(student.kanayama_command(error, reference_velocity, gains), want,
                     call_text("kanayama_command", error, reference_velocity, gains), rtol=1e-9, atol=1e-9)


@check("kanayama_command: zero error, then one error component at a time", points=2,
       hint="with zero error the command is [v_r, omega_r]; e1 enters v_c through K1; e2 and sin(e3) enter "
            "omega_c through K2 v_r and K3 v_r (both scaled by v_r); v_c uses v_r cos(e3)")
def command_fixed(student):
    gains = {"K1": 2.0, "K2": 5.0, "K3": 3.0}  # distinct gains, so that a swapped one shows
    _command_cases(student, [
        ([0.0, 0.0, 0.0], [0.5, 0.2], gains),
        ([0.1, 0.0, 0.0], [0.5, 0.2], gains),
        ([0.0, 0.1, 0.0], [0.5, 0.2], gains),
        ([0.0, -0.1, 0.0], [0.5, 0.2], gains),
        ([0.0, 0.0, 0.3], [0.5, 0.2], gains),
        ([0.1, -0.2, 0.3], [0.4, -0.3], gains),
    ])


@check("kanayama_command: 40 random errors, reference velocities and gains", points=2,
       hint="v_c = v_r cos(e3) + K1 e1; omega_c = omega_r + K2 v_r e2 + K3 v_r sin(e3); read the gains "
            "from the dict by name")
def command_random(student):
    draws = np.round(random_inputs(23, 40, [-0.5, -0.5, -3.0, -1.0, -2.0, 0.5, 0.5, 0.5],
                                   [0.5, 0.5, 3.0, 1.0, 2.0, 5.0, 8.0, 5.0]), 4)
    cases = []
    for row in draws.tolist():
        cases.append((row[0:3], row[3:5], {"K1": row[5], "K2": row[6], "K3": row[7]}))
    _command_cases(student, cases)


@check("closed loop: from an offset start onto the 1 m circle, within 2 mm and 0.002 rad after 10 s", points=3,
       time_limit=10.0,
       hint="the check drives the base with your command every 0.02 s; if the base drifts away or circles, "
            "look at the signs of e2 and of the K2, K3 terms (a reference to the left must turn the base left)")
def closed_loop(student):
    steps = int(round(DURATION / DT))
    t = np.arange(steps + 1) * DT
    ref = circle(t, RADIUS, ANGULAR_RATE)
    ref_pose, ref_velocity = ref.pose.tolist(), ref.velocity.tolist()
    pose = compose_pose(ref.pose[0], OFFSET).tolist()
    worst_position = worst_heading = 0.0
    worst_position_t = worst_heading_t = None
    start = None
    for k in range(steps + 1):
        judged = backstepping.tracking_error(pose, ref_pose[k])  # the check's own error: its state, its judge
        position, heading = math.hypot(judged[0], judged[1]), abs(float(judged[2]))
        if start is None:
            start = position
        if position > RUNAWAY:
            raise CheckFailed("the base ran away: at t = {:.2f} s it was {:.3g} m from the reference (it started "
                              "{:.3g} m off)".format(t[k], position, start))
        if t[k] >= SETTLE_FROM - 1e-9:
            if position > worst_position:
                worst_position, worst_position_t = position, t[k]
            if heading > worst_heading:
                worst_heading, worst_heading_t = heading, t[k]
        if k == steps:
            break
        call = call_text("tracking_error", _shown(pose), _shown(ref_pose[k]))
        error = as_array(student.tracking_error(pose, ref_pose[k]), (3,), call)
        expect(np.all(np.isfinite(error)), "{} returned {}, which is not finite (t = {:.2f} s)".format(
            call, error.tolist(), t[k]))
        call = call_text("kanayama_command", _shown(error), _shown(ref_velocity[k]), GAINS)
        command = as_array(student.kanayama_command(error.tolist(), ref_velocity[k], GAINS), (2,), call)
        expect(np.all(np.isfinite(command)), "{} returned {}, which is not finite (t = {:.2f} s)".format(
            call, command.tolist(), t[k]))
        pose = base.arc_step(pose, float(command[0]), float(command[1]), DT)
    final = backstepping.tracking_error(pose, ref_pose[-1])
    summary = "start {:.3g} m off; at {:g} s: position error {:.3g} m, heading error {:.3g} rad".format(
        start, DURATION, math.hypot(final[0], final[1]), abs(float(final[2])))
    expect(worst_position <= POSITION_TOLERANCE,
           "between {:g} s and {:g} s the position error reached {:.3g} m at t = {:.2f} s; expected at most {:g} m "
           "({})".format(SETTLE_FROM, DURATION, worst_position, worst_position_t, POSITION_TOLERANCE, summary))
    expect(worst_heading <= HEADING_TOLERANCE,
           "between {:g} s and {:g} s the heading error reached {:.3g} rad at t = {:.2f} s; expected at most {:g} rad "
           "({})".format(SETTLE_FROM, DURATION, worst_heading, worst_heading_t, HEADING_TOLERANCE, summary))
    return "converged: {}".format(summary)


# The biased loop of steady_lateral_error: the lab's law, the base turning at omega_c + omega_b, from the reference's
# start, 40 s at 20 Hz (the fixed point does not depend on the step; every case is within 3e-8 of it by then, and
# its e2 moves less than 1e-9 m over the last 2 s).  (v_r, omega_r; gains; omega_b [rad/s]).
BIASED_CASES = [((0.25, 0.0), {"K1": 2.0, "K2": 4.0, "K3": 4.0}, 0.03),     # a straight line, the lab's gains
                ((0.25, 0.25), {"K1": 2.0, "K2": 4.0, "K3": 4.0}, -0.02),   # the scenario's circle
                ((0.5, -0.5), {"K1": 1.0, "K2": 10.0, "K3": 3.0}, 0.05),    # a clockwise circle, other gains
                ((0.5, 0.0), {"K1": 1.5, "K2": 2.0, "K3": 3.0}, -0.04)]     # a faster straight line
BIASED_DT, BIASED_DURATION = 0.05, 40.0


def _biased_lateral_error(reference_velocity, gains, bias):
    """e2 at the end of the lab's loop with the yaw-rate bias, and how much it still moved over the last 2 s."""
    v_r, omega_r = reference_velocity
    steps = int(round(BIASED_DURATION / BIASED_DT))
    t = np.arange(steps + 1) * BIASED_DT
    if omega_r == 0.0:
        ref_pose = np.stack((v_r * t, np.zeros_like(t), np.zeros_like(t)), axis=-1)
    else:
        ref_pose = circle(t, v_r / abs(omega_r), omega_r).pose
    velocity = np.array([v_r, omega_r])
    pose, trail = ref_pose[0].tolist(), []
    for k in range(steps + 1):
        error = backstepping.tracking_error_unchecked(np.array(pose), ref_pose[k])
        trail.append(float(error[1]))
        if k == steps:
            break
        command = backstepping.kanayama_command_unchecked(error, velocity, _gain_tuple(gains))
        pose = base.arc_step(pose, float(command[0]), float(command[1]) + bias, BIASED_DT)
    settled = trail[-int(round(2.0 / BIASED_DT)):]
    return trail[-1], max(settled) - min(settled)


@check("steady_lateral_error: the lab's loop with a yaw-rate bias settles at your e2, on two straight lines and two "
       "circles", points=2, time_limit=5.0,
       hint="at the steady state every error rate is zero and omega = omega_r: then K2 v_r e2 + K3 v_r sin(e3) = "
            "-omega_b; on a straight line e3 settles at 0, on a circle e1 and sin(e3) follow from the other two rates")
def steady_lateral_values(student):
    for reference_velocity, gains, bias in BIASED_CASES:
        call = call_text("steady_lateral_error", bias, list(reference_velocity), gains)
        got = finite_number(student.steady_lateral_error(bias, list(reference_velocity), gains), call)
        settled, spread = _biased_lateral_error(reference_velocity, gains, bias)
        expect(spread <= 1e-8, "the lab's biased loop has not settled for {} (e2 still moved {:.3g} m over the last "
               "2 s): the check cannot judge".format(call, spread))
        expect_close(got, settled, "{} (the lab's loop settles at e2 = {:.9g} m after {:g} s with v_r = {:g} m/s, "
                     "omega_r = {:g} rad/s)".format(call, settled, BIASED_DURATION, reference_velocity[0],
                                                     reference_velocity[1]), rtol=1e-6, atol=1e-9)
