"""A team of N planar mobile manipulators carrying one payload: paper 2's slave side (lab issue 13).

Plain laws, no engine and no scenario file.  The robots are :mod:`mmlab.model.planar_manipulator`'s
(``q = [x, y, theta, q1, q2]``, ``nu = [v, omega, dq1, dq2]``, ``tau = [tau_R, tau_L, tau_1, tau_2]``); robot k's
end effector is pinned to the payload at a point ``(a_k, b_k)`` of the payload's frame; the payload is a rigid
plate with pose ``x_o = [x_o, y_o, phi_o]``.  Sources: paper 2 (Ahmad, Pan and Shen 2020) sections 4.3.1-4.3.3
and eqs. 59-72, with the corrections and decisions of sources.html#team-transport.

**The grasp map** (:func:`grasp_map`).  ``u_k`` [N] is the force robot k applies to the payload at its grasp
point, world axes; ``U = [u_1; ...; u_N]``.  The payload's wrench about its centre is ``A U`` with
``A = [G_1 ... G_N]``, ``G_k = [[1, 0], [0, 1], [-r_ky, r_kx]]`` (3 x 2), ``r_k = R(phi_o) (a_k, b_k)``.

**The distribution** (paper 2 eq. 72 with its missing inverse restored; :func:`distribute`)::

    U = A_sharp u_S + F_int,    A_sharp = Q^-1 A^T (A Q^-1 A^T)^-1,    A F_int = 0

``Q = diag(w_1, w_1, ..., w_N, w_N)``: the input of least ``U^T Q U`` that gives the wrench ``u_S``, so a robot
of larger weight carries less (with weights w_k, robot k's share of a pure force is ``(1/w_k) / sum_j (1/w_j)``).
``F_int`` is the squeeze (:func:`squeeze_forces`): every grasp pushed with ``f_d`` towards the grasps' centroid,
projected onto the null space of A by ``I - A_sharp A`` (an oblique projector: ``A (I - A_sharp A) = 0``).  The
null space has dimension 2N - 3: for two robots the one squeeze along the line joining the grasps.  The
**naive** distribution, the chapter's comparison, has every robot push the whole force command,
``u_k = [u_S,x, u_S,y]``, and no moment.  A uniform force lies in the range of A^T, so this command has no internal
part: what is wrong with it is that the team pushes N times the command (a loop gain N times too high, which the
sampled loop does not survive at the default step) and that nobody turns the payload.

**The robots' own loop: the operational-space reading** (paper 2 eqs. 46-56 read in operational space; its
printed form uses the object-level force as an end-effector acceleration, a unit mismatch the lab resolves as
sources.html#team-transport says).  Robot k's reduced model ``Mbar nu' + hbar = Ebar tau + J^T lambda_k``
(``lambda_k`` the payload's force on its end effector, J the end-effector position rows of the task Jacobian,
2 x 4) under (:func:`operational_space_torques`)::

    Ebar tau = J^T u_k + hbar - J^T Lambda (Jdot nu) + N^T Mbar u_N,
    Lambda = (J Mbar^-1 J^T)^-1,   J_dc = Mbar^-1 J^T Lambda,   N = I - J_dc J

gives ``Lambda x_e'' = u_k + lambda_k``: each end effector behaves as a mass Lambda_k pushed by ``u_k``, and the
null-space acceleration ``u_N`` moves the robot without moving its end effector (``J N = 0``; N is the dynamically
consistent projector of eq. 48).  With the pins, the payload and the end effectors move as one:

    M_S x_o'' + c_S = A U,    M_S = diag(m_o, m_o, I_o) + sum_k G_k Lambda_k G_k^T,
                              c_S = -omega_o^2 sum_k G_k Lambda_k r_k                      (:func:`object_model`)

**The object-level law** (paper 2 eqs. 64-66, :class:`ObjectController`)::

    e = x_o - x_od,   s = e' + k_s1 e,   x_r' = x_od' - k_s1 e,   x_r'' = x_od'' - k_s1 e'
    u_S = M_known x_r'' + c_S - K_d s + u_r + phi^T theta_hat + F_e,   theta_hat' = Proj(-Gamma phi s)

with the robots' part of M_S known (their model) and the payload's mass, yaw inertia and a constant wrench
bias unknown: ``theta = [m_o, I_o, b_x, b_y, b_m]``, ``phi^T theta = [m_o x_r,x'', m_o x_r,y'', I_o x_r,phi''] + b``.
The adaptation's sign is the corrected one (``gamma = -phi s``; eq. 66 prints it so); the projection keeps
theta_hat in its box (:mod:`mmlab.control.adaptation`); ``u_r = -(h^2 / (4 sigma)) s``.  The heading phi_o is a
third task coordinate the lab adds (paper 2's object only translates).  Not compensated: the term
``1/2 s^T M_S' s`` of the Lyapunov derivative (the end effectors' Lambda_k change slowly with the arms' posture).

**The bases, in the null space** (paper 2 eqs. 59-61): each base steers its look-ahead point
``X_p = [x, y] + d_p [cos theta, sin theta]`` (``d_p != 0``: at the axle midpoint the map from (v, omega) is
singular), whose acceleration is ``B(theta) [v', omega'] + Xdot_bias`` with ``B = R(theta) diag(1, d_p)``.  The
commanded acceleration u_p comes from the tracking law ``X_pd'' + k_pv (X_pd' - X_p') + k_bp (X_pd - X_p)``
(X_pd the start formation carried with the payload's reference), from delayed velocity consensus
(:mod:`mmlab.control.consensus`), pinned consensus, or a mix; it becomes ``u_N = [B^-1 (u_p - bias), 0, 0]``
(the arm's part zero, paper 2 eq. 57).

NumPy on small arrays; the laws run once per control step and robot.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ..model import planar_dynamics as dyn
from ..model import planar_manipulator as planar
from . import adaptation

DISTRIBUTIONS = ("weighted", "naive")


# --- the grasp map and the distribution ---------------------------------------------------------------------------

def grasp_offsets(phi_o, points):
    """The grasp points' offsets from the payload centre in world axes, ``r_k = R(phi_o) (a_k, b_k)``: (N, 2) [m]
    (:func:`mmlab.model.planar_manipulator.object_point` of a payload centred at the origin)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    return planar.object_point([0.0, 0.0, float(phi_o)], points)


def grasp_map(phi_o, points):
    """A (3 x 2N): the payload's wrench [F_x, F_y, M_z] (moment about its centre) from the robots' forces U.

        >>> grasp_map(0.0, [(1.0, 0.0), (-1.0, 0.0)])
        array([[ 1.,  0.,  1.,  0.],
               [ 0.,  1.,  0.,  1.],
               [ 0.,  1.,  0., -1.]])
    """
    r = grasp_offsets(phi_o, points)
    n = len(r)
    out = np.zeros((3, 2 * n))
    for k in range(n):
        out[0, 2 * k] = 1.0
        out[1, 2 * k + 1] = 1.0
        out[2, 2 * k] = 0.0 - r[k, 1]
        out[2, 2 * k + 1] = r[k, 0]
    return out


def check_weights(weights, count):
    """The per-robot weights as a float array; ValueError unless there are ``count`` of them, all finite and > 0."""
    w = np.asarray(weights, dtype=float).reshape(-1)
    if len(w) != count:
        raise ValueError("weights: {} values for {} robots (one weight per robot)".format(len(w), count))
    if not np.all(np.isfinite(w)) or np.any(w <= 0.0):
        raise ValueError("weights: every weight must be a finite number > 0, got {}".format(w.tolist()))
    return w


def weighted_pseudo_inverse(grasp, weights):
    """``A_sharp = Q^-1 A^T (A Q^-1 A^T)^-1`` (2N x 3), Q = diag(w_1, w_1, ..., w_N, w_N).  ``A A_sharp = I``.

    ValueError when the grasps cannot resist every wrench (all on one point, so A Q^-1 A^T is singular).
    """
    grasp = np.asarray(grasp, dtype=float)
    n = grasp.shape[1] // 2
    q_inv = np.repeat(1.0 / check_weights(weights, n), 2)
    a_q = grasp * q_inv                       # A Q^-1
    gram = a_q @ grasp.T
    if np.linalg.cond(gram) > 1e12:
        raise ValueError("the grasp map has rank below 3: the grasp points coincide, so no distribution can give "
                         "the payload a moment (place the grasps apart)")
    return a_q.T @ np.linalg.inv(gram)


def internal_projector(grasp, weights):
    """``I - A_sharp A`` (2N x 2N): the part of any U that does not move the payload; ``A P = 0``."""
    grasp = np.asarray(grasp, dtype=float)
    return np.eye(grasp.shape[1]) - weighted_pseudo_inverse(grasp, weights) @ grasp


def squeeze_forces(phi_o, points, squeeze, weights):
    """F_int (2N,) [N]: every grasp pushed with ``squeeze`` [N] towards the grasp points' centroid, projected onto
    the null space of the grasp map (``A F_int = 0`` exactly; for grasps symmetric about their centroid the
    projection changes nothing)."""
    r = grasp_offsets(phi_o, points)
    inward = r.mean(axis=0) - r
    length = np.linalg.norm(inward, axis=1)
    length[length == 0.0] = 1.0
    raw = (squeeze * inward / length[:, None]).reshape(-1)
    return internal_projector(grasp_map(phi_o, points), weights) @ raw


Distribution = namedtuple("Distribution", "forces moving internal")
Distribution.__doc__ = """The robots' forces on the payload, (N, 2) [N] each: ``forces`` = ``moving`` + ``internal``,
``moving`` = A_sharp A forces (the part that moves the payload), ``internal`` = (I - A_sharp A) forces."""


def split_forces(forces, phi_o, points, weights):
    """Split robot forces (N, 2) into the part that moves the payload and the internal part: :class:`Distribution`."""
    forces = np.asarray(forces, dtype=float).reshape(-1)
    grasp = grasp_map(phi_o, points)
    moving = weighted_pseudo_inverse(grasp, weights) @ (grasp @ forces)
    n = len(forces) // 2
    return Distribution(forces.reshape(n, 2), moving.reshape(n, 2), (forces - moving).reshape(n, 2))


def distribute(wrench, phi_o, points, weights, squeeze=0.0, mode="weighted"):
    """The robots' forces for a payload wrench command ``u_S`` [N, N, N m]: (N, 2) [N].

    ``"weighted"``: ``A_sharp u_S + F_int`` (paper 2 eq. 72); ``"naive"``: every robot the whole force
    ``[u_S,x, u_S,y]``, no moment (the squeeze is added in both).

        >>> np.round(distribute([3.0, 0.0, 0.0], 0.0, [(1, 0), (-0.5, 0.866), (-0.5, -0.866)], [1, 1, 1]), 6)
        array([[1., 0.],
               [1., 0.],
               [1., 0.]])
    """
    wrench = np.asarray(wrench, dtype=float).reshape(3)
    n = len(np.asarray(points).reshape(-1, 2))
    if mode == "weighted":
        u = weighted_pseudo_inverse(grasp_map(phi_o, points), weights) @ wrench
    elif mode == "naive":
        u = np.tile(wrench[:2], n)
    else:
        raise ValueError("mode: {!r} is not one of {}".format(mode, ", ".join(DISTRIBUTIONS)))
    if squeeze:
        u = u + squeeze_forces(phi_o, points, squeeze, weights)
    return u.reshape(n, 2)


# --- one robot's operational-space loop ---------------------------------------------------------------------------

OperationalSpace = namedtuple("OperationalSpace", "mass inertia jacobian bias projector inverse")
OperationalSpace.__doc__ = """One robot's operational-space terms at a state: ``mass`` Mbar (4, 4), ``inertia``
Lambda (2, 2) [kg], ``jacobian`` J (2, 4), ``bias`` Jdot nu (2,) [m/s^2], ``projector`` N = I - J_dc J (4, 4) and
``inverse`` the dynamically consistent inverse J_dc (4, 2); also ``hbar`` via :func:`operational_space`."""


def ee_acceleration_bias(q, nu, params):
    """``Jdot nu`` (..., 2) [m/s^2] of the end effector's position from nu: the end effector's acceleration is
    ``J nu' + Jdot nu``.  Its parts: the bodies' centripetal terms (dJ_e/dt qdot) and the heading's turning of
    the velocity v (J_e Sdot nu = v omega [-sin theta, cos theta])."""
    q = planar.check_q(q)
    qdot = np.einsum("...ij,...j->...i", planar.nullspace(q), nu)
    bias = dyn.ee_bias(q, qdot, params)[..., :2]
    turn = dyn.nullspace_rate_times(q, nu)[..., :2]
    return bias + turn


def operational_space(q, nu, params):
    """(:class:`OperationalSpace`, hbar) of one robot at (q, nu), or of several at once (leading batch dimensions):
    the terms of :func:`operational_space_torques`."""
    red = dyn.reduced(q, nu, params)
    jac = planar.task_jacobian(q, params)[..., :2, :]
    jac_t = np.swapaxes(jac, -1, -2)
    m_inv_jt = np.linalg.solve(red.mass, jac_t)
    inertia = np.linalg.inv(jac @ m_inv_jt)
    inverse = m_inv_jt @ inertia
    projector = np.eye(4) - inverse @ jac
    ops = OperationalSpace(red.mass, inertia, jac, ee_acceleration_bias(q, nu, params), projector, inverse)
    return ops, red.bias


def operational_space_torques(q, nu, force, null_acceleration, params, terms=None):
    """Robot k's torques (4,) [N m] for the force ``u_k`` (2,) [N] it should apply at its end effector and the
    null-space acceleration ``u_N`` (4,) [m/s^2, rad/s^2, ...]: ``Ebar^-1 (J^T u_k + hbar - J^T Lambda Jdot nu
    + N^T Mbar u_N)`` (module docstring).  Several robots at once with leading batch dimensions.  ``terms``: the
    (:class:`OperationalSpace`, hbar) of :func:`operational_space` at (q, nu) when the caller has them.
    Returns (tau, :class:`OperationalSpace`)."""
    ops, hbar = terms if terms is not None else operational_space(q, nu, params)
    force = np.asarray(force, dtype=float)
    u_null = np.asarray(null_acceleration, dtype=float)
    lam_bias = np.einsum("...ij,...j->...i", ops.inertia, ops.bias)
    generalized = (np.einsum("...ji,...j->...i", ops.jacobian, force - lam_bias) + hbar
                   + np.einsum("...ji,...j->...i", ops.projector, np.einsum("...ij,...j->...i", ops.mass, u_null)))
    tau = np.linalg.solve(dyn.reduced_input_matrix(params), generalized[..., np.newaxis])[..., 0]
    return tau, ops


# --- the object-level model and law -------------------------------------------------------------------------------

def object_model(phi_o, omega_o, points, inertias, payload_mass=0.0, payload_inertia=0.0):
    """(M_S (3, 3), c_S (3,)) of the payload with the end effectors' operational-space inertias ``inertias``
    (N, 2, 2) attached at its grasp points (module docstring).  With the payload's mass and inertia 0 (their
    defaults) this is the part the object-level law knows from the robots' model."""
    r = grasp_offsets(phi_o, points)
    grasp = grasp_map(phi_o, points)
    mass = np.diag([payload_mass, payload_mass, payload_inertia]).astype(float)
    bias = np.zeros(3)
    for k in range(len(r)):
        g = grasp[:, 2 * k:2 * k + 2]
        lam = np.asarray(inertias[k], dtype=float)
        mass += g @ lam @ g.T
        bias -= omega_o * omega_o * (g @ (lam @ r[k]))
    return mass, bias


def payload_regressor(reference_acceleration):
    """phi (5 x 3): the unknown payload parameters' regressor, ``phi^T theta = [m_o a_x, m_o a_y, I_o a_phi] + b``
    for ``theta = [m_o, I_o, b_x, b_y, b_m]`` and the reference acceleration ``x_r''`` [m/s^2, m/s^2, rad/s^2]."""
    a = np.asarray(reference_acceleration, dtype=float).reshape(3)
    return np.array([[a[0], a[1], 0.0], [0.0, 0.0, a[2]], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


ObjectGains = namedtuple("ObjectGains", "k_s1 K_d gamma lower upper sigma")
ObjectGains.__doc__ = """The object-level law's gains: ``k_s1`` (3,) [1/s], ``K_d`` (3,) [N s/m, N s/m, N m s/rad]
(diagonals), ``gamma`` (5,) the adaptation gains Gamma's diagonal, ``lower``/``upper`` (5,) theta's box,
``sigma`` [N m/s] the robust term's bound (paper 2 eq. 68)."""

ObjectCommand = namedtuple("ObjectCommand", "wrench error sliding estimate robust_gain")
ObjectCommand.__doc__ = """One step of the object-level law: ``wrench`` u_S (3,), ``error`` e = x_o - x_od (3,),
``sliding`` s (3,), ``estimate`` theta_hat after the step (5,), ``robust_gain`` h^2 / (4 sigma)."""


class ObjectController(object):
    """Paper 2's object-level adaptive robust law (eqs. 64-66, the corrected adaptation sign), module docstring.

    ``ObjectController(gains, initial_estimate)``; ``command(x_o, v_o, x_d, v_d, a_d, known_mass, known_bias,
    environment, dt)`` returns an :class:`ObjectCommand` and advances the estimate by dt [s].
    """

    def __init__(self, gains, initial_estimate):
        self.gains = gains
        self.estimate = [float(v) for v in initial_estimate]
        adaptation.check_box(self.estimate, list(gains.lower), list(gains.upper), "object_control.adaptation")

    def command(self, x_o, v_o, x_d, v_d, a_d, known_mass, known_bias, environment, dt):
        g = self.gains
        k_s1, k_d = np.asarray(g.k_s1, dtype=float), np.asarray(g.K_d, dtype=float)
        error = np.asarray(x_o, dtype=float) - np.asarray(x_d, dtype=float)
        error[2] = planar.wrap_angle(error[2])
        error_rate = np.asarray(v_o, dtype=float) - np.asarray(v_d, dtype=float)
        sliding = error_rate + k_s1 * error
        ref_acc = np.asarray(a_d, dtype=float) - k_s1 * error_rate
        phi = payload_regressor(ref_acc)
        theta = np.asarray(self.estimate)
        gain = adaptation.robust_gain(g.lower, g.upper, float(np.linalg.norm(phi)), g.sigma)
        wrench = (np.asarray(known_mass) @ ref_acc + np.asarray(known_bias) - k_d * sliding - gain * sliding
                  + phi.T @ theta + np.asarray(environment, dtype=float))
        self.estimate = adaptation.adapt(self.estimate, list(g.gamma), (-(phi @ sliding)).tolist(), list(g.lower),
                                         list(g.upper), dt)
        return ObjectCommand(wrench, error, sliding, list(self.estimate), gain)


# --- the reference filter (paper 2's H_r) -------------------------------------------------------------------------

class ReferenceFilter(object):
    """``H_r(s) = 1 / (tau_r s + 1)^2`` on each channel, stepped exactly for an input that moves linearly over each
    step (from the last target to the new one: a first-order hold).

    ``ReferenceFilter(tau_r, start)``; ``step(target, dt)`` returns (position, velocity, acceleration) lists after dt.
    The filter smooths a raw reference into one with the velocity and acceleration the object law needs (paper 2:
    x_od = H_r[k_m Phi_o(x_m(t - T))]).  Why a first-order hold: a staircase input (held over each step) makes a
    filter as fast as the step ring within it, and its acceleration sampled at the steps' ends is biased (measured
    on the default path's 0.1 m/s ramp at tau_r = dt = 5 ms: -6.77 m/s^2, tests/core/test_chapter_11.py); with
    the input a ramp within the step, a ramp in gives a ramp out, lagging by 2 tau_r with zero acceleration.
    Exact: with e = z - u, ``e'' + 2 e'/tau + e/tau^2 = -2 u'/tau``, whose solution from (e0, e0') is closed-form.

        >>> f = ReferenceFilter(0.5, [0.0])
        >>> [round(v, 6) for v in f.step([1.0], 0.5)[0]]      # the input ramped from 0 to 1 over one time constant
        [0.103638]
    """

    def __init__(self, tau_r, start):
        if not tau_r > 0.0:
            raise ValueError("tau_r: the filter's time constant must be > 0 s, got {!r}".format(tau_r))
        self.tau = float(tau_r)
        self.position = [float(v) for v in start]
        self.velocity = [0.0] * len(self.position)
        self.input = list(self.position)

    def step(self, target, dt):
        a = 1.0 / self.tau
        decay = math.exp(-a * dt)
        accelerations = []
        for k, u in enumerate(target):
            u0 = self.input[k]
            slope_u = (u - u0) / dt
            particular = -2.0 * slope_u / a
            h0 = self.position[k] - u0 - particular
            hd0 = self.velocity[k] - slope_u
            c = hd0 + a * h0
            h = (h0 + c * dt) * decay
            hd = (c - a * (h0 + c * dt)) * decay
            e = particular + h
            self.position[k] = u + e
            self.velocity[k] = slope_u + hd
            accelerations.append(-a * a * e - 2.0 * a * (hd + slope_u))
            self.input[k] = u
        return list(self.position), list(self.velocity), accelerations


# --- the bases ----------------------------------------------------------------------------------------------------

def look_ahead(q, nu, distance):
    """The look-ahead point d_p ahead of the axle midpoint: (position (2,), velocity (2,), acceleration bias (2,)).

    ``X_p = [x, y] + d_p u(theta)``, ``X_p' = v u(theta) + d_p omega n(theta)``, and its acceleration is
    ``B [v', omega'] + bias`` with ``B = [u, d_p n]`` and ``bias = v omega n - d_p omega^2 u``
    (u, n the heading's unit vector and its left normal).
    """
    x, y, theta = q[0], q[1], q[2]
    v, omega = nu[0], nu[1]
    c, s = math.cos(theta), math.sin(theta)
    position = np.array([x + distance * c, y + distance * s])
    velocity = np.array([v * c - distance * omega * s, v * s + distance * omega * c])
    bias = np.array([-v * omega * s - distance * omega * omega * c, v * omega * c - distance * omega * omega * s])
    return position, velocity, bias


def base_acceleration_for(q, nu, point_acceleration, distance):
    """The null-space command ``u_N = [v', omega', 0, 0]`` that gives the look-ahead point the acceleration
    ``point_acceleration`` (2,): ``[v', omega'] = B^-1 (u_p - bias)`` (:func:`look_ahead`); d_p must not be 0."""
    if distance == 0.0:
        raise ValueError("look_ahead: the distance d_p must not be 0 (at the axle midpoint the base cannot move "
                         "sideways, so no (v', omega') gives a sideways acceleration)")
    _, _, bias = look_ahead(q, nu, distance)
    c, s = math.cos(q[2]), math.sin(q[2])
    ax, ay = point_acceleration[0] - bias[0], point_acceleration[1] - bias[1]
    return np.array([c * ax + s * ay, (-s * ax + c * ay) / distance, 0.0, 0.0])


def tracking_acceleration(position, velocity, reference, k_pv, k_bp):
    """Paper 2's eq. 60: ``X_pd'' + k_pv (X_pd' - X_p') + k_bp (X_pd - X_p)`` (2,); ``reference`` (X_pd, X_pd', X_pd'')."""
    target, target_velocity, target_acceleration = (np.asarray(r, dtype=float) for r in reference)
    return target_acceleration + k_pv * (target_velocity - velocity) + k_bp * (target - position)


def formation_reference(x_d, v_d, a_d, offset):
    """A base's reference (X_pd, X_pd', X_pd''): its formation ``offset`` (2,) in the payload frame carried with the
    payload's reference pose x_d = [x, y, phi] and its derivatives."""
    c, s = math.cos(x_d[2]), math.sin(x_d[2])
    rx, ry = c * offset[0] - s * offset[1], s * offset[0] + c * offset[1]
    w, alpha = v_d[2], a_d[2]
    position = np.array([x_d[0] + rx, x_d[1] + ry])
    velocity = np.array([v_d[0] - w * ry, v_d[1] + w * rx])
    acceleration = np.array([a_d[0] - alpha * ry - w * w * rx, a_d[1] + alpha * rx - w * w * ry])
    return position, velocity, acceleration
