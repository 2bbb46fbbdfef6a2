"""The planar mobile manipulator: its arm, the whole robot in the world, and the grasp of a shared beam.

The robot is the tracked base of ``preset("thesis")`` carrying a 2-link arm whose joints turn about
VERTICAL axes, so robot and object move in the horizontal plane: the thesis's spatial arm re-posed in the
plane (its links 2 and 3 pitch; here they yaw).  Parameters: :func:`mmlab.params.planar_preset` (``l_a``,
``l_b``, ``arm_offset`` = d, ...); the beam: :func:`mmlab.params.beam_params`.

Coordinates of one robot ``q = [x, y, theta, q1, q2]`` (m, m, rad, rad, rad): (x, y) the axle midpoint in
the world, theta the heading (counter-clockwise from world x), q1 joint 1's angle from the heading, q2
joint 2's angle relative to link a, both counter-clockwise seen from above.  The arm base (joint 1's axis)
is d ahead of the axle midpoint on the heading line.  End-effector pose ``p_e = [x_e, y_e, phi_e]`` with
``phi_e = theta + q1 + q2`` (the direction of link b).  Reduced velocities ``nu = [v, omega, dq1, dq2]``,
``qdot = S(q) nu``; the no-slip constraint ``A(q) qdot = 0``.  The beam's pose ``q_o = [x_o, y_o, phi_o]``
(centre, axis direction).  The closed chain of n robots and one beam has coordinates
``z = [q_1, ..., q_n, q_o]`` (5 n + 3 of them; 13 for a pair).

Two kinds of grasp hold the object (the beam, or the team's payload plate, whose pose is the same q_o):

* a rigid grasp :class:`Grasp` ``(s, angle)``: the end effector's whole pose is locked to the point s on the
  object's axis at a fixed angle: 3 constraint rows (x, y, angle), a force and a moment;
* a pin grasp :class:`PinGrasp` ``(a, b)``: the end effector (the tip of link b) is pinned to the point (a, b)
  of the object's frame and link b turns freely about it: 2 constraint rows (x, y), a force only
  (a departure from paper 2, whose object is a translating point: sources.html#team-transport).

A chain may mix them; its constraint rows follow the robots' order, 3 per rigid grasp and 2 per pin grasp
(:func:`grasp_rows`, :func:`constraint_row_offsets`).

Public functions (arrays accept leading batch dimensions unless a function says "one configuration"):

    wrap_angle(angle) -> same shape, in (-pi, pi]
    planar_arm_position(q_arm, l_a, l_b) -> (..., 2)           end effector in the arm base's frame [m]
    planar_arm_jacobian(q_arm, l_a, l_b) -> (..., 2, 2)        [m/rad]
    planar_manipulability(q_arm, l_a, l_b) -> (...,)           w = |det J| = l_a l_b |sin q2| [m^2]
    planar_manipulability_max(l_a, l_b) -> PlanarManipulabilityPeak(w, q2)
    planar_singularity(q_arm, tol=1e-9) -> "stretched" | "folded" | None       (one configuration)
    planar_arm_inverse(point, l_a, l_b, elbow=1) -> (2,)       (one point; ValueError when out of reach)
    arm_base_position(q, params) -> (..., 2)
    arm_points(q, params) -> (..., 3, 2)                       arm base, joint 2, end effector in the world
    ee_pose(q, params) -> (..., 3)                             [x_e, y_e, phi_e] (phi_e not wrapped)
    ee_pose_jacobian(q, params) -> (..., 3, 5)                 J_e = d p_e / d q
    constraint_matrix(q) -> (..., 1, 5)                        A(q)
    nullspace(q) -> (..., 5, 4)                                S(q)
    task_jacobian(q, params) -> (..., 3, 4)                    J_e S, p_e rate from nu
    arm_base_jacobian(q, params) -> (..., 2, 2)                arm base velocity from [v, omega]
    base_velocity_for_arm_base(q, velocity, params) -> (..., 2)   [v, omega] moving the arm base at velocity
    Grasp(s, angle)                                            where along the beam [m], at what angle [rad]
    PinGrasp(a, b)                                             a pin at the point (a, b) of the object's frame [m]
    grasp_rows(grasp) -> 3 | 2;  constraint_row_offsets(grasps) -> (offsets, total)
    object_point(q_o, point) -> (..., 2)                       a point of the object's frame in the world
    grasp_points(length, margin) -> (s_1, s_2)
    beam_grasp_pose(q_o, s, grasp_angle) -> (..., 3)
    grasp_residual(q, q_o, grasp, params) -> (..., 3) | (..., 2)      c_k (rigid: the angle wrapped; pin: x, y)
    grasp_jacobians(q, q_o, grasp, params) -> (J_q (..., r, 5), J_o (..., r, 3))   r = grasp_rows(grasp)
    grasp_offset(q_o, grasp) -> (..., 2)                       object centre to the grasp point, world axes [m]
    chain_coordinates(robots, q_o) -> (..., 5 n + 3);  split_chain_coordinates(z, n) -> ([q_1, ...], q_o)
    closed_chain_residual(z, grasps, params) -> (..., m)       m = sum of grasp_rows (3 n for rigid grasps)
    closed_chain_jacobian(z, grasps, params) -> (..., m, 5 n + 3)
    rows_per_robot(values, grasps) -> (..., n, 3)              constraint rows laid out 3 per robot, 0 for a pin's angle
    wrench_in_wrist_frame(wrench_world, phi_e) -> (..., 3)
    place_for_grasp(base_pose, grasp_point, params, elbow=1) -> (5,)          (one configuration)
    place_robots_on_beam(q_o, s, base_poses, params, elbows=None) -> ChainPlacement(coordinates, grasps)
    place_robots_on_points(q_o, points, base_poses, params, elbows=None) -> ChainPlacement (pin grasps)
    robot_for_grasp_pose(grasp_pose, heading, q2, params) -> (5,)            (one configuration)

``params`` is anything with ``arm_offset``, ``l_a`` and ``l_b`` [m] (a :class:`mmlab.params.PlanarParams`).

    >>> from mmlab.params import planar_preset
    >>> p = planar_preset("planar-thesis")                # d = l_a = l_b = 0.2 m
    >>> ee_pose([0.0, 0.0, 0.0, 0.0, math.pi / 2], p)     # elbow bent left: 0.4 m ahead, 0.2 m to the left
    array([0.4       , 0.2       , 1.57079633])
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ._arrays import as_float_array, check_positive, stack_last
from .base import base_constraint_matrix, base_nullspace

PlanarManipulabilityPeak = namedtuple("PlanarManipulabilityPeak", "w q2")
PlanarManipulabilityPeak.__doc__ = """The planar arm's largest manipulability ``w`` [m^2] and the elbow angle
``q2`` [rad] where it is reached (also at -q2; any q1)."""
Grasp = namedtuple("Grasp", "s angle")
Grasp.__doc__ = """A rigid grasp of the beam: at ``s`` [m] along its axis from its centre, with the end effector's
direction ``angle`` [rad] counter-clockwise from the beam's axis.  Three constraint rows (x, y, angle)."""
PinGrasp = namedtuple("PinGrasp", "a b")
PinGrasp.__doc__ = """A pin grasp: the end effector (the tip of link b) pinned to the point ``(a, b)`` [m] of the
object's frame (from its centre, a along its x axis, b to its left); link b turns freely about it, so the grasp
carries a force and no moment.  Two constraint rows (x, y)."""
ChainPlacement = namedtuple("ChainPlacement", "coordinates grasps")
ChainPlacement.__doc__ = """Robots placed on a beam: ``coordinates`` z = [q_1, ..., q_n, q_o] (5 n + 3,) and the
``grasps`` (a :class:`Grasp` or :class:`PinGrasp` per robot) that hold there, so :func:`closed_chain_residual` is
zero."""

ELBOWS = (1, -1)
_REACH_SLACK = 1e-12  # m: a grasp point exactly at full stretch (or exactly folded) counts as reachable


def wrap_angle(angle):
    """An angle [rad] wrapped into (-pi, pi]: ``pi - ((pi - angle) mod 2 pi)``.

        >>> float(wrap_angle(3 * math.pi / 2)), float(wrap_angle(-math.pi)), float(wrap_angle(math.pi))
        (-1.5707963267948966, 3.141592653589793, 3.141592653589793)
    """
    return math.pi - np.mod(math.pi - np.asarray(angle, dtype=float), 2.0 * math.pi)


def _rotate(c, s, x, y):
    """R(angle) [x, y] with c, s its cosine and sine (arrays broadcast): two (...,) arrays."""
    return c * x - s * y, s * x + c * y


# --- The planar arm in its base's frame ---------------------------------------------------------------------------

def planar_arm_position(q_arm, l_a, l_b):
    """End effector in the arm base's frame (x along the heading, y to its left): (..., 2) [m].

    ``p = [l_a cos q1 + l_b cos(q1 + q2), l_a sin q1 + l_b sin(q1 + q2)]``; q_arm (..., 2) [rad], lengths [m].

        >>> planar_arm_position([0.0, 0.0], 0.2, 0.2)          # stretched along the heading
        array([0.4, 0. ])
    """
    q_arm = as_float_array(q_arm, "q_arm", (2,))
    q1, q12 = q_arm[..., 0], q_arm[..., 0] + q_arm[..., 1]
    return stack_last(l_a * np.cos(q1) + l_b * np.cos(q12), l_a * np.sin(q1) + l_b * np.sin(q12))


def planar_arm_jacobian(q_arm, l_a, l_b):
    """dp/dq_arm of :func:`planar_arm_position`: (..., 2, 2) [m/rad].

    ``[[-l_a s1 - l_b s12, -l_b s12], [l_a c1 + l_b c12, l_b c12]]`` (s12 = sin(q1 + q2), ...): column 1 is
    the end effector's position turned a quarter left (joint 1 swings all of it), column 2 link b's.
    """
    q_arm = as_float_array(q_arm, "q_arm", (2,))
    q1, q12 = q_arm[..., 0], q_arm[..., 0] + q_arm[..., 1]
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q12), np.cos(q12)
    return np.stack((stack_last(-l_a * s1 - l_b * s12, -l_b * s12),
                     stack_last(l_a * c1 + l_b * c12, l_b * c12)), axis=-2)


def planar_manipulability(q_arm, l_a, l_b):
    """The planar arm's manipulability ``w = |det J| = l_a l_b |sin q2|`` [m^2]: (...,).

    From :func:`planar_arm_jacobian`: ``det J = (-l_a s1 - l_b s12) l_b c12 + l_b s12 (l_a c1 + l_b c12)
    = l_a l_b (s12 c1 - c12 s1) = l_a l_b sin q2``; the l_b^2 terms cancel, and so does q1 (turning the
    whole arm changes nothing).  It is also the area of the parallelogram J's columns span, twice the
    triangle arm base, joint 2, end effector.  Zero when stretched (q2 = 0) or folded (q2 = pi); largest,
    l_a l_b, with the links at right angles (:func:`planar_manipulability_max`).

        >>> float(planar_manipulability([0.3, math.pi / 2], 0.2, 0.2))     # right angle: the peak, l_a l_b
        0.04000000000000001
        >>> round(float(planar_manipulability([0.0, math.pi / 6], 0.2, 0.2)), 12)   # sin 30 deg = 1/2
        0.02
    """
    q_arm = as_float_array(q_arm, "q_arm", (2,))
    return l_a * l_b * np.abs(np.sin(q_arm[..., 1]))


def planar_manipulability_max(l_a, l_b):
    """The largest manipulability ``w_max = l_a l_b`` [m^2], reached at ``q2 = pi/2`` (and -pi/2), any q1.

    |sin q2| <= 1 with equality only at q2 = +-pi/2.  The ratio ``mu = w / w_max = |sin q2|`` is the
    chapter-6 split's share (sources.html#manipulability-split).

        >>> planar_manipulability_max(0.2, 0.2)
        PlanarManipulabilityPeak(w=0.04000000000000001, q2=1.5707963267948966)
    """
    l_a, l_b = check_positive(l_a, "l_a"), check_positive(l_b, "l_b")
    return PlanarManipulabilityPeak(l_a * l_b, math.pi / 2)


def planar_singularity(q_arm, tol=1e-9):
    """Which singularity one arm configuration (q1, q2) [rad] is at: ``"stretched"`` (q2 = 0: the links in
    line, the end effector at full reach l_a + l_b), ``"folded"`` (q2 = pi: link b back over link a, at
    |l_a - l_b|), or None; q2 is wrapped first and compared within ``tol`` [rad].

    At both, J's columns are parallel (w = 0): the end effector cannot move along the line from the arm
    base to it.  (With l_a = l_b, folded puts the end effector on joint 1's axis.)

        >>> planar_singularity([0.4, 2 * math.pi]), planar_singularity([0.4, -math.pi]), planar_singularity([0.0, 1.0])
        ('stretched', 'folded', None)
    """
    q2 = float(wrap_angle(as_float_array(q_arm, "q_arm", (2,)).reshape(2)[1]))
    if abs(q2) <= tol:
        return "stretched"
    if math.pi - abs(q2) <= tol:
        return "folded"
    return None


def _check_elbow(elbow):
    if elbow not in ELBOWS:
        raise ValueError("elbow: must be +1 (joint 2 bent counter-clockwise, 0 < q2 < pi) or -1 (clockwise), "
                         "got {!r}".format(elbow))
    return int(elbow)


def planar_arm_inverse(point, l_a, l_b, elbow=1):
    """Joint angles (q1, q2) [rad] putting the end effector at ``point`` (x, y) [m] in the arm base's frame.

    One point.  ``cos q2 = (r^2 - l_a^2 - l_b^2) / (2 l_a l_b)`` with r = |point|, q2 taking the sign of
    ``elbow`` (+1: counter-clockwise, -1: clockwise); ``q1 = atan2(y, x) - atan2(l_b sin q2, l_a + l_b cos q2)``.
    ValueError, naming the distance, when the point is farther than l_a + l_b or nearer than |l_a - l_b|.

        >>> np.round(planar_arm_inverse([0.2, 0.2], 0.2, 0.2), 12)     # the elbow bent left: q1 = 0, q2 = 90 deg
        array([0.        , 1.57079633])
    """
    elbow = _check_elbow(elbow)
    l_a, l_b = check_positive(l_a, "l_a"), check_positive(l_b, "l_b")
    x, y = (float(v) for v in as_float_array(point, "point", (2,)).reshape(2))
    r = math.hypot(x, y)
    if r > l_a + l_b + _REACH_SLACK:
        raise ValueError("out of reach: the grasp point is {:.4g} m from the arm base, farther than "
                         "l_a + l_b = {:.4g} m".format(r, l_a + l_b))
    if r < abs(l_a - l_b) - _REACH_SLACK:
        raise ValueError("out of reach: the grasp point is {:.4g} m from the arm base, nearer than "
                         "|l_a - l_b| = {:.4g} m".format(r, abs(l_a - l_b)))
    c2 = min(1.0, max(-1.0, (r * r - l_a * l_a - l_b * l_b) / (2.0 * l_a * l_b)))
    q2 = elbow * math.acos(c2)
    q1 = math.atan2(y, x) - math.atan2(l_b * math.sin(q2), l_a + l_b * math.cos(q2))
    return np.array([float(wrap_angle(q1)), q2])


# --- The whole robot in the world ---------------------------------------------------------------------------------

def check_q(q):
    """q as a float array of shape (..., 5); ValueError naming it otherwise."""
    return as_float_array(q, "q", (5,))


def arm_base_position(q, params):
    """Joint 1's axis in the world, d ahead of the axle midpoint: ``[x + d cos theta, y + d sin theta]``
    (..., 2) [m]."""
    q = check_q(q)
    d, theta = params.arm_offset, q[..., 2]
    return stack_last(q[..., 0] + d * np.cos(theta), q[..., 1] + d * np.sin(theta))


def arm_points(q, params):
    """The arm base, joint 2 and the end effector in the world: (..., 3, 2) [m] (for drawing and bodies)."""
    q = check_q(q)
    base = arm_base_position(q, params)
    a1, phi = q[..., 2] + q[..., 3], q[..., 2] + q[..., 3] + q[..., 4]
    elbow = base + params.l_a * stack_last(np.cos(a1), np.sin(a1))
    tip = elbow + params.l_b * stack_last(np.cos(phi), np.sin(phi))
    return np.stack((base, elbow, tip), axis=-2)


def ee_pose(q, params):
    """The end-effector pose in the world ``p_e = [x_e, y_e, phi_e]`` (..., 3) [m, m, rad]:

    ``[x_e, y_e] = [x, y] + d [cos theta, sin theta] + R(theta) p_arm(q1, q2)``, p_arm from
    :func:`planar_arm_position`; ``phi_e = theta + q1 + q2``, not wrapped (the grasp residual wraps).
    """
    q = check_q(q)
    arm = planar_arm_position(q[..., 3:5], params.l_a, params.l_b)
    base = arm_base_position(q, params)
    c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
    ax, ay = _rotate(c, s, arm[..., 0], arm[..., 1])
    return stack_last(base[..., 0] + ax, base[..., 1] + ay, q[..., 2] + q[..., 3] + q[..., 4])


def ee_pose_jacobian(q, params):
    """``J_e(q) = d p_e / d q``: (..., 3, 5), columns x, y, theta, q1, q2; rows x_e, y_e, phi_e.

    Columns x, y: the identity on the position; column theta: the whole arm and the offset swung about
    the axle midpoint, ``[-(y_e - y), x_e - x, 1]``; columns q1, q2: R(theta) times the arm's
    :func:`planar_arm_jacobian`, and 1 in the angle row.

        >>> from mmlab.params import planar_preset
        >>> jac = ee_pose_jacobian([0.0, 0.0, 0.0, 0.0, 0.0], planar_preset())   # stretched along x
        >>> jac[1]                                # y_e per unit of x, y, theta, q1, q2: 0.6 m/rad for turning
        array([0. , 1. , 0.6, 0.4, 0.2])
    """
    q = check_q(q)
    pose = ee_pose(q, params)
    arm = planar_arm_jacobian(q[..., 3:5], params.l_a, params.l_b)
    c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
    j1x, j1y = _rotate(c, s, arm[..., 0, 0], arm[..., 1, 0])
    j2x, j2y = _rotate(c, s, arm[..., 0, 1], arm[..., 1, 1])
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack((stack_last(one, zero, -(pose[..., 1] - q[..., 1]), j1x, j2x),
                     stack_last(zero, one, pose[..., 0] - q[..., 0], j1y, j2y),
                     stack_last(zero, zero, one, one, one)), axis=-2)


def constraint_matrix(q):
    """The no-slip constraint ``A(q) = [-sin theta, cos theta, 0, 0, 0]`` (..., 1, 5): ``A qdot = 0``, the axle
    midpoint never moves sideways (the base's row, :func:`mmlab.model.base.base_constraint_matrix`)."""
    q = check_q(q)
    base = base_constraint_matrix(q[..., :3])
    return np.concatenate((base, np.zeros(base.shape[:-1] + (2,))), axis=-1)


def nullspace(q):
    """``S(q) = blockdiag(S_base(theta), I2)`` (..., 5, 4), ``qdot = S nu`` with nu = [v, omega, dq1, dq2];
    ``A S = 0``.  S_base = [[cos, 0], [sin, 0], [0, 1]] (:func:`mmlab.model.base.base_nullspace`)."""
    q = check_q(q)
    base = base_nullspace(q[..., :3])
    out = np.zeros(q.shape[:-1] + (5, 4))
    out[..., :3, :2] = base
    out[..., 3, 2] = 1.0
    out[..., 4, 3] = 1.0
    return out


def task_jacobian(q, params):
    """The task Jacobian ``J_e S`` (..., 3, 4): ``p_e rate = J_e S nu`` [m/s, m/s, rad/s] from nu = [v, omega,
    dq1, dq2]; column v is [cos theta, sin theta, 0], column omega is J_e's theta column."""
    return ee_pose_jacobian(q, params) @ nullspace(q)


def arm_base_jacobian(q, params):
    """The arm base's velocity from the base's [v, omega]: ``R(theta) [[1, 0], [0, d]]`` (..., 2, 2) [m/s per
    (m/s, rad/s)], i.e. ``[v c - d omega s, v s + d omega c]``.

    Its determinant is d: for d > 0 the base alone moves the arm base in any horizontal direction (forward
    by driving, sideways by turning), although the axle midpoint itself cannot move sideways.  This is the
    look-ahead point by which a base follows a planar velocity (:func:`base_velocity_for_arm_base`).
    """
    q = check_q(q)
    c, s, d = np.cos(q[..., 2]), np.sin(q[..., 2]), params.arm_offset
    return np.stack((stack_last(c, -d * s), stack_last(s, d * c)), axis=-2)


def base_velocity_for_arm_base(q, velocity, params):
    """The base's [v, omega] [m/s, rad/s] that move the arm base at ``velocity`` (..., 2) [m/s] in the world:
    ``v = c vx + s vy``, ``omega = (-s vx + c vy) / d``, the inverse of :func:`arm_base_jacobian`.

    ValueError when d = 0: an arm base on the axle cannot move sideways.

        >>> from mmlab.params import planar_preset
        >>> base_velocity_for_arm_base([0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.1], planar_preset())  # sideways: turn
        array([0. , 0.5])
    """
    q = check_q(q)
    velocity = as_float_array(velocity, "velocity", (2,))
    d = float(params.arm_offset)
    if not d > 0.0:
        raise ValueError("arm_offset: the arm base must sit ahead of the axle (d > 0, got {!r} m) for the base "
                         "alone to move it sideways".format(d))
    c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
    return stack_last(c * velocity[..., 0] + s * velocity[..., 1], (-s * velocity[..., 0] + c * velocity[..., 1]) / d)


# --- The grasp: one beam held rigidly by n robots -----------------------------------------------------------------

def grasp_points(length, margin):
    """The two grasp points along a beam of ``length`` [m], ``margin`` [m] in from each end: (s_1, s_2) [m]
    from its centre, ``(-L/2 + margin, L/2 - margin)``.

        >>> grasp_points(1.0, 0.1)
        (-0.4, 0.4)
    """
    length = check_positive(length, "length")
    margin = float(margin)
    if not 0.0 <= margin < 0.5 * length:
        raise ValueError("margin: must be in [0, length / 2) = [0, {:g}) m, got {!r}".format(0.5 * length, margin))
    return (-0.5 * length + margin, 0.5 * length - margin)


def check_q_o(q_o):
    """The beam's pose as a float array of shape (..., 3); ValueError naming it otherwise."""
    return as_float_array(q_o, "q_o", (3,))


def beam_grasp_pose(q_o, s, grasp_angle):
    """The pose an end effector holding the beam at ``s`` [m] along its axis must have: (..., 3)
    ``[x_o + s cos phi_o, y_o + s sin phi_o, phi_o + grasp_angle]`` [m, m, rad].

        >>> np.round(beam_grasp_pose([1.0, 2.0, math.pi / 2], 0.4, -math.pi / 2), 12)    # a beam along world y
        array([1. , 2.4, 0. ])
    """
    q_o = check_q_o(q_o)
    phi = q_o[..., 2]
    return stack_last(q_o[..., 0] + s * np.cos(phi), q_o[..., 1] + s * np.sin(phi), phi + grasp_angle)


def is_pin(grasp):
    """Whether ``grasp`` is a :class:`PinGrasp` (any other pair is read as a rigid :class:`Grasp` (s, angle))."""
    return isinstance(grasp, PinGrasp)


def grasp_rows(grasp):
    """The number of constraint rows of a grasp: 3 for a rigid :class:`Grasp` (x, y, angle), 2 for a
    :class:`PinGrasp` (x, y).

        >>> grasp_rows(Grasp(0.4, 1.0)), grasp_rows(PinGrasp(0.5, -0.5))
        (3, 2)
    """
    return 2 if is_pin(grasp) else 3


def constraint_row_offsets(grasps):
    """Where each robot's constraint rows start in the chain's residual, and how many rows there are in all:
    ``(offsets, total)``, rows following the robots' order, :func:`grasp_rows` of each.

        >>> constraint_row_offsets([Grasp(-0.4, 1.0), PinGrasp(0.5, 0.0), PinGrasp(0.0, 0.5)])
        ([0, 3, 5], 7)
    """
    offsets, total = [], 0
    for grasp in grasps:
        offsets.append(total)
        total += grasp_rows(grasp)
    return offsets, total


def object_point(q_o, point):
    """A point ``(a, b)`` [m] of the object's frame in the world: ``p_o + R(phi_o) (a, b)`` (..., 2) [m], for an
    object (beam or plate) at pose ``q_o = [x_o, y_o, phi_o]``; both broadcast over leading dimensions.

        >>> np.round(object_point([1.0, 2.0, math.pi / 2], [0.5, 0.5]), 12)     # a corner of a 1 m plate, turned left
        array([0.5, 2.5])
        >>> object_point([[0.0, 0.0, 0.0], [0.0, 0.0, math.pi]], [0.5, 0.0]).round(12)   # batch: two poses
        array([[ 0.5,  0. ],
               [-0.5,  0. ]])
    """
    q_o = check_q_o(q_o)
    point = as_float_array(point, "point", (2,))
    c, s = np.cos(q_o[..., 2]), np.sin(q_o[..., 2])
    rx, ry = _rotate(c, s, point[..., 0], point[..., 1])
    return stack_last(q_o[..., 0] + rx, q_o[..., 1] + ry)


def grasp_offset(q_o, grasp):
    """The vector from the object's centre to the grasp point in world axes, ``R(phi_o) (s, 0)`` for a rigid
    :class:`Grasp`, ``R(phi_o) (a, b)`` for a :class:`PinGrasp`: (..., 2) [m] (the lever arm of the grasp force
    about the object's centre)."""
    q_o = check_q_o(q_o)
    a, b = (float(grasp[0]), float(grasp[1])) if is_pin(grasp) else (float(grasp[0]), 0.0)
    c, s = np.cos(q_o[..., 2]), np.sin(q_o[..., 2])
    return stack_last(*_rotate(c, s, a, b))


def grasp_residual(q, q_o, grasp, params):
    """The grasp constraint of one robot: zero while the grasp holds.

    * rigid :class:`Grasp` (s [m], angle [rad]; any pair is read so): ``c_k(q_k, q_o) = p_e(q_k) -
      beam_grasp_pose(q_o, s_k, angle_k)``, the angle difference wrapped into (-pi, pi]: (..., 3) [m, m, rad];
    * :class:`PinGrasp` (a, b) [m]: the end effector's position minus the pinned point,
      ``[x_e, y_e] - object_point(q_o, (a, b))``: (..., 2) [m].

        >>> from mmlab.params import planar_preset
        >>> q = [0.0, 0.0, 0.0, 0.0, math.pi / 2]              # end effector at (0.4, 0.2), pointing along +y
        >>> grasp_residual(q, [0.9, 0.2, 0.0], PinGrasp(-0.5, 0.0), planar_preset()).round(12)
        array([0., 0.])
    """
    if is_pin(grasp):
        pose = ee_pose(q, params)
        point = object_point(q_o, [float(grasp[0]), float(grasp[1])])
        return pose[..., :2] - point
    s, angle = grasp
    error = ee_pose(q, params) - beam_grasp_pose(q_o, s, angle)
    return stack_last(error[..., 0], error[..., 1], wrap_angle(error[..., 2]))


def _beam_grasp_jacobian(q_o, s):
    """d beam_grasp_pose / d q_o: ``[[1, 0, -s sin phi_o], [0, 1, s cos phi_o], [0, 0, 1]]`` (..., 3, 3)."""
    phi = q_o[..., 2]
    zero, one = np.zeros_like(phi), np.ones_like(phi)
    return np.stack((stack_last(one, zero, -s * np.sin(phi)),
                     stack_last(zero, one, s * np.cos(phi)),
                     stack_last(zero, zero, one)), axis=-2)


def _pin_point_jacobian(q_o, a, b):
    """d object_point(q_o, (a, b)) / d q_o: ``[[1, 0, -r_y], [0, 1, r_x]]`` with r = R(phi_o) (a, b) (..., 2, 3)."""
    c, s = np.cos(q_o[..., 2]), np.sin(q_o[..., 2])
    rx, ry = _rotate(c, s, a, b)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack((stack_last(one, zero, -ry), stack_last(zero, one, rx)), axis=-2)


def grasp_jacobians(q, q_o, grasp, params):
    """The grasp residual's Jacobians ``(d c_k / d q_k, d c_k / d q_o)``: (..., r, 5) and (..., r, 3), r =
    :func:`grasp_rows` (3 rigid, 2 pin).

    Rigid: d c_k / d q_k is :func:`ee_pose_jacobian`; d c_k / d q_o is minus the grasp point's pose Jacobian,
    ``-[[1, 0, -s sin phi_o], [0, 1, s cos phi_o], [0, 0, 1]]`` (the wrap has slope 1 away from its cut
    at pi, which a holding grasp never nears).  Pin: the position rows of :func:`ee_pose_jacobian`, and
    ``-[[1, 0, -r_y], [0, 1, r_x]]`` with r = R(phi_o) (a, b) (the pinned point swings about the centre).
    """
    q_o = check_q_o(q_o)
    if is_pin(grasp):
        return ee_pose_jacobian(q, params)[..., :2, :], -_pin_point_jacobian(q_o, float(grasp[0]), float(grasp[1]))
    s, _ = grasp
    return ee_pose_jacobian(q, params), -_beam_grasp_jacobian(q_o, s)


def chain_coordinates(robots, q_o):
    """Stack the robots' coordinates and the beam's pose into ``z = [q_1, ..., q_n, q_o]`` (..., 5 n + 3)."""
    parts = [check_q(q) for q in robots] + [check_q_o(q_o)]
    batch = np.broadcast(*[p[..., 0] for p in parts]).shape  # a common batch shape
    return np.concatenate([np.broadcast_to(p, batch + p.shape[-1:]) for p in parts], axis=-1)


def split_chain_coordinates(z, n):
    """The inverse of :func:`chain_coordinates`: ([q_1, ..., q_n], q_o) from z (..., 5 n + 3)."""
    z = as_float_array(z, "z", (5 * n + 3,))
    return [z[..., 5 * k:5 * k + 5] for k in range(n)], z[..., 5 * n:]


def closed_chain_residual(z, grasps, params):
    """The closed chain's constraint ``c(z) = [c_1, ..., c_n]`` (..., m) for n = len(grasps) robots holding one
    object; z = [q_1, ..., q_n, q_o] (..., 5 n + 3).  Row layout: robot k's :func:`grasp_residual` in turn, 3 rows
    (x, y, angle) for a rigid :class:`Grasp`, 2 (x, y) for a :class:`PinGrasp`, so m = 3 n for rigid grasps only
    (:func:`constraint_row_offsets`).  ``params`` is one parameter set for all, or one per robot."""
    n = len(grasps)
    robots, q_o = split_chain_coordinates(z, n)
    each = _per_robot(params, n)
    return np.concatenate([grasp_residual(robots[k], q_o, grasps[k], each[k]) for k in range(n)], axis=-1)


def _per_robot(params, n):
    if hasattr(params, "arm_offset"):
        return [params] * n
    if len(params) != n:
        raise ValueError("params: one parameter set, or one per robot ({}), got {}".format(n, len(params)))
    return list(params)


def closed_chain_jacobian(z, grasps, params):
    """``C(z) = d c / d z`` (..., m, 5 n + 3), rows as :func:`closed_chain_residual`'s (3 per rigid grasp, 2 per
    pin grasp): robot k's rows hold ``J_e(q_k)`` (a pin: its position rows) in its own five columns and
    ``d c_k / d q_o`` in the beam's last three; zero elsewhere (the robots touch only through the beam).

    For a constrained model ``M(z) zdd + h(z, zd) = Q + C(z)^T lambda`` with ``c(z) = 0`` (and each base's
    ``A qdot = 0`` on top), the multipliers ``lambda = [lambda_1, ..., lambda_n]`` are the grasp wrenches:
    ``lambda_k = [f_x, f_y, m]`` is the wrench THE BEAM EXERTS ON ROBOT k's END EFFECTOR, in the world
    frame: a force [N] at the end effector and a moment [N m] about it, counter-clockwise positive.  So it
    is because robot k's share of ``C^T lambda`` is ``J_e(q_k)^T lambda_k``, the generalized force of that
    wrench (virtual work ``lambda_k . delta p_e``), and the beam's is ``-(d p_grasp / d q_o)^T lambda_k``:
    the opposite wrench at the grasp point, Newton's third law.  A wrist sensor reads lambda_k in its own
    frame: :func:`wrench_in_wrist_frame`.  A pin grasp's multiplier is ``lambda_k = [f_x, f_y]``, the force
    alone (the pin carries no moment).  Rigid motions of the whole chain lie in C's null space.
    """
    n = len(grasps)
    robots, q_o = split_chain_coordinates(z, n)
    each = _per_robot(params, n)
    offsets, total = constraint_row_offsets(grasps)
    out = np.zeros(q_o.shape[:-1] + (total, 5 * n + 3))
    for k in range(n):
        j_q, j_o = grasp_jacobians(robots[k], q_o, grasps[k], each[k])
        rows = slice(offsets[k], offsets[k] + grasp_rows(grasps[k]))
        out[..., rows, 5 * k:5 * k + 5] = j_q
        out[..., rows, 5 * n:] = j_o
    return out


def rows_per_robot(values, grasps):
    """Constraint-row values (..., m) in :func:`closed_chain_residual`'s layout (a residual, its rate, the
    multipliers) laid out 3 per robot: (..., n, 3), a pin grasp's third entry 0 (it has no angle row).  For
    rigid grasps only it is a reshape.

        >>> rows_per_robot([1.0, 2.0, 3.0, 4.0, 5.0], [Grasp(0.4, 1.0), PinGrasp(0.5, 0.0)])
        array([[1., 2., 3.],
               [4., 5., 0.]])
    """
    values = np.asarray(values, dtype=float)
    offsets, total = constraint_row_offsets(grasps)
    if values.shape[-1:] != (total,):
        raise ValueError("values: expected shape (..., {}) for these grasps, got {}".format(total, values.shape))
    out = np.zeros(values.shape[:-1] + (len(grasps), 3))
    for k, grasp in enumerate(grasps):
        rows = grasp_rows(grasp)
        out[..., k, :rows] = values[..., offsets[k]:offsets[k] + rows]
    return out


def wrench_in_wrist_frame(wrench_world, phi_e):
    """A planar wrench [f_x, f_y, m] [N, N, N m] in the world, expressed in the wrist frame of an end effector
    pointing at ``phi_e`` [rad] (x_w along link b, y_w to its left): ``[R(phi_e)^T f, m]``; the moment, about
    the vertical, is the same in both.  (..., 3).

        >>> np.round(wrench_in_wrist_frame([1.0, 0.0, 0.5], math.pi / 2), 12)   # a pull along world x, wrist along y
        array([ 0. , -1. ,  0.5])
    """
    wrench_world = as_float_array(wrench_world, "wrench_world", (3,))
    phi_e = np.asarray(phi_e, dtype=float)
    fx, fy = _rotate(np.cos(phi_e), -np.sin(phi_e), wrench_world[..., 0], wrench_world[..., 1])
    return stack_last(fx, fy, wrench_world[..., 2] + 0.0 * phi_e)


# --- Placing robots on a beam -------------------------------------------------------------------------------------

def place_for_grasp(base_pose, grasp_point, params, elbow=1):
    """The coordinates q = [x, y, theta, q1, q2] of a robot whose base stands at ``base_pose`` (x, y, theta)
    [m, m, rad] with its end effector on ``grasp_point`` (x, y) [m] in the world, elbow bent ``elbow`` (+1
    counter-clockwise, -1 clockwise): :func:`planar_arm_inverse` in the arm base's frame.  One configuration.

    The arm has two joints, so it places the end effector's position only; its direction follows (the angle
    a rigid grasp then locks: :func:`place_robots_on_beam` reads it).  ValueError when the grasp point is
    farther than l_a + l_b from the arm base, or nearer than |l_a - l_b|.
    """
    base_pose = as_float_array(base_pose, "base_pose", (3,)).reshape(3)
    point = as_float_array(grasp_point, "grasp_point", (2,)).reshape(2)
    q0 = np.array([base_pose[0], base_pose[1], base_pose[2], 0.0, 0.0])
    origin = arm_base_position(q0, params)
    c, s = math.cos(base_pose[2]), math.sin(base_pose[2])
    dx, dy = point[0] - origin[0], point[1] - origin[1]
    q_arm = planar_arm_inverse([c * dx + s * dy, -s * dx + c * dy], params.l_a, params.l_b, elbow)
    q0[3:] = q_arm
    return q0


def place_robots_on_beam(q_o, s, base_poses, params, elbows=None):
    """Place n robots, base k at ``base_poses[k]`` (x, y, theta), to hold the beam at pose ``q_o`` (x_o, y_o,
    phi_o) at the points ``s`` [m] along its axis (:func:`grasp_points` for a pair); ``elbows[k]`` is +1 or -1
    (all +1 by default).  Returns a :class:`ChainPlacement`: z = [q_1, ..., q_n, q_o] and the grasps, each
    angle read off the placed end effector (wrapped), so :func:`closed_chain_residual` is zero there.

    ValueError naming the robot and what is out of reach.

        >>> from mmlab.params import planar_preset
        >>> p = planar_preset()                                  # arm bases at (-0.4, 0.2) and (0.4, 0.2)
        >>> placed = place_robots_on_beam([0.0, 0.5, 0.0], grasp_points(1.0, 0.1),
        ...                               [[-0.4, 0.0, math.pi / 2], [0.4, 0.0, math.pi / 2]], p, elbows=(-1, 1))
        >>> [round(math.degrees(g.angle), 2) for g in placed.grasps]     # elbows bent outward, mirrored
        [48.59, 131.41]
        >>> float(np.abs(closed_chain_residual(placed.coordinates, placed.grasps, p)).max()) < 1e-15
        True
        >>> place_robots_on_beam([0.0, 0.9, 0.0], (-0.4, 0.4), [[-0.4, 0.0, math.pi / 2]] * 2, p)
        Traceback (most recent call last):
        ...
        ValueError: robot 1 (grasp at s = -0.4 m): out of reach: the grasp point is 0.7 m from the arm base, farther than l_a + l_b = 0.4 m
    """
    q_o = check_q_o(q_o).reshape(3)
    n = len(s)
    if len(base_poses) != n:
        raise ValueError("base_poses: one per grasp point ({}), got {}".format(n, len(base_poses)))
    elbows = [1] * n if elbows is None else list(elbows)
    if len(elbows) != n:
        raise ValueError("elbows: one per grasp point ({}), got {}".format(n, len(elbows)))
    each = _per_robot(params, n)
    robots, grasps = [], []
    for k in range(n):
        point = beam_grasp_pose(q_o, float(s[k]), 0.0)[:2]
        try:
            q = place_for_grasp(base_poses[k], point, each[k], elbows[k])
        except ValueError as error:
            raise ValueError("robot {} (grasp at s = {:g} m): {}".format(k + 1, float(s[k]), error))
        robots.append(q)
        grasps.append(Grasp(float(s[k]), float(wrap_angle(ee_pose(q, each[k])[2] - q_o[2]))))
    return ChainPlacement(chain_coordinates(robots, q_o), tuple(grasps))


def place_robots_on_points(q_o, points, base_poses, params, elbows=None):
    """Place n robots, base k at ``base_poses[k]`` (x, y, theta), each pinning its end effector to the point
    ``points[k]`` = (a_k, b_k) [m] of the object's frame (:class:`PinGrasp`), the object at pose ``q_o``;
    ``elbows[k]`` +1 or -1 (all +1 by default).  Returns a :class:`ChainPlacement` whose grasps are
    :class:`PinGrasp` s, so :func:`closed_chain_residual` is zero there.  ValueError naming the robot and what is
    out of reach.

        >>> from mmlab.params import planar_preset
        >>> p = planar_preset()                   # a 1 m plate; robot 1 behind its -x edge, robot 2 below it
        >>> placed = place_robots_on_points([0.0, 0.0, 0.0], [(-0.5, 0.0), (0.0, -0.5)],
        ...                                 [[-1.1, 0.0, 0.0], [0.0, -1.1, math.pi / 2]], p)
        >>> placed.grasps
        (PinGrasp(a=-0.5, b=0.0), PinGrasp(a=0.0, b=-0.5))
        >>> float(np.abs(closed_chain_residual(placed.coordinates, placed.grasps, p)).max()) < 1e-15
        True
    """
    q_o = check_q_o(q_o).reshape(3)
    n = len(points)
    if len(base_poses) != n:
        raise ValueError("base_poses: one per grasp point ({}), got {}".format(n, len(base_poses)))
    elbows = [1] * n if elbows is None else list(elbows)
    if len(elbows) != n:
        raise ValueError("elbows: one per grasp point ({}), got {}".format(n, len(elbows)))
    each = _per_robot(params, n)
    robots, grasps = [], []
    for k in range(n):
        a, b = (float(v) for v in as_float_array(points[k], "points[{}]".format(k), (2,)).reshape(2))
        try:
            q = place_for_grasp(base_poses[k], object_point(q_o, [a, b]), each[k], elbows[k])
        except ValueError as error:
            raise ValueError("robot {} (pin at ({:g}, {:g}) m): {}".format(k + 1, a, b, error))
        robots.append(q)
        grasps.append(PinGrasp(a, b))
    return ChainPlacement(chain_coordinates(robots, q_o), tuple(grasps))


def robot_for_grasp_pose(grasp_pose, heading, q2, params):
    """The coordinates of a robot holding the end-effector pose ``grasp_pose`` (x_e, y_e, phi_e) exactly, its base
    heading ``heading`` [rad] and its elbow at ``q2`` [rad]: the base goes where the arm needs it.  One configuration.

    ``q1 = phi_e - heading - q2``; the arm base is ``p_e - R(heading) p_arm(q1, q2)`` and the axle midpoint d
    behind it.  Use it to start a chain with chosen grasp angles (:func:`beam_grasp_pose` gives the pose).
    """
    grasp_pose = as_float_array(grasp_pose, "grasp_pose", (3,)).reshape(3)
    theta, q2 = float(heading), float(q2)
    q1 = float(wrap_angle(grasp_pose[2] - theta - q2))
    arm = planar_arm_position([q1, q2], params.l_a, params.l_b)
    c, s = math.cos(theta), math.sin(theta)
    ax, ay = _rotate(c, s, arm[0], arm[1])
    d = params.arm_offset
    return np.array([grasp_pose[0] - ax - d * c, grasp_pose[1] - ay - d * s, theta, q1, q2])
