"""Checks of the exercise "the constraint force of the tracked base" against mmlab.dynamics (the constrained model)."""
import math

import numpy as np

from mmlab import dynamics
from mmlab.grading import call_text, check, expect, expect_close, finite_number, random_inputs
from mmlab.grading.protocol import short
from mmlab.params import preset

TITLE = "The constraint force of the tracked base"
FUNCTIONS = ("base_mass_matrix", "constraint_rate_term", "multiplier", "axle_force")

UGV = preset("thesis-ugv")  # Table 8.1's 50 kg base, r = 0.06 m, W = 0.3 m, d = 0.2 m; I_base assumed; no arm
THESIS = preset("thesis")   # the whole robot, for the multiplier of six coordinates
KEYS = ("m_base", "I_base", "arm_offset", "wheel_radius", "track_width")
PI = math.pi
Q_NAMES = ("x", "y", "theta")



def _student_params(params):
    return {k: float(getattr(params, k)) for k in KEYS}


def _random_bases(seed, count, offset=True):
    """Bare bases (the preset thesis-ugv with other values): m, I, d, r, W; d = 0 when offset is False."""
    draws = random_inputs(seed, count, [10.0, 0.3, 0.0, 0.03, 0.2], [100.0, 5.0, 0.5, 0.15, 0.8], decimals=4).tolist()
    return [UGV.replace(**dict(zip(KEYS, row[:2] + [row[2] if offset else 0.0] + row[3:]))) for row in draws]


def _random_states(seed, count):
    """(pose, nu, tau) of the bare base: pose [m, m, rad], nu = [v, omega], tau = [tau_R, tau_L] [N m]."""
    draws = random_inputs(seed, count, [-3.0, -3.0, -PI, -1.0, -2.0, -5.0, -5.0],
                                   [3.0, 3.0, PI, 1.0, 2.0, 5.0, 5.0], decimals=4).tolist()
    return [(row[0:3], row[3:5], row[5:7]) for row in draws]


def _lab(pose, nu, tau, params):
    """The lab's constrained model of the bare base at (pose, nu, tau).

    Returns (q (6), qdot (6), qddot (6), lambda, kappa (6)).
    """
    q = np.array(list(pose) + [0.0, 0.0, 0.0])
    qdot = dynamics.nullspace(q) @ np.array(list(nu) + [0.0, 0.0, 0.0])
    torques = np.array(list(tau) + [0.0, 0.0, 0.0])
    qddot, lam = dynamics.constrained_accelerations(q, qdot, torques, params)
    force = dynamics.input_matrix(q, params) @ torques - dynamics.bias(q, qdot, params) - dynamics.friction(q, qdot,
                                                                                                           params)
    return q, qdot, qddot, float(lam), force


def _describe(params):
    if params.name in ("thesis", "thesis-ugv"):
        return "preset '{}'".format(params.name)
    return "{{{}}}".format(", ".join("'{}': {:g}".format(k, getattr(params, k)) for k in KEYS))


def _mass_call(theta, params):
    return "base_mass_matrix({}, params) with params = {}".format(short(theta), _describe(params))


def _expect_mass(student, theta, params):
    q = np.array([0.0, 0.0, theta, 0.0, 0.0, 0.0])
    call = _mass_call(theta, params)
    return expect_close(student.base_mass_matrix(theta, _student_params(params)),
                        dynamics.mass_matrix(q, params)[:3, :3], call, labels=(Q_NAMES, Q_NAMES)), call


@check("base_mass_matrix: the lab's M (preset thesis-ugv) at four headings, and 20 random bases", points=2,
       hint="the mass moves at J_c qdot with J_c = [x_hat, y_hat, d (-sin theta, cos theta)]: M = m_c J_c^T J_c plus "
            "the yaw inertia I_c in the theta-theta entry, so M_theta_theta = I_c + m_c d^2")
def mass_values(student):
    cases = [(theta, UGV) for theta in (0.0, PI / 2, PI, -0.7)]
    thetas = random_inputs(301, 20, [-PI], [PI], decimals=4)[:, 0].tolist()
    cases += list(zip(thetas, _random_bases(302, 20)))
    for theta, params in cases:
        _expect_mass(student, theta, params)


@check("constraint_rate_term: the lab's Adot qdot on 30 random poses and rates (sideways ones too); -v omega along "
       "an admissible motion", points=1,
       hint="A = [-sin theta, cos theta, 0, ...] changes only through theta: Adot = -thetadot [cos theta, sin theta, "
            "0, ...]; along qdot = S nu, cos theta xdot + sin theta ydot is v")
def rate_values(student):
    draws = random_inputs(311, 30, [-3.0, -3.0, -PI, -1.0, -1.0, -2.0], [3.0, 3.0, PI, 1.0, 1.0, 2.0], decimals=4)
    for row in draws.tolist():
        pose, rate = row[0:3] + [0.3, 0.2, -0.4], row[3:6] + [0.5, -0.1, 0.2]
        want = float(dynamics.constraint_matrix_rate(pose, rate)[0] @ np.array(rate))
        call = call_text("constraint_rate_term", pose, rate)
        expect_close(finite_number(student.constraint_rate_term(pose, rate), call), want, call)
    for pose, nu, _ in _random_states(312, 10):
        v, omega = nu
        rate = [v * math.cos(pose[2]), v * math.sin(pose[2]), omega]
        call = call_text("constraint_rate_term", pose, rate)
        expect_close(finite_number(student.constraint_rate_term(pose, rate), call), -v * omega,
                     "{} (the base driving at v = {:g} m/s, turning at omega = {:g} rad/s)".format(call, v, omega))


@check("multiplier: the lambda of the lab's constrained model of the whole robot (preset thesis) on 12 random states",
       points=2,
       hint="differentiate the constraint, A qddot + Adot qdot = 0, and put qddot = M^-1 (f + A^T lambda) in it: "
            "lambda = -(A M^-1 kappa + Adot qdot) / (A M^-1 A^T); solve with M, do not invert it by hand")
def multiplier_values(student):
    draws = random_inputs(321, 12, [-3.0, -3.0] + [-PI] * 4 + [-1.0, -2.0] + [-1.0] * 3 + [-5.0] * 5,
                                   [3.0, 3.0] + [PI] * 4 + [1.0, 2.0] + [1.0] * 3 + [5.0] * 5, decimals=4).tolist()
    for row in draws:
        q, nu, tau = np.array(row[0:6]), np.array(row[6:11]), np.array(row[11:16])
        qdot = dynamics.nullspace(q) @ nu
        _, lam = dynamics.constrained_accelerations(q, qdot, tau, THESIS)
        mass = dynamics.mass_matrix(q, THESIS)
        force = dynamics.input_matrix(q, THESIS) @ tau - dynamics.bias(q, qdot, THESIS) - dynamics.friction(
            q, qdot, THESIS)
        a_row = dynamics.constraint_matrix(q)[0]
        rate = float(dynamics.constraint_matrix_rate(q, qdot)[0] @ qdot)
        call = ("multiplier(M, kappa, A, Adot qdot) with the lab's terms of preset 'thesis' at q = {}, nu = {}, "
                "tau = {} (Adot qdot = {:.6g})".format(row[0:6], row[6:11], row[11:16], rate))
        got = finite_number(student.multiplier(mass, force, a_row, rate), call)
        expect_close(got, float(lam), call, rtol=1e-9, atol=1e-9)


@check("your base model end to end: your M, Adot qdot and multiplier give the lab's constrained accelerations of the "
       "bare base, keep the constraint, and agree with the reduced model", points=2,
       hint="qddot = M^-1 (kappa + A^T lambda) with your M and your lambda; if it slides sideways (A qddot + "
            "Adot qdot is not 0) the rate term or the multiplier has a sign wrong")
def end_to_end(student):
    for params, (pose, nu, tau) in zip([UGV] + _random_bases(331, 9), _random_states(332, 10)):
        q, qdot, qddot, lam, force = _lab(pose, nu, tau, params)
        mass, mass_call = _expect_mass(student, pose[2], params)
        rate_call = call_text("constraint_rate_term", pose, qdot[:3].tolist())
        rate = float(expect_close(finite_number(student.constraint_rate_term(pose, qdot[:3].tolist()), rate_call),
                                  float(dynamics.constraint_matrix_rate(q, qdot)[0] @ qdot), rate_call))
        a_row = np.array([-math.sin(pose[2]), math.cos(pose[2]), 0.0])
        call = ("multiplier(your M, kappa, A, your Adot qdot) for the bare base with params = {} at pose {}, "
                "nu = {}, tau = {} (kappa = {})".format(_describe(params), pose, nu, tau,
                                                        np.round(force[:3], 6).tolist()))
        got = finite_number(student.multiplier(mass, force[:3], a_row, rate), call)
        expect_close(got, lam, call, rtol=1e-9, atol=1e-9)
        mine = np.linalg.solve(mass, force[:3] + a_row * got)
        where = "with your M, kappa and your lambda = {:.9g} N, qddot = M^-1 (kappa + A^T lambda) = {}".format(
            got, np.round(mine, 9).tolist())
        expect_close(mine, qddot[:3], where + ", compared with the lab's constrained model", rtol=1e-8, atol=1e-9)
        slip = float(a_row @ mine + rate)
        expect(abs(slip) <= 1e-8, "{}: A qddot + Adot qdot = {:.3g} m/s^2, so the base would start to slide "
               "(expected 0)".format(where, slip))
        full = np.array(list(nu) + [0.0, 0.0, 0.0])
        reduced = (dynamics.nullspace(q) @ dynamics.forward(q, full, np.array(list(tau) + [0.0] * 3), params)
                   + dynamics.nullspace_rate(q, full) @ full)
        expect_close(mine, reduced[:3], where + ", compared with the reduced model's S nudot + Sdot nu",
                     rtol=1e-8, atol=1e-9)


def _axle_call(nu, tau, params):
    return "axle_force({}, {}, params) with params = {}".format(short(nu), short(tau), _describe(params))


@check("axle_force: the lab's lambda of the bare base on 24 random bases, velocities and torques", points=2,
       hint="across the heading the mass accelerates at v omega + d omegadot, so m_c (v omega + d omegadot) = "
            "lambda; about the mass I_c omegadot = taubar_omega - d lambda (lambda acts d behind it); eliminate "
            "omegadot")
def axle_values(student):
    bases = [UGV] + _random_bases(341, 23)
    for params, (pose, nu, tau) in zip(bases, _random_states(342, 24)):
        lam = _lab(pose, nu, tau, params)[3]
        call = _axle_call(nu, tau, params)
        expect_close(finite_number(student.axle_force(nu, tau, _student_params(params)), call), lam,
                     "{} (the lab's lambda at pose {})".format(call, pose), rtol=1e-9, atol=1e-9)


@check("axle_force: the mass on the axle gives the centripetal force m_c v omega; the push does not enter",
       points=1,
       hint="with d = 0 the sideways force only turns the velocity, lambda = m_c v omega whatever the torques; with "
            "d > 0 only the moment (tau_R - tau_L) enters, never the sum")
def axle_properties(student):
    for params, (pose, nu, tau) in zip(_random_bases(351, 8, offset=False), _random_states(352, 8)):
        lam = _lab(pose, nu, tau, params)[3]
        call = _axle_call(nu, tau, params)
        got = finite_number(student.axle_force(nu, tau, _student_params(params)), call)
        expect_close(got, lam, call, rtol=1e-9, atol=1e-9)
        expect(abs(got - params.m_base * nu[0] * nu[1]) <= 1e-9 * (1.0 + abs(got)),
               "{} returned {:.9g} N; with the mass on the axle the sideways force is m_c v omega = {:.9g} "
               "N".format(call, got, params.m_base * nu[0] * nu[1]))
    for params, (pose, nu, tau) in zip(_random_bases(353, 6), _random_states(354, 6)):
        pushed = [tau[0] + 3.0, tau[1] + 3.0]  # the same moment, 6 N m more push
        for torques in (tau, pushed):
            call = _axle_call(nu, torques, params)
            expect_close(finite_number(student.axle_force(nu, torques, _student_params(params)), call),
                         _lab(pose, nu, torques, params)[3], "{} (the lab's lambda at pose {})".format(call, pose),
                         rtol=1e-9, atol=1e-9)
