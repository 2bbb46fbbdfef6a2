"""A ``contact_estimation`` run: one contact moved along a prescribed motion, identified online by paper 2's
environment estimator (lab issue 14).

Each sample (period dt), per axis j:

1. the prescribed motion (:func:`motion`, analytic: the displacement x_j from the rest point and its velocity);
2. the measured force: the true environment's ``B_j x_j' + K_j x_j + C_j`` plus the sensor's Gaussian noise
   (``sensor.noise``, one draw per axis and sample from ``random.Random(sensor.seed)``: the same in every runtime);
3. the record: the estimate theta_e_hat(t), each axis's lambda_max(Gamma(t)), the filtered regressor and force and
   the prediction error eps_j = phi_f^T theta_hat_j - F_f,j (the law's own eps, at the estimate before this
   sample's step);
4. one step of :class:`mmlab.control.estimation.EnvironmentEstimator` (the estimator the teleoperation loop uses).

The estimator filters its samples itself and does not hand its filtered signals out; the record's come from a
second pair of :class:`mmlab.control.estimation.ContactFilter` fed the same samples (the same filter on the same
input: the same output, so eps is the law's).  Plain floats in the loop (the page re-runs it in Pyodide).

The run stops (status ``diverged``) if the estimator's covariance goes singular or non-finite (its Euler step keeps it
positive definite only for dt < nu: nu = 0 with a large cap; the preflight warns); the trace keeps the samples
before it.  The file format
is :mod:`mmlab.scenarios.contact_estimation`, the page :mod:`mmlab.viz.contact_estimation`.
"""
from __future__ import annotations

import math
import random
from array import array

import numpy as np

from ..control.estimation import ContactFilter, EnvironmentEstimator
from ..scenarios.contact_estimation import AXES, PARAMETERS, true_parameters
from ..scenarios.fields import Problem
from .trace import OK, Trace

REPORTS_PROGRESS = True
PROGRESS_CALLS = 100
SETTLE_FRACTION = 0.05  # an estimate has converged once it stays within 5 % of the true value ...
SETTLE_FLOOR = 1.0  # ... or within 5 % of 1 unit (N s/m, N/m, N) for a true value smaller than 1 in size

# one recorded sample: (name, width); a name of width 2 holds axis 1 then axis 2
LAYOUT = (("t", 1), ("position", 2), ("velocity", 2), ("force", 2), ("force_true", 2), ("estimate", 6),
          ("lambda_max", 2), ("prediction_error", 2), ("filtered_velocity", 2), ("filtered_position", 2),
          ("filtered_force", 2))


def motion(axis, stop_time, t):
    """(displacement [m], velocity [m/s]) of one axis at time ``t`` [s]: ``offset + amplitude sin(2 pi frequency t)
    + amplitude2 sin(2 pi frequency2 t)`` until ``stop_time``, from then on the position reached, at rest.

    ``axis`` is one ``excitation.axis_j`` section (amplitude, frequency, amplitude2, frequency2, offset).

        >>> axis = {"amplitude": 0.1, "frequency": 0.25, "amplitude2": 0.0, "frequency2": 0.0, "offset": 0.02}
        >>> [round(v, 6) for v in motion(axis, 5.0, 1.0)]      # a quarter period: the top of the sine, at rest
        [0.12, 0.0]
        >>> [round(v, 6) for v in motion(axis, 5.0, 0.0)]      # the start: through the offset at 2 pi f a
        [0.02, 0.15708]
        >>> motion(axis, 1.0, 7.0) == motion(axis, 1.0, 1.0)   # stopped at 1 s: held there
        True
    """
    held = t >= stop_time
    tau = stop_time if held else t
    w1, w2 = 2.0 * math.pi * axis["frequency"], 2.0 * math.pi * axis["frequency2"]
    a1, a2 = axis["amplitude"], axis["amplitude2"]
    position = axis["offset"] + a1 * math.sin(w1 * tau) + a2 * math.sin(w2 * tau)
    velocity = 0.0 if held else a1 * w1 * math.cos(w1 * tau) + a2 * w2 * math.cos(w2 * tau)
    return position, velocity


def make_estimator(values):
    """The scenario's :class:`mmlab.control.estimation.EnvironmentEstimator`."""
    est = values["estimator"]
    return EnvironmentEstimator(est["initial"], est["min"], est["max"], est["covariance0"], est["forgetting"],
                                est["nu"], est["cap"], est["filter_time_constant"])


def simulate(values, progress=None):
    """Run the scenario's loop: (dict of arrays by :data:`LAYOUT`'s names, reason or None, stop time or None)."""
    true = [float(v) for v in true_parameters(values)]
    b1, b2, k1, k2, c1, c2 = true
    estimator = make_estimator(values)
    gamma_f = values["estimator"]["filter_time_constant"]
    filters = (ContactFilter(gamma_f), ContactFilter(gamma_f))
    noise = float(values["sensor"]["noise"])
    gauss = random.Random(int(values["sensor"]["seed"])).gauss
    axes = [values["excitation"][name] for name in AXES]
    stop_time = float(values["excitation"]["stop_time"])
    sim = values["simulation"]
    dt = float(sim["dt"])
    steps = int(round(sim["duration"] / dt))
    every = max(1, steps // PROGRESS_CALLS)
    rows = array("d")
    extend = rows.extend
    reason = stop = None
    isfinite = math.isfinite
    for k in range(steps + 1):
        t = k * dt
        x1, v1 = motion(axes[0], stop_time, t)
        x2, v2 = motion(axes[1], stop_time, t)
        true1 = b1 * v1 + k1 * x1 + c1
        true2 = b2 * v2 + k2 * x2 + c2
        f1 = true1 + noise * gauss(0.0, 1.0)  # always drawn: a noise level scales the same noise
        f2 = true2 + noise * gauss(0.0, 1.0)
        phi1, ff1 = filters[0].step(v1, x1, f1, dt)
        phi2, ff2 = filters[1].step(v2, x2, f2, dt)
        theta = estimator.estimate
        eps1 = phi1[0] * theta[0] + phi1[1] * theta[2] + phi1[2] * theta[4] - ff1
        eps2 = phi2[0] * theta[1] + phi2[1] * theta[3] + phi2[2] * theta[5] - ff2
        extend((t, x1, x2, v1, v2, f1, f2, true1, true2))
        extend(theta)
        extend(estimator.lambda_max)
        extend((eps1, eps2, phi1[0], phi2[0], phi1[1], phi2[1], ff1, ff2))
        if k == steps:
            break
        try:
            estimator.update((x1, x2), (v1, v2), (f1, f2), dt)
            broken = not isfinite(sum(estimator.estimate) + sum(estimator.lambda_max))
        except (ValueError, ZeroDivisionError, OverflowError):  # an indefinite covariance in the projection, or an overflow
            broken = True
        if broken:
            reason = ("the estimator's covariance became singular or non-finite at t = {:.3f} s (its Euler step "
                      "lost positive definiteness: raise nu above dt or lower dt)").format(t + dt)
            stop = t + dt
            break
        if progress is not None and k % every == 0:
            progress(k / float(steps))
    width = sum(w for _, w in LAYOUT)
    table = np.frombuffer(rows, dtype=float).reshape(-1, width)
    out, at = {}, 0
    for name, w in LAYOUT:
        out[name] = table[:, at].copy() if w == 1 else table[:, at:at + w].copy()
        at += w
    return out, reason, stop


def settle_times(t, estimate, true):
    """For each parameter, the first time after which its estimate stays within 5 % of the true value (within
    0.05 max(|true|, 1 unit)) to the end of the record, or None if it is outside at the end.

        >>> t = np.array([0.0, 1.0, 2.0, 3.0])
        >>> settle_times(t, np.array([[80.0], [49.0], [53.0], [50.5]]), [50.0])
        [3.0]
        >>> settle_times(t, np.array([[50.0], [50.0], [50.0], [60.0]]), [50.0])
        [None]
    """
    out = []
    for k, value in enumerate(true):
        band = SETTLE_FRACTION * max(abs(value), SETTLE_FLOOR)
        outside = np.nonzero(np.abs(estimate[:, k] - value) > band)[0]
        if len(outside) == 0:
            out.append(float(t[0]))
        elif outside[-1] == len(t) - 1:
            out.append(None)
        else:
            out.append(float(t[outside[-1] + 1]))
    return out


def box_excursion(estimate, lower, upper):
    """The largest distance of any recorded estimate outside its box [lower, upper] (0 when it never leaves)."""
    below = np.asarray(lower, dtype=float) - estimate
    above = estimate - np.asarray(upper, dtype=float)
    return float(max(0.0, below.max(), above.max()))


def first_above(t, values, level):
    """The first time ``values`` (T,) is above ``level``, or None."""
    above = np.nonzero(values > level)[0]
    return float(t[above[0]]) if len(above) else None


def contact_metrics(rec, values, reason):
    """The run's measures (parameters in paper order, axes 1 then 2): the final estimate and its error, the settle
    times, the box excursion, lambda_max at the end, at its peak and when it first passes the cap, the RMS
    prediction error."""
    t, estimate, lam = rec["t"], rec["estimate"], rec["lambda_max"]
    true = true_parameters(values)
    est = values["estimator"]
    final = estimate[-1]
    return {
        "status": "diverged" if reason else "ok",
        "duration": float(t[-1]),
        "parameters": list(PARAMETERS),
        "estimate_true": [float(v) for v in true],
        "estimate_final": [float(v) for v in final],
        "estimate_error_final": [float(abs(final[k] - true[k])) for k in range(6)],
        "estimate_settle_time": settle_times(t, estimate, true),
        "estimate_box_excursion_max": box_excursion(estimate, est["min"], est["max"]),
        "covariance_lambda_max_final": [float(v) for v in lam[-1]],
        "covariance_lambda_max_peak": [float(v) for v in lam.max(axis=0)],
        "covariance_cap_time": [first_above(t, lam[:, j], est["cap"]) for j in range(2)],
        "prediction_error_rms": [float(np.sqrt(np.mean(rec["prediction_error"][:, j] ** 2))) for j in range(2)],
    }


def _columns():
    axes = ("1", "2")
    return {
        "position": [("x_1", "m"), ("x_2", "m")],
        "velocity": [("v_1", "m/s"), ("v_2", "m/s")],
        "force": [("F_1", "N"), ("F_2", "N")],
        "force_true": [("F_true_1", "N"), ("F_true_2", "N")],
        "estimate": [(name + "_hat", unit) for name, unit in zip(PARAMETERS, ("N s/m", "N s/m", "N/m", "N/m", "N",
                                                                              "N"))],
        "lambda_max": [("lambda_max_" + j, "") for j in axes],
        "prediction_error": [("eps_" + j, "N") for j in axes],
        "filtered_velocity": [("v_f_" + j, "m/s") for j in axes],
        "filtered_position": [("x_f_" + j, "m") for j in axes],
        "filtered_force": [("F_f_" + j, "N") for j in axes],
    }


def run(scenario, progress=None):
    """Simulate a contact_estimation scenario: a Trace (series :data:`LAYOUT`, metrics :func:`contact_metrics`)."""
    values = scenario.values
    recorded, reason, stop = simulate(values, progress)
    status = dict(OK) if reason is None else {"diverged": True, "diverged_at": stop, "reason": reason}
    metrics = contact_metrics(recorded, values, reason)
    if progress is not None:
        progress(1.0)
    est = values["estimator"]
    details = {"true": [float(v) for v in true_parameters(values)], "lower": list(est["min"]),
               "upper": list(est["max"]), "cap": est["cap"], "stop_time": values["excitation"]["stop_time"]}
    return Trace("contact_estimation", recorded, metrics, status, _columns(), warnings=preflight(scenario),
                 details=details)


def preflight(scenario):
    """Warnings (not refusals): a true parameter the estimator's box excludes (its estimate can at best sit on the
    bound); a covariance that starts at the cap (it freezes within the first step); a step that can make the
    covariance's Euler update lose positive definiteness (dt >= nu)."""
    values = scenario.values
    est, sim = values["estimator"], values["simulation"]
    true = true_parameters(values)
    out = []
    fields = ("damping", "damping", "stiffness", "stiffness", "offset", "offset")
    for k, name in enumerate(PARAMETERS):
        if not est["min"][k] <= true[k] <= est["max"][k]:
            out.append(Problem("environment." + fields[k], values["environment"][fields[k]], (
                "the true {} = {:g} is outside the estimator's box [{:g}, {:g}] (estimator.min, estimator.max): its "
                "estimate can at best sit on the bound").format(name, true[k], est["min"][k], est["max"][k])))
    if est["covariance0"] * (1.0 + est["forgetting"] * sim["dt"]) > est["cap"]:
        out.append(Problem("estimator.covariance0", est["covariance0"], (
            "Gamma(0) = {:g} I is at or near the cap zeta_M = {:g} (estimator.cap): one step's forgetting takes its "
            "largest eigenvalue past the cap and Gamma stops changing at once, leaving a fixed-gain gradient "
            "law").format(est["covariance0"], est["cap"])))
    if sim["dt"] >= est["nu"]:
        out.append(Problem("estimator.nu", est["nu"], (
            "the sample period dt = {:g} s is not below nu = {:g}: the covariance's Euler step keeps Gamma positive "
            "definite only for dt < nu, so here it can lose it (an indefinite Gamma jumps past the cap, which freezes "
            "it, or the run stops)").format(
                sim["dt"], est["nu"])))
    return out
