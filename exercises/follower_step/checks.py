"""Checks of the exercise "one step of the follower" against mmlab.model.planar_manipulator and
mmlab.control.resolved_rate (the composition of the lab's functions that the step is)."""
import math
from collections import namedtuple

import numpy as np

from mmlab.control import resolved_rate
from mmlab.grading import CheckFailed, as_array, call_text, check, expect, expect_close, finite_number, random_inputs
from mmlab.model import planar_manipulator as pm
from mmlab.params import planar_preset

TITLE = "One step of the follower: from a wrist reading to the robot's rates"
FUNCTIONS = ("world_wrench_change", "arm_share", "base_rates", "follower_step")

PLANAR = planar_preset("planar-thesis")  # d = l_a = l_b = 0.2 m (thesis Table 8.1, the arm re-posed in the plane)
THESIS_ROBOT = {"arm_offset": PLANAR.arm_offset, "l_a": PLANAR.l_a, "l_b": PLANAR.l_b}
# The check's choices (the thesis names no gain): admittances that move the end effector a few cm/s for a change
# of a few N, and the chapter-7 scenarios' damping 0.01 (sources.html#redundancy-resolution).
GAINS = {"K_F": 0.01, "K_M": 0.1, "damping": 0.01}
PI = math.pi

Geometry = namedtuple("Geometry", "arm_offset l_a l_b")


def _geometry(robot):
    return Geometry(robot["arm_offset"], robot["l_a"], robot["l_b"])


def _rotation(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


# --- the lab's step, composed from its own functions ----------------------------------------------------------

def _lab_world_change(q, reading, reading0, robot):
    change = np.asarray(reading, dtype=float) - np.asarray(reading0, dtype=float)
    phi_e = float(pm.ee_pose(q, _geometry(robot))[2])
    # wrench_in_wrist_frame takes world to wrist, f_w = R(phi_e)^T f; the world's is the one it maps onto the change
    world = np.concatenate((_rotation(phi_e) @ change[:2], change[2:]))
    assert np.allclose(pm.wrench_in_wrist_frame(world, phi_e), change, rtol=0.0, atol=1e-12)
    return world


def _lab_share(q, robot):
    w = float(pm.planar_manipulability(q[3:], robot["l_a"], robot["l_b"]))
    return min(w / pm.planar_manipulability_max(robot["l_a"], robot["l_b"]).w, 1.0)


def _lab_base(q, planar_velocity, share, robot):
    return pm.base_velocity_for_arm_base(q, (1.0 - share) * np.asarray(planar_velocity, dtype=float),
                                         _geometry(robot))


def _lab_twist(q, reading, reading0, gains, robot):
    world = _lab_world_change(q, reading, reading0, robot)
    return np.array([gains["K_F"] * world[0], gains["K_F"] * world[1], gains["K_M"] * world[2]])


def _lab_step(q, reading, reading0, gains, robot):
    twist = _lab_twist(q, reading, reading0, gains, robot)
    jac = pm.task_jacobian(q, _geometry(robot)).tolist()
    return np.array(resolved_rate.split_rates(q, jac, twist.tolist(), _lab_share(q, robot), gains["damping"],
                                              robot["arm_offset"]))


# --- known slips: the step with one thing done wrong --------------------------------------------------------------

def _slipped_step(q, reading, reading0, gains, robot, slip):
    """The step as _lab_step computes it, with one slip (a name below); numbers only, for matching."""
    reading, reading0 = np.asarray(reading, dtype=float), np.asarray(reading0, dtype=float)
    change = reading - reading0 if slip != "reading" else reading
    phi_e = float(pm.ee_pose(q, _geometry(robot))[2])
    angle = {"transpose": -phi_e, "unrotated": 0.0, "heading": q[2]}.get(slip, phi_e)
    force = _rotation(angle) @ change[:2]
    twist = np.array([gains["K_F"] * force[0], gains["K_F"] * force[1],
                      (gains["K_F"] if slip == "moment_gain" else gains["K_M"]) * change[2]])
    share = _lab_share(q, robot)
    base_share = {"all_to_base": 0.0, "swapped": 1.0 - share}.get(slip, share)
    base = np.array(_lab_base(q, twist[:2], base_share, robot))
    if slip == "axle":
        u = (1.0 - share) * twist[:2]
        base = np.array([math.cos(q[2]) * u[0] + math.sin(q[2]) * u[1], 0.0])
    jac = pm.task_jacobian(q, _geometry(robot))
    rest = twist if slip == "no_base_part" else twist - jac[:, :2] @ base
    arm_jac = jac[:, 2:]
    if slip == "undamped":
        arm = np.linalg.pinv(arm_jac) @ rest
    elif slip == "position_rows":
        if abs(np.linalg.det(arm_jac[:2])) < 1e-9:
            return np.full(4, np.nan)  # singular: no such slip to match
        arm = np.linalg.solve(arm_jac[:2], rest[:2])
    else:
        damping = gains["damping"]
        arm = np.linalg.solve(arm_jac.T @ arm_jac + damping * damping * np.eye(2), arm_jac.T @ rest)
    return np.concatenate((base, arm))


SLIPS = [
    ("transpose", "Your step matches the twist rotated by -phi_e (R(phi_e)^T, the way wrench_in_wrist_frame goes: "
                  "world to wrist). The reading is in the wrist frame, so world = R(phi_e) F."),
    ("unrotated", "Your step matches the change used in wrist axes, unrotated: the wrist frame turns with the end "
                  "effector, world = R(phi_e) dF with phi_e = theta + q1 + q2."),
    ("heading", "Your step matches the change rotated by the heading theta alone: the wrist frame is turned by "
                "phi_e = theta + q1 + q2."),
    ("reading", "Your step matches the reading F itself: the follower answers the change dF = F - F0 (F0 is what "
                "it felt when it took the load)."),
    ("moment_gain", "Your step matches K_F applied to the moment: the angular rate is K_M dM_z."),
    ("all_to_base", "Your step matches the base taking the whole planar velocity: the arm base moves at (1 - mu) "
                    "of it."),
    ("swapped", "Your step matches the base taking mu of the planar velocity: mu is the arm's share, the base's "
                "is (1 - mu)."),
    ("axle", "Your step matches the base share computed at the axle (omega = 0: the axle midpoint cannot move "
             "sideways); steer the arm base, d ahead, which turning moves sideways."),
    ("no_base_part", "Your step matches an arm that ignores what the base does: turning the base swings the arm "
                     "and turns the end effector, so the arm answers dp_c - Jbar_b [v, omega]."),
    ("undamped", "Your step matches the undamped least-squares inverse: use the damping mu_d, "
                 "Jbar_a^T (Jbar_a Jbar_a^T + mu_d^2 I)^-1."),
    ("position_rows", "Your step matches an arm that serves the position rows alone: it does the rest of the twist, "
                      "angle included (three rows, least squares)."),
]


def _slip_note(got, q, reading, reading0, gains, robot):
    for slip, meaning in SLIPS:
        wrong = _slipped_step(q, reading, reading0, gains, robot, slip)
        if got.shape == wrong.shape and np.all(np.abs(got - wrong) <= 1e-8 * np.abs(wrong) + 1e-10):
            return "\n" + meaning
    return ""


# --- inputs --------------------------------------------------------------------------------------------------

def _states(seed, count):
    """q = [x, y, theta, q1, q2]: anywhere, any heading, any arm posture (rounded: readable in messages)."""
    return random_inputs(seed, count, [-3.0, -3.0, -PI, -PI, -3.0], [3.0, 3.0, PI, PI, 3.0], decimals=4).tolist()


def _readings(seed, count):
    """Wrist readings [F_x, F_y, M_z]: forces up to 15 N, moments up to 1.5 N m."""
    return random_inputs(seed, count, [-15.0, -15.0, -1.5], [15.0, 15.0, 1.5], decimals=3).tolist()


def _robots(seed, count):
    rows = random_inputs(seed, count, [0.1, 0.1, 0.1], [0.4, 0.4, 0.4], decimals=3).tolist()
    return [THESIS_ROBOT] + [{"arm_offset": r[0], "l_a": r[1], "l_b": r[2]} for r in rows[1:]]


def _gains(seed, count):
    rows = random_inputs(seed, count, [0.002, 0.02, 0.005], [0.02, 0.3, 0.1], decimals=4).tolist()
    return [GAINS] + [{"K_F": r[0], "K_M": r[1], "damping": r[2]} for r in rows[1:]]


# --- the checks ----------------------------------------------------------------------------------------------

@check("world_wrench_change: a pull along the wrist's x with the wrist turned, and 30 random states and readings",
       points=2,
       hint="dF = F - F0; its force is in the wrist frame, turned by phi_e = theta + q1 + q2 from the world, so "
            "world = R(phi_e) [dF_x, dF_y]; the moment about the vertical is the same in both frames")
def world_change_values(student):
    cases = [([0.0, 0.0, 0.0, 0.0, PI / 2], [2.0, 0.0, 0.0], [0.0, 0.0, 0.0]),  # wrist along world y
             ([1.0, -1.0, PI / 2, 0.3, -0.3], [5.0, 1.0, 0.2], [3.0, 1.0, 0.5]),  # wrist along world y, F0 subtracted
             ([0.0, 0.0, 0.4, 0.5, 1.2], [0.0, 3.0, -0.7], [0.0, 0.0, 0.0])]
    cases += list(zip(_states(1301, 30), _readings(1302, 30), _readings(1303, 30)))
    for q, reading, reading0 in cases:
        call = call_text("world_wrench_change", q, reading, reading0)
        got = as_array(student.world_wrench_change(q, reading, reading0), (3,), call)
        want = _lab_world_change(q, reading, reading0, THESIS_ROBOT)
        try:
            expect_close(got, want, call, rtol=1e-9, atol=1e-9)
        except CheckFailed as failure:
            phi_e = q[2] + q[3] + q[4]
            change = np.asarray(reading, dtype=float) - np.asarray(reading0, dtype=float)
            notes = [(np.concatenate((_rotation(-phi_e) @ change[:2], change[2:])),
                      "You rotated by -phi_e (R(phi_e)^T, the direction of wrench_in_wrist_frame: world to wrist); "
                      "the reading is in the wrist frame, so world = R(phi_e) F."),
                     (change, "You left the change in wrist axes; world = R(phi_e) dF."),
                     (np.concatenate((_rotation(q[2]) @ change[:2], change[2:])),
                      "You rotated by the heading theta alone; the wrist is turned by phi_e = theta + q1 + q2."),
                     (np.concatenate((_rotation(phi_e) @ np.asarray(reading[:2]), reading[2:])),
                      "You rotated the reading F itself; the change is dF = F - F0.")]
            for wrong, meaning in notes:
                if np.all(np.abs(got - wrong) <= 1e-9 * np.abs(wrong) + 1e-9):
                    raise CheckFailed("{}\n{}".format(failure, meaning))
            raise


@check("arm_share: stretched, folded, at a right angle, and 30 random postures and robots", points=1,
       hint="mu = min(w / w_max, 1) with w = l_a l_b |sin q2| and w_max = l_a l_b: |sin q2|, never negative")
def share_values(student):
    cases = [([0.0, 0.0, 0.0, 0.4, 0.0], THESIS_ROBOT), ([0.0, 0.0, 0.0, 0.4, PI], THESIS_ROBOT),
             ([0.0, 0.0, 0.0, -1.0, PI / 2], THESIS_ROBOT), ([0.0, 0.0, 1.0, 0.2, -PI / 2], THESIS_ROBOT)]
    cases += list(zip(_states(1311, 30), _robots(1312, 30)))
    for q, robot in cases:
        call = call_text("arm_share", q, robot)
        got = finite_number(student.arm_share(q, robot), call)
        try:
            expect_close(got, _lab_share(q, robot), call, rtol=1e-9, atol=1e-12)
        except CheckFailed as failure:
            if abs(got - math.sin(q[4])) <= 1e-9 and got < 0.0:
                raise CheckFailed("{}\nmu is never negative: w = |det J| = l_a l_b |sin q2|.".format(failure))
            if abs(got - robot["l_a"] * robot["l_b"] * abs(math.sin(q[4]))) <= 1e-12:
                raise CheckFailed("{}\nThat is w itself; divide by w_max = l_a l_b.".format(failure))
            raise


def _base_notes(got, q, planar_velocity, share, robot):
    c, s, d = math.cos(q[2]), math.sin(q[2]), robot["arm_offset"]
    u = (1.0 - share) * np.asarray(planar_velocity, dtype=float)
    right = np.array(_lab_base(q, planar_velocity, share, robot))
    notes = [(np.array(_lab_base(q, planar_velocity, 0.0, robot)),
              "Your base takes the whole planar velocity: it moves the arm base at (1 - mu) of it."),
             (np.array(_lab_base(q, planar_velocity, 1.0 - share, robot)),
              "Your base takes mu of the planar velocity: mu is the arm's share, (1 - mu) the base's."),
             (np.array([right[0], 0.0]), "You computed the base share at the axle: the axle midpoint cannot move "
                                         "sideways (omega = 0 there); the arm base, d ahead, moves sideways when the "
                                         "base turns, at d omega."),
             (np.array([right[0], right[1] * d]), "omega is (-sin theta u_x + cos theta u_y) / d: divide by d."),
             (np.array([right[0], -right[1]]), "omega has the wrong sign: turning counter-clockwise moves the arm "
                                               "base to the left of the heading."),
             (np.array([c * u[0] - s * u[1], s * u[0] + c * u[1]]), "That is R(theta) u: you need the inverse of "
                                                                    "the arm base's map, [[c, s], [-s/d, c/d]] u.")]
    for wrong, meaning in notes:
        if np.all(np.abs(got - wrong) <= 1e-9 * np.abs(wrong) + 1e-12):
            return "\n" + meaning
    return ""


@check("base_rates: ahead, sideways, turned, all to the arm, and 30 random cases and robots", points=2,
       hint="the arm base moves at [v cos theta - d omega sin theta, v sin theta + d omega cos theta]; set that to "
            "(1 - share) [xdot_c, ydot_c] = [u_x, u_y] and solve: v = cos(theta) u_x + sin(theta) u_y, "
            "omega = (-sin(theta) u_x + cos(theta) u_y) / d")
def base_values(student):
    zero = [0.0, 0.0, 0.0, 0.3, 1.0]
    cases = [(zero, [0.1, 0.0], 0.25, THESIS_ROBOT), (zero, [0.0, 0.1], 0.25, THESIS_ROBOT),
             ([1.0, 2.0, PI / 2, 0.0, 0.5], [0.0, 0.1], 0.5, THESIS_ROBOT),
             ([1.0, 2.0, PI / 2, 0.0, 0.5], [0.1, 0.0], 0.0, THESIS_ROBOT), (zero, [0.05, -0.08], 1.0, THESIS_ROBOT)]
    draws = random_inputs(1321, 30, [-0.3, -0.3, 0.0], [0.3, 0.3, 1.0], decimals=4).tolist()
    for q, row, robot in zip(_states(1322, 30), draws, _robots(1323, 30)):
        cases.append((q, row[:2], row[2], robot))
    for q, planar_velocity, share, robot in cases:
        call = call_text("base_rates", q, planar_velocity, share, robot)
        got = as_array(student.base_rates(q, planar_velocity, share, robot), (2,), call)
        try:
            expect_close(got, _lab_base(q, planar_velocity, share, robot), call, rtol=1e-9, atol=1e-12)
        except CheckFailed as failure:
            raise CheckFailed("{}{}".format(failure, _base_notes(got, q, planar_velocity, share, robot)))


def _step(student, q, reading, reading0, gains, robot):
    """The student's step judged against the lab's, with the known slips named; returns it as an array."""
    call = call_text("follower_step", q, reading, reading0, gains, robot)
    got = as_array(student.follower_step(q, reading, reading0, gains, robot), (4,), call)
    try:
        expect_close(got, _lab_step(q, reading, reading0, gains, robot), call, rtol=1e-8, atol=1e-10)
    except CheckFailed as failure:
        raise CheckFailed("{}{}".format(failure, _slip_note(got, q, reading, reading0, gains, robot)))
    return got


@check("follower_step: 40 random states, readings, gains and robots against the lab's split_rates on its task Jacobian",
       points=3,
       hint="world change (R(phi_e) dF), twist [K_F dF_x, K_F dF_y, K_M dM_z], mu, the base's [v, omega] from "
            "(1 - mu) of the planar twist at the arm base, then the arm: the damped least-squares inverse of the "
            "task Jacobian's arm columns (3 x 2) applied to twist - Jbar_b [v, omega]")
def step_values(student):
    cases = [([0.0, 0.0, 0.0, 0.3, 1.2], [4.0, -2.0, 0.3], [1.0, 1.0, 0.0], GAINS, THESIS_ROBOT)]
    cases += list(zip(_states(1331, 40), _readings(1332, 40), _readings(1333, 40), _gains(1334, 40),
                      _robots(1335, 40)))
    for q, reading, reading0, gains, robot in cases:
        _step(student, q, reading, reading0, gains, robot)


@check("prediction: stretched, the base moves the arm base at the whole planar velocity; at a right angle it "
       "stands still; a pure moment leaves the base still and turns the end effector its way, not in place", points=2,
       hint="stretched, mu = 0: the base takes everything planar (the arm still counter-turns q1 against the base's "
            "turn); at a right angle mu = 1 and the arm takes it all; a pure moment asks no planar velocity, so v = omega = 0 whatever mu is, and two joints cannot "
            "turn the end effector without moving it")
def prediction(student):
    geometry = _geometry(THESIS_ROBOT)
    for q, reading in zip(_states(1341, 6), _readings(1342, 6)):
        q = q[:4] + [0.0]  # stretched
        got = _step(student, q, reading, [0.0, 0.0, 0.0], GAINS, THESIS_ROBOT)
        planar = _lab_twist(q, reading, [0.0, 0.0, 0.0], GAINS, THESIS_ROBOT)[:2]
        moved = pm.arm_base_jacobian(q, geometry) @ got[:2]
        expect_close(moved, planar, "the arm base's velocity from the [v, omega] of {} (stretched: mu = 0, so the "
                     "base takes the whole planar velocity)".format(call_text("follower_step", q, reading,
                                                                              [0.0, 0.0, 0.0], GAINS, THESIS_ROBOT)),
                     rtol=1e-9, atol=1e-12)
    for k, (q, reading) in enumerate(zip(_states(1344, 4), _readings(1345, 4))):
        q = q[:4] + [(PI / 2, -PI / 2)[k % 2]]  # the elbow at a right angle: mu = 1
        call = call_text("follower_step", q, reading, [0.0, 0.0, 0.0], GAINS, THESIS_ROBOT)
        got = _step(student, q, reading, [0.0, 0.0, 0.0], GAINS, THESIS_ROBOT)
        expect(np.all(np.abs(got[:2]) <= 1e-12), "{} returned base rates [v, omega] = {}; with the elbow at a right "
               "angle mu = 1: the arm takes the whole twist and the base stands still".format(call, got[:2].tolist()))
    for q, moment in zip(_states(1343, 6), (0.8, -0.5, 1.2, -1.0, 0.3, -1.4)):
        q = q[:4] + [q[4] if abs(math.sin(q[4])) > 0.2 else q[4] + 1.0]  # not singular: the arm cannot turn in place
        reading = [1.5, -2.0, round(0.4 + moment, 6)]
        reading0 = [1.5, -2.0, 0.4]
        call = call_text("follower_step", q, reading, reading0, GAINS, THESIS_ROBOT)
        got = _step(student, q, reading, reading0, GAINS, THESIS_ROBOT)
        expect(np.all(np.abs(got[:2]) <= 1e-12), "{} returned base rates [v, omega] = {}; a pure moment asks no "
               "planar velocity, so the base stands still".format(call, got[:2].tolist()))
        delivered = pm.task_jacobian(q, geometry) @ got
        asked = GAINS["K_M"] * moment
        expect(0.0 < delivered[2] / asked < 1.0 and float(np.hypot(delivered[0], delivered[1])) > 1e-6,
               "with the rates of {} the end effector turns at {:.6g} rad/s (asked {:.6g}) and moves at {:.3g} m/s; "
               "two joints turn it the moment's way, a little slower than asked, and move it".format(
                   call, delivered[2], asked, float(np.hypot(delivered[0], delivered[1]))))
