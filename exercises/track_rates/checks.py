"""Checks of the exercise "track rates and the pose rate" against mmlab.model.base."""
import numpy as np

from mmlab.grading import call_text, check, expect, expect_close, finite_number, random_inputs
from mmlab.model import base
from mmlab.params import preset

TITLE = "Track rates and the pose rate"
FUNCTIONS = ("body_velocity", "track_rates", "pose_rate", "turning_radius")

THESIS = preset("thesis")  # wheel radius 0.06 m, track width 0.3 m (thesis Table 8.1)
R, W = THESIS.wheel_radius, THESIS.track_width


def _body_velocity_cases(student, cases):
    for right, left, radius, width in cases:
        want = base.body_velocity_from_track_rates([right, left], radius, width)
        expect_close(student.body_velocity(right, left, radius, width), want,
                     call_text("body_velocity", right, left, radius, width))


@check("body_velocity: straight ahead, spinning in place, a left turn", points=1,
       hint="v is the mean track speed r (rate_right + rate_left) / 2; omega uses the full width W")
def body_velocity_fixed(student):
    _body_velocity_cases(student, [(10.0, 10.0, R, W), (5.0, -5.0, R, W), (8.0, 4.0, R, W)])


@check("body_velocity: 40 random rates and geometries", points=2,
       hint="check the sign: a faster right track turns the base counter-clockwise (omega > 0)")
def body_velocity_random(student):
    draws = random_inputs(11, 40, [-20.0, -20.0, 0.02, 0.1], [20.0, 20.0, 0.2, 1.0])
    _body_velocity_cases(student, [tuple(float(x) for x in row) for row in draws])


@check("track_rates: the inverse map on 40 random velocities", points=2,
       hint="solve the two equations of body_velocity for the rates: rate_right = (v + W omega / 2) / r")
def track_rates_random(student):
    draws = random_inputs(12, 40, [-1.0, -3.0, 0.02, 0.1], [1.0, 3.0, 0.2, 1.0])
    for v, omega, radius, width in (tuple(float(x) for x in row) for row in draws):
        want = base.track_rates_from_body_velocity([v, omega], radius, width)
        expect_close(student.track_rates(v, omega, radius, width), want,
                     call_text("track_rates", v, omega, radius, width))


@check("pose_rate: headings 0, pi/2 and 20 random poses", points=1,
       hint="xdot = v cos(theta), ydot = v sin(theta): the base moves along its heading only")
def pose_rate_values(student):
    poses = [[0.0, 0.0, 0.0], [1.0, -2.0, np.pi / 2]] + random_inputs(13, 20, [-5, -5, -np.pi], [5, 5, np.pi]).tolist()
    speeds = [(0.5, 0.0), (0.3, 0.2)] + random_inputs(14, 20, [-1, -2], [1, 2]).tolist()
    for pose, (v, omega) in zip(poses, speeds):
        want = base.pose_rate(pose, [v, omega])
        expect_close(student.pose_rate(pose, v, omega), want, call_text("pose_rate", pose, v, omega))


@check("driving with your pose_rate: 4 s on a circle of radius 0.5 m ends on the arc", points=2, time_limit=5.0,
       hint="integrating your pose_rate should trace a circle of radius v / omega")
def drive_on_circle(student):
    v, omega, dt, steps = 0.25, 0.5, 0.01, 400
    pose = np.array([0.0, 0.0, 0.0])
    for _ in range(steps):  # RK4 on the student's pose rate; the judge keeps the state
        k1 = np.asarray(student.pose_rate(pose.tolist(), v, omega), dtype=float)
        k2 = np.asarray(student.pose_rate((pose + 0.5 * dt * k1).tolist(), v, omega), dtype=float)
        k3 = np.asarray(student.pose_rate((pose + 0.5 * dt * k2).tolist(), v, omega), dtype=float)
        k4 = np.asarray(student.pose_rate((pose + dt * k3).tolist(), v, omega), dtype=float)
        pose = pose + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    t = steps * dt
    radius = v / omega
    want = [radius * np.sin(omega * t), radius * (1.0 - np.cos(omega * t)), omega * t]  # the exact arc
    expect_close(pose, want, "the pose after {:g} s at v = {:g} m/s, omega = {:g} rad/s".format(t, v, omega),
                 rtol=0.0, atol=1e-6)


def _radius_cases():
    """(rate_right, rate_left, radius, width): a left turn, a right turn, each track stopped, spinning in place,
    backing up, and 20 random cases with rates at least 1 rad/s apart (never a straight line)."""
    cases = [(10.0, 5.0, R, W), (5.0, 10.0, R, W), (10.0, 0.0, R, W), (0.0, 10.0, R, W), (5.0, -5.0, R, W),
             (-8.0, -4.0, R, W)]
    for row in random_inputs(15, 20, [-20.0, -20.0, 0.02, 0.1], [20.0, 20.0, 0.2, 1.0]).round(4).tolist():
        right, left, radius, width = row
        if abs(right - left) < 1.0:
            left = right + (1.0 if left >= right else -1.0)
        cases.append((right, round(left, 4), radius, width))
    return cases


@check("turning_radius: left and right turns, one track stopped, spinning in place, backing up, 20 random cases; "
       "the lab's base stays on your circle", points=2, time_limit=3.0,
       hint="the radius is v / omega: the wheel radius cancels; with the left track stopped the base pivots about "
            "it, W / 2 to the left; a spin in place has radius 0")
def turning_radius_values(student):
    poses = random_inputs(16, len(_radius_cases()), [-2.0, -2.0, -np.pi], [2.0, 2.0, np.pi]).round(4).tolist()
    for (right, left, radius, width), pose in zip(_radius_cases(), poses):
        call = call_text("turning_radius", right, left, radius, width)
        v, omega = base.body_velocity_from_track_rates([right, left], radius, width).tolist()
        got = float(expect_close(finite_number(student.turning_radius(right, left, radius, width), call),
                                 v / omega, call))
        centre = [pose[0] - got * np.sin(pose[2]), pose[1] + got * np.cos(pose[2])]
        moved = list(pose)
        for k in range(1, 11):  # the lab's exact arcs, 0.3 s each
            moved = base.arc_step(moved, v, omega, 0.3)
            distance = float(np.hypot(moved[0] - centre[0], moved[1] - centre[1]))
            expect(abs(distance - abs(got)) <= 1e-9 + 1e-9 * abs(got),
                   "{} returned {:.9g}: from pose {} the circle's centre is at {}, but after {:.1f} s at these rates "
                   "the lab's base is {:.9g} m from it".format(call, got, pose, np.round(centre, 6).tolist(),
                                                               0.3 * k, distance))
