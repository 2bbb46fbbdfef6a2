"""Figures of chapter 1, the tracked base's kinematics: the base from above, and the drive-turn-back-turn
manoeuvre whose sideways step is the Lie bracket of the drive and turn fields.

Every number these figures show comes from the lab's parameters (preset ``thesis``) and model
(:mod:`mmlab.model.base`); poses, speeds and segment times are drawing choices, said so where they are made."""
from __future__ import annotations

import math

import numpy as np

from ..model import base
from ..params import preset
from ..viz.svg import ACCENT, GOLD, INK, MUTED, PURPLE, WARM, Axes, Drawing, rich_text
from .registry import figure


@figure("base-from-above")
def base_from_above():
    """The base seen from above: world and body frames, the axle midpoint, W, r, d, the heading and the
    instantaneous centre of rotation of a turning base (the thesis robot's dimensions)."""
    p = preset("thesis")
    half_w, r, d = 0.5 * p.track_width, p.wheel_radius, p.arm_offset
    length = 0.5  # the drawn body length [m] (the default appearance of the lab's 3D view)
    pose = np.array([0.62, 0.3, math.radians(30.0)])
    v, omega = 0.3, 0.6  # a turning base: its centre of rotation lies on the axle's line, v/omega to the left
    drawing = Drawing((-0.12, -0.06, 1.3, 1.02), width=560,
                      title="The tracked base seen from above",
                      description="World axes x and y; the base at heading theta with its body frame x_B, y_B at the "
                                  "axle midpoint; the two tracks W apart; the arm base a distance d ahead of the axle; "
                                  "for a base driving at v and turning at omega, its instantaneous centre of rotation "
                                  "on the axle's line, v/omega to the left.")
    c, s = math.cos(pose[2]), math.sin(pose[2])

    def body(x, y):
        return (pose[0] + c * x - s * y, pose[1] + s * x + c * y)

    # world frame
    drawing.arrow((0.0, 0.0), (0.3, 0.0), MUTED)
    drawing.arrow((0.0, 0.0), (0.0, 0.3), MUTED)
    drawing.text((0.3, 0.0), "x", MUTED, italic=True, offset=(8, -4))
    drawing.text((0.0, 0.3), "y", MUTED, italic=True, offset=(-8, 0))
    # tracks: belts of the track length, centred on the axle, W apart.  The model's contact is one point per
    # track, on the axle's line under the sprocket axis (thesis section 4.2); the belt is drawn only to show the
    # vehicle (a real belt touches along its length and must skid to turn: chapter 1's limits)
    for side in (1.0, -1.0):
        corners = [body(-length / 2, side * half_w - 0.03), body(length / 2, side * half_w - 0.03),
                   body(length / 2, side * half_w + 0.03), body(-length / 2, side * half_w + 0.03)]
        drawing.polygon(corners, INK, 1.2, fill="#cbd2d9")
    drawing.polygon([body(-length / 2, -half_w + 0.03), body(length / 2, -half_w + 0.03),
                     body(length / 2, half_w - 0.03), body(-length / 2, half_w - 0.03)], INK, 1.0, fill="#f5f7fa")
    # axle and body frame at its midpoint
    drawing.line(body(0.0, -half_w), body(0.0, half_w), INK, 1.0, dash="4 3")
    drawing.arrow(body(0.0, 0.0), body(0.42, 0.0), ACCENT, 2.0)
    drawing.arrow(body(0.0, 0.0), body(0.0, 0.25), ACCENT, 2.0)
    drawing.text(body(0.42, 0.0), "x_B", ACCENT, italic=True, offset=(14, 4))
    drawing.text(body(0.0, 0.25), "y_B", ACCENT, italic=True, offset=(-12, 4))
    drawing.dot(body(0.0, 0.0), INK)
    drawing.text(body(0.0, 0.0), "(x, y)", INK, offset=(-26, -14))
    # heading angle
    drawing.line(body(0.0, 0.0), (pose[0] + 0.3, pose[1]), MUTED, 1.0, dash="3 3")
    drawing.arc(body(0.0, 0.0), 0.12, 0.0, pose[2], MUTED, 1.0, arrow=True)
    drawing.text((pose[0] + 0.15 * math.cos(pose[2] / 2), pose[1] + 0.15 * math.sin(pose[2] / 2)), "θ", MUTED,
                 italic=True, offset=(8, -4))
    # arm base d ahead, its distance as a dimension line beside the body's centre line
    drawing.dot(body(d, 0.0), WARM, 4.0)
    drawing.text(body(d, 0.0), "arm base", WARM, size=12, offset=(10, -20))
    drawing.line(body(0.0, -0.08), body(d, -0.08), INK, 1.0)
    drawing.line(body(0.0, -0.06), body(0.0, -0.10), INK, 1.0)
    drawing.line(body(d, -0.06), body(d, -0.10), INK, 1.0)
    drawing.text(body(d / 2, -0.08), "d = {:g} m".format(d), INK, size=11, offset=(0, -14))
    # width and radius annotations
    drawing.line(body(-length / 2 - 0.05, -half_w), body(-length / 2 - 0.05, half_w), INK, 1.0)
    drawing.text(body(-length / 2 - 0.05, 0.0), "W = {:g} m".format(p.track_width), INK, size=11, offset=(-30, 0))
    drawing.text(body(0.0, -half_w), "tracks on sprockets of radius r = {:g} m".format(r), MUTED, size=11,
                 offset=(40, -26))
    # instantaneous centre of rotation, v/omega to the left along the axle
    radius = v / omega
    icr = body(0.0, radius)
    drawing.line(body(0.0, half_w), icr, WARM, 1.0, dash="5 4")
    drawing.dot(icr, WARM, 4.0)
    drawing.text(icr, "centre of rotation, v/ω = {:g} m to the left".format(radius), WARM, size=11, offset=(0, 12))
    # the velocity of the axle midpoint: along x_B only (no sideways slip)
    step = base.pose_rate(pose, [v, omega])
    tip = (pose[0] + step[0] * 0.9, pose[1] + step[1] * 0.9)
    drawing.arrow(body(0.0, 0.0), tip, WARM, 2.0)
    drawing.text(tip, "v", WARM, italic=True, offset=(-2, 10))
    return drawing.svg()


# --- the manoeuvre: drive, turn, drive back, turn back ----------------------------------------------

MANOEUVRE_TIMES = (0.6, 0.4, 0.2)  # s: the segment times t_s drawn (drawing choices, large enough to see)
MANOEUVRE_SPEED, MANOEUVRE_TURN = 1.0, 1.0  # m/s and rad/s: the unit drive and turn of the nonholonomy exercise


def manoeuvre_segments(segment_time):
    """The four segments [v, omega, duration] of the manoeuvre: drive (g1), turn (g2), drive back (-g1), turn
    back (-g2), each held ``segment_time`` = t_s [s]."""
    v, w, t = MANOEUVRE_SPEED, MANOEUVRE_TURN, float(segment_time)
    return [(v, 0.0, t), (0.0, w, t), (-v, 0.0, t), (0.0, -w, t)]


def manoeuvre_poses(segment_time, start=(0.0, 0.0, 0.0)):
    """The pose at the start and after each of the four segments, by the lab's exact arcs (base.arc_step)."""
    poses = [list(start)]
    for v, omega, duration in manoeuvre_segments(segment_time):
        poses.append(base.arc_step(poses[-1], v, omega, duration))
    return poses


def bracket_drive_turn(pose, step=1e-6):
    """[g1, g2] at ``pose`` = (d g2/dq) g1 - (d g1/dq) g2, by central differences of the columns of S(q)
    (base.base_nullspace: g1 the drive column, g2 the turn column)."""
    pose = np.asarray(pose, dtype=float)
    fields = base.base_nullspace(pose)

    def jacobian(column):
        out = np.zeros((3, 3))
        for j in range(3):
            ahead, behind = pose.copy(), pose.copy()
            ahead[j] += step
            behind[j] -= step
            out[:, j] = (base.base_nullspace(ahead)[:, column] - base.base_nullspace(behind)[:, column]) / (2 * step)
        return out

    return jacobian(1) @ fields[:, 0] - jacobian(0) @ fields[:, 1]


def manoeuvre_steps():
    """For each drawn t_s: (t_s, the net displacement [dx, dy, dtheta] after the four segments from the origin
    heading along +x, and t_s^2 [g1, g2] there)."""
    start = (0.0, 0.0, 0.0)
    bracket = bracket_drive_turn(start)
    return [(t, np.array(manoeuvre_poses(t, start)[-1]) - np.array(start), t * t * bracket) for t in MANOEUVRE_TIMES]


@figure("lie-bracket-manoeuvre")
def lie_bracket_manoeuvre():
    """The drive, turn, drive back, turn back manoeuvre for three segment times t_s (left), and its net sideways
    step against t_s (right): the step is t_s^2 times the bracket [g1, g2], to the base's right."""
    steps = manoeuvre_steps()
    colours = (ACCENT, PURPLE, GOLD)
    drawing = Drawing((-0.30, -0.42, 1.78, 0.24), width=620,
                      title="Drive, turn, drive back, turn back: the Lie bracket made visible",
                      description="Left: the path of the axle midpoint seen from above for three segment times t_s "
                                  "(0.6, 0.4 and 0.2 s at 1 m/s and 1 rad/s). Each manoeuvre drives forward along x "
                                  "(1), turns in place by t_s (2), drives back for the same time along the turned "
                                  "heading (3) and turns back (4): the base ends with its start heading but displaced "
                                  "to its right, by " + ", ".join("{:.3f} m".format(-d[1]) for _, d, _ in steps)
                                  + ". Right: that sideways step plotted against t_s with the curve t_s squared times "
                                    "the bracket's size (1): the measured steps lie on it, closer the smaller t_s.")
    nb = "\u00a0"  # a space that a subscript's tspan does not swallow
    # left: the paths (a turn in place leaves the axle midpoint where it is, so each path is two strokes)
    drawing.line((-0.05, 0.0), (0.7, 0.0), MUTED, 1.0, dash="3 3")
    for (t, moved, _), colour in zip(steps, colours):
        poses = manoeuvre_poses(t)
        drawing.line(poses[0][:2], poses[1][:2], INK, 1.6)
        drawing.line(poses[2][:2], poses[3][:2], colour, 2.2)
        mid = [poses[2][k] + 0.55 * (poses[3][k] - poses[2][k]) for k in range(2)]
        ahead = [poses[2][k] + 0.62 * (poses[3][k] - poses[2][k]) for k in range(2)]
        drawing.arrow(mid, ahead, colour, 2.2)
        end = poses[-1]
        drawing.dot(end[:2], colour, 3.5)
        drawing.line((end[0], 0.0), end[:2], colour, 1.0, dash="2 2")
        rich_text(drawing, end[:2], "t_{s}" + nb + "=" + nb + "{:g} s".format(t), colour, 11, anchor="end",
                  offset=(-8, -4))
    drawing.dot((0.0, 0.0), INK, 3.5)
    drawing.text((0.0, 0.0), "start", INK, size=11, offset=(0, 9))
    # the largest manoeuvre's four segments, numbered, with the two turns in place
    poses = manoeuvre_poses(steps[0][0])
    drawing.arrow((0.24, 0.0), (0.32, 0.0), INK, 1.6)
    drawing.text((0.28, 0.0), "1 drive", INK, size=11, offset=(0, 8))
    corner, end = poses[2], poses[-1]
    drawing.arc(corner[:2], 0.12, 0.0, corner[2], WARM, 1.4, arrow=True)
    rich_text(drawing, corner[:2], "2 turn by t_{s}", WARM, 11, offset=(24, 32))
    back = [corner[k] + 0.5 * (end[k] - corner[k]) for k in range(2)]
    drawing.text(back, "3 drive back", colours[0], size=11, anchor="start", offset=(14, -10))
    drawing.arc(end[:2], 0.1, end[2] + steps[0][0], end[2], WARM, 1.4, arrow=True)
    drawing.text(end[:2], "4 turn back", WARM, size=11, anchor="start", offset=(32, -2))
    # right: the step against t_s, with t_s^2 |[g1, g2]|
    size = float(np.linalg.norm(steps[0][2])) / steps[0][0] ** 2  # |[g1, g2]| (1 at any heading)
    t_max = 0.7
    axes = Axes(drawing, (1.02, -0.33), (0.7, 0.5), (0.0, t_max), (0.0, 0.5))
    axes.frame([0.0, 0.2, 0.4, 0.6], [0.0, 0.2, 0.4], "segment time t_{s}\u00a0[s]", "sideways step [m]")
    grid = np.linspace(0.0, t_max, 50)
    axes.curve(grid, size * grid ** 2, WARM, 1.6)
    rich_text(drawing, axes.to(0.7, size * 0.49), "t_{s}^{2} |[g_{1}, g_{2}]|", WARM, 11, anchor="end",
              offset=(-4, 8))
    for (t, moved, predicted), colour in zip(steps, colours):
        drawing.dot(axes.to(t, -moved[1]), colour, 4.0)
        rich_text(drawing, axes.to(t, -moved[1]), "{:.3f} m".format(-moved[1]), colour, 11, anchor="end",
                  offset=(-8, 6))
    return drawing.svg()
