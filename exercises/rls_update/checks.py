"""Checks of the exercise "one step of the environment estimator" against mmlab.control.estimation
(environment_force, rls_update, projected_rate, lambda_max, ContactFilter)."""
import math

import numpy as np

from mmlab.control import estimation as est
from mmlab.grading import CheckFailed, Named, as_array, call_text, check, expect, expect_close
from mmlab.grading.protocol import short

TITLE = "One step of the environment estimator: bounded least squares with forgetting"
FUNCTIONS = ("environment_force", "rls_update")

# Tolerances.  Values: rtol 1e-9 with atol 1e-9 (covariance entries up to 300, estimates up to 150, forces up to
# 40 N).  The reference solution (NumPy: eigvalsh, solve) against the lab's float loops over every case below:
# estimates within 7.1e-15, covariances within 2.2e-16 (measured).  The cases keep away from the law's switches
# (the cap within 1e-3 relative of lambda_max, a rate on a bound within 1e-6 of zero are redrawn), where two
# correct codes could decide differently on rounding.
VALUE_RTOL, VALUE_ATOL = 1e-9, 1e-9
MATCH_RTOL, MATCH_ATOL = 1e-8, 1e-9  # how close an answer must be to a known slip to be named
OFF = 1e6  # a cap no covariance here reaches (eigenvalues up to 300): the cap "off"
# The runs (the paper's axis 1 with the default scenario's environment, paper 2's alpha, nu, zeta_M and gamma_f;
# Gamma(0) = 1000 I assumed): x(t) = 0.1 sin(pi t) + 0.05 sin(2.3 pi t) + 0.01 m, sampled every 10 ms for 10 s,
# from [80, 80, 0] towards the true [50, 50, 0] in [0, 100] x [0, 80] x [0, 0].  The reference solution ends at
# B = 50.035, K = 50.565 (1.13 % off: K is the slow direction); the check allows 2 %.  The contact held still at
# x = 0.05 m for 3 s against [50, 50, 2] from [80, 60, 0], C free in [-10, 10]: K x + C ends 5.1e-4 N from the
# force (the check allows 2e-3 N) with K = 60.07 and C = 1.50.
RUN_DT, RUN_SECONDS, RUN_TOL = 0.01, 10.0, 0.02
HELD_SECONDS, HELD_TOL, HELD_AT = 3.0, 2e-3, 0.05
PAPER = dict(dt=RUN_DT, forgetting=0.02, nu=0.1, cap=5000.0)


# --- cases ----------------------------------------------------------------------------------------------------------

def _matrix(generator, low, high, diagonal):
    """A symmetric positive-definite 3 x 3 (list of lists): eigenvalues log-uniform in [low, high], turned by a random
    rotation unless ``diagonal``; entries rounded to 3 decimals, the lower triangle a copy of the upper."""
    values = 10.0 ** generator.uniform(math.log10(low), math.log10(high), 3)
    if diagonal:
        m = np.diag(values)
    else:
        q = np.linalg.qr(generator.normal(size=(3, 3)))[0]
        m = q @ np.diag(values) @ q.T
    m = np.round(m, 3)
    return [[float(m[min(r, c), max(r, c)]) for c in range(3)] for r in range(3)]


def _draw(generator, diagonal, faces, cap_near=False):
    """One case (estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper).

    faces: None (the estimate inside its box), or a list of components put on a bound (each on its lower or upper
    bound at random; a third of them pinned, lower = upper)."""
    lower = [round(float(v), 2) for v in generator.uniform(-50.0, 50.0, 3)]
    upper = [round(lo + float(w), 2) for lo, w in zip(lower, generator.uniform(5.0, 100.0, 3))]
    estimate = [round(lo + (hi - lo) * float(s), 3) for lo, hi, s in zip(lower, upper, generator.uniform(0.1, 0.9, 3))]
    for k in faces or []:
        if generator.uniform() < 0.33:
            upper[k] = lower[k]
        estimate[k] = lower[k] if generator.uniform() < 0.5 else upper[k]
    covariance = _matrix(generator, 1.0, 300.0, diagonal)
    regressor = [round(float(generator.uniform(-0.5, 0.5)), 4), round(float(generator.uniform(-0.1, 0.1)), 4), 1.0]
    measured = round(float(generator.uniform(-40.0, 40.0)), 3)
    dt = round(float(generator.uniform(0.001, 0.01)), 4)
    forgetting = round(float(generator.uniform(0.0, 0.5)), 3)
    nu = round(float(generator.uniform(0.05, 1.0)), 3)
    top = est.lambda_max(covariance)
    cap = round(top * float(generator.choice([0.6, 0.9, 1.1, 1.5])), 2) if cap_near else OFF
    return (estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper)


def _outward(theta, rate, lower, upper):
    return [k for k in range(3) if (theta[k] <= lower[k] and rate[k] < 0.0) or (theta[k] >= upper[k] and rate[k] > 0.0)]


def _raw_rate(case, sign=-1.0, normalised=True, nu_used=True):
    estimate, covariance, regressor, measured, _, _, nu, _, _, _ = case
    gamma, phi = np.array(covariance), np.array(regressor)
    gain = gamma @ phi
    norm = (1.0 + (nu if nu_used else 1.0) * float(phi @ gain)) if normalised else 1.0
    return sign * gain * (float(phi @ np.array(estimate)) - measured) / norm


def _clear(case):
    """No rate within 1e-6 of a switch: the unprojected and projected rates of the components on a bound, and the
    cap (1e-3 relative of lambda_max)."""
    estimate, covariance, _, _, _, _, _, cap, lower, upper = case
    raw = _raw_rate(case)
    projected = est.projected_rate(estimate, list(raw), covariance, lower, upper)
    for k in range(3):
        if estimate[k] in (lower[k], upper[k]) and (abs(raw[k]) < 1e-6 or 0.0 < abs(projected[k]) < 1e-6):
            return False
    return cap == OFF or abs(est.lambda_max(covariance) - cap) > 1e-3 * cap


def _cases(seed, count, diagonal, faces, cap_near=False, want=None):
    """count clear cases; ``want(case)`` (optional) must hold for each (drawn again until it does)."""
    generator = np.random.RandomState(seed)
    found = []
    while len(found) < count:
        chosen = None
        if faces is not None:
            chosen = sorted(generator.choice(3, size=int(generator.randint(1, 3)), replace=False).tolist())
        case = _draw(generator, diagonal, chosen, cap_near)
        if _clear(case) and (want is None or want(case)):
            found.append(case)
    return found


def _active(case):
    estimate, _, _, _, _, _, _, _, lower, upper = case
    return _outward(estimate, list(_raw_rate(case)), lower, upper)


def _grows(case):
    """Removing the first active faces turns another component outward."""
    estimate, covariance, _, _, _, _, _, _, lower, upper = case
    first = _active(case)
    if not first:
        return False
    projected = _face_removed(_raw_rate(case), np.array(covariance), first)
    return bool(set(_outward(estimate, list(projected), lower, upper)) - set(first))


def _coupled(case):
    """On a face, and eq. 27 moves some free component at another rate than plain clipping does (by 1 %)."""
    estimate, covariance, _, _, _, _, _, _, lower, upper = case
    if not _active(case):
        return False
    raw = _raw_rate(case)
    projected = np.array(est.projected_rate(estimate, list(raw), covariance, lower, upper))
    clipped = np.array([0.0 if k in _active(case) else raw[k] for k in range(3)])
    return bool(np.max(np.abs(projected - clipped)) > 0.01 * np.max(np.abs(raw)))


def _crosses(case):
    """Inside the box, and the Euler step overshoots a bound (the final clip matters)."""
    estimate, _, _, _, dt, _, _, _, lower, upper = case
    step = np.array(estimate) + dt * _raw_rate(case)
    return bool(np.any(step < np.array(lower)) or np.any(step > np.array(upper)))


def _near_bound(seed, count):
    """Inside-box cases whose step crosses a bound: an estimate 0.01 inside a bound, the rate's sign left to chance."""
    generator = np.random.RandomState(seed)
    found = []
    while len(found) < count:
        case = _draw(generator, False, None)
        estimate, lower, upper = list(case[0]), case[8], case[9]
        k = int(generator.randint(0, 3))
        estimate[k] = round(lower[k] + 0.01, 3) if generator.uniform() < 0.5 else round(upper[k] - 0.01, 3)
        case = (estimate,) + case[1:]
        if _clear(case) and _crosses(case):
            found.append(case)
    return found


# --- the lab's step, and the known slips -----------------------------------------------------------------------------

def _lab(case):
    theta, gamma = est.rls_update(*case)
    return np.array(theta), np.array(gamma)


def _face_removed(rate, gamma, active):
    a = list(active)
    out = rate - gamma[:, a] @ np.linalg.solve(gamma[np.ix_(a, a)], rate[a])
    out[a] = 0.0
    return out


def _slipped(case, slip):
    """(estimate, covariance) of one step made with the slip ``slip``."""
    estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper = case
    gamma, phi, theta = np.array(covariance), np.array(regressor), np.array(estimate)
    gain = gamma @ phi
    norm = 1.0 if slip == "no_norm" else 1.0 + (1.0 if slip == "norm_without_nu" else nu) * float(phi @ gain)
    alpha = -forgetting if slip == "forgetting_sign" else forgetting
    moved = gamma + dt * (alpha * gamma - np.outer(gain, gain) / norm)
    if slip == "cap_ignored":
        moves = True
    elif slip == "cap_on_diagonal":
        moves = float(np.max(np.diag(gamma))) <= cap
    elif slip == "cap_after":
        moves = float(np.linalg.eigvalsh(moved)[-1]) <= cap
    else:
        moves = est.lambda_max(covariance) <= cap
    new_gamma = moved if moves else gamma
    used = new_gamma if slip == "new_gamma" else gamma
    sign = 1.0 if slip == "printed_sign" else -1.0
    rate = sign * (used @ phi) * (float(phi @ theta) - measured) / norm
    active = _outward(estimate, list(rate), lower, upper)
    if slip == "clipping":
        rate[active] = 0.0
    elif slip == "no_grow":
        rate = _face_removed(rate, used, active) if active else rate
    else:
        rate = np.array(est.projected_rate(estimate, list(rate), used.tolist(), lower, upper))
    new_theta = theta + dt * rate
    if slip != "no_clip":
        new_theta = np.minimum(np.maximum(new_theta, lower), upper)
    return new_theta, new_gamma


SIGN_NOTE = ("paper 2's eq. 33 prints + Gamma phi eps / n; with eps = phi^T theta_hat - F_f a prediction that is too "
             "large is raised further, and the estimate runs away (sources.html#teleoperation): theta_hat' = "
             "Proj(-Gamma phi eps / n)")
SLIPS = [
    ("printed_sign", "Your estimate moves with +Gamma phi eps / n: " + SIGN_NOTE + "."),
    ("forgetting_sign", "Your covariance forgets with the wrong sign, -alpha Gamma: the forgetting term is +alpha Gamma "
                        "(it keeps Gamma from shrinking to zero, so the estimate can still follow a change); "
                        "Gamma' = alpha Gamma - Gamma phi phi^T Gamma / n."),
    ("cap_ignored", "Your covariance moves although lambda_max(Gamma) is above the cap zeta_M: there Gamma' = 0 (the "
                    "cap stops the forgetting from winding Gamma up while nothing excites it)."),
    ("cap_on_diagonal", "Your cap compares Gamma's largest DIAGONAL entry with zeta_M: the switch is on lambda_max(Gamma), "
                        "the largest eigenvalue, which a non-diagonal Gamma can hold above every diagonal entry."),
    ("cap_after", "Your cap tests the covariance AFTER the step: the switch looks at Gamma at the step's start "
                  "(lambda_max(Gamma) <= zeta_M: move; else hold), so one step may pass the cap by its growth."),
    ("no_norm", "Your step leaves out the normalisation n = 1 + nu phi^T Gamma phi: both rates, Gamma phi eps and "
                "Gamma phi phi^T Gamma, are divided by n (it keeps a large regressor from making the step explode)."),
    ("norm_without_nu", "Your n is 1 + phi^T Gamma phi: the weight nu multiplies the quadratic term, "
                        "n = 1 + nu phi^T Gamma phi."),
    ("new_gamma", "Your estimate moves with the covariance AFTER its update: in this explicit Euler step both rates "
                  "are evaluated at the step's start, the estimate's with the old Gamma."),
    ("no_clip", "Your estimate leaves the box: after the Euler step, clip it into [lower, upper] (the continuous law "
                "never leaves it; a finite step can overshoot a bound)."),
    ("clipping", "Your projection zeroes the outward components only (plain clipping, or no projection before the "
                 "final clip): that keeps the box, but eq. 27 removes the outward part in Gamma's metric, and with a "
                 "non-diagonal Gamma that changes the other components too: r = v - Gamma[:, A] Gamma[A, A]^-1 v[A] "
                 "for the active set A."),
    ("no_grow", "Your projection removes only the faces active at first: once they are removed, another component on "
                "its bound may point out; add it to the active set and project v again."),
]


def _matches(got, wrong):
    return (got.shape == wrong.shape and bool(np.all(np.isfinite(got)))
            and bool(np.all(np.abs(got - wrong) <= MATCH_RTOL * np.abs(wrong) + MATCH_ATOL)))


def _named(failure, got, wrongs):
    """CheckFailed with the meaning of the slip(s) ``got`` matches (wrongs: [(meaning, wrong answer)])."""
    return _told(failure, [meaning for meaning, wrong in wrongs if _matches(got, wrong)])


def _told(failure, meanings):
    """CheckFailed with the meanings of the slips an answer fits appended."""
    if len(meanings) > 1:  # a small case can make two slips give the same numbers
        return CheckFailed("{}\nYour answer fits more than one known slip on this input:\n{}".format(
            failure, "\n".join(meanings)))
    if meanings:
        return CheckFailed("{}\n{}".format(failure, meanings[0]))
    return failure


def _call(case):
    return call_text("rls_update", *case)


def _student_step(student, case):
    """The student's (estimate (3,), covariance (3, 3)) as arrays and the call's text, or CheckFailed saying what came
    back.  The text is written only when a message needs it (a run makes a thousand calls): the third item is a
    function of no arguments that returns it."""
    got = student.rls_update(*case)
    if isinstance(got, (list, tuple)) and len(got) == 2:
        try:
            estimate, covariance = np.array(got[0], dtype=float), np.array(got[1], dtype=float)
        except (TypeError, ValueError):
            estimate = covariance = None
        if estimate is not None and estimate.shape == (3,) and covariance.shape == (3, 3):
            return estimate, covariance, lambda: _call(case)
    call = _call(case)
    if not isinstance(got, (list, tuple)) or len(got) != 2:
        raise CheckFailed("{} returned {}; expected a pair (estimate, covariance): a list of 3 numbers and a "
                          "3 x 3 list of lists".format(call, short(got, 300)))
    return (as_array(got[0], (3,), call + ", its estimate"), as_array(got[1], (3, 3), call + ", its covariance"),
            lambda: call)


def _judge(student, cases, part, slips):
    """The student's estimate (part 0) or covariance (part 1) against the lab's on every case.  On the first
    wrong answer, the slips it matches are named; when several match there, the student's answers to the other
    cases decide between them (a slip is kept if it matches every one; if none does, all that matched first)."""
    what = ("estimate", "covariance")[part]
    for index, case in enumerate(cases):
        answer = _student_step(student, case)
        got, call = answer[part], answer[2]()
        want = _lab(case)[part]
        try:
            expect_close(got, want, "{}, its {}".format(call, what), rtol=VALUE_RTOL, atol=VALUE_ATOL)
        except CheckFailed as failure:
            kept = [(slip, meaning) for slip, meaning in SLIPS if slip in slips
                    and _matches(got, _slipped(case, slip)[part])]
            for other in cases[:index] + cases[index + 1:]:
                if len(kept) < 2:
                    break
                answer = _student_step(student, other)[part]
                narrowed = [(slip, meaning) for slip, meaning in kept
                            if _matches(answer, _slipped(other, slip)[part])]
                kept = narrowed or kept  # none fits every case: name what fitted the first wrong one
            raise _told(failure, [meaning for _, meaning in kept])


# --- environment_force ----------------------------------------------------------------------------------------------

FORCE_SLIPS = [
    ("axis_order", "Your theta is read axis by axis, [B1, K1, C1, B2, K2, C2]: the paper's order is "
                   "[B1, B2, K1, K2, C1, C2] (both axes' damping, then both stiffnesses, then both offsets)."),
    ("on_payload", "Your force has the wrong sign: F_e is the force the payload exerts ON the environment, "
                   "B x' + K x + C per axis (the environment pushes the payload with -F_e)."),
    ("swapped", "Your force multiplies B by the displacement and K by the velocity: F_e,j = B_j x_j' + K_j x_j + C_j."),
]


def _slipped_force(theta, position, velocity, slip):
    b, k, c = theta[0:2], theta[2:4], theta[4:6]
    if slip == "axis_order":
        b, k, c = theta[0::3], theta[1::3], theta[2::3]
    x, v = (velocity, position) if slip == "swapped" else (position, velocity)
    force = np.array([b[j] * v[j] + k[j] * x[j] + c[j] for j in range(2)])
    return -force if slip == "on_payload" else force


@check("environment_force: the paper's values and 30 random environments, displacements and velocities", points=1,
       hint="theta = [B1, B2, K1, K2, C1, C2]; F_e,j = B_j x_j' + K_j x_j + C_j, a pair [N]")
def force_values(student):
    generator = np.random.RandomState(1401)
    cases = [([50.0, -30.0, 50.0, 10.0, 0.0, 0.0], [0.1, -0.05], [0.2, 0.3])]
    for _ in range(30):
        theta = [round(float(v), 2) for v in generator.uniform([0, -40, 0, 0, -5, -5], [100, 100, 80, 80, 5, 5])]
        position = [round(float(v), 4) for v in generator.uniform(-0.2, 0.2, 2)]
        velocity = [round(float(v), 4) for v in generator.uniform(-0.5, 0.5, 2)]
        cases.append((theta, position, velocity))
    for theta, position, velocity in cases:
        call = call_text("environment_force", theta, position, velocity)
        got = student.environment_force(theta, position, velocity)
        try:
            expect_close(got, est.environment_force(theta, position, velocity), call, rtol=VALUE_RTOL,
                         atol=VALUE_ATOL)
        except CheckFailed as failure:
            array = as_array(got, (2,), call)
            raise _named(failure, array, [(meaning, _slipped_force(theta, position, velocity, slip))
                                          for slip, meaning in FORCE_SLIPS])


# --- rls_update, one step ------------------------------------------------------------------------------------------

@check("rls_update: the covariance step, inside the box with the cap not reached (30 random SPD covariances, "
       "regressors, forces and steps)", points=2,
       hint="g = Gamma phi, n = 1 + nu phi^T g; Gamma(t + dt) = Gamma + dt (alpha Gamma - g g^T / n), symmetric")
def covariance_step(student):
    _judge(student, _cases(1411, 30, False, None), 1, ("forgetting_sign", "no_norm", "norm_without_nu"))


@check("rls_update: the estimate step, inside the box (30 random cases, 6 of them stepping over a bound)", points=2,
       hint="eps = phi^T theta_hat - F_f; theta_hat(t + dt) = theta_hat - dt Gamma phi eps / n with the OLD Gamma, "
            "then clipped into [lower, upper]")
def estimate_step(student):
    cases = _cases(1421, 24, False, None) + _near_bound(1422, 6)
    _judge(student, cases, 0, ("printed_sign", "no_norm", "norm_without_nu", "new_gamma", "no_clip"))


@check("rls_update: the cap zeta_M: 24 covariances with lambda_max above or below it", points=1,
       hint="lambda_max(Gamma) <= zeta_M at the step's start: Gamma moves; above it Gamma stays as it is")
def cap_step(student):
    # half the covariances non-diagonal with the cap between their largest diagonal entry and lambda_max
    def between(case):
        return float(np.max(np.diag(case[1]))) <= case[7] < est.lambda_max(case[1])

    def after(case):
        moved = _lab(case)[1]
        return est.lambda_max(case[1]) <= case[7] < float(np.linalg.eigvalsh(moved)[-1])

    plain = _cases(1431, 12, False, None, cap_near=True)
    # first the covariances above the cap with a diagonal entry above it too: there every cap slip is told apart
    plain.sort(key=lambda case: not (float(np.max(np.diag(case[1]))) > case[7]))
    cases = plain + _cases(1432, 6, False, None, cap_near=True, want=between) + _near_cap(1433, 6)
    assert all(after(case) for case in cases[-6:])
    _judge(student, cases, 1, ("cap_ignored", "cap_on_diagonal", "cap_after", "forgetting_sign", "no_norm",
                               "norm_without_nu"))


def _near_cap(seed, count):
    """Covariances just below the cap whose step's growth carries lambda_max over it (alpha 0.5 1/s, a regressor
    that excites little)."""
    generator = np.random.RandomState(seed)
    found = []
    while len(found) < count:
        case = _draw(generator, False, None)
        estimate, covariance, regressor = case[0], case[1], [0.0, 0.0, 0.0]
        top = est.lambda_max(covariance)
        dt = case[4]
        cap = top * (1.0 + 0.25 * 0.5 * dt)
        case = (estimate, covariance, regressor, case[3], dt, 0.5, case[6], cap) + case[8:]
        if abs(top - cap) > 1e-5 * cap:
            found.append(case)
    return found


@check("rls_update: on a face with a diagonal Gamma (24 cases: estimates on their bounds, pinned components, rates "
       "out and in)", points=1,
       hint="a component on its bound whose rate points out of the box stops there; with a diagonal Gamma the "
            "others move as they would")
def diagonal_face_step(student):
    _judge(student, _cases(1441, 24, True, True), 0, ("printed_sign", "no_norm", "norm_without_nu", "no_clip",
                                                        "new_gamma"))


@check("rls_update: on faces with a non-diagonal Gamma, eq. 27 in Gamma's metric (24 cases, 7 where removing one "
       "face turns another outward)", points=2,
       hint="v = -Gamma phi eps / n; A = the components on a bound whose rate points out; r = v - Gamma[:, A] "
            "Gamma[A, A]^-1 v[A], A grown while r points out through another bound; theta_hat + dt r, clipped")
def metric_face_step(student):
    cases = _cases(1451, 18, False, True, want=_coupled) + _cases(1452, 6, False, True, want=_grows)
    _judge(student, cases, 0, ("clipping", "no_grow", "printed_sign", "no_norm", "norm_without_nu", "new_gamma",
                               "no_clip"))


# --- the runs -------------------------------------------------------------------------------------------------------

def _contact(t):
    w1, w2 = math.pi, 2.3 * math.pi
    return (0.1 * math.sin(w1 * t) + 0.05 * math.sin(w2 * t) + 0.01,
            0.1 * w1 * math.cos(w1 * t) + 0.05 * w2 * math.cos(w2 * t))


def _run(student, true, start, lower, upper, seconds, motion):
    """The student's rls_update fed the lab's ContactFilter every RUN_DT: the estimates after each step."""
    theta = list(start)
    gamma = [[1000.0 if r == c else 0.0 for c in range(3)] for r in range(3)]
    contact_filter = est.ContactFilter(0.005)
    history = []
    for k in range(int(round(seconds / RUN_DT)) + 1):
        x, v = motion(k * RUN_DT)
        phi, measured = contact_filter.step(v, x, true[0] * v + true[1] * x + true[2], RUN_DT)
        case = (theta, gamma, phi, measured, PAPER["dt"], PAPER["forgetting"], PAPER["nu"], PAPER["cap"], lower, upper)
        got_theta, got_gamma, call = _student_step(student, case)
        if not (np.all(np.isfinite(got_theta)) and np.all(np.isfinite(got_gamma))):
            raise CheckFailed("step {} at t = {:g} s: {} returned a value that is not finite".format(
                k + 1, k * RUN_DT, call()))
        theta, gamma = got_theta.tolist(), got_gamma.tolist()
        if not all(lo <= q <= hi for q, lo, hi in zip(theta, lower, upper)):
            raise CheckFailed("step {} at t = {:g} s: {} returned the estimate {}, outside the box [{}, {}]; the "
                              "estimate never leaves it".format(k + 1, k * RUN_DT, call(), theta, lower, upper))
        history.append(theta)
    return history


# The runs call rls_update 1001 and 301 times: the reference solution takes 0.61 s and 0.14 s in-process (CPython 3.11;
# 2.0 s for the whole exercise sandboxed), hence time limits of 10 s and 5 s for a slower interpreter.
@check("a run: 10 s of a moving contact (two tones), the paper's axis 1, box, alpha, nu and zeta_M: the estimate "
       "reaches the true [B, K, C] = [50, 50, 0] within 2 % and never leaves the box", points=2, time_limit=10.0,
       hint="each step: the estimate's rate -Gamma phi eps / n, projected on the box's faces, then clipped; Gamma's "
            "rate alpha Gamma - Gamma phi phi^T Gamma / n below the cap")
def moving_run(student):
    true, start, lower, upper = [50.0, 50.0, 0.0], [80.0, 80.0, 0.0], [0.0, 0.0, 0.0], [100.0, 80.0, 0.0]
    history = _run(student, true, start, lower, upper, RUN_SECONDS, _contact)
    final = history[-1]
    errors = [abs(final[k] - true[k]) / true[k] for k in range(2)]
    away = math.hypot(final[0] - true[0], final[1] - true[1]) > math.hypot(start[0] - true[0], start[1] - true[1])
    expect(max(errors) <= RUN_TOL and final[2] == 0.0,
           "after {:g} s of {} (x(t) = 0.1 sin(pi t) + 0.05 sin(2.3 pi t) + 0.01 m, every {:g} s, Gamma(0) = 1000 I) "
           "your estimate is [B, K, C] = {}; the true values are {} (allowed {:g} %, C pinned at 0 by its bounds).{}"
           .format(RUN_SECONDS, call_text("rls_update", Named("theta_hat"), Named("Gamma"), Named("phi_f"),
                                          Named("F_f"), **dict(PAPER, lower=lower, upper=upper)),
                   RUN_DT, [round(v, 4) for v in final], true, 100 * RUN_TOL,
                   " It ended farther from them than it started: " + SIGN_NOTE + "." if away else ""))


@check("prediction: a contact held still at x = 0.05 m for 3 s: B never moves from its start, and K x + C reaches "
       "the force there", points=1, time_limit=5.0,
       hint="with x' = 0 the regressor is [0, x, 1]: B's entry of Gamma phi stays 0 (Gamma starts diagonal), so B "
            "learns nothing; the prediction error goes to zero along [x, 1] only")
def held_run(student):
    true, start, lower, upper = [50.0, 50.0, 2.0], [80.0, 60.0, 0.0], [0.0, 0.0, -10.0], [100.0, 80.0, 10.0]
    history = _run(student, true, start, lower, upper, HELD_SECONDS, lambda t: (HELD_AT, 0.0))
    final = history[-1]
    drift = max(abs(theta[0] - start[0]) for theta in history)
    expect(drift <= 1e-9, "with the contact held still your B moved from its start {:g} by up to {:.3g}: its "
           "regressor entry x' is 0 and Gamma starts diagonal, so nothing moves it".format(start[0], drift))
    force = true[1] * HELD_AT + true[2]
    miss = abs(final[1] * HELD_AT + final[2] - force)
    away = miss > abs(start[1] * HELD_AT + start[2] - force)
    expect(miss <= HELD_TOL, "after {:g} s held at x = {:g} m your K x + C = {:.6g} N, the force there is {:g} N "
           "(allowed {:g} N); your estimate is {}.{}".format(
               HELD_SECONDS, HELD_AT, final[1] * HELD_AT + final[2], force, HELD_TOL, [round(v, 4) for v in final],
               " The prediction ended farther from the force than it started: " + SIGN_NOTE + "." if away else ""))
