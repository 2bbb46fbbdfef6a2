"""The environment estimator (control/estimation.py; paper 2 eqs. 29-34 with the corrected sign, lab issue 14).

A synthetic contact per axis: x_j(t) = a sin(2 pi f t) + (a / 2) sin(2 pi 2.3 f t) + offset_j (a = 0.1 m,
f = 0.5 Hz: two incommensurate tones, so [x', x, 1] is persistently exciting), the force from the true theta,
sampled every 5 ms (the lab's step), the paper's alpha = 0.02 1/s, nu = 0.1, zeta_M = 5000, gamma_f = 5 ms and
Gamma(0) = 1000 I (assumed, as the scenarios).  Every band comes from a measurement on this machine (CPython 3.11);
the measured value is in each test's docstring.  The reference for the batch fit is scipy.optimize.lsq_linear
(a test dependency: required under CI, skipped elsewhere when missing).
"""
import importlib
import math
import os

import numpy as np
import pytest

from mmlab.control import estimation as est

DT = 0.005
PAPER_INITIAL = [80.0, 0.0, 80.0, 3.0, 0.0, 0.0]
PAPER_LOWER = [0.0, -40.0, 0.0, 0.0, 0.0, 0.0]
PAPER_UPPER = [100.0, 100.0, 80.0, 80.0, 0.0, 0.0]
FREE_LOWER = [0.0, -40.0, 0.0, 0.0, -10.0, -10.0]          # C free in [-10, 10] N
FREE_UPPER = [100.0, 100.0, 80.0, 80.0, 10.0, 10.0]
ALPHA, NU, CAP, GAMMA_F, GAMMA0 = 0.02, 0.1, 5000.0, 0.005, 1000.0
OFFSETS = (0.01, -0.02)


def _scipy_optimize():
    if os.environ.get("CI"):
        return importlib.import_module("scipy.optimize")
    return pytest.importorskip("scipy.optimize")


def contact(t, axis, amplitude=0.1, frequency=0.5):
    """The synthetic contact's displacement [m] and velocity [m/s] on one axis at time t [s]."""
    w1, w2 = 2.0 * math.pi * frequency, 2.0 * math.pi * 2.3 * frequency
    half = 0.5 * amplitude
    x = amplitude * math.sin(w1 * t) + half * math.sin(w2 * t) + OFFSETS[axis]
    v = amplitude * w1 * math.cos(w1 * t) + half * w2 * math.cos(w2 * t)
    return x, v


def run_estimator(true, lower, upper, duration, initial=PAPER_INITIAL, forgetting=ALPHA, gamma0=GAMMA0,
                  motion=contact, every=None):
    """Feed the estimator the synthetic record; returns (estimator, history of estimates, record per axis of
    (phi_f, F_f) from an independent ContactFilter, lambda_max history)."""
    estimator = est.EnvironmentEstimator(initial, lower, upper, gamma0, forgetting, NU, CAP, GAMMA_F)
    filters = [est.ContactFilter(GAMMA_F), est.ContactFilter(GAMMA_F)]
    history, record, lambdas = [], ([], []), []
    for k in range(int(round(duration / DT)) + 1):
        t = k * DT
        x, v = zip(*(motion(t, j) for j in range(2)))
        force = est.environment_force(true, x, v)
        history.append(estimator.update(x, v, force, DT))
        lambdas.append(list(estimator.lambda_max))
        if every is not None:
            every(estimator)
        for j in range(2):
            record[j].append(filters[j].step(v[j], x[j], force[j], DT))
    return estimator, history, record, lambdas


def relative_errors(estimate, true, indices):
    return [abs(estimate[i] - true[i]) / abs(true[i]) for i in indices]


def test_lambda_max_in_closed_form_matches_numpy():
    """200 random symmetric 3 x 3 (and diagonal, rank-one, triple-eigenvalue cases): the closed form against
    numpy.linalg.eigvalsh to 1e-12 of the largest entry (measured: below 1e-13).  A repeated largest eigenvalue
    (eigenvalues 5, 5, 1 in a rotated frame) loses half the digits (acos near 1; measured 3.2e-9, band 1e-8):
    harmless for a cap test (a covariance winding up along two directions at once is such a case)."""
    rng = np.random.default_rng(14)
    cases = [rng.normal(size=(3, 3)) * 10.0 ** rng.uniform(-3, 4) for _ in range(200)]
    cases = [m + m.T for m in cases]
    q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    cases += [q @ np.diag([2.0, 2.0, 2.0]) @ q.T, np.diag([1.0, -3.0, 0.5]), np.outer([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])]

    def error(m):
        return abs(est.lambda_max([list(row) for row in m]) - np.linalg.eigvalsh(m)[-1]) / max(1.0, np.abs(m).max())

    worst = max(error(m) for m in cases)
    assert worst < 1e-12, worst
    assert error(q @ np.diag([5.0, 5.0, 1.0]) @ q.T) < 1e-8


def test_persistent_excitation_converges_inside_the_box_with_the_offsets_pinned():
    """The paper's box and start, true theta = [50, 30, 50, 10, 0, 0] (B2 = +30, the default scenario's): the
    largest relative error falls from 5 s to 15 s (measured 0.032 at 5 s, 0.012 at 10 s, 0.0073 at 15 s, K2, the
    weakest direction: about 1/t, the covariance shrinking as the record grows; the forgetting's exponential rate
    alpha = 0.02 1/s shows only later), below 1 % at 15 s (band 1.0 %, measured 0.73 %).  At every
    step the estimate is in the box, C1 = C2 = 0 exactly (pinned by its bounds), the covariances are exactly
    symmetric and the filtered record keeps F_f = phi_f^T theta (the filter is linear; measured 1.4e-14 N)."""
    true = [50.0, 30.0, 50.0, 10.0, 0.0, 0.0]

    def symmetric(estimator):
        for gamma in estimator.covariances:
            assert all(gamma[r][c] == gamma[c][r] for r in range(3) for c in range(3))

    _, history, record, _ = run_estimator(true, PAPER_LOWER, PAPER_UPPER, 15.0, every=symmetric)
    for theta in history:
        assert all(lo <= v <= hi for v, lo, hi in zip(theta, PAPER_LOWER, PAPER_UPPER)), theta
        assert theta[4] == 0.0 and theta[5] == 0.0
    worst = {}
    for seconds in (5.0, 10.0, 15.0):
        worst[seconds] = max(relative_errors(history[int(round(seconds / DT))], true, range(4)))
    assert worst[15.0] < worst[10.0] < worst[5.0], worst
    assert worst[15.0] < 0.01, worst
    assert worst[15.0] / worst[5.0] < 0.35, worst     # measured 0.226 (1/t would give 0.33)
    for j in range(2):
        residual = max(abs(phi[0] * true[j] + phi[1] * true[2 + j] + phi[2] * true[4 + j] - force)
                       for phi, force in record[j])
        assert residual < 1e-9, residual


def _printed_sign_step(theta, gamma, phi, measured, lower, upper):
    """Paper 2's eq. 33 as printed: theta_hat' = Proj(+Gamma phi eps / n) (the covariance as the lab's)."""
    gain = [sum(gamma[r][c] * phi[c] for c in range(3)) for r in range(3)]
    norm = 1.0 + NU * sum(p * g for p, g in zip(phi, gain))
    error = sum(p * q for p, q in zip(phi, theta)) - measured
    rate = est.projected_rate(theta, [g * error / norm for g in gain], gamma, lower, upper)
    _, gamma = est.rls_update(theta, gamma, phi, measured, DT, ALPHA, NU, CAP, lower, upper)
    return [min(max(theta[k] + DT * rate[k], lower[k]), upper[k]) for k in range(3)], gamma


@pytest.mark.parametrize("sign", ["corrected", "printed"])
def test_the_corrected_sign_converges_and_the_printed_sign_runs_to_the_bounds(sign):
    """One axis, true [B, K, C] = [50, 50, 2], box [0, 100] x [0, 80] x [-10, 10], 15 s.  Corrected sign (the
    lab's rls_update): within 1 % (measured 0.64 %, K).  The printed sign: the error grows, the estimate is driven
    onto the box (measured at 15 s: B = 100 and C = -10 on their bounds, K = 68.9; largest relative error 6.0 (C),
    the estimate having spent 86 % of the steps on a bound), the projection alone keeping it in."""
    true, lower, upper = [50.0, 50.0, 2.0], [0.0, 0.0, -10.0], [100.0, 80.0, 10.0]
    theta = [80.0, 80.0, 0.0]
    gamma = [[GAMMA0 if r == c else 0.0 for c in range(3)] for r in range(3)]
    contact_filter = est.ContactFilter(GAMMA_F)
    on_bound = 0
    steps = int(round(15.0 / DT)) + 1
    for k in range(steps):
        x, v = contact(k * DT, 0)
        phi, measured = contact_filter.step(v, x, true[0] * v + true[1] * x + true[2], DT)
        if sign == "corrected":
            theta, gamma = est.rls_update(theta, gamma, phi, measured, DT, ALPHA, NU, CAP, lower, upper)
        else:
            theta, gamma = _printed_sign_step(theta, gamma, phi, measured, lower, upper)
        assert all(lo <= q <= hi for q, lo, hi in zip(theta, lower, upper))
        on_bound += any(q in (lo, hi) for q, lo, hi in zip(theta, lower, upper))
    worst = max(relative_errors(theta, true, range(3)))
    if sign == "corrected":
        assert worst < 0.01, (theta, worst)
    else:
        assert worst > 1.0, (theta, worst)
        assert on_bound > 0.5 * steps, on_bound


def test_a_constant_push_identifies_the_force_there_not_the_damping_or_the_stiffness():
    """The payload held still at x = [0.05, -0.03] m (v = 0) against true [50, 30, 50, 10, 2, -1], C free: B's
    regressor is zero and Gamma stays block-diagonal, so B never moves off its start (exactly); the estimator
    fits the force at that point (K x + C to 1e-3 N, measured 7e-5 N at 15 s) but puts it almost all in C
    (Gamma phi = Gamma0 [0, x, 1] is mostly along C; measured K1 = 80, its start, held by its upper bound, against
    50, C1 = 0.50 against 2; K2 = 3.04 against 10, C2 = -1.21 against -1), so the prediction 0.1 m further is off
    by 3.0 N on axis 1 (band > 2 N).  The lesson: a contact that does not move teaches
    the force it feels, nothing about what a motion would meet; the master's prediction needs excitation."""
    true = [50.0, 30.0, 50.0, 10.0, 2.0, -1.0]
    held = (0.05, -0.03)
    estimator, history, _, _ = run_estimator(true, FREE_LOWER, FREE_UPPER, 15.0,
                                             motion=lambda t, j: (held[j], 0.0))
    theta = history[-1]
    assert theta[0] == PAPER_INITIAL[0] and theta[1] == PAPER_INITIAL[1]
    for j in range(2):
        assert abs(theta[2 + j] * held[j] + theta[4 + j] - (true[2 + j] * held[j] + true[4 + j])) < 1e-3
    further = [held[0] + 0.1, held[1] + 0.1]
    miss = max(abs(a - b) for a, b in zip(est.environment_force(theta, further, [0.0, 0.0]),
                                         est.environment_force(true, further, [0.0, 0.0])))
    assert miss > 2.0, miss
    assert abs(theta[2] - true[2]) > 20.0, theta


def test_forgetting_without_excitation_winds_the_covariance_up_to_the_cap_and_stops_there():
    """No motion (phi = [0, 0, 1]: only C is excited), alpha = 0.02 1/s, Gamma(0) = 4000 I, zeta_M = 5000: the B
    and K directions grow as exp(alpha t) (the measured lambda_max at 10 s is 4886.1, exp(0.2) 4000 = 4885.6) up to
    the cap, which they pass by at most one step's growth (lambda_max <= zeta_M (1 + alpha dt); measured overshoot
    0.45 of the allowed 0.5), after which the covariance does not move (wind-up guarded: it would reach 5967 by
    20 s uncapped)."""
    estimator = est.EnvironmentEstimator(PAPER_INITIAL, FREE_LOWER, FREE_UPPER, 4000.0, ALPHA, NU, CAP, GAMMA_F)
    lambdas, frozen = [], None
    for k in range(int(round(20.0 / DT)) + 1):
        estimator.update([0.0, 0.0], [0.0, 0.0], [1.0, -1.0], DT)
        lambdas.append(estimator.lambda_max[0])
        if frozen is None and lambdas[-1] > CAP:
            frozen = (k, [[list(row) for row in gamma] for gamma in estimator.covariances])
    assert abs(lambdas[int(round(10.0 / DT))] - 4000.0 * math.exp(0.2)) < 5.0, lambdas[int(round(10.0 / DT))]
    assert frozen is not None, max(lambdas)
    assert max(lambdas) <= CAP * (1.0 + ALPHA * DT), max(lambdas)
    assert all(lam == lambdas[frozen[0]] for lam in lambdas[frozen[0]:])
    assert estimator.covariances == frozen[1]


def test_the_online_estimate_agrees_with_the_bounded_batch_fit():
    """Against scipy.optimize.lsq_linear(Phi_f, F_f, bounds) over the same filtered record (30 s), true
    [50, 30, 50, 10, 2, -1] inside the free-C box: the batch fit recovers it to 1e-6 (measured 1.4e-14); the online
    estimate at the end agrees with it to 0.5 % (measured 0.29 %, K2; the online law forgets and started at
    [80, 0, 80, 3, 0, 0])."""
    optimize = _scipy_optimize()
    true = [50.0, 30.0, 50.0, 10.0, 2.0, -1.0]
    _, history, record, _ = run_estimator(true, FREE_LOWER, FREE_UPPER, 30.0)
    for j in range(2):
        index = [j, 2 + j, 4 + j]
        phi = np.array([r[0] for r in record[j]])
        force = np.array([r[1] for r in record[j]])
        fit = optimize.lsq_linear(phi, force, bounds=([FREE_LOWER[i] for i in index], [FREE_UPPER[i] for i in index]),
                                  method="bvls", tol=1e-12)
        assert np.allclose(fit.x, [true[i] for i in index], rtol=0.0, atol=1e-6), fit.x
        online = [history[-1][i] for i in index]
        assert np.allclose(online, fit.x, rtol=5e-3, atol=1e-2), (online, fit.x)


def test_a_true_value_outside_the_box_puts_both_fits_on_the_bound():
    """True K1 = 90 N/m above its bound 80 (the rest as above, 15 s): lsq_linear's bounded optimum has K1 = 80
    (active) and so does the online estimate at the end, exactly; over the last 10 s it sits on the bound at 99.5 %
    of the steps and leaves it by at most 5.6e-6 N/m (band 1e-4: it may step inwards, the projection acting only
    on outward rates); the other two follow the same compromise (batch vs online, measured: B1 50.0065 vs 50.012,
    C1 2.1468 vs 2.1363; bands 0.05 N s/m and 0.05 N)."""
    optimize = _scipy_optimize()
    true = [50.0, 30.0, 90.0, 10.0, 2.0, -1.0]
    _, history, record, _ = run_estimator(true, FREE_LOWER, FREE_UPPER, 15.0)
    phi = np.array([r[0] for r in record[0]])
    force = np.array([r[1] for r in record[0]])
    fit = optimize.lsq_linear(phi, force, bounds=([0.0, 0.0, -10.0], [100.0, 80.0, 10.0]), method="bvls", tol=1e-12)
    assert fit.x[1] == pytest.approx(80.0, abs=1e-9), fit.x
    assert fit.active_mask[1] == 1, fit.active_mask
    late = history[int(round(5.0 / DT)):]
    assert history[-1][2] == 80.0
    assert max(80.0 - theta[2] for theta in late) < 1e-4
    assert sum(theta[2] == 80.0 for theta in late) > 0.95 * len(late)
    assert abs(history[-1][0] - fit.x[0]) < 0.05 and abs(history[-1][4] - fit.x[2]) < 0.05, (history[-1], fit.x)


# --- the projection ---------------------------------------------------------------------------------------------

GAMMA = [[2.0, 1.0, 0.5], [1.0, 2.0, 0.3], [0.5, 0.3, 1.0]]
BOX_LOWER, BOX_UPPER = [0.0, 0.0, -1.0], [1.0, 1.0, 1.0]


def _metric_projection(rate, gamma, active):
    """The nearest point to v on {r: r[A] = 0} in the norm of Gamma^-1, as a constrained least-squares problem
    solved through its KKT system (numpy): minimise (r - v)^T Gamma^-1 (r - v) with r[A] = 0."""
    g_inv = np.linalg.inv(np.array(gamma))
    n, m = 3, len(active)
    kkt = np.zeros((n + m, n + m))
    kkt[:n, :n] = 2.0 * g_inv
    rhs = np.zeros(n + m)
    rhs[:n] = 2.0 * g_inv @ np.array(rate)
    for row, i in enumerate(active):
        kkt[n + row, i] = kkt[i, n + row] = 1.0
    return np.linalg.solve(kkt, rhs)[:n]


def test_the_projection_removes_the_outward_part_in_gammas_metric():
    """B on its lower bound, the rate pushing out, Gamma non-diagonal: eq. 27's rate (the KKT solution of the
    metric projection, numpy) to 1e-12; its outward component is 0; the step keeps B on its bound exactly and
    moves the others as the projection says.  Plain clipping keeps the box too but moves K and C at other rates
    (measured 0.4 vs 0.9 for K, 0.2 vs 0.45 for C: it is not eq. 27)."""
    theta, rate = [0.0, 0.5, 0.2], [-1.0, 0.4, 0.2]
    projected = est.projected_rate(theta, rate, GAMMA, BOX_LOWER, BOX_UPPER)
    assert np.allclose(projected, _metric_projection(rate, GAMMA, [0]), rtol=0.0, atol=1e-12), projected
    assert projected[0] == 0.0
    clipped = [0.0, rate[1], rate[2]]
    assert abs(projected[1] - clipped[1]) > 0.4 and abs(projected[2] - clipped[2]) > 0.2, (projected, clipped)
    # the same through one rls_update step: B on its upper bound, phi = [1, 0.5, 0], eps = phi^T theta - F = -1,
    # nu = 0, so the unprojected rate -Gamma phi eps / n = Gamma phi = [2.5, 2, 0.65] pushes B out
    theta_up, phi = [1.0, 0.5, 0.2], [1.0, 0.5, 0.0]
    new_theta, _ = est.rls_update(theta_up, GAMMA, phi, 2.25, DT, 0.0, 0.0, CAP, BOX_LOWER, BOX_UPPER)
    expected = _metric_projection(list(np.array(GAMMA) @ np.array(phi)), GAMMA, [0])     # [0, 0.75, 0.025]
    assert new_theta[0] == 1.0
    assert np.allclose(np.subtract(new_theta, theta_up) / DT, expected, rtol=0.0, atol=1e-9), (new_theta, expected)
    assert abs(expected[1] - 2.0) > 1.0                  # clipping would move K at 2 instead of 0.75


def test_removing_one_face_can_activate_another_and_the_projection_takes_both():
    """theta = [0, 1, 0.2] (B on its lower, K on its upper bound), v = [-1, -0.2, 0.1]: at first only B's face
    is active (K's rate points inwards), but removing it turns K's rate outward (-0.2 + 1 * 1 / 2 = 0.3 > 0), so
    both faces are removed: the result is the two-face metric projection (KKT, numpy) to 1e-12, r = [0, 0, 0.34]
    (the one-face projection [0, 0.3, 0.35] would leave K pushing out)."""
    theta, rate = [0.0, 1.0, 0.2], [-1.0, -0.2, 0.1]
    one_face = _metric_projection(rate, GAMMA, [0])
    assert one_face[1] > 0.0                             # K would leave through its upper bound
    projected = est.projected_rate(theta, rate, GAMMA, BOX_LOWER, BOX_UPPER)
    assert np.allclose(projected, _metric_projection(rate, GAMMA, [0, 1]), rtol=0.0, atol=1e-12), projected
    assert projected[0] == 0.0 and projected[1] == 0.0


# --- the filter and the estimator's start ---------------------------------------------------------------------

def test_the_filter_starts_at_the_first_sample_and_follows_h_f():
    """The first sample comes out unchanged (no rise from zero), and a constant input then stays put (to 1e-13).
    A unit force step after the first sample, which the first-order hold sees as a ramp over one step, comes out
    as H_f's exact ramp response y(t) = (S(t) - S(t - dt)) / dt, with S(t) = t - 2 gamma_f + (2 gamma_f + t)
    exp(-t / gamma_f) the integral of the step response (to 1e-12; measured 5e-15), while the regressor's
    constant 1 stays 1."""
    f = est.ContactFilter(GAMMA_F)
    assert f.step(0.3, -0.02, 4.0, DT) == ([0.3, -0.02, 1.0], 4.0)
    for _ in range(20):
        phi, force = f.step(0.3, -0.02, 4.0, DT)
    assert max(abs(a - b) for a, b in zip(phi + [force], [0.3, -0.02, 1.0, 4.0])) < 1e-13

    def integral(t):
        return t - 2.0 * GAMMA_F + (2.0 * GAMMA_F + t) * math.exp(-t / GAMMA_F) if t > 0.0 else 0.0

    g = est.ContactFilter(GAMMA_F)
    g.step(0.0, 0.0, 0.0, DT)
    worst = 0.0
    for k in range(1, 41):
        phi, force = g.step(0.0, 0.0, 1.0, DT)
        t = k * DT
        worst = max(worst, abs(force - (integral(t) - integral(t - DT)) / DT))
        assert phi[2] == 1.0
    assert worst < 1e-12, worst


# --- errors -----------------------------------------------------------------------------------------------------

I3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
GOOD = dict(estimate=[0.5, 0.5, 0.0], covariance=I3, regressor=[0.1, 0.2, 1.0], measured=1.0, dt=DT,
            forgetting=ALPHA, nu=NU, cap=CAP, lower=[0.0, 0.0, -1.0], upper=[1.0, 1.0, 1.0])


@pytest.mark.parametrize("field, value, words", [
    ("estimate", [0.5, 0.5], "estimate: expected 3 numbers"),
    ("regressor", [0.1, float("nan"), 1.0], "regressor[1]: must be finite"),
    ("covariance", [[1.0, 0.0], [0.0, 1.0]], "covariance: expected 3 rows"),
    ("covariance", [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "covariance: not symmetric"),
    ("covariance", [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "covariance[0][0]"),
    ("measured", float("inf"), "measured: must be finite"),
    ("lower", [0.0, 2.0, -1.0], "lower[1] = 2.0 is above upper[1] = 1.0"),
    ("estimate", [1.5, 0.5, 0.0], "estimate[0] = 1.5 is outside"),
    ("dt", 0.0, "dt: the step must be > 0"),
    ("forgetting", -0.1, "forgetting"),
    ("nu", -1.0, "nu"),
    ("cap", 0.0, "cap"),
])
def test_rls_update_names_the_bad_argument(field, value, words):
    arguments = dict(GOOD, **{field: value})
    with pytest.raises(ValueError, match=words.replace("[", r"\[").replace("]", r"\]")):
        est.rls_update(**arguments)


def test_the_estimator_and_the_force_name_their_bad_arguments():
    with pytest.raises(ValueError, match=r"estimator.min\[1\]"):
        est.EnvironmentEstimator(PAPER_INITIAL, [0.0, 200.0, 0.0, 0.0, 0.0, 0.0], PAPER_UPPER, GAMMA0, ALPHA, NU, CAP,
                                 GAMMA_F)
    with pytest.raises(ValueError, match="initial: expected 6 numbers"):
        est.EnvironmentEstimator(PAPER_INITIAL[:4], PAPER_LOWER, PAPER_UPPER, GAMMA0, ALPHA, NU, CAP, GAMMA_F)
    with pytest.raises(ValueError, match="covariance0"):
        est.EnvironmentEstimator(PAPER_INITIAL, PAPER_LOWER, PAPER_UPPER, 0.0, ALPHA, NU, CAP, GAMMA_F)
    with pytest.raises(ValueError, match="above the cap"):
        est.EnvironmentEstimator(PAPER_INITIAL, PAPER_LOWER, PAPER_UPPER, 6000.0, ALPHA, NU, CAP, GAMMA_F)
    with pytest.raises(ValueError, match="time_constant"):
        est.EnvironmentEstimator(PAPER_INITIAL, PAPER_LOWER, PAPER_UPPER, GAMMA0, ALPHA, NU, CAP, 0.0)
    estimator = est.EnvironmentEstimator(PAPER_INITIAL, PAPER_LOWER, PAPER_UPPER, GAMMA0, ALPHA, NU, CAP, GAMMA_F)
    with pytest.raises(ValueError, match=r"force\[1\]: must be finite"):
        estimator.update([0.0, 0.0], [0.0, 0.0], [1.0, float("nan")], DT)
    with pytest.raises(ValueError, match="velocity: expected 2 numbers"):
        est.environment_force(PAPER_INITIAL, [0.0, 0.0], [0.0])
