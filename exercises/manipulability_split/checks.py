"""Checks of the exercise "the manipulability split" against mmlab.control.resolved_rate and mmlab.model.arm."""
import math

import numpy as np

from mmlab.control import resolved_rate
from mmlab import kinematics
from mmlab.grading import (CheckFailed, Named, as_array, call_text, check, expect, expect_close, finite_number,
                           random_inputs)
from mmlab.model import base
from mmlab.model import arm
from mmlab.model.arm import manipulability_max
from mmlab.params import preset
from mmlab.sim.ee_reference import smooth_curve

TITLE = "The manipulability split between the base and the arm"
FUNCTIONS = ("arm_manipulability", "arm_share", "base_rates", "split_rates", "base_ee_velocity")

THESIS = preset("thesis")  # Table 8.1: l2 = l3 = 0.2 m, arm_offset d = 0.2 m; platform height assumed 0.6 m
ARM = {"l2": THESIS.l2, "l3": THESIS.l3}
A = THESIS.arm_offset
W_MAX, BEST_Q3, BEST_Q2 = manipulability_max(THESIS.l2, THESIS.l3)  # 0.01232 m^3 at q3 = 70.5 deg
# scenarios/mm_case1_smooth.yaml (assumed values there, sources.html#case-i-curve): the Case I curve, its start
# posture, the end-effector gain and the damping.
CURVE = dict(start=(1.0, 0.5, 1.0), forward_speed=0.04, sway=0.25, dip=0.05, period=30.0)
Q_START = [0.6581 - 0.05, 0.5, 0.0, 0.0, 1.5754, -0.8 - 0.1]  # the scenario's start, moved 5 cm back, elbow bent
EE_GAIN, DAMPING = 2.0, 0.01
# The check's choices: 50 Hz, 8 s, and the band after 4 s (the lab's rates stay inside 0.11 mm from then on).
DT, DURATION, SETTLE_FROM, EE_TOLERANCE = 0.02, 8.0, 4.0, 0.001




JAC = Named("J(q)")


def _shown(values):
    """Values to 6 significant digits, for messages about a closed loop's state (the call got them whole)."""
    return [float("{:.6g}".format(v)) for v in values]


def _jacobian(q):
    return kinematics.task_jacobian(q, THESIS).tolist()


def _reference_w(q2, q3):
    return float(arm.manipulability([0.0, q2, q3], THESIS))


def _reference_base(theta, planar, share, offset):
    q = [0.0, 0.0, theta, 0.0, 0.3, 0.9]
    jac = kinematics.task_jacobian(q, THESIS).tolist()
    return resolved_rate.split_rates(q, jac, [planar[0], planar[1], 0.0], share, DAMPING, offset)[:2]


@check("arm_manipulability: stretched, folded, on the waist axis, the best posture, and 30 random postures",
       points=2,
       hint="w = l2 l3 |sin q3| |l2 cos q2 + l3 cos(q2 + q3)|: it is 0 with the arm stretched (q3 = 0) and with "
            "the end effector above the waist; take absolute values (w >= 0)")
def manipulability_values(student):
    cases = [(0.3, 0.0), (0.3, math.pi), (math.pi / 4, math.pi / 2), (0.0, math.pi / 2), (BEST_Q2, BEST_Q3),
             (-BEST_Q2, -BEST_Q3), (0.5, -1.2)]
    draws = random_inputs(51, 30, [-math.pi, -math.pi], [math.pi, math.pi], decimals=4)
    cases += [tuple(row) for row in draws.tolist()]
    for q2, q3 in cases:
        call = call_text("arm_manipulability", q2, q3, ARM)
        got = finite_number(student.arm_manipulability(q2, q3, ARM), call)
        expect_close(got, _reference_w(q2, q3), call, rtol=1e-9, atol=1e-12)


@check("arm_share: 1 at the best posture, 0 with the arm stretched, w / w_max on 20 random postures", points=1,
       hint="mu = w / w_max, never above 1, with w_max = {:.7f} m^3 passed in".format(W_MAX))
def share_values(student):
    cases = [(BEST_Q2, BEST_Q3, 1.0), (0.4, 0.0, 0.0)]
    for q2, q3 in random_inputs(52, 20, [-1.0, -2.5], [1.5, 2.5], decimals=4).tolist():
        cases.append((q2, q3, min(_reference_w(q2, q3) / W_MAX, 1.0)))
    cases.append((BEST_Q2, BEST_Q3, 1.0))
    for q2, q3, want in cases:
        call = call_text("arm_share", q2, q3, ARM, W_MAX)
        expect_close(finite_number(student.arm_share(q2, q3, ARM, W_MAX), call), want, call, rtol=1e-9, atol=1e-9)
    call = call_text("arm_share", BEST_Q2, BEST_Q3, ARM, 0.5 * W_MAX)
    expect_close(finite_number(student.arm_share(BEST_Q2, BEST_Q3, ARM, 0.5 * W_MAX), call), 1.0,
                 call + " (w is twice this w_max: mu stops at 1)", rtol=0.0, atol=1e-12)


@check("base_rates: ahead, sideways, turned, all to the arm, and 30 random cases", points=2,
       hint="the mount point moves at [[cos theta, -d sin theta], [sin theta, d cos theta]] [v, omega]; set that to "
            "(1 - share) [xdot_c, ydot_c] = [u_x, u_y] and solve: v = cos(theta) u_x + sin(theta) u_y, "
            "omega = (-sin(theta) u_x + cos(theta) u_y) / d")
def base_values(student):
    cases = [(0.0, [0.1, 0.0], 0.25), (0.0, [0.0, 0.1], 0.25), (math.pi / 2, [0.0, 0.1], 0.5),
             (math.pi / 2, [0.1, 0.0], 0.0), (0.7, [0.05, -0.08], 1.0)]
    for row in random_inputs(53, 30, [-math.pi, -0.3, -0.3, 0.0], [math.pi, 0.3, 0.3, 1.0], decimals=4).tolist():
        cases.append((row[0], row[1:3], row[3]))
    for theta, planar, share in cases:
        call = call_text("base_rates", theta, planar, share, A)
        expect_close(student.base_rates(theta, planar, share, A), _reference_base(theta, planar, share, A), call,
                     rtol=1e-9, atol=1e-12)


def _random_postures(seed, count):
    return random_inputs(seed, count, [-2.0, -2.0, -math.pi, -math.pi, -1.0, -2.5],
                                  [2.0, 2.0, math.pi, math.pi, 1.5, 2.5], decimals=4).tolist()


@check("split_rates: 30 random postures, velocities and shares against mmlab's split_rates", points=2,
       hint="first the base's [v, omega] (base_rates with velocity[:2]); then subtract what the base does to the "
            "end effector, J[:, :2] [v, omega] (turning swings the whole arm), and give the arm the rest by damped "
            "least squares on J[:, 2:]")
def split_values(student):
    postures = _random_postures(54, 30)
    extras = random_inputs(55, 30, [-0.2, -0.2, -0.1, 0.0], [0.2, 0.2, 0.1, 1.0], decimals=4).tolist()
    for q, row in zip(postures, extras):
        velocity, share = row[0:3], row[3]
        jac = _jacobian(q)
        want = resolved_rate.split_rates(q, jac, velocity, share, DAMPING, A)
        call = call_text("split_rates", q, JAC, velocity, share, DAMPING, A)
        expect_close(student.split_rates(q, jac, velocity, share, DAMPING, A), want, call, rtol=1e-8, atol=1e-10)


@check("split_rates: mu = 1 at the best posture stops the base; without damping J nu is the asked velocity",
       points=2,
       hint="the base's mount point must move at exactly (1 - mu) of the planar velocity, and the arm must make "
            "up the rest of the end effector's velocity, z included (the base cannot lift the end effector)")
def split_properties(student):
    q = [0.3, -0.2, 0.4, 0.5, BEST_Q2, BEST_Q3]
    velocity = [0.1, -0.05, 0.03]
    call = call_text("split_rates", q, JAC, velocity, 1.0, DAMPING, A)
    rates = as_array(student.split_rates(q, _jacobian(q), velocity, 1.0, DAMPING, A), (5,), call)
    expect(np.all(np.abs(rates[:2]) <= 1e-12),
           "{} returned base rates [v, omega] = {}; with mu = 1 (the arm at its best posture takes the whole "
           "planar velocity) the base must stand still".format(call, rates[:2].tolist()))
    postures = [p for p in _random_postures(56, 60)
                if abs(math.sin(p[5])) > 0.3 and abs(0.2 * math.cos(p[4]) + 0.2 * math.cos(p[4] + p[5])) > 0.1][:20]
    extras = random_inputs(57, len(postures), [-0.2, -0.2, -0.1, 0.0], [0.2, 0.2, 0.1, 1.0], decimals=4).tolist()
    for q, row in zip(postures, extras):
        velocity, share = row[0:3], row[3]
        jac = np.array(_jacobian(q))
        call = call_text("split_rates", q, JAC, velocity, share, 0.0, A)
        rates = as_array(student.split_rates(q, jac.tolist(), velocity, share, 0.0, A), (5,), call)
        expect_close(jac.dot(rates), velocity, "J times " + call, rtol=1e-9, atol=1e-9)
        theta = q[2]
        mount = [math.cos(theta) * rates[0] - A * math.sin(theta) * rates[1],
                 math.sin(theta) * rates[0] + A * math.cos(theta) * rates[1]]
        expect_close(mount, [(1.0 - share) * velocity[0], (1.0 - share) * velocity[1]],
                     "the mount point's velocity from the base rates of " + call, rtol=1e-9, atol=1e-12)


def _move(q, rates, dt):
    """The whole robot moved for dt at the held rates: the base on its exact arc, the joints at their rates."""
    return base.arc_step(q[:3], rates[0], rates[1], dt) + [q[3 + i] + rates[2 + i] * dt for i in range(3)]


@check("closed loop: the end effector on the Case I curve from 4 cm off, within 1 mm after 4 s", points=3,
       time_limit=10.0,
       hint="the check moves the robot with your split_rates and arm_share (mu = min(w / w_max, 1)) every 0.02 s; "
            "if the end effector lags or drifts, the arm is not making up all that the base does not do (J nu must "
            "equal the asked velocity)")
def closed_loop(student):
    steps = int(round(DURATION / DT))
    q = list(Q_START)
    worst, worst_t, start = 0.0, None, None
    for k in range(steps + 1):
        t = k * DT
        position, velocity = smooth_curve(t, **CURVE)
        position, velocity = position.tolist(), velocity.tolist()
        ee, jac = kinematics.ee_position(q, THESIS).tolist(), kinematics.task_jacobian(q, THESIS).tolist()
        error = math.sqrt(sum((position[i] - ee[i]) ** 2 for i in range(3)))
        if start is None:
            start = error
        if error > 1.0:
            raise CheckFailed("the end effector ran away: {:.3g} m from the curve at t = {:.2f} s".format(error, t))
        if t >= SETTLE_FROM - 1e-9 and error > worst:
            worst, worst_t = error, t
        if k == steps:
            break
        wanted = [velocity[i] + EE_GAIN * (position[i] - ee[i]) for i in range(3)]
        call = call_text("arm_share", *(_shown(q[4:6]) + [ARM, W_MAX]))
        share = finite_number(student.arm_share(q[4], q[5], ARM, W_MAX), call)
        expect_close(share, min(_reference_w(q[4], q[5]) / W_MAX, 1.0), "at t = {:.2f} s {}".format(t, call),
                     rtol=1e-9, atol=1e-9)
        call = call_text("split_rates", _shown(q), JAC, _shown(wanted), _shown([share])[0], DAMPING, A)
        rates = as_array(student.split_rates(q, [list(row) for row in jac], wanted, share, DAMPING, A), (5,), call)
        expect(np.all(np.isfinite(rates)), "{} returned {}, which is not finite (t = {:.2f} s)".format(
            call, rates.tolist(), t))
        theta = q[2]
        mount = [math.cos(theta) * rates[0] - A * math.sin(theta) * rates[1],
                 math.sin(theta) * rates[0] + A * math.cos(theta) * rates[1]]
        expect_close(mount, [(1.0 - share) * wanted[0], (1.0 - share) * wanted[1]],
                     "at t = {:.2f} s the mount point's velocity from the base rates of {}".format(t, call),
                     rtol=1e-9, atol=1e-12)
        q = _move(q, rates.tolist(), DT)
    final = math.sqrt(sum((a - b) ** 2 for a, b in zip(smooth_curve(DURATION, **CURVE)[0].tolist(),
                                                         kinematics.ee_position(q, THESIS))))
    summary = "started {:.3g} m off; {:.3g} m off at {:g} s".format(start, final, DURATION)
    expect(worst <= EE_TOLERANCE, "between {:g} s and {:g} s the end-effector error reached {:.3g} m at t = {:.2f} s; "
           "expected at most {:g} m ({})".format(SETTLE_FROM, DURATION, worst, worst_t, EE_TOLERANCE, summary))
    return summary


@check("base_ee_velocity: the base's own part of the end-effector velocity, J[:, :2] [v, omega], on 30 random "
       "postures, speeds and geometries", points=2,
       hint="driving moves the end effector at v (cos theta, sin theta, 0); turning swings it about the axle midpoint: "
            "omega times the horizontal lever (d cos theta + rho cos psi, d sin theta + rho sin psi) turned a quarter "
            "to the left, with psi = theta + q1; the base never moves it vertically")
def base_ee_velocity_values(student):
    postures = _random_postures(58, 30)
    draws = random_inputs(59, 30, [-0.5, -1.0, 0.05, 0.05, 0.05], [0.5, 1.0, 0.5, 0.6, 0.6], decimals=4).tolist()
    thesis = {"arm_offset": A, "l2": THESIS.l2, "l3": THESIS.l3}
    cases = [([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0, 1.0, thesis),
             ([1.0, 2.0, math.pi / 2, 0.0, BEST_Q2, BEST_Q3], 0.3, 0.0, thesis)]
    for q, row in zip(postures, draws):
        cases.append((q, row[0], row[1], {"arm_offset": row[2], "l2": row[3], "l3": row[4]}))
    for q, v, omega, geometry in cases:
        params = THESIS.replace(**geometry)
        want = kinematics.task_jacobian(q, params)[:, :2] @ np.array([v, omega])
        call = call_text("base_ee_velocity", q, v, omega, geometry)
        expect_close(student.base_ee_velocity(q, v, omega, geometry), want, call, rtol=1e-9, atol=1e-12)
