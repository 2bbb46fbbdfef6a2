"""Lagrange dynamics of the planar mobile manipulator, and of two (or n) of them holding one beam.

Lab issue 12 (the ``lab`` engine), built the way chapter 4 builds the single robot: Lagrange's
equations on the coordinates, the tracks' nonholonomic no-slip constraint eliminated through its
null space, and the closed chain's grasp constraints kept with multipliers, which are the grasp
wrenches a wrist sensor reads.  The robot is :mod:`mmlab.model.planar_manipulator`'s (the thesis's
base carrying its arm re-posed in the plane: assumed, the thesis's arm pitches its links 2 and 3,
here they yaw); its kinematics, null space and grasp Jacobians are that module's, not copied here.

**Mass model** (the same as :mod:`mmlab.sim.pymunk_world`'s, read from the same fields,
:func:`mass_model`): four rigid bodies per robot, each a mass at its mass centre plus a yaw inertia

* the base: ``m_base``, ``I_base``, its mass centre at the arm base, d = ``arm_offset`` ahead of the
  axle midpoint, turning with theta;
* the waist (the thesis's link 1): ``m_waist``, ``I_waist`` on joint 1's axis, turning with theta + q1;
* link a: ``m_a`` at its middle (l_a / 2 out from joint 1) with the yaw inertia ``I_a`` about it, turning with
  theta + q1;
* link b: ``m_b`` at its middle with ``I_b`` about it, turning with phi_e = theta + q1 + q2.

(``I_a``, ``I_b`` are read from the config or the parameters: for preset planar-thesis they are the uniform rods'
``m l^2 / 12``, sources.html#inertias; paper 2's links, 3 kg and 1.5 m with 1 kg m^2, are not uniform rods.)

Each body's mass centre is a point ``axle + d u(theta) + rho_a u(theta + q1) + rho_b u(phi_e)``
(``rho_a, rho_b`` = (0, 0), (0, 0), (l_a/2, 0), (l_a, l_b/2)), so its Jacobian is
:func:`mmlab.model.planar_manipulator.ee_pose_jacobian`'s position rows for an arm of lengths
(rho_a, rho_b); its angular Jacobian is a constant row of ones in the angles it turns with.  Then

    T(q, qdot) = 1/2 qdot^T M(q) qdot,   M(q) = sum_b m_b J_b^T J_b + I_b J_wb^T J_wb          (5 x 5)
    h(q, qdot) = sum_b m_b J_b^T (dJ_b/dt qdot)          (= Mdot qdot - dT/dq: planar bodies have no
                                                            gyroscopic term, and J_wb is constant)
    M qddot + h = E(q) tau + A(q)^T lambda_slip,   A qdot = 0,     E(q) = S(q) Ebar

with ``tau = [tau_R, tau_L, tau_1, tau_2]`` [N m]: the tracks push forward with tau/r on lines W/2
either side of the centre line at the axle, the joints act on their relative angles, so ``Ebar`` is
the lab's base-and-joints input matrix (:func:`mmlab.model.actuation.reduced_input_matrix`) for two
joints.  With ``qdot = S nu``, nu = [v, omega, dq1, dq2], the no-slip multiplier drops out:

    Mbar = S^T M S,   hbar = S^T (M Sdot nu + h(q, S nu)),   Mbar nu_dot + hbar = Ebar tau.

**The closed chain** of n robots and one object, a beam or the team's plate (``mass`` m_o, yaw ``inertia`` I_o
about its centre):
z = [q_1, ..., q_n, q_o] (5 n + 3), w = [nu_1, ..., nu_n, qdot_o] (4 n + 3), ``zdot = B(z) w`` with
B = blockdiag(S_1, ..., S_n, I3) (:func:`chain_velocity_map`).  With c(z) the grasp residual and
C = dc/dz (:func:`mmlab.model.planar_manipulator.closed_chain_jacobian`), G = C B:

    Mbar w_dot + hbar = Ebar tau + G^T lambda,        G w_dot = -Gdot w - 2 zeta omega_b G w - omega_b^2 c

(the last the acceleration-level constraint with Baumgarte's terms), solved together as one KKT
system (:func:`chain_accelerations`).  ``lambda = [lambda_1, ..., lambda_n]``, ``lambda_k = [f_x,
f_y, m]``: the wrench THE BEAM EXERTS ON ROBOT k's END EFFECTOR in world axes, the moment about the
end effector, counter-clockwise positive (planar_manipulator's sign convention).  Each robot's grasp is
rigid (:class:`mmlab.model.planar_manipulator.Grasp`, 3 constraint rows) or a pin
(:class:`mmlab.model.planar_manipulator.PinGrasp`, 2 rows: x, y); a pin's multiplier is ``[f_x, f_y]``, the
object's force on the end effector, and its row of the (n, 3) ``wrenches`` carries the moment exactly 0.

**The environment** (lab issue 14, the teleoperation wing; sources.html#teleoperation): the payload may touch a
visco-elastic contact, one per world axis, described by an :class:`Environment` (rest point p_0, damping B,
stiffness K, bias C, 2-vectors).  The force the payload exerts on it is (:func:`environment_force`, paper 2 eq. 3)

    F_e = B o v + K o (p - p_0) + C        [N], world axes (o: entry by entry)

with p the payload's centre and v its velocity; the environment pushes back with -F_e at the centre (no moment),
a generalized force [-F_e, 0] on the payload's coordinates q_o = [x_o, y_o, phi_o]:
``Mbar w_dot + hbar = Ebar tau + G^T lambda + [0, ..., 0, -F_e, 0]`` (:func:`chain_accelerations`'
``environment``).  B and K carry no sign restriction: a negative damping is an active environment, which feeds
energy in.

Units SI.  Functions of one robot accept leading batch dimensions; the chain's take one configuration.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ._arrays import as_float_array
from .actuation import reduced_input_matrix as _base_and_joints_input_matrix
from . import planar_manipulator as planar

MASS_FIELDS = ("wheel_radius", "track_width", "arm_offset", "m_base", "I_base", "m_waist", "I_waist",
               "l_a", "m_a", "l_b", "m_b", "I_a", "I_b")
_POSITIVE = ("wheel_radius", "track_width", "m_base", "I_base", "l_a", "l_b")
BODIES = ("base", "waist", "link a", "link b")
N_Q, N_NU, N_TAU = 5, 4, 4

PlanarMassModel = namedtuple("PlanarMassModel", MASS_FIELDS)
PlanarMassModel.__doc__ = """One planar robot's geometry and masses [m, kg, kg m^2], the fields of
:func:`mmlab.sim.pymunk_world.default_config` of the same names (see :func:`mass_model`); ``I_a``, ``I_b`` the
links' yaw inertias about their middles."""
BeamMass = namedtuple("BeamMass", "mass inertia")
BeamMass.__doc__ = """The beam's mass [kg] and yaw inertia about its centre [kg m^2]."""
ChainAccelerations = namedtuple("ChainAccelerations", "w_dot wrenches residual constraint_velocity")
ChainAccelerations.__doc__ = """The closed chain's accelerations ``w_dot`` (4 n + 3), the grasp
``wrenches`` (n, 3) [N, N, N m] (world axes, the object's wrench on each end effector; a pin grasp's moment is
exactly 0), and the grasp ``residual`` c(z) (m,) [m, m, rad] and its rate ``constraint_velocity`` G w at that
state, in :func:`mmlab.model.planar_manipulator.closed_chain_residual`'s row layout (3 rows per rigid grasp, 2
per pin: m = 3 n for rigid grasps; :func:`mmlab.model.planar_manipulator.rows_per_robot` lays them out 3 per
robot)."""
BaumgarteGains = namedtuple("BaumgarteGains", "omega zeta")
BaumgarteGains.__doc__ = """Baumgarte's stabilisation of the grasp constraint: its error obeys
``c'' + 2 zeta omega c' + omega^2 c = 0`` (``omega`` [rad/s], ``zeta`` the damping ratio)."""
# omega_b = 5 rad/s, critically damped: a drift of the grasp decays in about 1 s, slow beside the robots' motions,
# and omega_b dt = 0.025 at the lab engine's 5 ms step, far inside RK4's stable region.  Chosen by measurement
# (the default world, the asymmetric torques of tests/core/test_pymunk_world.py plus random start velocities,
# 6 s): without the terms the residual drifts linearly, to 2.7e-7 m; with them it stays bounded, at 1e-9 to
# 4e-9 m for 5 rad/s, 3e-9 to 1e-8 m for 2 rad/s and 1e-8 to 2e-8 m for 20 rad/s (a stiffer gain reacts to the
# O(h^2) residual of RK4's intermediate stages, which lie on straight lines off the constraint manifold).
# The terms' share of the wrenches is of order M omega_b^2 c, below 1e-6 N.
DEFAULT_GAINS = BaumgarteGains(5.0, 1.0)
Environment = namedtuple("Environment", "origin damping stiffness offset")
Environment.__doc__ = """The payload's visco-elastic environment, per world axis (x, y): its rest point ``origin``
p_0 [m], ``damping`` B [N s/m], ``stiffness`` K [N/m] and bias ``offset`` C [N], each a pair of floats
(:func:`environment_force`; :func:`mmlab.sim.pymunk_world.payload_environment` builds one from a world's
``"environment"`` key)."""


def _field(source, name):
    if isinstance(source, dict):
        return source[name]
    return getattr(source, name)


def mass_model(source):
    """A :class:`PlanarMassModel` from a dict with those keys (a :mod:`mmlab.sim.pymunk_world` config) or an
    object with those attributes; ValueError naming a missing, non-finite or impossible value."""
    values = []
    for name in MASS_FIELDS:
        try:
            value = float(_field(source, name))
        except (KeyError, AttributeError):
            raise ValueError("{}: missing (a planar mass model needs {})".format(name, ", ".join(MASS_FIELDS)))
        if not math.isfinite(value) or value < 0.0 or (name in _POSITIVE and value == 0.0):
            raise ValueError("{}: {!r} must be a number {} 0".format(name, value, ">" if name in _POSITIVE else ">="))
        values.append(value)
    return PlanarMassModel(*values)


def rod_inertia(mass, length, width=0.0):
    """A uniform bar's yaw inertia about its middle, ``m (L^2 + w^2) / 12`` [kg m^2]."""
    return mass * (length ** 2 + width ** 2) / 12.0


def beam_mass(source):
    """The beam's :class:`BeamMass` from a pymunk_world config (``beam_mass``, ``beam_length``, ``beam_width``:
    a uniform bar, :func:`rod_inertia`) or from an object with ``mass`` and ``inertia``
    (:func:`mmlab.params.beam_params`)."""
    if isinstance(source, dict):
        mass = float(source["beam_mass"])
        inertia = rod_inertia(mass, float(source["beam_length"]), float(source.get("beam_width", 0.0)))
    else:
        mass, inertia = float(source.mass), float(source.inertia)
    if not (mass > 0.0 and inertia > 0.0 and math.isfinite(mass) and math.isfinite(inertia)):
        raise ValueError("beam: mass {!r} kg and inertia {!r} kg m^2 must be finite and > 0".format(mass, inertia))
    return BeamMass(mass, inertia)


# --- the bodies ---------------------------------------------------------------------------------------------------

def body_masses(model):
    """[m_base, m_waist, m_a, m_b] [kg], in the order of :data:`BODIES`."""
    return np.array([model.m_base, model.m_waist, model.m_a, model.m_b])


def body_inertias(model):
    """The bodies' yaw inertias about their mass centres [kg m^2]: I_base, I_waist, I_a, I_b."""
    return np.array([model.I_base, model.I_waist, model.I_a, model.I_b])


# which angles each body turns with (its angular Jacobian, constant): theta; theta + q1 (twice); theta + q1 + q2
_ANGLE_ROWS = np.array([[0.0, 0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0, 0.0],
                        [0.0, 0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0, 1.0]])


class _Reach(object):
    """The arm lengths (rho_a, rho_b) that put planar_manipulator's end effector on each body's mass centre."""

    __slots__ = ("arm_offset", "l_a", "l_b")

    def __init__(self, model):
        self.arm_offset = model.arm_offset
        self.l_a = np.array([0.0, 0.0, 0.5 * model.l_a, model.l_a])
        self.l_b = np.array([0.0, 0.0, 0.0, 0.5 * model.l_b])


def _per_body(q):
    """q (..., 5) repeated for the four bodies: (..., 4, 5)."""
    return np.broadcast_to(q[..., np.newaxis, :], q.shape[:-1] + (len(BODIES), N_Q))


def body_positions(q, model):
    """The four bodies' mass centres in the world: (..., 4, 2) [m]."""
    q = planar.check_q(q)
    return planar.ee_pose(_per_body(q), _Reach(model))[..., :2]


def body_jacobians(q, model):
    """The bodies' Jacobians (..., 4, 3, 5): rows the mass centre's velocity (x, y) and the body's yaw rate,
    columns x, y, theta, q1, q2 (planar_manipulator.ee_pose_jacobian of each mass centre, and _ANGLE_ROWS)."""
    q = planar.check_q(q)
    jac = planar.ee_pose_jacobian(_per_body(q), _Reach(model))
    jac[..., 2, :] = _ANGLE_ROWS
    return jac


def _point_bias(q, qdot, arm_offset, rho_a, rho_b):
    """dJ/dt qdot of the point ``axle + d u(theta) + rho_a u(theta + q1) + rho_b u(phi_e)``: (..., 2) [m/s^2].

    Each term turns at its own angle's rate, so its velocity-product acceleration is centripetal:
    ``-(d thetadot^2 u(theta) + rho_a (thetadot + dq1)^2 u(theta + q1) + rho_b (thetadot + dq1 + dq2)^2 u(phi_e))``.
    """
    a0, a1 = q[..., 2], q[..., 2] + q[..., 3]
    a2 = a1 + q[..., 4]
    w0, w1 = qdot[..., 2], qdot[..., 2] + qdot[..., 3]
    w2 = w1 + qdot[..., 4]
    k0, k1, k2 = arm_offset * w0 * w0, rho_a * w1 * w1, rho_b * w2 * w2
    return -np.stack((k0 * np.cos(a0) + k1 * np.cos(a1) + k2 * np.cos(a2),
                      k0 * np.sin(a0) + k1 * np.sin(a1) + k2 * np.sin(a2)), axis=-1)


def ee_bias(q, qdot, model):
    """dJ_e/dt qdot of the end-effector pose (..., 3) [m/s^2, m/s^2, rad/s^2] (the angle row's is zero)."""
    pos = _point_bias(q, qdot, model.arm_offset, model.l_a, model.l_b)
    return np.concatenate((pos, np.zeros(pos.shape[:-1] + (1,))), axis=-1)


def _mass_and_velocity_terms(q, qdot, model):
    """M(q) and h(q, qdot) from one evaluation of the bodies' Jacobians (q, qdot checked float arrays)."""
    reach = _Reach(model)
    jac = planar.ee_pose_jacobian(_per_body(q), reach)
    jc = jac[..., :2, :]
    m = body_masses(model)
    mass = (np.einsum("b,...bik,...bil->...kl", m, jc, jc)
            + np.einsum("b,bk,bl->kl", body_inertias(model), _ANGLE_ROWS, _ANGLE_ROWS))
    if qdot is None:
        return mass, None
    bias = _point_bias(q[..., np.newaxis, :], qdot[..., np.newaxis, :], reach.arm_offset, reach.l_a, reach.l_b)
    return mass, np.einsum("b,...bik,...bi->...k", m, jc, bias)


def mass_matrix(q, model):
    """M(q) = sum over the bodies of m J_c^T J_c + I J_w^T J_w: (..., 5, 5) [kg, kg m, kg m^2].

    (J_w, the angular rows, are constant, so their part is a constant matrix.)
    """
    return _mass_and_velocity_terms(planar.check_q(q), None, model)[0]


def velocity_terms(q, qdot, model):
    """The Coriolis and centripetal terms h(q, qdot) = sum_b m_b J_b^T (dJ_b/dt qdot): (..., 5) [N, N, N m, ...].

    Equal to ``Mdot qdot - dT/dq`` (the Christoffel form; tests/core/test_planar_dynamics.py checks it
    against finite differences of M): the angular rows' Jacobians are constant and a planar body has no
    gyroscopic moment, so only the mass centres' centripetal accelerations enter.
    """
    q = planar.check_q(q)
    return _mass_and_velocity_terms(q, as_float_array(qdot, "qdot", (N_Q,)), model)[1]


def kinetic_energy(q, qdot, model):
    """T = 1/2 qdot^T M(q) qdot [J]: (...,)."""
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    return 0.5 * np.einsum("...k,...kl,...l->...", qdot, mass_matrix(q, model), qdot)


def reduced_input_matrix(model):
    """Ebar (4 x 4): [tau_R, tau_L, tau_1, tau_2] [N m] to the generalized forces on nu = [v, omega, dq1, dq2]:
    ``[[1/r, 1/r, 0, 0], [W/(2r), -W/(2r), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]`` (the lab's base-and-joints
    matrix, :func:`mmlab.model.actuation.reduced_input_matrix`, for two joints)."""
    return _base_and_joints_input_matrix(model)[:N_TAU, :N_TAU]


def input_matrix(q, model):
    """E(q) = S(q) Ebar: the torques' generalized forces on q = [x, y, theta, q1, q2]: (..., 5, 4).

    The base's rows are the lab's base model's: (tau_R + tau_L)/r along the heading at the axle, and
    W (tau_R - tau_L) / (2 r) about it; the joint torques act on the relative angles q1, q2.
    """
    return planar.nullspace(q) @ reduced_input_matrix(model)


def nullspace_rate_times(q, nu):
    """dS/dt nu = omega v [-sin theta, cos theta, 0, 0, 0]: (..., 5) (only S's v column turns with theta)."""
    q = planar.check_q(q)
    nu = as_float_array(nu, "nu", (N_NU,))
    k = nu[..., 0] * nu[..., 1]
    zero = np.zeros_like(k)
    return np.stack((-k * np.sin(q[..., 2]), k * np.cos(q[..., 2]), zero, zero, zero), axis=-1)


Reduced = namedtuple("Reduced", "mass bias input")
Reduced.__doc__ = """The reduced model ``mass nu_dot + bias = input tau``: Mbar (..., 4, 4), hbar (..., 4),
Ebar (4, 4)."""


def reduced(q, nu, model):
    """The reduced model of one robot (the no-slip constraint eliminated): :class:`Reduced`.

    ``Mbar = S^T M S``, ``hbar = S^T (M Sdot nu + h(q, S nu))``, ``Ebar`` = :func:`reduced_input_matrix`
    (= S^T E, since S^T S = I).
    """
    q = planar.check_q(q)
    nu = as_float_array(nu, "nu", (N_NU,))
    s = planar.nullspace(q)
    st = np.swapaxes(s, -1, -2)
    m = mass_matrix(q, model)
    qdot = np.einsum("...ij,...j->...i", s, nu)
    force = np.einsum("...ij,...j->...i", m, nullspace_rate_times(q, nu)) + velocity_terms(q, qdot, model)
    return Reduced(st @ m @ s, np.einsum("...ij,...j->...i", st, force), reduced_input_matrix(model))


def reduced_accelerations(q, nu, tau, model):
    """nu_dot of one free robot (no grasp) under torques tau: Mbar^-1 (Ebar tau - hbar), (..., 4)."""
    red = reduced(q, nu, model)
    tau = as_float_array(tau, "tau", (N_TAU,))
    rhs = np.einsum("ij,...j->...i", red.input, tau) - red.bias
    return np.linalg.solve(red.mass, rhs[..., np.newaxis])[..., 0]


# --- the closed chain ---------------------------------------------------------------------------------------------

def _robots(z, n):
    z = as_float_array(z, "z", (5 * n + 3,))
    return z[:5 * n].reshape(n, 5), z[5 * n:]


def chain_velocity_map(z, n):
    """B(z) = blockdiag(S(q_1), ..., S(q_n), I3): zdot = B w, (5 n + 3, 4 n + 3).  One configuration."""
    robots, _ = _robots(z, n)
    s = planar.nullspace(robots)
    out = np.zeros((5 * n + 3, 4 * n + 3))
    for k in range(n):
        out[5 * k:5 * k + 5, 4 * k:4 * k + 4] = s[k]
    out[5 * n:, 4 * n:] = np.eye(3)
    return out


def chain_rate(z, w, n):
    """zdot = B(z) w (5 n + 3,) without forming B."""
    robots, _ = _robots(z, n)
    w = as_float_array(w, "w", (4 * n + 3,))
    nu = w[:4 * n].reshape(n, 4)
    theta = robots[:, 2]
    qdot = np.stack((nu[:, 0] * np.cos(theta), nu[:, 0] * np.sin(theta), nu[:, 1], nu[:, 2], nu[:, 3]), axis=-1)
    return np.concatenate((qdot.reshape(-1), w[4 * n:]))


def chain_mass_matrix(z, n, model, beam):
    """Mbar of the chain: blockdiag(S_k^T M_k S_k, diag(m_o, m_o, I_o)) (4 n + 3, 4 n + 3)."""
    robots, _ = _robots(z, n)
    s = planar.nullspace(robots)
    mbar = np.swapaxes(s, -1, -2) @ mass_matrix(robots, model) @ s
    out = np.zeros((4 * n + 3, 4 * n + 3))
    for k in range(n):
        out[4 * k:4 * k + 4, 4 * k:4 * k + 4] = mbar[k]
    out[4 * n:, 4 * n:] = np.diag([beam.mass, beam.mass, beam.inertia])
    return out


def chain_energy(z, w, n, model, beam):
    """The chain's kinetic energy 1/2 w^T Mbar w [J] (one configuration)."""
    w = as_float_array(w, "w", (4 * n + 3,))
    return 0.5 * float(w @ chain_mass_matrix(z, n, model, beam) @ w)


def chain_constraint_jacobian(z, grasps, model):
    """G = C(z) B(z) (m, 4 n + 3): the grasps' rates from w, G w = dc/dt (rows 3 per rigid grasp, 2 per pin)."""
    n = len(grasps)
    return planar.closed_chain_jacobian(z, grasps, model) @ chain_velocity_map(z, n)


def environment_force(position, velocity, environment):
    """F_e = B o v + K o (p - p_0) + C [N] (..., 2): the force the payload exerts on its :class:`Environment` (what
    a force sensor at the contact reads; the environment's force on the payload is -F_e), from the payload's centre
    ``position`` p (..., 2 or more: [x_o, y_o, ...] [m], only x and y read) and its ``velocity`` v (..., 2 or more
    [m/s]).  Zeros for ``environment`` None.

        >>> env = Environment(origin=(0.0, 0.0), damping=(50.0, 30.0), stiffness=(50.0, 10.0), offset=(0.0, 1.0))
        >>> environment_force([0.1, 0.0, 0.3], [0.2, -0.1, 0.0], env).tolist()
        [15.0, -2.0]
    """
    p = np.asarray(position, dtype=float)[..., :2]
    v = np.asarray(velocity, dtype=float)[..., :2]
    if environment is None:
        return np.zeros(np.broadcast(p, v).shape)
    origin, damping, stiffness, offset = (np.asarray(f, dtype=float) for f in environment)
    return damping * v + stiffness * (p - origin) + offset


def chain_accelerations(z, w, tau, grasps, model, beam, gains=DEFAULT_GAINS, environment=None):
    """The closed chain's accelerations and grasp wrenches at one state: :class:`ChainAccelerations`.

    z (5 n + 3) and w (4 n + 3) the state, ``tau`` (n, 4) [N m] each robot's [tau_R, tau_L, tau_1, tau_2],
    ``grasps`` (a :class:`mmlab.model.planar_manipulator.Grasp` or ``PinGrasp`` per robot, mixed as wanted),
    ``model`` a :class:`PlanarMassModel` (all robots alike), ``beam`` a :class:`BeamMass` (the object's mass and
    inertia), ``gains`` Baumgarte's (:data:`DEFAULT_GAINS`; ``BaumgarteGains(0, 0)`` for none), ``environment`` the
    payload's :class:`Environment` (None: none).  Solves the KKT system (m constraint rows: 3 per rigid grasp, 2 per
    pin)

        [[Mbar, -G^T], [G, 0]] [w_dot, lambda] = [Ebar tau - hbar + Q_e, -Gdot w - 2 zeta omega G w - omega^2 c],

    Q_e zero but in the payload's x and y rows, where it is the environment's force -F_e (:func:`environment_force`
    at this state).

    The grasp point's own velocity-product acceleration, ``-dphi_o^2 r_k`` with r_k the object centre to the
    grasp point (:func:`mmlab.model.planar_manipulator.grasp_offset`), enters Gdot w negated: ``+dphi_o^2 r_k``
    in the x, y rows (the residual is the end effector minus the grasp point).
    """
    n = len(grasps)
    robots, q_o = _robots(z, n)
    w = as_float_array(w, "w", (4 * n + 3,))
    tau = as_float_array(tau, "tau", (N_TAU,)).reshape(n, N_TAU)
    nu, v_o = w[:4 * n].reshape(n, 4), w[4 * n:]
    s = planar.nullspace(robots)                                          # (n, 5, 4)
    st = np.swapaxes(s, -1, -2)
    qdot = np.einsum("kij,kj->ki", s, nu)
    sdot_nu = nullspace_rate_times(robots, nu)
    m, h = _mass_and_velocity_terms(robots, qdot, model)                 # (n, 5, 5), (n, 5)
    hbar = np.einsum("kij,kj->ki", st, np.einsum("kij,kj->ki", m, sdot_nu) + h)
    force = np.einsum("ij,kj->ki", reduced_input_matrix(model), tau) - hbar
    size = 4 * n + 3
    offsets, n_rows = planar.constraint_row_offsets(grasps)
    kkt = np.zeros((size + n_rows, size + n_rows))
    rhs = np.zeros(size + n_rows)
    mbar = st @ m @ s
    c_jac = planar.closed_chain_jacobian(z, grasps, model)                # (m, 5 n + 3)
    g = np.zeros((n_rows, size))
    gdot_w = np.zeros(n_rows)
    residual = planar.closed_chain_residual(z, grasps, model)
    je_bias = ee_bias(robots, qdot, model)                                # (n, 3)
    phi_o, dphi_o = q_o[2], v_o[2]
    for k in range(n):
        count = planar.grasp_rows(grasps[k])
        rows, cols = slice(offsets[k], offsets[k] + count), slice(4 * k, 4 * k + 4)
        kkt[cols, cols] = mbar[k]
        rhs[cols] = force[k]
        j_e = c_jac[rows, 5 * k:5 * k + 5]
        g[rows, cols] = j_e @ s[k]
        g[rows, 4 * n:] = c_jac[rows, 5 * n:]
        # d/dt(C B) w: the end effector's J_e (Sdot nu) + dJ_e/dt qdot, minus the grasp point's dJ_g/dt qdot_o
        gdot_w[rows] = j_e @ sdot_nu[k] + je_bias[k, :count]
        if planar.is_pin(grasps[k]):
            a, b = float(grasps[k][0]), float(grasps[k][1])
            rx, ry = a * math.cos(phi_o) - b * math.sin(phi_o), a * math.sin(phi_o) + b * math.cos(phi_o)
            gdot_w[offsets[k]] += dphi_o * dphi_o * rx
            gdot_w[offsets[k] + 1] += dphi_o * dphi_o * ry
        else:
            s_k = float(grasps[k][0])
            gdot_w[offsets[k]] += s_k * dphi_o * dphi_o * math.cos(phi_o)
            gdot_w[offsets[k] + 1] += s_k * dphi_o * dphi_o * math.sin(phi_o)
    kkt[4 * n:size, 4 * n:size] = np.diag([beam.mass, beam.mass, beam.inertia])
    if environment is not None:
        rhs[4 * n:4 * n + 2] = -environment_force(q_o, v_o, environment)
    kkt[:size, size:] = -g.T
    kkt[size:, :size] = g
    g_w = g @ w
    rhs[size:] = -gdot_w - 2.0 * gains.zeta * gains.omega * g_w - gains.omega ** 2 * residual
    sol = np.linalg.solve(kkt, rhs)
    return ChainAccelerations(sol[:size], planar.rows_per_robot(sol[size:], grasps), residual, g_w)


def beam_wrench_from_grasps(q_o, wrenches, grasps):
    """The total wrench on the beam (or plate) [F_x, F_y, M] [N, N, N m] (world axes, the moment about its centre)
    from the grasp wrenches on the end effectors (n, 3): Newton's third law, each grasp's opposite wrench at its
    point (``s_k`` along the axis for a rigid grasp, ``(a_k, b_k)`` in the object's frame for a pin, whose
    moment m_k is 0), ``-f_k`` and ``-m_k - (p_k - p_o) x f_k``."""
    q_o = as_float_array(q_o, "q_o", (3,))
    wrenches = np.asarray(wrenches, dtype=float)
    total = np.zeros(wrenches.shape[:-2] + (3,))
    for k, grasp in enumerate(grasps):
        if planar.is_pin(grasp):
            offset = planar.grasp_offset(q_o, grasp)
            rx, ry = offset[..., 0], offset[..., 1]
        else:
            s = float(grasp[0])
            rx, ry = s * np.cos(q_o[..., 2]), s * np.sin(q_o[..., 2])
        fx, fy, mz = wrenches[..., k, 0], wrenches[..., k, 1], wrenches[..., k, 2]
        total[..., 0] -= fx
        total[..., 1] -= fy
        total[..., 2] -= mz + rx * fy - ry * fx
    return total
