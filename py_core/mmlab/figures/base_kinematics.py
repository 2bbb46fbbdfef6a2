"""Figures of chapter 1, the tracked base's kinematics."""
from __future__ import annotations

import math

import numpy as np

from ..model import base
from ..params import preset
from ..viz.svg import ACCENT, INK, MUTED, WARM, Drawing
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
    # tracks: belts of the track length, centred on the axle, W apart (line contact drawn as the belt)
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
