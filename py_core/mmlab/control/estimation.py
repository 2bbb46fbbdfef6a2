"""The environment estimator: bounded recursive least squares with forgetting (paper 2 eqs. 29-34; lab issue 14).

The environment the payload pushes against is, per axis j (paper 2 eq. 3; order as in the paper's bounds)::

    F_e,j = B_j x_j' + K_j (x_j - p0_j) + C_j          theta_e = [B1, B2, K1, K2, C1, C2]

with x - p0 the payload's displacement from the rest point [m], x' its velocity [m/s], B [N s/m], K [N/m],
C [N] (:func:`environment_force`).  Each axis is estimated on its own (the lab's per-axis form of paper 2's
6-parameter law: the two axes share no parameter, so the 6 x 6 Gamma of the paper is block-diagonal and stays so).

**Filtering** (eq. 29).  The regressor phi = [x', x - p0, 1] and the measured force F are both passed through
``H_f(s) = 1 / (gamma_f s + 1)^2``: the filtered force obeys the same linear relation F_f = phi_f^T theta
(the filter is linear and the parameters constant), without differentiating anything noisy.  The lab reuses
:class:`mmlab.control.team_transport.ReferenceFilter` (exact for an input that moves linearly over each step).
The filter's state starts at the first sample's values, so the filtered record has no start transient: an
estimate is never fed the filter's rise from zero (the lab's decision; paper 2 says nothing).

**The law** (eqs. 30-34, per axis; three parameters theta = [B, K, C])::

    eps    = phi_f^T theta_hat - F_f                       the prediction error [N]
    n      = 1 + nu phi_f^T Gamma phi_f                    the normalisation (dimensionless)
    Gamma' = alpha Gamma - Gamma phi_f phi_f^T Gamma / n   while lambda_max(Gamma) <= zeta_M, else 0
    theta_hat' = Proj(-Gamma phi_f eps / n)

The sign: paper 2's eq. 33 prints ``+ Gamma phi eps / n``, which with eps = phi^T theta_hat - F drives the
estimate away from the data (a positive error raises the prediction further); the lab uses the minus sign
(sources.html#teleoperation; tests/core/test_estimation.py shows the printed sign diverging).  The forgetting
factor alpha >= 0 [1/s] keeps Gamma from shrinking to zero so the estimate can follow a changing environment;
without excitation it grows Gamma exponentially, which the cap zeta_M stops (covariance wind-up).

**The projection** (eq. 27 with the full Gamma).  On an active face i (the estimate on its bound and the rate
pointing out), the outward part is removed in Gamma's metric: for the active set A,
``r = v - Gamma[:, A] Gamma[A, A]^-1 v[A]`` (the point of the face nearest to v in the norm of Gamma^-1; it has
r[A] = 0 and keeps the Lyapunov argument of the unprojected law).  Removing it may make another face active;
the set grows until none does.  Zeroing the outward components instead (plain clipping, as
:func:`mmlab.control.adaptation.projected_rate` does for a diagonal gain) also keeps the box, but with a
non-diagonal Gamma the other components' rates then differ from eq. 27's.

**The discrete step** (:func:`rls_update`): one explicit-Euler step of the coupled system over dt.  Both rates
are evaluated at the step's start: theta_hat moves with the OLD Gamma, then Gamma is advanced.  The new estimate
is clipped into the box against the step's discretisation error (the continuous law never leaves it).  The
covariance update keeps Gamma symmetric exactly (each entry is computed once and mirrored) and positive definite
whenever dt < nu (Gamma - dt g g^T / n with g = Gamma phi is positive definite when
dt phi^T Gamma phi / n < 1, and phi^T Gamma phi / n < 1 / nu); the cap is tested on the old Gamma, so
lambda_max can pass zeta_M by at most one step's growth.  Once past it, Gamma' = 0 holds for good (no term is
left to bring it back below): the switch read literally; a later excitation then adapts with the frozen Gamma.
So Gamma(0) = c I with c = zeta_M freezes after the first step that grows any direction.

Plain floats (lists), no NumPy: the estimator runs every control step in the page's loop.
"""
from __future__ import annotations

import math

from mmlab.control.adaptation import check_box
from mmlab.control.team_transport import ReferenceFilter


# --- the environment ----------------------------------------------------------------------------------------------

def environment_force(theta, position, velocity):
    """The force the payload exerts on the environment, F_e (2,) [N], per axis ``B_j v_j + K_j x_j + C_j``.

    ``theta`` = [B1, B2, K1, K2, C1, C2] (paper order; N s/m, N/m, N), ``position`` the payload's displacement
    from the rest point (2,) [m], ``velocity`` (2,) [m/s].

        >>> environment_force([50.0, 30.0, 50.0, 10.0, 0.0, 1.0], [0.1, -0.2], [0.02, 0.5])
        [6.0, 14.0]
    """
    theta = _vector("theta", theta, 6)
    position = _vector("position", position, 2)
    velocity = _vector("velocity", velocity, 2)
    return [theta[j] * velocity[j] + theta[2 + j] * position[j] + theta[4 + j] for j in range(2)]


# --- the symmetric 3 x 3 eigenvalue -------------------------------------------------------------------------------

def lambda_max(matrix):
    """The largest eigenvalue of a symmetric 3 x 3 matrix (list of lists), in closed form (the trigonometric
    solution of the characteristic cubic; only the upper triangle is read).  Accurate to about 1e-13 of the largest
    entry; a repeated largest eigenvalue loses half the digits (acos near 1: measured 3e-9), enough for a cap.

        >>> round(lambda_max([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 1.0]]), 12)
        3.0
        >>> lambda_max([[4.0, 0.0, 0.0], [0.0, 7.0, 0.0], [0.0, 0.0, 5.0]])
        7.0
    """
    a00, a01, a02 = matrix[0][0], matrix[0][1], matrix[0][2]
    a11, a12, a22 = matrix[1][1], matrix[1][2], matrix[2][2]
    off = a01 * a01 + a02 * a02 + a12 * a12
    if off == 0.0:
        return max(a00, a11, a22)
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    p = math.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) / 6.0)
    # det((A - q I) / p) / 2, clamped against rounding
    det = (b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02))
    r = det / (2.0 * p * p * p)
    r = min(max(r, -1.0), 1.0)
    return q + 2.0 * p * math.cos(math.acos(r) / 3.0)


# --- one step of the law ------------------------------------------------------------------------------------------

def rls_update(estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper):
    """One explicit-Euler step over ``dt`` [s] of the bounded RLS law for one axis (module docstring).

    ``estimate`` theta_hat (3,) = [B, K, C], inside [lower, upper] (3,) each; ``covariance`` Gamma, a symmetric
    positive-definite 3 x 3 list of lists; ``regressor`` the filtered phi_f = [x', x, 1] (3,); ``measured`` the
    filtered force F_f [N]; ``forgetting`` alpha >= 0 [1/s]; ``nu`` >= 0 the normalisation weight; ``cap`` zeta_M
    > 0 (``math.inf`` turns the cap off).  Returns (estimate (list of 3), covariance (3 x 3 list of lists)):
    theta_hat moves with the old Gamma, then Gamma is advanced; the estimate is clipped into the box.

        >>> theta, gamma = rls_update([0.0, 0.0, 0.0], [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ...                           [1.0, 2.0, 1.0], 6.0, 0.1, 0.0, 0.0, 10.0, [-9.0] * 3, [9.0] * 3)
        >>> [round(v, 12) for v in theta]
        [0.6, 1.2, 0.6]
        >>> gamma[0]
        [0.9, -0.2, -0.1]
    """
    estimate = _vector("estimate", estimate, 3)
    covariance = _covariance("covariance", covariance)
    regressor = _vector("regressor", regressor, 3)
    measured = _number("measured", measured)
    lower = _vector("lower", lower, 3)
    upper = _vector("upper", upper, 3)
    for k in range(3):
        if not lower[k] <= upper[k]:
            raise ValueError("lower[{}] = {!r} is above upper[{}] = {!r} (the bounds are reversed)".format(
                k, lower[k], k, upper[k]))
        if not lower[k] <= estimate[k] <= upper[k]:
            raise ValueError("estimate[{}] = {!r} is outside [lower, upper] = [{!r}, {!r}] (an estimate stays in "
                             "its box)".format(k, estimate[k], lower[k], upper[k]))
    dt = _number("dt", dt)
    if not dt > 0.0:
        raise ValueError("dt: the step must be > 0 s, got {!r}".format(dt))
    forgetting = _number("forgetting", forgetting)
    if forgetting < 0.0:
        raise ValueError("forgetting: alpha must be >= 0 1/s, got {!r}".format(forgetting))
    nu = _number("nu", nu)
    if nu < 0.0:
        raise ValueError("nu: the normalisation weight must be >= 0, got {!r}".format(nu))
    if isinstance(cap, bool) or not isinstance(cap, (int, float)) or math.isnan(cap) or not cap > 0.0:
        raise ValueError("cap: zeta_M must be a number > 0 (math.inf for no cap), got {!r}".format(cap))
    return _rls_step(estimate, covariance, regressor, measured, dt, forgetting, nu, float(cap), lower, upper)


def projected_rate(estimate, rate, covariance, lower, upper):
    """Eq. 27 with the full Gamma: ``rate`` (3,) with its outward part on the active faces removed in Gamma's
    metric, r = v - Gamma[:, A] Gamma[A, A]^-1 v[A], the active set A grown while a new face becomes active.

        >>> projected_rate([0.0, 0.5, 0.5], [-1.0, 1.0, 0.0], [[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 1.0]],
        ...                [0.0, 0.0, 0.0], [1.0, 1.0, 1.0])
        [0.0, 1.5, 0.0]
    """
    active = [k for k in range(3) if _pushes_out(estimate[k], rate[k], lower[k], upper[k])]
    projected = list(rate)
    while active:
        projected = _remove_faces(rate, covariance, active)
        grown = [k for k in range(3) if k not in active and _pushes_out(estimate[k], projected[k], lower[k], upper[k])]
        if not grown:
            break
        active = sorted(active + grown)
    return projected


def _pushes_out(value, rate, low, high):
    return (value <= low and rate < 0.0) or (value >= high and rate > 0.0)


_INDEFINITE = ("covariance: Gamma is no longer positive definite, so the projection has no metric (the explicit step "
               "keeps Gamma positive definite only while dt < nu: shorten dt or raise nu)")


def _remove_faces(rate, covariance, active):
    """r = v - Gamma[:, A] Gamma[A, A]^-1 v[A] (r[A] set to exactly 0)."""
    if len(active) == 3:
        return [0.0, 0.0, 0.0]
    if len(active) == 1:
        i = active[0]
        if not covariance[i][i] > 0.0:
            raise ValueError(_INDEFINITE)
        weights = [rate[i] / covariance[i][i]]
    else:
        i, k = active
        a, b, d = covariance[i][i], covariance[i][k], covariance[k][k]
        det = a * d - b * b
        if not (a > 0.0 and det > 0.0):
            raise ValueError(_INDEFINITE)
        weights = [(d * rate[i] - b * rate[k]) / det, (a * rate[k] - b * rate[i]) / det]
    out = []
    for row in range(3):
        if row in active:
            out.append(0.0)
        else:
            out.append(rate[row] - sum(covariance[row][col] * w for col, w in zip(active, weights)))
    return out


def _rls_step(estimate, covariance, regressor, measured, dt, forgetting, nu, cap, lower, upper):
    """rls_update on checked input (floats, lists)."""
    gain = [covariance[r][0] * regressor[0] + covariance[r][1] * regressor[1] + covariance[r][2] * regressor[2]
            for r in range(3)]                                                     # g = Gamma phi
    norm = 1.0 + nu * (regressor[0] * gain[0] + regressor[1] * gain[1] + regressor[2] * gain[2])
    error = regressor[0] * estimate[0] + regressor[1] * estimate[1] + regressor[2] * estimate[2] - measured
    rate = [-g * error / norm for g in gain]
    rate = projected_rate(estimate, rate, covariance, lower, upper)
    new_estimate = [min(max(estimate[k] + dt * rate[k], lower[k]), upper[k]) for k in range(3)]
    if lambda_max(covariance) <= cap:
        new = [[0.0] * 3 for _ in range(3)]
        for r in range(3):
            for c in range(r, 3):
                value = covariance[r][c] + dt * (forgetting * covariance[r][c] - gain[r] * gain[c] / norm)
                new[r][c] = value
                new[c][r] = value
    else:
        new = [[covariance[r][c] for c in range(3)] for r in range(3)]
        for r in range(3):
            for c in range(r + 1, 3):
                new[c][r] = new[r][c]
    return new_estimate, new


# --- the filter ---------------------------------------------------------------------------------------------------

class ContactFilter(object):
    """H_f(s) = 1 / (gamma_f s + 1)^2 on one axis's regressor [x', x, 1] and force F (eq. 29).

    ``ContactFilter(time_constant)`` (gamma_f [s] > 0); ``step(velocity, displacement, force, dt)`` returns
    (phi_f (list of 3), F_f) after ``dt`` [s] since the previous sample.  The first call sets the filter's state to
    that sample's values and returns them (no start transient; its dt is not used).  Built on
    :class:`mmlab.control.team_transport.ReferenceFilter` (exact for inputs that move linearly over each step).

        >>> f = ContactFilter(0.005)
        >>> f.step(0.0, 0.0, 0.0, 0.005)
        ([0.0, 0.0, 1.0], 0.0)
        >>> phi, force = f.step(0.0, 0.0, 1.0, 0.005)       # the force ramps from 0 to 1 N over one time constant
        >>> round(force, 6), phi[2]
        (0.103638, 1.0)
    """

    def __init__(self, time_constant):
        time_constant = _number("time_constant", time_constant)
        if not time_constant > 0.0:
            raise ValueError("time_constant: gamma_f must be > 0 s, got {!r}".format(time_constant))
        self.time_constant = time_constant
        self._filter = None

    def step(self, velocity, displacement, force, dt):
        sample = [_number("velocity", velocity), _number("displacement", displacement), 1.0, _number("force", force)]
        if self._filter is None:
            self._filter = ReferenceFilter(self.time_constant, sample)
            return sample[:3], sample[3]
        dt = _number("dt", dt)
        if not dt > 0.0:
            raise ValueError("dt: the step must be > 0 s, got {!r}".format(dt))
        out = self._filter.step(sample, dt)[0]
        return out[:3], out[3]


# --- the estimator ------------------------------------------------------------------------------------------------

class EnvironmentEstimator(object):
    """Both axes' filters and RLS laws: theta_e_hat (6, paper order [B1, B2, K1, K2, C1, C2]).

    ``EnvironmentEstimator(initial, lower, upper, covariance0, forgetting, nu, cap, time_constant)``: ``initial``,
    ``lower``, ``upper`` (6,) in paper order (initial inside the box); ``covariance0`` c > 0, Gamma(0) = c I per
    axis, at most zeta_M (above the cap Gamma would never move); ``forgetting`` alpha [1/s], ``nu``, ``cap``
    zeta_M as :func:`rls_update`; ``time_constant`` gamma_f [s].

    ``update(displacement (2,) [m], velocity (2,) [m/s], force (2,) [N], dt [s])`` filters the new sample (dt the
    time since the previous one) and advances each axis's estimate by one step of dt; returns the estimate (list
    of 6).  Attributes: ``estimate`` (list of 6), ``covariances`` (two 3 x 3 lists of lists, axis 1 then 2),
    ``lambda_max`` (two floats, the covariances' largest eigenvalues).

        >>> est = EnvironmentEstimator([80.0, 0.0, 80.0, 3.0, 0.0, 0.0], [0.0, -40.0, 0.0, 0.0, 0.0, 0.0],
        ...                            [100.0, 100.0, 80.0, 80.0, 0.0, 0.0], 100.0, 0.02, 0.1, 5000.0, 0.005)
        >>> [round(v, 4) for v in est.update([0.01, 0.0], [0.1, 0.0], [5.5, 0.0], 0.005)]
        [79.9851, 0.0, 79.9985, 3.0, 0.0, 0.0]
    """

    def __init__(self, initial, lower, upper, covariance0, forgetting, nu, cap, time_constant):
        initial = _vector("initial", initial, 6)
        lower = _vector("lower", lower, 6)
        upper = _vector("upper", upper, 6)
        check_box(initial, lower, upper, name="estimator")
        covariance0 = _number("covariance0", covariance0)
        if not covariance0 > 0.0:
            raise ValueError("covariance0: Gamma(0) = c I needs c > 0, got {!r}".format(covariance0))
        forgetting = _number("forgetting", forgetting)
        if forgetting < 0.0:
            raise ValueError("forgetting: alpha must be >= 0 1/s, got {!r}".format(forgetting))
        nu = _number("nu", nu)
        if nu < 0.0:
            raise ValueError("nu: the normalisation weight must be >= 0, got {!r}".format(nu))
        if isinstance(cap, bool) or not isinstance(cap, (int, float)) or math.isnan(cap) or not cap > 0.0:
            raise ValueError("cap: zeta_M must be a number > 0 (math.inf for no cap), got {!r}".format(cap))
        if covariance0 > cap:
            raise ValueError("covariance0: Gamma(0) = {!r} I is above the cap zeta_M = {!r}, so it would never update "
                             "(Gamma' = 0 above the cap); choose c <= zeta_M".format(covariance0, cap))
        self.forgetting, self.nu, self.cap = forgetting, nu, float(cap)
        self.lower, self.upper = lower, upper
        self.estimate = list(initial)
        self.covariances = [[[covariance0 if r == c else 0.0 for c in range(3)] for r in range(3)] for _ in range(2)]
        self.lambda_max = [covariance0, covariance0]
        self.filters = [ContactFilter(time_constant), ContactFilter(time_constant)]

    def update(self, displacement, velocity, force, dt):
        displacement = _vector("displacement", displacement, 2)
        velocity = _vector("velocity", velocity, 2)
        force = _vector("force", force, 2)
        dt = _number("dt", dt)
        if not dt > 0.0:
            raise ValueError("dt: the step must be > 0 s, got {!r}".format(dt))
        for j in range(2):
            phi, measured = self.filters[j].step(velocity[j], displacement[j], force[j], dt)
            index = (j, 2 + j, 4 + j)
            theta, gamma = _rls_step([self.estimate[i] for i in index], self.covariances[j], phi, measured, dt,
                                     self.forgetting, self.nu, self.cap,
                                     [self.lower[i] for i in index], [self.upper[i] for i in index])
            for i, value in zip(index, theta):
                self.estimate[i] = value
            self.covariances[j] = gamma
            self.lambda_max[j] = lambda_max(gamma)
        return list(self.estimate)


# --- input checks -------------------------------------------------------------------------------------------------

def _number(name, value):
    if isinstance(value, bool):
        raise ValueError("{}: expected a number, got {!r}".format(name, value))
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError("{}: expected a number, got {!r}".format(name, value))
    if not math.isfinite(value):
        raise ValueError("{}: must be finite, got {!r}".format(name, value))
    return value


def _vector(name, values, length):
    try:
        items = list(values)
    except TypeError:
        raise ValueError("{}: expected {} numbers, got {!r}".format(name, length, values))
    if len(items) != length:
        raise ValueError("{}: expected {} numbers, got {}".format(name, length, len(items)))
    if all(type(v) is float for v in items) and math.isfinite(sum(items)):
        return items          # the per-step case, checked without building a name per entry
    return [_number("{}[{}]".format(name, k), v) for k, v in enumerate(items)]


def _covariance(name, matrix):
    try:
        rows = list(matrix)
    except TypeError:
        raise ValueError("{}: expected a 3 x 3 list of lists, got {!r}".format(name, matrix))
    if len(rows) != 3:
        raise ValueError("{}: expected 3 rows, got {}".format(name, len(rows)))
    out = [_vector("{}[{}]".format(name, r), row, 3) for r, row in enumerate(rows)]
    scale = max(abs(v) for row in out for v in row)
    for r in range(3):
        if not out[r][r] > 0.0:
            raise ValueError("{}[{}][{}] = {!r}: a covariance's diagonal must be > 0 (positive definite)".format(
                name, r, r, out[r][r]))
        for c in range(r + 1, 3):
            if abs(out[r][c] - out[c][r]) > 1e-9 * scale:
                raise ValueError("{}: not symmetric ([{}][{}] = {!r}, [{}][{}] = {!r})".format(
                    name, r, c, out[r][c], c, r, out[c][r]))
            out[c][r] = out[r][c]                  # the upper triangle is the covariance: exactly symmetric
    return out
