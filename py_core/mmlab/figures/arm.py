"""Figures of chapter 2, the arm: its Denavit-Hartenberg frames.

The frames are the lab's forward kinematics (:func:`mmlab.model.arm.arm_transforms`) for the thesis's
link lengths (preset ``thesis``, Table 8.1); the pose drawn and the viewing direction are drawing choices,
said so where they are made."""
from __future__ import annotations

import math

import numpy as np

from ..model import arm
from ..params import preset
from ..viz.svg import ACCENT, GOLD, INK, MUTED, PURPLE, WARM, Drawing, rich_text
from .registry import figure

DH_POSE = (0.55, 0.8, -1.35)  # rad: q1, q2, q3 drawn (a drawing choice: waist turned, elbow bent, every axis apart)
VIEW_AZIMUTH, VIEW_ELEVATION = math.radians(-28.0), math.radians(20.0)  # the viewing direction (a drawing choice)
AXIS_LENGTH = 0.075  # m: the drawn length of each frame's x and z axes (a drawing choice)


def _project(point):
    """An orthographic view from azimuth VIEW_AZIMUTH and elevation VIEW_ELEVATION: 3-D {0} point -> 2-D."""
    x, y, z = (float(c) for c in point)
    a, e = VIEW_AZIMUTH, VIEW_ELEVATION
    right = -math.sin(a) * x + math.cos(a) * y
    up = -math.cos(a) * math.sin(e) * x - math.sin(a) * math.sin(e) * y + math.cos(e) * z
    return (right, up)


def _arc(centre, first, second, radius, angle, steps=24):
    """Points of the arc of ``radius`` about ``centre`` from unit vector ``first`` turning by ``angle`` towards
    the unit vector ``second`` (perpendicular to ``first``), projected."""
    centre, first, second = (np.asarray(v, dtype=float) for v in (centre, first, second))
    return [_project(centre + radius * (math.cos(angle * k / steps) * first + math.sin(angle * k / steps) * second))
            for k in range(steps + 1)]


@figure("arm-dh-frames")
def arm_dh_frames():
    """The arm's DH frames {0}-{3} with their x and z axes, the three joint axes z0, z1, z2, the link lengths
    l1, l2, l3 and the joint angles q1, q2, q3, drawn at one pose in an oblique view."""
    p = preset("thesis")
    q = np.array(DH_POSE)
    frames = arm.arm_transforms(q, p)  # 0T1, 0T2, 0T3
    transforms = [np.eye(4)] + [frames[k] for k in range(3)]
    origins = [t[:3, 3] for t in transforms]
    tip = arm.arm_position(q, p)
    if float(np.max(np.abs(origins[3] - tip))) > 1e-12:
        raise ValueError("the origin of 0T3 is not the end effector: {} vs {}".format(origins[3], tip))
    floor = [(-0.05, -0.07, 0.0), (0.1, -0.07, 0.0), (0.1, 0.08, 0.0), (-0.05, 0.08, 0.0)]  # a patch of ground
    seen = [_project(c) for c in floor] + [_project(o) for o in origins] + [
        _project(o + AXIS_LENGTH * t[:3, c]) for o, t in zip(origins, transforms) for c in (0, 2)]
    low, high = np.min(seen, axis=0), np.max(seen, axis=0)
    drawing = Drawing((low[0] - 0.05, low[1] - 0.02, high[0] + 0.07, high[1] + 0.03), width=560,
                      title="The arm's Denavit-Hartenberg frames",
                      description="An oblique view of the three-joint arm at q1 = {:.2f}, q2 = {:.2f}, q3 = {:.2f} rad. "
                                  "Frame 0 sits at the arm base with z0 up along the waist axis and x0 forward. Frame 1 "
                                  "is l1 = {:g} m above it, at the shoulder, with z1 along the horizontal shoulder axis "
                                  "and x1 turned by q1 about z0. Frame 2 is at the elbow, l2 = {:g} m along x2, with z2 "
                                  "the elbow axis, parallel to z1; the upper arm is at q2 above the horizontal. Frame 3 "
                                  "is at the end effector, l3 = {:g} m further along x3, turned by q3 from x2; z3 is "
                                  "parallel to z2. The dashed lines are the joint axes z0, z1 and z2.".format(
                                      q[0], q[1], q[2], p.l1, p.l2, p.l3))
    drawing.polygon([_project(c) for c in floor], MUTED, 0.8, fill="#f5f7fa")
    # the joint axes: z0 (waist), z1 (shoulder), z2 (elbow), as long dashed lines through their joints
    for k, reach in ((0, (-0.02, 0.3)), (1, (-0.09, 0.09)), (2, (-0.09, 0.09))):
        axis, at = transforms[k][:3, 2], origins[k]
        drawing.line(_project(at + reach[0] * axis), _project(at + reach[1] * axis), MUTED, 1.0, dash="6 4")
    # the links: l1 up the waist axis, l2 to the elbow, l3 to the end effector
    links = ((origins[0], origins[1], "l_{1}", p.l1), (origins[1], origins[2], "l_{2}", p.l2),
             (origins[2], origins[3], "l_{3}", p.l3))
    label_offsets = ((-12, -16), (10, -10), (10, 12))  # px, beside each link (drawing choices)
    for (a, b, name, length), offset in zip(links, label_offsets):
        drawing.line(_project(a), _project(b), "#e3a58f", 6.0)
        middle = _project(0.5 * (a + b))
        rich_text(drawing, middle, "{} = {:g} m".format(name, length).replace("= ", "=\u00a0"), INK, 12,
                  anchor="end" if offset[0] < 0 else "start", offset=offset)
    for k in range(3):
        drawing.dot(_project(origins[k]), INK, 4.0)
    drawing.dot(_project(origins[3]), WARM, 4.5)
    # each frame's x and z axes (y completes them, right-handed, and is left out)
    colours = (INK, ACCENT, PURPLE, GOLD)
    # label offsets in px for (x_i, z_i), chosen so that no two labels meet (drawing choices)
    offsets = (((2, -14), (12, -10)), ((10, -4), (-8, 6)), ((6, 6), (-12, 4)), ((8, -2), (-10, -2)))
    for k, (t, colour) in enumerate(zip(transforms, colours)):
        at = origins[k]
        for column, name, offset in ((0, "x", offsets[k][0]), (2, "z", offsets[k][1])):
            # frame 0's z axis runs up link 1 to the shoulder: drawn shorter than l1, so it stays apart from {1}
            length = 0.7 * p.l1 if (k, column) == (0, 2) else AXIS_LENGTH
            end = at + length * t[:3, column]
            drawing.arrow(_project(at), _project(end), colour, 2.0)
            rich_text(drawing, _project(end), "{}_{{{}}}".format(name, k), colour, 13, italic=True, offset=offset)
    rich_text(drawing, _project(origins[0]), "{0}", INK, 12, anchor="end", offset=(-8, -16))
    # the joint angles: q1 about z0 from x0 to x1 (at the shoulder's height), q2 about z1 from the horizontal x1
    # to x2, q3 about z2 from x2's extension to x3
    up = np.array([0.0, 0.0, 1.0])
    x1 = transforms[1][:3, 0]
    drawing.polyline(_arc(origins[1], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.05, q[0]), WARM, 1.3)
    drawing.line(_project(origins[1]), _project(origins[1] + 0.06 * np.array([1.0, 0.0, 0.0])), MUTED, 1.0,
                 dash="2 2")
    rich_text(drawing, _arc(origins[1], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.05, q[0])[12], "q_{1}", WARM, 12,
              italic=True, offset=(8, -12))
    drawing.polyline(_arc(origins[1], x1, up, 0.045, q[1]), WARM, 1.3)
    rich_text(drawing, _arc(origins[1], x1, up, 0.045, q[1])[12], "q_{2}", WARM, 12, italic=True, offset=(10, 0))
    x2 = transforms[2][:3, 0]
    normal = np.cross(transforms[2][:3, 2], x2)  # in the arm's plane, perpendicular to x2 (y2)
    drawing.line(_project(origins[2]), _project(origins[2] + 0.06 * x2), MUTED, 1.0, dash="2 2")
    drawing.polyline(_arc(origins[2], x2, normal, 0.045, q[2]), WARM, 1.3)
    rich_text(drawing, _arc(origins[2], x2, normal, 0.045, q[2])[12], "q_{3}", WARM, 12, italic=True,
              offset=(10, -6))
    drawing.text(_project(origins[3]), "end effector", WARM, size=11, anchor="start", offset=(10, -18))
    return drawing.svg()
