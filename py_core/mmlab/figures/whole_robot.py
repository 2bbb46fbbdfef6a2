"""Figures of chapters 3 and 4: the whole robot's kinematics (what the base adds to the arm) and the
bare base's dynamics (the forces on it, seen from above).

Every number these figures show comes from the lab's parameters (preset ``thesis`` or ``thesis-ugv``)
and its model (:mod:`mmlab.model.base`, :mod:`mmlab.dynamics`); the poses and speeds drawn are drawing
choices, said so where they are made."""
from __future__ import annotations

import math

import numpy as np

from .. import dynamics
from ..model import base
from ..model.dynamics import point_mass_jacobians_unchecked, velocity_product_accelerations_unchecked
from ..params import preset
from ..viz.svg import ACCENT, INK, MUTED, PURPLE, WARM, Drawing, rich_text
from .registry import figure

BODY_LENGTH = 0.5  # the drawn body length [m] (the default appearance of the lab's 3D view, as in chapter 1)
TRACK_BAND = 0.03  # half the drawn width of a track belt [m]


def _draw_base(drawing, half_w, pose=(0.0, 0.0, 0.0)):
    """The base from above: two track belts W apart on the axle, the body between them, the axle dashed.
    Returns body(x, y), the map from body coordinates to the drawing."""
    c, s = math.cos(pose[2]), math.sin(pose[2])

    def body(x, y):
        return (pose[0] + c * x - s * y, pose[1] + s * x + c * y)

    length = BODY_LENGTH
    for side in (1.0, -1.0):
        drawing.polygon([body(-length / 2, side * half_w - TRACK_BAND), body(length / 2, side * half_w - TRACK_BAND),
                         body(length / 2, side * half_w + TRACK_BAND), body(-length / 2, side * half_w + TRACK_BAND)],
                        MUTED, 1.0, fill="#e4e7eb")
    drawing.polygon([body(-length / 2, -half_w + TRACK_BAND), body(length / 2, -half_w + TRACK_BAND),
                     body(length / 2, half_w - TRACK_BAND), body(-length / 2, half_w - TRACK_BAND)], MUTED, 1.0,
                    fill="#f5f7fa")
    drawing.line(body(0.0, -half_w - TRACK_BAND), body(0.0, half_w + TRACK_BAND), MUTED, 1.0, dash="4 3")
    return body


def _newtons(value):
    """A force or moment to one decimal, with a real minus sign."""
    return "{:.1f}".format(float(value) + 0.0).replace("-", "\u2212")


def _arm_base_velocity(q, nu, params):
    """The arm base's velocity in the world (x, y) for reduced velocities nu: J_c S(q) nu, the base mass's
    Jacobian (it sits at the arm base) times the null space of the no-slip constraint."""
    jac = point_mass_jacobians_unchecked(np.asarray(q, dtype=float), params)[0]
    return (jac @ dynamics.nullspace(q) @ np.asarray(nu, dtype=float))[:2]


@figure("arm-base-velocities")
def arm_base_velocities():
    """Chapter 3: what the base alone can do. Left, the axle midpoint: it moves only along the heading.
    Right, the arm base, a point d ahead of the axle: v along the heading plus d omega sideways, so the
    base can move it in every horizontal direction (eight of them drawn, all at one speed)."""
    p = preset("thesis")
    half_w, d = 0.5 * p.track_width, p.arm_offset
    speed = 0.2  # the speed of every drawn velocity [m/s] (a drawing choice)
    scale = 1.5  # drawing metres per m/s (a drawing choice)
    shift = 0.95  # the second base is drawn this far to the right [m] (a drawing choice)
    drawing = Drawing((-0.36, -0.39, 1.9, 0.52), width=640,
                      title="What the base alone can do: the axle midpoint against the arm base",
                      description="Two drawings of the tracked base seen from above, heading to the right. Left: "
                                  "the axle midpoint can only move along the heading, forward or back; turning "
                                  "spins the base about it and leaves it where it is. Right: the arm base, a "
                                  "distance d ahead of the axle, can move in any horizontal direction. Eight arrows "
                                  "of equal length leave it in eight directions: driving moves it along the heading "
                                  "at v, turning swings it sideways at d times omega, and every other direction is a "
                                  "sum of the two, as the dashed decomposition of one diagonal arrow shows.")
    # left: the axle midpoint, whose velocity is the first two rows of S(q) nu
    left = _draw_base(drawing, half_w)
    origin = left(0.0, 0.0)
    pose = np.zeros(3)
    for v in (speed, -speed):
        rate = base.pose_rate(pose, [v, 0.0])
        drawing.arrow(origin, (origin[0] + scale * rate[0], origin[1] + scale * rate[1]), ACCENT, 2.4)
    turning = base.pose_rate(pose, [0.0, speed / d])
    if abs(turning[0]) + abs(turning[1]) > 1e-12:
        raise ValueError("turning moved the axle midpoint: {}".format(turning[:2]))
    drawing.arc(origin, 0.07, 0.4, 2.4, MUTED, 1.0, arrow=True)
    rich_text(drawing, left(0.0, 0.07), "ω", MUTED, 11, italic=True, offset=(0, 6))
    drawing.dot(origin, INK, 3.5)
    rich_text(drawing, origin, "axle midpoint", INK, 12, offset=(0, -20))
    rich_text(drawing, (-0.34, 0.47), "axle midpoint: along the heading only", ACCENT, 12, anchor="start")
    rich_text(drawing, left(0.0, -half_w - TRACK_BAND), "turning spins the base about it", MUTED, 11,
              offset=(0, -18))
    # right: the arm base, d ahead; (v, omega) with v = V cos a and d omega = V sin a, eight directions
    right = _draw_base(drawing, half_w, (shift, 0.0, 0.0))
    q = np.array([shift, 0.0, 0.0, 0.0, 0.0, 0.0])
    mount = right(d, 0.0)
    tips = []
    for k in range(8):
        angle = 2.0 * math.pi * k / 8
        nu = [speed * math.cos(angle), speed * math.sin(angle) / d, 0.0, 0.0, 0.0]
        velocity = _arm_base_velocity(q, nu, p)
        tip = (mount[0] + scale * velocity[0], mount[1] + scale * velocity[1])
        tips.append((nu, tip))
        drawing.arrow(mount, tip, WARM, 1.8)
    ring = [(mount[0] + scale * speed * math.cos(a), mount[1] + scale * speed * math.sin(a))
            for a in np.linspace(0.0, 2.0 * math.pi, 73)]
    drawing.polyline(ring, WARM, 0.8, dash="3 4")
    drawing.dot(mount, INK, 4.0)
    rich_text(drawing, (right(-0.25, 0.0)[0], 0.47), "arm base, d = {:g} m ahead: any direction".format(d), WARM, 12,
              anchor="start")
    # the two pure motions, labelled with their (v, omega)
    nu, tip = tips[0]
    rich_text(drawing, tip, "v = {:g} m/s, ω = 0".format(nu[0]), WARM, 12, anchor="start", offset=(8, -4))
    nu, tip = tips[2]
    rich_text(drawing, tip, "v = 0, ω = {:g} rad/s".format(nu[1]), WARM, 12, offset=(0, 8))
    # the decomposition of one diagonal arrow: v u(theta) (along the forward arrow) then d omega n(theta)
    nu, tip = tips[1]
    drive = _arm_base_velocity(q, [nu[0], 0.0, 0.0, 0.0, 0.0], p)
    corner = (mount[0] + scale * drive[0], mount[1] + scale * drive[1])
    drawing.line(mount, corner, PURPLE, 1.2, dash="5 3")
    drawing.line(corner, tip, PURPLE, 1.2, dash="5 3")
    rich_text(drawing, (mount[0] + 0.7 * (corner[0] - mount[0]), corner[1]), "v u(θ)", PURPLE, 11, italic=True,
              offset=(0, 5))
    rich_text(drawing, (corner[0], (corner[1] + tip[1]) / 2), "d ω n(θ)", PURPLE, 11, italic=True, anchor="start",
              offset=(6, -4))
    rich_text(drawing, (mount[0], -0.36), "each arrow: v u(θ) + d ω n(θ), all at {:g} m/s".format(speed), WARM, 11)
    return drawing.svg()


@figure("bare-base-forces")
def bare_base_forces():
    """Chapter 4: the bare base (preset thesis-ugv) in a steady turn, seen from above: the two track
    forces, the ground's sideways force lambda at the axle, and the mass's m_c times its acceleration,
    all from the lab's constrained model, the arrows to one scale; and the moments about the mass."""
    p = preset("thesis-ugv")
    half_w, d, r, m = 0.5 * p.track_width, p.arm_offset, p.wheel_radius, p.m_base
    v, omega = 0.5, 1.0  # the turn drawn: forward at v, turning left at omega (a drawing choice)
    q = np.zeros(6)
    nu = np.array([v, omega, 0.0, 0.0, 0.0])
    # the torques that hold this turn steady: nu_dot = 0, so Ebar tau = hbar (the reduced model)
    _, hbar, _ = dynamics.reduced(q, nu, p)
    tau = dynamics.actuator_torques(hbar, p)
    qdot = dynamics.nullspace(q) @ nu
    qddot, lam = dynamics.constrained_accelerations(q, qdot, tau, p)
    nu_dot = dynamics.forward(q, nu, tau, p)
    if not np.allclose(nu_dot[:2], 0.0, atol=1e-9):
        raise ValueError("the drawn turn is not steady: nu_dot = {}".format(nu_dot[:2]))
    # the mass's acceleration, J_c qddot + dJ_c/dt qdot, and the forces in the world's x-y
    acc = (point_mass_jacobians_unchecked(q, p)[0] @ qddot
           + velocity_product_accelerations_unchecked(q, qdot, p)[0])[:2]
    theta = q[2]
    heading, left = np.array([math.cos(theta), math.sin(theta)]), np.array([-math.sin(theta), math.cos(theta)])
    push_r, push_l = tau[0] / r * heading, tau[1] / r * heading
    side = float(lam) * left
    total = push_r + push_l + side
    if not np.allclose(total, m * acc, atol=1e-9):
        raise ValueError("the forces do not add up to m a: {} against {}".format(total, m * acc))
    # the moments about the mass (counter-clockwise positive): the tracks' and lambda's, d behind it
    track_moment = half_w * float(tau[0] - tau[1]) / r
    lambda_moment = -d * float(lam)
    if abs(track_moment + lambda_moment) > 1e-9:
        raise ValueError("the moments about the mass do not vanish in a steady turn")
    radius = v / omega
    scale = 0.009  # drawing metres per newton (a drawing choice)
    drawing = Drawing((-0.56, -0.42, 0.66, 0.58), width=640,
                      title="The bare base in a steady turn: the forces on it, from above",
                      description="The base heading to the right and turning left about a centre on the axle's "
                                  "line. The two tracks push along the heading, the right one forward and the left "
                                  "one backward. At the axle midpoint the ground pushes sideways, to the left: the "
                                  "multiplier lambda. Their sum, drawn at the mass ahead of the axle, points at the "
                                  "centre of the turn: it is the mass times its centripetal acceleration. About the "
                                  "mass, the tracks' moment and lambda's moment, lambda acting d behind the mass, "
                                  "cancel.")
    body = _draw_base(drawing, half_w, (0.0, 0.0, theta))
    origin, mass = body(0.0, 0.0), body(d, 0.0)
    centre = body(0.0, radius)

    def tip_of(start, force):
        return (start[0] + scale * force[0], start[1] + scale * force[1])

    # the centre of the turn and the circle the mass runs on
    drawing.line(body(0.0, half_w + TRACK_BAND), centre, MUTED, 1.0, dash="5 4")
    drawing.dot(centre, MUTED, 3.5)
    rich_text(drawing, centre, "centre of the turn, v/ω = {:g} m to the left".format(radius), MUTED, 11,
              anchor="start", offset=(8, -4))
    drawing.arc(centre, math.hypot(radius, d), -math.pi / 2 + math.atan2(d, radius) - 0.35,
                -math.pi / 2 + math.atan2(d, radius) + 0.25, MUTED, 1.0, arrow=True)
    # the track forces along the tracks' centre lines (drawn from the axle: a force along the heading
    # has the same moment wherever on its line it acts)
    start = body(0.0, -half_w)
    drawing.arrow(start, tip_of(start, push_r), ACCENT, 2.4)
    rich_text(drawing, start, "right track τ_{R}/r = " + _newtons(push_r @ heading) + " N", ACCENT, 11,
              anchor="start", offset=(-14, -30))
    start = body(0.0, half_w)
    drawing.arrow(start, tip_of(start, push_l), ACCENT, 2.4)
    rich_text(drawing, tip_of(start, push_l), "left track τ_{L}/r = " + _newtons(push_l @ heading) + " N",
              ACCENT, 11, anchor="end", offset=(-8, -4))
    # the constraint force at the axle midpoint
    drawing.arrow(origin, tip_of(origin, side), WARM, 2.6)
    rich_text(drawing, tip_of(origin, side), "λ = " + _newtons(lam) + " N", WARM, 12, anchor="end",
              offset=(-8, 4))
    drawing.dot(origin, INK, 3.0)
    rich_text(drawing, origin, "axle midpoint", INK, 11, anchor="end", offset=(-8, -16))
    # the resultant at the mass: m_c times its acceleration
    drawing.line(mass, tip_of(mass, total), PURPLE, 2.0, dash="6 3", arrow=True)
    rich_text(drawing, tip_of(mass, total), "sum = m_{c}\u00a0a = " + "(" + _newtons(total[0]) + ", " + _newtons(total[1]) + ") N",
              PURPLE, 11, anchor="start", offset=(6, 4))
    drawing.dot(mass, INK, 6.0)
    rich_text(drawing, mass, "m_{c}, d = " + "{:g} m ahead".format(d), INK, 11, anchor="start", offset=(10, -16))
    rich_text(drawing, (-0.5, -0.31), "v = {:g} m/s, ω = {:g} rad/s, held steady; the forces to one scale"
              .format(v, omega), INK, 12, anchor="start")
    rich_text(drawing, (-0.5, -0.39), "moments about m_{c}:\u00a0tracks (W/2)(τ_{R}\u00a0− τ_{L})/r = " + _newtons(track_moment)
              + " N m, λ: −dλ = " + _newtons(lambda_moment) + " N m, sum 0", INK, 12, anchor="start")
    return drawing.svg()
