"""The ``pymunk`` engine's world: planar mobile manipulators grasping one beam or plate, seen from above.

Lab issue 12 ("Two engines").  This module builds a pymunk 7.4.0 space, steps it with given
actuator torques and returns states, the grasp wrenches and the tracks' lateral slip; it holds
no controller.  The same world in the lab's own NumPy model is the ``lab`` engine.

pymunk is imported lazily, inside the functions that need it: the browser's bundled runtime
(Pyodide 0.17.1) has no pymunk, so importing this module works everywhere and building a world
without pymunk raises :class:`PymunkMissing`, which names the ``lab`` engine as the alternative.

The robot (binding conventions of issue 12): the tracked base of ``preset("thesis")`` carrying a
2-link arm whose joints turn about VERTICAL axes, so robot and beam move in the horizontal plane
(assumed: the thesis's arm re-posed in the plane; the thesis's arm pitches its links 2 and 3, here
they yaw).  Coordinates of one robot ``q = [x, y, theta, q1, q2]``: (x, y) the axle midpoint [m],
theta the heading [rad], q1 joint 1 from the heading, q2 joint 2 from link 1 [rad], counter-
clockwise seen from above; joint 1 is ``arm_offset`` (d) ahead of the axle midpoint; link a runs
from joint 1 to the elbow (``l_a``), link b from the elbow to the end effector (``l_b``);
``phi_e = theta + q1 + q2``.  Reduced velocities ``nu = [v, omega, dq1, dq2]`` [m/s, rad/s].

Bodies (all without shapes: nothing collides; gravity is out of the plane, so pymunk's is zero):

* **base**: mass ``m_base``, yaw inertia ``I_base`` about its mass centre, which sits at the arm
  base, d ahead of the axle on the heading line (the lab's mass model, sources.html#mass-model;
  :mod:`mmlab.model.dynamics` puts ``m_base`` at the arm base).  The body's origin is the axle
  midpoint, its local x axis the heading.
* **link a**: ``m_a`` at its middle with the yaw inertia ``I_a`` about it (``l_a`` long) plus
  the thesis's waist link (``m_waist`` = m1 on joint 1's axis, with its inertia ``I_waist`` = I1),
  which turns with theta + q1 as in the lab's mass model.  Origin at joint 1.
* **link b**: ``m_b`` at its middle with ``I_b`` about it (``l_b`` long).  Origin at the elbow; its
  far end is the end effector.  (For preset planar-thesis ``I_a``, ``I_b`` are the uniform rods'
  ``m l^2 / 12``.)
* **beam** (or plate): a uniform bar (``beam_mass``, ``beam_length``, ``beam_width``; inertia
  ``m (L^2 + w^2) / 12`` about its centre; a square plate of side L has ``beam_width = beam_length``,
  ``m L^2 / 6``).  Origin at its centre, local x its axis.

Constraints:

* arm joints: ``PivotJoint`` (base-link a at joint 1, link a-link b at the elbow);
* grasps: a ``PivotJoint`` (beam at ``s_k`` on its axis, link b at its tip) plus a ``GearJoint``
  (ratio 1, phase = the grasp angle).  Chosen over a two-pivot weld because the gear holds the
  relative angle directly, without a lever arm whose length would set the conditioning, and its
  impulse *is* the grasp moment, while the pivot's impulse is the grasp force at the grasp point:
  the two map one to one onto the sensor's reading;
* pin grasps (a robot with ``"pin": true``): the ``PivotJoint`` alone, at the point ``"point"`` =
  (a, b) of the beam's (plate's) frame, link b at its tip; link b turns freely about it (the team
  wing's grasp, :class:`mmlab.model.planar_manipulator.PinGrasp`);
* no slip: pymunk has no nonholonomic joint.  Each base's axle midpoint is held on a
  ``GrooveJoint`` of a kinematic "ground" body that is placed before every substep at the axle
  midpoint and heading the base will have after pymunk's position update (pymunk moves the bodies
  first, then solves the velocities).  The groove runs along the heading, so the solver removes the
  axle's lateral velocity *together with* the grasps and the arm joints (a velocity correction
  applied after the solve would fight the closed chain), and its positional error is zero at every
  solve, so it adds no bias force.  The ground (a kinematic body) is external: it exerts on each
  base a lateral force at the axle midpoint, the no-slip force, reported as ``ground_force``.

Actuators: track torques ``tau_R, tau_L`` [N m] become forward forces ``tau / r`` on the right
and left track lines (W/2 to the right and left of the centre line, at the axle); joint torques
``tau1, tau2`` act equal and opposite on the two bodies each joint connects (tau1: +link a, -base;
tau2: +link b, -link a).  No friction (preset("thesis") has none).

Sensor readings (the grasp wrenches): pymunk 7 reports only each constraint's impulse *magnitude*
(``Constraint.impulse``), so the wrench's direction is read from the bodies' momentum balance: for
each body, the constraint impulse it received in a substep is its momentum change minus the
applied forces times the substep.  On the base, taking moments about joint 1 isolates the ground's
lateral impulse; the robot's total momentum change minus that gives the grasp force; link b's
angular balance gives the grasp moment.  Link a's angular balance is left over as a check
(``reading_residual``), and the tests hold the magnitudes equal to pymunk's own impulses divided by
the substep.  A pin carries no moment: a pin robot's reported moment is 0, and link b's angular
balance about the pin (which a pin leaves at rounding) joins ``reading_residual`` as a second check.
Sign and frame: **the wrench the beam exerts on the end effector** (link b),
``[F_x, F_y, M_z]`` in N, N, N m, the moment about the grasp point, counter-clockwise positive,
averaged over the step (the impulses of its substeps divided by ``dt``):

* ``wrench_world``: F in world axes;
* ``wrench_wrist``: the wrist sensor's frame: origin at the end effector, x along link b (phi_e),
  y to its left, z up: ``[F . u(phi_e), F . n(phi_e), M_z]``.

This needs the joint 1 axis off the axle (``arm_offset > 0``, as in the thesis's 0.2 m).

The environment (lab issue 14, optional key ``"environment"``, :func:`payload_environment`): a visco-elastic
contact per world axis whose force on the payload is ``-F_e``, ``F_e = B o v + K o (p - p_0) + C``
(:func:`mmlab.model.planar_dynamics.environment_force`), at the payload's centre (no moment).  It is the payload
body's ``velocity_func``: pymunk calls it in every substep after it has moved the bodies and before it solves the
constraints, so it reads the payload's position after this substep's position update and the velocity the last
solve left, sets the force, and lets pymunk's own velocity update apply it.  That is exact where setting the force
before ``space.step`` (or ``apply_force_at_world_point``) is not: the position update adds the bias velocity of
the last solve's position correction, which pymunk does not expose, so a position predicted from outside would be
off by it; and the spring then enters the symplectic (semi-implicit) Euler scheme pymunk uses for everything else
(the velocity from the updated position), whose energy error stays bounded, instead of the explicit one, whose
error grows.  Its impulse joins ``external_impulse``; ``state()["environment_force"]`` is ``F_e`` at the state.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from ..model import planar_manipulator as planar
from ..model.planar_dynamics import Environment, rod_inertia
from ..params import planar_preset
from . import _kernel

PYMUNK_VERSION = "7.4.0"
ROBOT_KEYS = ("s", "grasp_angle", "theta", "q1", "q", "grasped", "base_held", "point", "pin")
PIN_KEYS = ("point", "pin", "q", "grasped")  # what a pin robot's dict may hold
ENVIRONMENT_KEYS = ("origin", "damping", "stiffness", "offset")  # the "environment" dict's (Environment's fields)
START_TOLERANCE = 1e-9  # m, rad: the largest grasp residual a given start "q" may have
N_TAU, N_Q, N_NU = 4, 5, 4


class PymunkMissing(ImportError):
    """pymunk is not installed (the browser's bundled runtime has none): use the ``lab`` engine."""


def _pymunk():
    try:
        import pymunk
    except ImportError as error:
        raise PymunkMissing(
            "the pymunk engine needs pymunk {0} (pip install pymunk=={0}), which is not installed here; the "
            "browser's bundled runtime has no pymunk: use the `lab` engine (the lab's own planar model) "
            "instead".format(PYMUNK_VERSION)) from error
    return pymunk


def pymunk_available():
    """Whether pymunk can be imported here."""
    try:
        _pymunk()
    except PymunkMissing:
        return False
    return True


# ---------------------------------------------------------------------------------------------
# the world's description: a plain dict
# ---------------------------------------------------------------------------------------------

def default_config(params=None):
    """The world as a plain dict: geometry and masses from ``params``, a :class:`mmlab.params.PlanarParams`
    (default ``planar_preset()``, the thesis's robot re-posed in the plane).

    Keys (SI units): ``wheel_radius``, ``track_width``, ``arm_offset`` [m]; ``m_base`` [kg],
    ``I_base`` [kg m^2]; ``m_waist``, ``I_waist`` (thesis link 1, on joint 1's axis); ``l_a``, ``m_a``
    (thesis l2, m2, re-posed) and ``l_b``, ``m_b`` (thesis l3, m3, re-posed); the beam
    (``beam_length``, ``beam_mass``, ``beam_width``, ``beam_pose`` = [x_o, y_o, phi_o]); ``robots``: one
    dict per robot with ``s`` (grasp point on the beam's axis from its centre [m]), ``grasp_angle``
    (phi_e - phi_o [rad]), ``theta`` and ``q1`` (the start's heading and first joint; the base is
    placed so that the grasp holds), optionally ``q`` (a full start; then it must match the grasp),
    ``grasped`` (default True) and ``base_held`` (a kinematic base that does not move, default False);
    or, for a pin grasp, ``{"pin": True, "point": [a, b], "q": [x, y, theta, q1, q2]}``: the grasp point in
    the beam's (plate's) frame [m] and a full start whose end effector is on it (``grasped`` allowed, nothing
    else); stepping: ``dt`` [s] (one step = one sensor sample = one torque command), ``substeps`` per step,
    ``iterations`` of pymunk's solver, ``groove_half_length`` [m]; optionally ``environment``, the payload's
    visco-elastic contact ``{"origin": [x_0, y_0] [m], "damping": [B_1, B_2] [N s/m], "stiffness": [K_1, K_2]
    [N/m], "offset": [C_1, C_2] [N]}`` (each key optional: the origin defaults to the payload's start centre,
    the others to [0, 0]; absent or None: no environment; :func:`payload_environment`).  ``I_a``, ``I_b``
    [kg m^2] are the links' yaw inertias about their middles (the links' mass centres; the preset's ``com_a``,
    ``com_b`` are the middles and are not read).  :data:`PROVENANCE` says where each default comes from (the robot's values:
    ``params.provenance``).
    """
    p = params if params is not None else planar_preset()
    length, margin = 1.0, 0.1
    s = length / 2.0 - margin
    return {
        "wheel_radius": p.wheel_radius, "track_width": p.track_width, "arm_offset": p.arm_offset,
        "m_base": p.m_base, "I_base": p.I_base, "m_waist": p.m_waist, "I_waist": p.I_waist,
        "l_a": p.l_a, "m_a": p.m_a, "l_b": p.l_b, "m_b": p.m_b, "I_a": p.I_a, "I_b": p.I_b,
        "beam_length": length, "beam_mass": 2.0, "beam_width": 0.05, "beam_pose": [0.0, 0.0, 0.0],
        "robots": [
            {"s": -s, "grasp_angle": math.pi / 2.0, "theta": math.pi / 2.0, "q1": 0.5},
            {"s": s, "grasp_angle": math.pi / 2.0, "theta": math.pi / 2.0, "q1": -0.5},
        ],
        "dt": 0.005, "substeps": 5, "iterations": 10, "groove_half_length": 1.0,
    }


_ASSUMED_START = "assumed: a symmetric start, both robots behind the beam facing its normal, elbows out"
PROVENANCE = {
    "wheel_radius": "thesis Table 8.1", "track_width": "thesis Table 8.1 (full width)",
    "arm_offset": "thesis Table 8.1 (centre of the wheels to the manipulator base)",
    "m_base": "thesis Table 8.1", "I_base": "preset('thesis'), assumed there (a uniform 0.5 m x 0.3 m plate)",
    "m_waist": "thesis Table 8.1 (m1), on joint 1's axis as in the lab's mass model",
    "I_waist": "preset('thesis') I1, assumed there (a 2 kg cylinder of radius 0.03 m)",
    "l_a": "thesis Table 8.1 (l2), assumed: the thesis's arm re-posed in the plane",
    "m_a": "thesis Table 8.1 (m2), assumed: the thesis's arm re-posed in the plane",
    "l_b": "thesis Table 8.1 (l3), assumed: the thesis's arm re-posed in the plane",
    "m_b": "thesis Table 8.1 (m3), assumed: the thesis's arm re-posed in the plane",
    "I_a": "the preset's I_a (planar-thesis: preset('thesis') I2, assumed there: a slender rod, m l^2 / 12), "
           "about link a's middle",
    "I_b": "the preset's I_b (planar-thesis: preset('thesis') I3, assumed there: a slender rod, m l^2 / 12), "
           "about link b's middle",
    "beam_length": "assumed: the thesis gives no object for section 6.2's runs; 1 m",
    "beam_mass": "assumed: 2 kg", "beam_width": "assumed: 0.05 m (enters the inertia only)",
    "beam_pose": _ASSUMED_START, "robots": _ASSUMED_START + "; grasps 0.1 m in from the beam's ends",
    "dt": "assumed: a lab choice (200 Hz sensor and command)",
    "substeps": "assumed: a lab choice (1 ms pymunk steps)",
    "iterations": "assumed: pymunk's default 10 (30 changed the grasp residual little; tests/core/test_pymunk_world.py)",
    "groove_half_length": "assumed: longer than any base moves in one substep",
}


def check_config(config):
    """ValueError naming the first bad field of a world description (both engines read the same one)."""
    for key in ("wheel_radius", "track_width", "arm_offset", "m_base", "I_base", "l_a", "m_a", "l_b", "m_b",
                "I_a", "I_b", "beam_length", "beam_mass", "dt", "groove_half_length"):
        if key not in config:
            raise ValueError("{}: missing (a world needs it; default_config gives every key)".format(key))
        value = float(config[key])
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError("{}: {!r} must be a positive number".format(key, config[key]))
    for key in ("m_waist", "I_waist", "beam_width"):
        value = float(config[key])
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError("{}: {!r} must be a number >= 0".format(key, config[key]))
    for key in ("substeps", "iterations"):
        if int(config[key]) != config[key] or config[key] < 1:
            raise ValueError("{}: {!r} must be a whole number >= 1".format(key, config[key]))
    robots = config["robots"]
    if not robots:
        raise ValueError("robots: at least one robot is needed")
    half = float(config["beam_length"]) / 2.0
    half_diagonal = 0.5 * math.hypot(float(config["beam_length"]), float(config["beam_width"]))
    for k, robot in enumerate(robots):
        unknown = sorted(set(robot) - set(ROBOT_KEYS))
        if unknown:
            raise ValueError("robots[{}]: unknown key(s) {}; known: {}".format(k, ", ".join(unknown), ", ".join(ROBOT_KEYS)))
        if "pin" in robot and robot["pin"] not in (True, False):
            raise ValueError("robots[{}].pin: {!r} must be true or false".format(k, robot["pin"]))
        if robot.get("pin", False):
            _check_pin_robot(k, robot, half_diagonal)
            continue
        if "point" in robot:
            raise ValueError("robots[{}].point: a grasp point (a, b) is a pin grasp's; add \"pin\": true (a rigid "
                             "grasp is placed by s along the beam's axis)".format(k))
        if robot.get("grasped", True) and abs(float(robot["s"])) > half:
            raise ValueError("robots[{}].s: {!r} is off the beam (|s| <= {:g} m)".format(k, robot["s"], half))
    _check_environment(config.get("environment"))


def _check_environment(environment):
    """ValueError naming the bad key of a world's ``environment`` dict (None: no environment, nothing to check).
    No sign is required of the damping or the stiffness: a negative damping is an active environment."""
    if environment is None:
        return
    if not isinstance(environment, dict):
        raise ValueError("environment: {!r} must be a dict with keys {} (or absent: no environment)".format(
            environment, ", ".join(ENVIRONMENT_KEYS)))
    unknown = sorted(str(key) for key in set(environment) - set(ENVIRONMENT_KEYS))
    if unknown:
        raise ValueError("environment: unknown key(s) {}; known: {}".format(", ".join(unknown),
                                                                         ", ".join(ENVIRONMENT_KEYS)))
    units = {"origin": "[x_0, y_0] [m]", "damping": "[B_1, B_2] [N s/m]", "stiffness": "[K_1, K_2] [N/m]",
             "offset": "[C_1, C_2] [N]"}
    for key in ENVIRONMENT_KEYS:
        if key not in environment:
            continue
        value = environment[key]
        try:
            pair = [float(v) for v in value] if not isinstance(value, (str, bytes, dict)) else []
        except (TypeError, ValueError):
            pair = []
        if len(pair) != 2 or not all(math.isfinite(v) for v in pair):
            raise ValueError("environment.{}: {!r} must be two finite numbers {} (one per world axis)".format(
                key, value, units[key]))


def payload_environment(config):
    """The payload's :class:`mmlab.model.planar_dynamics.Environment` of a world description (its ``environment``
    key, checked as :func:`check_config` does), or None when it has none.  Unset keys: ``origin`` the payload's start
    centre (``beam_pose``'s x, y: the environment at rest where the payload starts), ``damping``, ``stiffness`` and
    ``offset`` [0, 0].

        >>> env = payload_environment(dict(default_config(), environment={"damping": [50.0, -30.0]}))
        >>> env.origin, env.damping, env.stiffness
        ((0.0, 0.0), (50.0, -30.0), (0.0, 0.0))
    """
    spec = config.get("environment")
    _check_environment(spec)
    if spec is None:
        return None
    start = config.get("beam_pose", (0.0, 0.0, 0.0))
    origin = spec.get("origin", (start[0], start[1]))
    return Environment(*(tuple(float(v) for v in value) for value in (
        origin, spec.get("damping", (0.0, 0.0)), spec.get("stiffness", (0.0, 0.0)), spec.get("offset", (0.0, 0.0)))))


def _check_pin_robot(k, robot, half_diagonal):
    """ValueError naming the bad key of a pin robot's dict (its point, its start q, or a rigid grasp's key)."""
    extra = sorted(set(robot) - set(PIN_KEYS))
    if extra:
        raise ValueError("robots[{}]: {}: not for a pin robot (those keys place a rigid grasp or hold a base); a pin "
                         "robot has {}".format(k, ", ".join(extra), ", ".join(PIN_KEYS)))
    if "point" not in robot:
        raise ValueError("robots[{}].point: missing; a pin robot needs its grasp point [a, b] in the payload's "
                         "frame [m]".format(k))
    try:
        point = [float(v) for v in robot["point"]]
    except (TypeError, ValueError):
        point = []
    if len(point) != 2 or not all(math.isfinite(v) for v in point):
        raise ValueError("robots[{}].point: {!r} must be two finite numbers [a, b] [m]".format(k, robot["point"]))
    if math.hypot(point[0], point[1]) > half_diagonal:
        raise ValueError("robots[{}].point: {!r} is off the payload ({:.4g} m from its centre; at most its "
                         "half-diagonal, {:.4g} m)".format(k, robot["point"], math.hypot(*point), half_diagonal))
    if "q" not in robot:
        raise ValueError("robots[{}].q: missing; a pin robot needs a full start [x, y, theta, q1, q2] with its "
                         "end effector on the point".format(k))
    try:
        q = [float(v) for v in robot["q"]]
    except (TypeError, ValueError):
        q = []
    if len(q) != 5 or not all(math.isfinite(v) for v in q):
        raise ValueError("robots[{}].q: {!r} must be five finite numbers [x, y, theta, q1, q2]".format(k, robot["q"]))


def robot_grasp(spec):
    """The grasp a robot's dict describes: :class:`mmlab.model.planar_manipulator.PinGrasp` (a, b) for a pin
    robot, else :class:`mmlab.model.planar_manipulator.Grasp` (s, grasp_angle)."""
    if spec.get("pin", False):
        a, b = (float(v) for v in spec["point"])
        return planar.PinGrasp(a, b)
    return planar.Grasp(float(spec.get("s", 0.0)), float(spec.get("grasp_angle", 0.0)))


def start_coordinates(k, spec, beam_pose, config):
    """Robot k's start q = [x, y, theta, q1, q2] from its dict: the given ``q`` (checked against its grasp when
    grasped: ValueError naming robots[k].q) or, for a rigid grasp, placed from ``theta`` and ``q1``."""
    grasp = robot_grasp(spec)
    if "q" in spec:
        q = np.array(spec["q"], dtype=float)
        if spec.get("grasped", True):
            err = planar.grasp_residual(q, beam_pose, grasp, _Geometry(config))
            if np.max(np.abs(err)) > START_TOLERANCE:
                what = ("its end effector is not on the point {} of the payload".format(list(grasp))
                        if planar.is_pin(grasp) else "the grasp does not hold at the start")
                raise ValueError("robots[{}].q: {} (residual {})".format(k, what, err.tolist()))
        return q
    if planar.is_pin(grasp):
        raise ValueError("robots[{}].q: missing; a pin robot needs a full start".format(k))
    return place_for_grasp(grasp_pose(beam_pose, grasp.s, grasp.angle), float(spec["theta"]), float(spec["q1"]),
                           config)


# ---------------------------------------------------------------------------------------------
# kinematics of one planar robot: mmlab.model.planar_manipulator's, on the world's geometry
# ---------------------------------------------------------------------------------------------

class _Geometry(object):
    """What the planar kinematics read of a world's description: arm_offset, l_a, l_b [m]."""

    def __init__(self, config):
        self.arm_offset, self.l_a, self.l_b = (float(config[k]) for k in ("arm_offset", "l_a", "l_b"))


def end_effector_pose(q, config):
    """p_e = [x_e, y_e, phi_e] of a robot at q = [x, y, theta, q1, q2] [m, m, rad] (planar_manipulator.ee_pose)."""
    return planar.ee_pose(q, _Geometry(config))


def place_for_grasp(ee_pose, theta, q1, config):
    """The q = [x, y, theta, q1, q2] whose end effector has ``ee_pose`` = [x_e, y_e, phi_e], for a given
    heading ``theta`` and first joint ``q1`` [rad]: q2 = phi_e - theta - q1, and the base placed behind
    (three grasp equations, five coordinates: theta and q1 chosen)."""
    xe, ye, phie = [float(v) for v in ee_pose]
    q = np.array([0.0, 0.0, float(theta), float(q1), phie - float(theta) - float(q1)])
    at_origin = end_effector_pose(q, config)
    q[0], q[1] = xe - at_origin[0], ye - at_origin[1]
    return q


def grasp_pose(beam_pose, s, grasp_angle):
    """The end-effector pose that grasps a beam at [x_o, y_o, phi_o] at s [m] along its axis, at grasp_angle [rad]."""
    return planar.beam_grasp_pose(beam_pose, s, grasp_angle)


def grasp_residual(q, beam_pose, s, grasp_angle, config):
    """The grasp constraint's residual [m, m, rad]: p_e(q) minus the grasp pose, the angle wrapped
    (planar_manipulator.grasp_residual)."""
    return planar.grasp_residual(q, beam_pose, planar.Grasp(s, grasp_angle), _Geometry(config))


# ---------------------------------------------------------------------------------------------
# the world
# ---------------------------------------------------------------------------------------------

def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


class _Robot(object):
    """One robot's bodies and constraints, and its per-substep bookkeeping."""

    __slots__ = ("base", "link_a", "link_b", "ground", "joint1", "elbow", "grasp_pivot", "grasp_gear",
                 "groove", "spec", "held", "grasped", "cg_a", "inertias", "grasp", "pin")


class PymunkPairWorld(object):
    """Robots rigidly grasping one beam in a pymunk space, stepped with given torques.

    ``world = PymunkPairWorld(config)`` (a dict as :func:`default_config` gives, default that);
    ``world.state()`` the current coordinates; ``world.step(tau)`` one step of ``dt`` with
    ``tau[k] = [tau_R, tau_L, tau1, tau2]`` [N m] for robot k held over its substeps, returning the
    readings; ``world.run(torques, duration)`` arrays of a whole run.
    """

    def __init__(self, config=None):
        pymunk = _pymunk()
        self.config = copy.deepcopy(config) if config is not None else default_config()
        cfg = self.config
        check_config(cfg)
        self.dt = float(cfg["dt"])
        self.substeps = int(cfg["substeps"])
        self.h = self.dt / self.substeps
        self.r, self.w = float(cfg["wheel_radius"]), float(cfg["track_width"])
        self.d, self.la, self.lb = float(cfg["arm_offset"]), float(cfg["l_a"]), float(cfg["l_b"])
        self.geometry = _Geometry(cfg)
        self.space = space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.damping = 1.0
        space.iterations = int(cfg["iterations"])
        self.time = 0.0
        self.environment = payload_environment(cfg)
        self._environment_push = (0.0, 0.0, 0.0, 0.0)  # the last substep's (f_x, f_y) on the payload at (x, y)

        length, mass, width = float(cfg["beam_length"]), float(cfg["beam_mass"]), float(cfg["beam_width"])
        beam_pose = [float(v) for v in cfg["beam_pose"]]
        self.beam = pymunk.Body(mass, rod_inertia(mass, length, width))
        self.beam.angle = beam_pose[2]  # angles first: pymunk turns a body about its mass centre
        self.beam.position = (beam_pose[0], beam_pose[1])
        space.add(self.beam)

        m_a, m_w = float(cfg["m_a"]), float(cfg["m_waist"])
        total_a = m_a + m_w
        cg_a = m_a * self.la / 2.0 / total_a
        inertia_a = (float(cfg["I_a"]) + m_a * (self.la / 2.0 - cg_a) ** 2
                     + float(cfg["I_waist"]) + m_w * cg_a ** 2)
        m_b, inertia_b = float(cfg["m_b"]), float(cfg["I_b"])
        half_groove = float(cfg["groove_half_length"])

        self.robots = []
        for k, spec in enumerate(cfg["robots"]):
            rob = _Robot()
            rob.spec = spec
            rob.held = bool(spec.get("base_held", False))
            rob.grasped = bool(spec.get("grasped", True))
            rob.grasp = robot_grasp(spec)
            rob.pin = planar.is_pin(rob.grasp)
            q = start_coordinates(k, spec, beam_pose, cfg)
            x, y, theta, q1, q2 = q
            if rob.held:
                rob.base = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            else:
                rob.base = pymunk.Body(float(cfg["m_base"]), float(cfg["I_base"]))
                rob.base.center_of_gravity = (self.d, 0.0)
            rob.base.angle = theta  # angles before positions: pymunk turns a body about its mass centre
            rob.base.position = (x, y)
            rob.link_a = pymunk.Body(total_a, inertia_a)
            rob.link_a.center_of_gravity = (cg_a, 0.0)
            rob.link_a.angle = theta + q1
            rob.link_a.position = (x + self.d * math.cos(theta), y + self.d * math.sin(theta))
            rob.cg_a = cg_a
            rob.link_b = pymunk.Body(m_b, inertia_b)
            rob.link_b.center_of_gravity = (self.lb / 2.0, 0.0)
            ax, ay = rob.link_a.position
            rob.link_b.angle = theta + q1 + q2
            rob.link_b.position = (ax + self.la * math.cos(theta + q1), ay + self.la * math.sin(theta + q1))
            space.add(rob.base, rob.link_a, rob.link_b)
            rob.inertias = [(b.mass, b.moment) for b in self._bodies(rob)]
            rob.joint1 = pymunk.PivotJoint(rob.base, rob.link_a, (self.d, 0.0), (0.0, 0.0))
            rob.elbow = pymunk.PivotJoint(rob.link_a, rob.link_b, (self.la, 0.0), (0.0, 0.0))
            space.add(rob.joint1, rob.elbow)
            rob.grasp_pivot = rob.grasp_gear = rob.ground = rob.groove = None
            if rob.grasped and rob.pin:
                rob.grasp_pivot = pymunk.PivotJoint(self.beam, rob.link_b, (rob.grasp.a, rob.grasp.b), (self.lb, 0.0))
                space.add(rob.grasp_pivot)
            elif rob.grasped:
                rob.grasp_pivot = pymunk.PivotJoint(self.beam, rob.link_b, (rob.grasp.s, 0.0), (self.lb, 0.0))
                rob.grasp_gear = pymunk.GearJoint(self.beam, rob.link_b, rob.grasp.angle, 1.0)
                space.add(rob.grasp_pivot, rob.grasp_gear)
            if not rob.held:
                rob.ground = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
                rob.ground.angle = theta
                rob.ground.position = (x, y)
                rob.groove = pymunk.GrooveJoint(rob.ground, rob.base, (-half_groove, 0.0), (half_groove, 0.0),
                                                (0.0, 0.0))
                space.add(rob.ground, rob.groove)
            self.robots.append(rob)
        self.n = len(self.robots)
        if self.environment is not None:
            self.beam.velocity_func = self._environment_velocity

    def _environment_velocity(self, body, gravity, damping, dt):
        """The payload's velocity update with the environment's force -F_e (the module's docstring: called by pymunk
        after its position update, so ``body.position`` is this substep's, ``body.velocity`` the last solve's)."""
        px, py = body.position
        fx, fy = _kernel.environment_force_floats((px, py), body.velocity, self.environment)
        body.force = (-fx, -fy)
        self._environment_push = (-fx, -fy, px, py)
        _pymunk().Body.update_velocity(body, gravity, damping, dt)

    # -- reading the state ----------------------------------------------------------------------

    def state(self):
        """The current state: ``q`` (n, 5), ``nu`` (n, 4), ``beam`` [x_o, y_o, phi_o], ``beam_velocity``
        [vx, vy, omega] (at its centre), ``slip`` (n,) the lateral velocity of each axle midpoint
        along n(theta) [m/s], ``grasp_residual`` (n, 3) [m, m, rad] (zeros where not grasped; a pin's angle
        entry 0: it has no angle row), ``environment_force`` F_e (2,) [N] the force the payload exerts on its
        environment at this state (world axes; zeros without one)."""
        q = np.zeros((self.n, N_Q))
        nu = np.zeros((self.n, N_NU))
        slip = np.zeros(self.n)
        res = np.zeros((self.n, 3))
        bx, by = self.beam.position
        beam = np.array([bx, by, self.beam.angle])
        for k, rob in enumerate(self.robots):
            base, la, lb = rob.base, rob.link_a, rob.link_b
            x, y = base.position
            theta, w0 = base.angle, base.angular_velocity
            c, s = math.cos(theta), math.sin(theta)
            vx, vy = base.velocity  # the mass centre's velocity, d ahead of the axle
            vax, vay = vx + w0 * self.d * s, vy - w0 * self.d * c  # the axle's: v_c + w x (axle - c)
            if rob.held:
                vax = vay = 0.0
            q[k] = (x, y, theta, la.angle - theta, lb.angle - la.angle)
            nu[k] = (vax * c + vay * s, w0, la.angular_velocity - w0, lb.angular_velocity - la.angular_velocity)
            slip[k] = -vax * s + vay * c
            if rob.grasped:
                res[k, :planar.grasp_rows(rob.grasp)] = planar.grasp_residual(q[k], beam, rob.grasp, self.geometry)
        bv = self.beam.velocity
        return {"q": q, "nu": nu, "beam": beam, "beam_velocity": np.array([bv[0], bv[1], self.beam.angular_velocity]),
                "slip": slip, "grasp_residual": res,
                "environment_force": np.array(_kernel.environment_force_floats(beam, bv, self.environment))}

    def momentum(self):
        """[p_x, p_y, L_z] of all moving bodies: linear momentum [kg m/s], angular momentum about the world
        origin [kg m^2/s]."""
        px = py = lz = 0.0
        for body in self._moving_bodies():
            m, vx, vy = body.mass, body.velocity[0], body.velocity[1]
            cx, cy = body.local_to_world(body.center_of_gravity)
            px += m * vx
            py += m * vy
            lz += body.moment * body.angular_velocity + m * _cross(cx, cy, vx, vy)
        return np.array([px, py, lz])

    def _moving_bodies(self):
        bodies = [self.beam]
        for rob in self.robots:
            bodies.extend([rob.link_a, rob.link_b] if rob.held else [rob.base, rob.link_a, rob.link_b])
        return bodies

    # -- stepping -------------------------------------------------------------------------------

    @staticmethod
    def _bodies(rob):
        return [rob.link_a, rob.link_b] if rob.held else [rob.base, rob.link_a, rob.link_b]

    def _snapshot(self, rob):
        """(x_o, y_o, angle, v_x, v_y, omega) of the robot's moving bodies: the origin's position, the mass
        centre's velocity (pymunk's convention)."""
        snap = []
        for body in self._bodies(rob):
            px, py = body.position
            vx, vy = body.velocity
            snap.append((px, py, body.angle, vx, vy, body.angular_velocity))
        return snap

    def _apply(self, rob, tau, snap):
        """Set the substep's forces and torques on one robot, and place its ground body; returns the applied
        (f_x, f_y, torque about the mass centre) per moving body."""
        tau_r, tau_l, tau1, tau2 = tau
        rob.link_a.torque = tau1 - tau2
        rob.link_b.torque = tau2
        if rob.held:
            return [(0.0, 0.0, tau1 - tau2), (0.0, 0.0, tau2)]
        x, y, theta, vx, vy, w0 = snap[0]
        c, s = math.cos(theta), math.sin(theta)
        f = (tau_r + tau_l) / self.r
        # the tracks push along u at axle -/+ (W/2) n; about the mass centre (d ahead) their moment is
        # (W/2)(F_R - F_L): the forward offset -d u is parallel to the forces
        t_base = self.w / 2.0 * (tau_r - tau_l) / self.r - tau1
        rob.base.force = (f * c, f * s)
        rob.base.torque = t_base
        # the ground body: at the axle and heading that pymunk's position update will give the base
        h = self.h
        theta_next = theta + w0 * h
        cx, cy = x + self.d * c + vx * h, y + self.d * s + vy * h
        rob.ground.angle = theta_next
        rob.ground.position = (cx - self.d * math.cos(theta_next), cy - self.d * math.sin(theta_next))
        return [(f * c, f * s, t_base), (0.0, 0.0, tau1 - tau2), (0.0, 0.0, tau2)]

    def _read(self, rob, before, after, forces):
        """The constraint impulses one robot received in the last substep, from its bodies' momentum balance.

        Returns (F_x, F_y, M, s, residual): the beam's impulse on link b at the grasp point (world) and its
        angular impulse about that point (0 for a pin); the ground's lateral impulse on the base along the ground
        body's left normal; the left-over angular balance of link a, and for a pin the larger of it and link b's
        (the moment the pin does not carry): checks [N s, N s, N m s, N s, N m s].
        """
        h = self.h
        p = []
        for (m, inertia), b0, b1, (fx, fy, t) in zip(rob.inertias, before, after, forces):
            p.append((m * (b1[3] - b0[3]) - fx * h, m * (b1[4] - b0[4]) - fy * h, inertia * (b1[5] - b0[5]) - t * h))
        (pbx, pby, lb0), (pax, pay, la1), (pcx, pcy, lc2) = p
        (x0, y0, a0, _, _, _), (x1, y1, a1, _, _, _), (x2, y2, a2, _, _, _) = after
        c0, s0 = math.cos(a0), math.sin(a0)
        c1, s1 = math.cos(a1), math.sin(a1)
        c2, s2 = math.cos(a2), math.sin(a2)
        j1x, j1y = x0 + self.d * c0, y0 + self.d * s0  # joint 1 on the base: the base's mass centre
        g1x, g1y = x1 + rob.cg_a * c1, y1 + rob.cg_a * s1  # link a's mass centre
        e1x, e1y = x1 + self.la * c1, y1 + self.la * s1  # the elbow on link a
        g2x, g2y = x2 + 0.5 * self.lb * c2, y2 + 0.5 * self.lb * s2  # link b's mass centre
        tx, ty = x2 + self.lb * c2, y2 + self.lb * s2  # the end effector
        ga = rob.ground.angle
        nx, ny = -math.sin(ga), math.cos(ga)
        # the base, moments about joint 1 (its mass centre): only the ground's impulse at the axle is left
        # the lever of the ground's impulse about joint 1, -d cos(theta - ground angle): the ground is placed on the
        # heading every substep, so it vanishes only when a blown-up state turns the base by 90 degrees within one
        # substep; the reading is then undefined, and a NaN (not a ZeroDivisionError) lets the run stop as diverged
        lever = _cross(x0 - j1x, y0 - j1y, nx, ny)
        s = lb0 / lever if lever != 0.0 else float("nan")
        jx, jy = s * nx - pbx, s * ny - pby        # impulse on link a from the base (at joint 1)
        jex, jey = jx - pax, jy - pay              # impulse on link b from link a (at the elbow)
        fx, fy = pcx - jex, pcy - jey              # impulse on link b from the beam (at the end effector)
        m = lc2 - _cross(x2 - g2x, y2 - g2y, jex, jey) - _cross(tx - g2x, ty - g2y, fx, fy)
        residual = la1 - _cross(x1 - g1x, y1 - g1y, jx, jy) + _cross(e1x - g1x, e1y - g1y, jex, jey)
        if not rob.grasped:
            fx = fy = m = 0.0
        elif rob.pin:
            residual = max(abs(residual), abs(m))
            m = 0.0
        return fx, fy, m, s, residual

    def step(self, tau):
        """Advance one step ``dt`` with torques ``tau`` (n, 4): rows [tau_R, tau_L, tau1, tau2] [N m].

        Returns a dict: ``wrench_world`` and ``wrench_wrist`` (n, 3) [N, N, N m] (see the module's docstring),
        ``ground_force`` (n,) [N] the no-slip force on each base (lateral, along its left normal, at the axle),
        ``external_impulse`` [J_x, J_y, H_z] of the tracks, the ground and the environment on the system over the
        step [N s, N s, N m s about the world origin], ``pymunk_force`` (n, 3) pymunk's own impulse magnitudes of the
        grasp pivot, the grasp gear and the groove over the last substep divided by the substep [N, N m, N],
        ``reading_residual`` (n,) the unused angular balance of link a over the step (a pin robot's: the larger
        of it and link b's about the pin) [N m], and the :meth:`state` after the step.  A pin robot's moment in
        ``wrench_world`` and ``wrench_wrist`` is 0 and its gear impulse in ``pymunk_force`` 0.
        """
        tau = np.asarray(tau, dtype=float).reshape(self.n, N_TAU)
        impulse = [[0.0, 0.0, 0.0, 0.0] for _ in range(self.n)]
        residual = [0.0] * self.n
        ex = ey = ez = 0.0  # the tracks' and the ground's impulses on the system
        h = self.h
        taus = [tuple(float(v) for v in row) for row in tau]
        snaps = [self._snapshot(rob) for rob in self.robots]
        nan = float("nan")
        for _ in range(self.substeps):
            applied = []
            for rob, t, snap in zip(self.robots, taus, snaps):
                applied.append(self._apply(rob, t, snap))
                if not rob.held:
                    x, y, theta, vx, vy, _ = snap[0]
                    fx, fy = applied[-1][0][0], applied[-1][0][1]
                    # position update first: the force acts on the moved mass centre; the tracks' own moment
                    # about it; the joint torques are internal
                    cx, cy = x + self.d * math.cos(theta) + vx * h, y + self.d * math.sin(theta) + vy * h
                    ex += fx * h
                    ey += fy * h
                    ez += (_cross(cx, cy, fx, fy) + self.w / 2.0 * (t[0] - t[1]) / self.r) * h
            self.space.step(h)
            for k, rob in enumerate(self.robots):
                after = self._snapshot(rob)
                if rob.held:
                    impulse[k] = [nan] * 4
                    residual[k] = nan
                else:
                    fx, fy, m, s, res = self._read(rob, snaps[k], after, applied[k])
                    acc = impulse[k]
                    acc[0] += fx
                    acc[1] += fy
                    acc[2] += m
                    acc[3] += s
                    residual[k] = max(residual[k], abs(res) / h)
                    ga = rob.ground.angle
                    nx, ny = -math.sin(ga), math.cos(ga)
                    ex += s * nx
                    ey += s * ny
                    ez += _cross(after[0][0], after[0][1], s * nx, s * ny)
                snaps[k] = after
            if self.environment is not None:  # the environment's impulse on the payload, at its moved centre
                fx, fy, px, py = self._environment_push
                ex += fx * h
                ey += fy * h
                ez += _cross(px, py, fx, fy) * h
        self.time += self.dt
        out = self.state()
        impulse = np.array(impulse)
        wrench = impulse[:, :3] / self.dt
        wrist = np.zeros_like(wrench)
        for k in range(self.n):
            phi = out["q"][k, 2] + out["q"][k, 3] + out["q"][k, 4]
            c, s = math.cos(phi), math.sin(phi)
            wrist[k] = (wrench[k, 0] * c + wrench[k, 1] * s, -wrench[k, 0] * s + wrench[k, 1] * c, wrench[k, 2])
        out["wrench_world"] = wrench
        out["wrench_wrist"] = wrist
        out["ground_force"] = impulse[:, 3] / self.dt
        out["external_impulse"] = np.array([ex, ey, ez])
        out["reading_residual"] = np.array(residual)
        out["pymunk_force"] = np.array([
            [(c.impulse / h if c is not None else 0.0) for c in (rob.grasp_pivot, rob.grasp_gear, rob.groove)]
            for rob in self.robots])
        out["time"] = self.time
        return out

    def run(self, torques, duration):
        """Run for ``duration`` [s] (whole steps); ``torques`` is an (n, 4) array held throughout, an array
        (steps, n, 4) one row per step, or a callable ``torques(t, state) -> (n, 4)``.

        Returns a dict of arrays with a leading axis of samples at t = 0, dt, ... (index 0 the start):
        ``t``, ``q`` (N, n, 5), ``nu`` (N, n, 4), ``beam`` (N, 3), ``beam_velocity`` (N, 3), ``slip`` (N, n)
        [m/s] (the axle's lateral velocity after each step), ``slip_step`` (N, n) [m/s] (the axle's lateral
        displacement over the step, along the normal of the step's mean heading, over dt), ``grasp_residual``
        (N, n, 3), ``environment_force`` (N, 2) [N] (at each sample's state), ``wrench_world``, ``wrench_wrist``
        (N, n, 3), ``ground_force`` (N, n),
        ``reading_residual`` (N, n), ``pymunk_force`` (N, n, 3), ``momentum`` (N, 3) and
        ``external_impulse`` (N, 3) (cumulative from the start).  Readings at index 0 are NaN (no step yet).
        """
        steps = int(round(duration / self.dt))
        state = self.state()
        n = self.n
        keys_state = ("q", "nu", "beam", "beam_velocity", "slip", "grasp_residual", "environment_force")
        keys_step = ("wrench_world", "wrench_wrist", "ground_force", "reading_residual", "pymunk_force")
        out = {key: [state[key]] for key in keys_state}
        for key, shape in (("wrench_world", (n, 3)), ("wrench_wrist", (n, 3)), ("ground_force", (n,)),
                           ("reading_residual", (n,)), ("pymunk_force", (n, 3))):
            out[key] = [np.full(shape, np.nan)]
        out["slip_step"] = [np.full(n, np.nan)]
        out["momentum"] = [self.momentum()]
        out["external_impulse"] = [np.zeros(3)]
        out["t"] = [self.time]
        table = None if callable(torques) else np.asarray(torques, dtype=float)
        for i in range(steps):
            tau = step_torques(torques, table, i, self.time, state)
            previous = state
            state = self.step(tau)
            for key in keys_state + keys_step:
                out[key].append(state[key])
            out["slip_step"].append(_slip_over_step(previous["q"], state["q"], self.dt))
            out["momentum"].append(self.momentum())
            out["external_impulse"].append(out["external_impulse"][-1] + state["external_impulse"])
            out["t"].append(self.time)
        return {key: np.array(value) for key, value in out.items()}


def step_torques(torques, table, step, time, state):
    """The torques (n, 4) [N m] of step ``step``: ``torques(time, state)`` when callable, else row ``step`` of a
    (steps, n, 4) ``table``, or the (n, 4) ``table`` held for every step."""
    if callable(torques):
        return torques(time, state)
    return table[step] if table.ndim == 3 else table


def _slip_over_step(q0, q1, dt):
    mid = 0.5 * (q0[:, 2] + q1[:, 2])
    return (-(q1[:, 0] - q0[:, 0]) * np.sin(mid) + (q1[:, 1] - q0[:, 1]) * np.cos(mid)) / dt


def run(torques, duration, config=None):
    """Build a world from ``config`` (default :func:`default_config`) and run it: see :meth:`PymunkPairWorld.run`."""
    return PymunkPairWorld(config).run(torques, duration)
