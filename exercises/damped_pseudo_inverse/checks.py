"""Checks of the exercise "the damped pseudo-inverse and the null-space projection" against
mmlab.control.resolved_rate."""
import math

import numpy as np

from mmlab import kinematics
from mmlab.control import resolved_rate
from mmlab.grading import call_text, check, expect, expect_close, Named, random_inputs
from mmlab.model import dynamics, redundancy
from mmlab.params import preset

TITLE = "The damped pseudo-inverse and the null-space projection"
FUNCTIONS = ("damped_pseudo_inverse", "null_space_projector", "singular_response")

THESIS = preset("thesis")  # Table 8.1's robot; platform height assumed 0.6 m
PI = math.pi
DAMPINGS = (0.01, 0.05, 0.2)  # mu_d; the scenarios' default is 0.01 (sources.html#redundancy-resolution)
NU_NAMES, TASK = ("v", "omega", "dq1", "dq2", "dq3"), ("x", "y", "z")
ARM_RATES = ("dq1", "dq2", "dq3")




def _postures(seed, count):
    lows, highs = [-2.0, -2.0, -PI, -PI, -1.0, -2.5], [2.0, 2.0, PI, PI, 1.5, 2.5]
    return random_inputs(seed, count, lows, highs, decimals=4).tolist()


def _task(q):
    return kinematics.task_jacobian(q, THESIS)


def _arm(q):
    return kinematics.arm_jacobian(q[3:], THESIS)


# Singular cases: the task Jacobian with the arm pointing straight up (no vertical motion left), the arm's own
# Jacobian stretched (elbow) and with the end effector on the waist axis (shoulder).
UP = [0.5, -0.3, 0.4, 0.2, PI / 2, 0.0]
STRETCHED = [0.0, 0.0, 0.0, 0.3, 0.4, 0.0]
ON_AXIS = [0.0, 0.0, 0.0, 0.0, PI / 4, PI / 2]


def _cases(seed, count):
    """(label, Jacobian, names of its columns): task Jacobians of random postures, then the arm's alone."""
    cases = [("J_v S at q = {}".format(q), _task(q), NU_NAMES) for q in _postures(seed, count)]
    cases += [("the arm's J at q_arm = {}".format(q[3:]), _arm(q), ARM_RATES) for q in _postures(seed + 1, 3)]
    return cases


def _singular_cases():
    return [("J_v S at q = {} (arm pointing up)".format(UP), _task(UP), NU_NAMES),
            ("the arm's J at q_arm = {} (stretched)".format(STRETCHED[3:]), _arm(STRETCHED), ARM_RATES),
            ("the arm's J at q_arm = {} (end effector on the waist axis)".format(ON_AXIS[3:]), _arm(ON_AXIS),
             ARM_RATES)]


def _lab_inverse(jac, damping):
    """The lab's Jbar* column by column: dls_rates(J, e_k, damping) (pinv without damping)."""
    if damping == 0.0:
        return np.linalg.pinv(jac)
    rows = tuple(tuple(r) for r in np.asarray(jac).tolist())
    return np.column_stack([resolved_rate.dls_rates(rows, tuple(np.eye(3)[k]), damping) for k in range(3)])


def _lab_projector(jac, damping):
    if damping == 0.0:
        return redundancy.null_space_projector(jac)
    rows = tuple(tuple(r) for r in np.asarray(jac).tolist())
    n = len(rows[0])
    return np.column_stack([resolved_rate.null_space_motion(rows, tuple(np.eye(n)[k]), damping) for k in range(n)])


def _inverse(student, label, jac, damping, names):
    call = call_text("damped_pseudo_inverse", Named("J"), damping) + " with J = " + label
    got = expect_close(student.damped_pseudo_inverse(np.asarray(jac).tolist(), damping), _lab_inverse(jac, damping),
                       call, rtol=1e-8, atol=1e-10, labels=(names, TASK))
    return got, call


def _projector(student, label, jac, damping, names):
    call = call_text("null_space_projector", Named("J"), damping) + " with J = " + label
    got = expect_close(student.null_space_projector(np.asarray(jac).tolist(), damping), _lab_projector(jac, damping),
                       call, rtol=1e-8, atol=1e-10, labels=(names, names))
    return got, call


@check("damped_pseudo_inverse: the lab's Jbar* on 12 task Jacobians and 3 arm Jacobians, at three dampings and none",
       points=2,
       hint="the gradient of ||J nu - pdot||^2 + mu_d^2 ||nu||^2 is 2 (J^T J + mu_d^2 I) nu - 2 J^T pdot; with the "
            "identity of the statement nu = J^T (J J^T + mu_d^2 I)^-1 pdot, so Jbar* = J^T (J J^T + mu_d^2 I)^-1 "
            "(n x m)")
def inverse_values(student):
    for k, (label, jac, names) in enumerate(_cases(401, 12)):
        for damping in DAMPINGS + (0.0,) if k % 3 == 0 else DAMPINGS[k % 3:k % 3 + 1] + (0.0,):
            _inverse(student, label, jac, damping, names)


@check("damped_pseudo_inverse: J Jbar* = I without damping; ||Jbar*|| <= 1 / (2 mu_d) with it, at singular "
       "configurations too", points=2,
       hint="without damping Jbar* is a right inverse of a full-rank J; with it every singular value sigma_k of J "
            "becomes sigma_k / (sigma_k^2 + mu_d^2) in Jbar*, which is never above 1 / (2 mu_d)")
def inverse_properties(student):
    for label, jac, names in _cases(411, 6)[:6]:
        got, call = _inverse(student, label, jac, 0.0, names)
        expect_close(np.asarray(jac) @ got, np.eye(3), "J times " + call, rtol=0.0, atol=1e-9)
    for label, jac, names in _singular_cases() + _cases(412, 4):
        for damping in DAMPINGS:
            got, call = _inverse(student, label, jac, damping, names)
            size = float(np.linalg.norm(got, 2))
            expect(size <= (1.0 + 1e-9) / (2.0 * damping),
                   "{} has the 2-norm {:.6g}; a damped inverse never exceeds 1 / (2 mu_d) = {:.6g}".format(
                       call, size, 1.0 / (2.0 * damping)))


@check("null_space_projector: the lab's I - Jbar* J (null_space_motion; pinv without damping) on 8 Jacobians",
       points=2,
       hint="I - Jbar* J with your damped Jbar* (n x n, n the number of rates): Jbar* J is n x n, not m x m")
def projector_values(student):
    for k, (label, jac, names) in enumerate(_cases(421, 6)[:5] + _singular_cases()):
        for damping in (DAMPINGS[k % 3], 0.0) if k < 5 else (DAMPINGS[k % 3],):
            _projector(student, label, jac, damping, names)


@check("null motion: Pi^2 = Pi, Pi^T = Pi and J Pi z = 0 without damping, a small leak with it; the lab's robot "
       "moved along S Pi z keeps its end effector in place", points=2,
       hint="Pi projects onto the null space of J: applying it twice changes nothing, and J Pi = J - J J^+ J = 0 when "
            "J J^+ = I; damped, the projection is only nearly exact")
def null_motion(student):
    generator = np.random.RandomState(431)
    for q in _postures(432, 6):
        jac = _task(q)
        label = "J_v S at q = {}".format(q)
        got, call = _projector(student, label, jac, 0.0, NU_NAMES)
        expect_close(got @ got, got, "Pi @ Pi with Pi = " + call, rtol=0.0, atol=1e-9, labels=(NU_NAMES, NU_NAMES))
        expect_close(got.T, got, "the transpose of " + call, rtol=0.0, atol=1e-9, labels=(NU_NAMES, NU_NAMES))
        z = np.round(generator.normal(size=5), 4)
        expect_close(jac @ got @ z, np.zeros(3), "J Pi z with Pi = {} and z = {}".format(call, z.tolist()),
                     rtol=0.0, atol=1e-9)
        qdot = dynamics.nullspace(q) @ (got @ z)
        step = 1e-4
        moved = (kinematics.ee_position(np.asarray(q) + step * qdot, THESIS)
                 - kinematics.ee_position(np.asarray(q) - step * qdot, THESIS)) / (2.0 * step)
        expect(float(np.linalg.norm(moved)) <= 1e-5,
               "the lab's robot moving along qdot = S Pi z (Pi = {}, z = {}) moves its end effector at {} m/s; the "
               "null motion must leave it in place".format(call, z.tolist(), np.round(moved, 7).tolist()))
        damping = DAMPINGS[1]  # damped, the end effector moves at mu_d^2 (J J^T + mu_d^2 I)^-1 J z: a little
        damped, damped_call = _projector(student, label, jac, damping, NU_NAMES)
        leak = float(np.linalg.norm(jac @ damped @ z))
        bound = (damping / float(np.linalg.svd(jac, compute_uv=False)[-1])) ** 2 * float(np.linalg.norm(jac @ z))
        expect(0.0 < leak <= bound * (1.0 + 1e-9),
               "J (I - Jbar* J) z with {} and z = {} has the size {:.3g}; damped, the null motion moves the end "
               "effector a little, between 0 and (mu_d / sigma_min)^2 ||J z|| = {:.3g}".format(
                   damped_call, z.tolist(), leak, bound))


def _built(sigma, seed):
    """A 3x5 Jacobian U diag(sigma, 0.6, 1.1) V^T[:3] with random orthogonal U and V, and U's first column."""
    generator = np.random.RandomState(seed)
    u, _ = np.linalg.qr(generator.normal(size=(3, 3)))
    v, _ = np.linalg.qr(generator.normal(size=(5, 5)))
    return u @ np.diag([sigma, 0.6, 1.1]) @ v[:, :3].T, u[:, 0]


@check("singular_response: the rates and the delivered share of the lab's dls_rates along a singular direction, for 18 "
       "singular values and dampings", points=2,
       hint="along U_k, Jbar* U_k = sigma_k / (sigma_k^2 + mu_d^2) V_k and J V_k = sigma_k U_k: the gain peaks at "
            "sigma_k = mu_d with 1 / (2 mu_d), and both numbers go to 0 as sigma_k -> 0")
def response_values(student):
    cases = [(sigma, damping) for damping in (0.01, 0.05, 0.1) for sigma in (0.0, 0.005, damping, 0.05, 0.3)]
    cases += [(0.2, 0.0), (0.05, 0.0), (1.5, 0.02)]
    for k, (sigma, damping) in enumerate(cases):
        jac, direction = _built(sigma, 440 + k)
        rates = np.array(resolved_rate.dls_rates(tuple(tuple(r) for r in jac.tolist()), tuple(direction.tolist()),
                                                 damping))
        want = [float(np.linalg.norm(rates)), float(direction @ (jac @ rates))]
        call = call_text("singular_response", sigma, damping)
        expect_close(student.singular_response(sigma, damping), want,
                     "{} (the lab's dls_rates on a Jacobian with that singular value)".format(call),
                     rtol=1e-7, atol=1e-9)


@check("the whole law: Jbar* pdot_c + (I - Jbar* J) z from your two matrices is the lab's pseudo_inverse_rates with "
       "a null-space motion", points=1,
       hint="nu_ref = Jbar* pdot_c + (I - Jbar* J) z, with the same damping in both parts; z moves only the shoulder "
            "and the elbow here, z = k_m [0, 0, 0, g2, g3]")
def whole_law(student):
    velocities = random_inputs(451, 6, [-0.2, -0.2, -0.1], [0.2, 0.2, 0.1], decimals=4).tolist()
    gradients = random_inputs(452, 6, [-1.0, -1.0], [1.0, 1.0], decimals=4).tolist()
    for k, (q, velocity, gradient) in enumerate(zip(_postures(453, 6), velocities, gradients)):
        jac, damping, gain = _task(q), DAMPINGS[k % 3], 0.5
        rows = tuple(tuple(r) for r in jac.tolist())
        want = resolved_rate.pseudo_inverse_rates(rows, tuple(velocity), damping, gain, tuple(gradient))
        label = "J_v S at q = {}".format(q)
        inverse, _ = _inverse(student, label, jac, damping, NU_NAMES)
        projector, _ = _projector(student, label, jac, damping, NU_NAMES)
        z = np.array([0.0, 0.0, 0.0, gain * gradient[0], gain * gradient[1]])
        expect_close(inverse @ np.array(velocity) + projector @ z, want,
                     "Jbar* pdot_c + (I - Jbar* J) z from your damped_pseudo_inverse and null_space_projector (J = {}, "
                     "damping {:g}, pdot_c = {}, z = {})".format(label, damping, velocity, z.tolist()),
                     rtol=1e-8, atol=1e-10)
