"""The stand-alone estimation lesson (lab issue 14, scenario kind ``contact_estimation``): one contact moved along a
prescribed motion and identified online by paper 2's estimator (scenarios/contact_estimation*.yaml).

The claims the chapter makes, each a physical outcome of the lab's runs with a band from a measurement (CPython 3.11,
NumPy 2, this machine; the measured value is in each test's docstring), then the record's own consistency against
independent computations, then the file format's refusals and warnings.
"""
import doctest
import importlib
import json
import math

import numpy as np
import pytest

from conftest import claim_runs
from mmlab.control.estimation import environment_force
from mmlab.scenarios.load import ScenarioError
from mmlab.sim import preflight
from mmlab.sim.contact_estimation import make_estimator

RICH, POOR, NOISY = "contact_estimation.yaml", "contact_estimation_poor.yaml", "contact_estimation_noisy.yaml"
B_AND_K = (0, 1, 2, 3)  # B1, B2, K1, K2 in paper 2's order
NAMES = ("B1", "B2", "K1", "K2", "C1", "C2")


def _run(name, overrides=None):
    return claim_runs().run(name, overrides)


# --- the chapter's claims ---------------------------------------------------------------------------------------

def test_claim_a_rich_excitation_brings_every_damping_and_stiffness_within_5_percent_by_5_s():
    """Measured on contact_estimation.yaml: B1, B2, K1, K2 stay within 5 % of the truth from 2.03, 1.72, 3.41 and
    3.93 s; at 15 s they are 0.11 %, 0.13 %, 0.67 % and 0.70 % off.  Bands: 5 s and 1 %.  C1, C2, pinned at 0 by
    their bounds, are exactly 0 throughout."""
    trace = _run(RICH)
    m = trace.metrics
    assert m["status"] == "ok" and not trace.status["diverged"]
    for k in B_AND_K:
        assert m["estimate_settle_time"][k] is not None and m["estimate_settle_time"][k] <= 5.0, (NAMES[k], m)
        assert m["estimate_error_final"][k] <= 0.01 * abs(m["estimate_true"][k]), (NAMES[k], m)
    assert np.all(trace.series["estimate"][:, 4:] == 0.0)


def test_claim_a_poor_excitation_leaves_the_less_excited_axis_far_off_while_the_rich_axis_converges():
    """contact_estimation_poor.yaml: axis 1 moves along one 1 cm sine until 5 s, axis 2 as in the rich run.  Measured:
    B1 and K1 never settle (35 % and 50 % off at the end: 17.6 N s/m and 24.9 N/m; the rich run has them within
    5 % from 2.03 and 3.41 s); K1, whose regressor (the 1 cm displacement) is the smaller, ends the further off;
    axis 2 settles as in the rich run (B2 at 1.76 s against 1.72 s, K2 at 3.96 s against 3.93 s; the poor run's
    20 ms step).  Bands: B1 > 25 % off, K1 > 40 % and further than B1, axis 2 within 0.2 s of the rich run."""
    poor, rich = _run(POOR).metrics, _run(RICH).metrics
    assert poor["estimate_settle_time"][0] is None and poor["estimate_settle_time"][2] is None
    assert rich["estimate_settle_time"][0] is not None and rich["estimate_settle_time"][2] is not None
    error = [poor["estimate_error_final"][k] / abs(poor["estimate_true"][k]) for k in range(4)]
    assert error[0] > 0.25 and error[2] > 0.40 and error[2] > error[0], error
    for k in (1, 3):
        assert abs(poor["estimate_settle_time"][k] - rich["estimate_settle_time"][k]) < 0.2, (NAMES[k], poor, rich)


def test_claim_the_estimate_stays_in_its_box_at_every_sample_even_when_the_truth_lies_outside():
    """Every sample of the three files' runs lies in the box (K1 starts on its upper bound, 80 N/m).  With the true
    B2 = -50 N s/m below its bound -40, the preflight says so, and the B2 estimate reaches -40 (measured: first at
    0.73 s), sits exactly on it for 95 % of the samples (it leaves it inwards where the data point inwards: 1.04 s)
    and ends there, never below.  Bands: on the bound before 1 s, for more than 90 % of the run, at the end."""
    for name in (RICH, POOR, NOISY):
        trace = _run(name)
        assert trace.metrics["estimate_box_excursion_max"] == 0.0, name
        lower, upper = np.array(trace.details["lower"]), np.array(trace.details["upper"])
        assert np.all(trace.series["estimate"] >= lower) and np.all(trace.series["estimate"] <= upper), name
    outside = {"environment.damping": [50.0, -50.0]}
    warnings = [w.format() for w in preflight(claim_runs().scenario(RICH, outside))]
    assert any(w.startswith("environment.damping:") and "B2 = -50" in w and "[-40, 100]" in w for w in warnings)
    trace = _run(RICH, outside)
    b2 = trace.series["estimate"][:, 1]
    assert b2.min() == -40.0 and b2[-1] == -40.0 and trace.metrics["estimate_box_excursion_max"] == 0.0
    on_bound = b2 == -40.0
    assert trace.series["t"][np.nonzero(on_bound)[0][0]] < 1.0 and on_bound.mean() > 0.9, on_bound.mean()


def test_claim_with_nothing_to_learn_forgetting_winds_the_covariance_up_to_the_cap_and_no_further():
    """contact_estimation_poor.yaml, axis 1: lambda_max(Gamma_1) is 909 when the motion stops at 5 s and at most 1028
    before; from then on it grows as e^(alpha t) (measured log slope 0.01998 1/s over 30-90 s, alpha = 0.02), passes
    the cap zeta_M = 5000 at 90.88 s (by 1.98, one step's growth being cap alpha dt = 2.0) and stays at 5001.98 to
    the end.  Bands: the slope within 1 % of alpha, the cap passed after the motion stops, never by more than one
    step's growth, and frozen after (paper 2's guard)."""
    trace = _run(POOR)
    s, d = trace.series, trace.details
    t, lam = s["t"], s["lambda_max"][:, 0]
    est = claim_runs().scenario(POOR).values["estimator"]
    dt = t[1] - t[0]
    a, b = np.searchsorted(t, 30.0), np.searchsorted(t, 90.0)
    slope = (math.log(lam[b]) - math.log(lam[a])) / (t[b] - t[a])
    assert abs(slope - est["forgetting"]) < 0.01 * est["forgetting"], slope
    passed = trace.metrics["covariance_cap_time"][0]
    assert passed is not None and passed > d["stop_time"]
    assert lam[t <= d["stop_time"]].max() < d["cap"]
    assert lam.max() <= d["cap"] * (1.0 + est["forgetting"] * dt) * (1.0 + 1e-12), lam.max()
    after = lam[t >= passed]
    assert np.all(after == after[0]) and after[0] > d["cap"]


def test_claim_forgetting_trades_convergence_for_noise():
    """contact_estimation_noisy.yaml (2 N of sensor noise), noise seeds 1 to 5, alpha = 0.02 1/s (paper 2) and 1 1/s.
    Measured, the mean over the seeds of the final error of B1, B2, K1, K2: 0.231, 0.071, 0.621, 0.482 at alpha 0.02;
    0.479, 0.400, 1.001, 0.986 at alpha 1 (2.1, 5.6, 1.6, 2.0 times).  Band: at least 1.3 times for each.  The other
    side, without noise (contact_estimation.yaml): K1 is still 0.336 N/m off at 15 s with alpha 0.02, and within
    1e-3 N/m with alpha 1 (measured 1e-6)."""
    mean = {}
    for alpha in (0.02, 1.0):
        errors = [_run(NOISY, {"estimator.forgetting": alpha, "sensor.seed": seed}).metrics["estimate_error_final"]
                  for seed in range(1, 6)]
        mean[alpha] = np.mean(np.array(errors)[:, :4], axis=0)
    ratio = mean[1.0] / mean[0.02]
    assert np.all(ratio >= 1.3), (mean, ratio)
    slow = _run(RICH).metrics["estimate_error_final"][2]
    fast = _run(RICH, {"estimator.forgetting": 1.0}).metrics["estimate_error_final"][2]
    assert slow > 0.2 and fast < 1e-3, (slow, fast)


# --- the record against independent computations ----------------------------------------------------------------

def test_the_record_is_the_motion_the_environment_and_the_filtered_law_it_says():
    """On the rich run: the velocity is the position's derivative (central differences agree to within their own
    error, a w^3 dt^2 / 6 summed over the sines: 3.14e-5 m/s, measured 3.138e-5); the force is
    :func:`environment_force` of the recorded motion (noise 0); the filtered force is the true environment applied
    to the filtered regressor (H_f is linear; measured 7e-15 N); the recorded estimate at t_k is the
    EnvironmentEstimator's after the samples before t_k; the prediction error falls from 3.7 and 3.5 N RMS in the
    first 2 s to 0.038 and 0.013 N after 10 s (band 0.1 N, a thirtieth of the start's)."""
    trace = _run(RICH)
    s = trace.series
    values = claim_runs().scenario(RICH).values
    t, x, v = s["t"], s["position"], s["velocity"]
    dt = t[1] - t[0]
    for j, axis in enumerate(("axis_1", "axis_2")):
        motion = values["excitation"][axis]
        size = sum(motion[a] * (2.0 * math.pi * motion[f]) ** 3
                   for a, f in (("amplitude", "frequency"), ("amplitude2", "frequency2")))
        error = np.abs((x[2:, j] - x[:-2, j]) / (2.0 * dt) - v[1:-1, j]).max()
        bound = size * dt ** 2 / 6.0
        assert error <= 1.01 * bound, (axis, error, bound)
    true = trace.details["true"]
    expected = np.array([environment_force(true, x[k], v[k]) for k in range(len(t))])
    assert np.array_equal(expected, s["force"]) and np.array_equal(s["force"], s["force_true"])
    model = np.stack([true[j] * s["filtered_velocity"][:, j] + true[2 + j] * s["filtered_position"][:, j]
                      + true[4 + j] for j in range(2)], axis=1)
    assert np.abs(model - s["filtered_force"]).max() < 1e-9
    estimator = make_estimator(values)
    for k in range(len(t)):
        assert estimator.estimate == s["estimate"][k].tolist(), k
        if k + 1 < len(t):
            estimator.update(x[k], v[k], s["force"][k], dt)
    eps = s["prediction_error"]
    early, late = np.sqrt(np.mean(eps[t < 2.0] ** 2, axis=0)), np.sqrt(np.mean(eps[t >= 10.0] ** 2, axis=0))
    assert np.all(late < 0.1) and np.all(late < early / 30.0), (early, late)


def test_the_noise_is_the_sensors_stated_size_and_its_seed_makes_it_again():
    """The noisy run's measured force minus the true one: standard deviation 1.964 and 1.996 N for the stated 2 N
    (3001 samples per axis: a sample deviation within 5 %), mean within 0.1 N of 0; the same seed gives the same
    record, another seed another; a noise level scales the same draws."""
    s = _run(NOISY).series
    noise = s["force"] - s["force_true"]
    assert np.all(np.abs(noise.std(axis=0) - 2.0) < 0.1) and np.all(np.abs(noise.mean(axis=0)) < 0.1)
    again = claim_runs().scenario(NOISY)
    from mmlab.sim import run
    assert np.array_equal(run(again).series["force"], s["force"])
    other = _run(NOISY, {"sensor.seed": 2}).series
    assert not np.array_equal(other["force"], s["force"])
    half = _run(NOISY, {"sensor.noise": 1.0}).series
    assert np.allclose(half["force"] - half["force_true"], 0.5 * noise, rtol=0.0, atol=1e-12)


# --- the format: refusals, warnings, the payload ----------------------------------------------------------------

@pytest.mark.parametrize("overrides, paths, words", [
    ({"estimator.min": [0.0, -40.0, 0.0, 0.0, 0.0, 1.0]}, {"estimator.min", "estimator.max"}, ("reversed", "C2")),
    ({"estimator.initial": [80.0, 0.0, 90.0, 3.0, 0.0, 0.0]}, {"estimator.initial", "estimator.min", "estimator.max"},
     ("K1 (90 not in [0, 80])",)),
    ({"estimator.initial": [80.0, 0.0, 80.0]}, {"estimator.initial"}, ("6 numbers",)),
    ({"simulation.dt": 0.0005, "simulation.duration": 600.0}, {"simulation.dt", "simulation.duration"},
     ("1200000 samples", "at most 200000")),
    ({"environment.damping": [50.0]}, {"environment.damping"}, ("2 numbers",)),
    ({"excitation.axis_1.frequency": -1.0}, {"excitation.axis_1.frequency"}, (">= 0",)),
    ({"sensor.seed": 1.5}, {"sensor.seed"}, ("whole number",)),
    ({"estimator.cap": 0.0}, {"estimator.cap"}, ("> 0",)),
])
def test_a_bad_contact_scenario_is_refused_naming_every_field_involved(overrides, paths, words):
    with pytest.raises(ScenarioError) as caught:
        claim_runs().scenario(RICH, overrides)
    problems = caught.value.problems
    assert {p.path for p in problems} == paths, [p.format() for p in problems]
    for problem in problems:
        assert all(word in problem.format() for word in words), problem.format()


@pytest.mark.parametrize("overrides, path, words", [
    ({"environment.offset": [2.0, 0.0]}, "environment.offset", ("C1 = 2", "at best sit on the bound")),
    ({"estimator.covariance0": 5000.0}, "estimator.covariance0", ("cap", "stops changing at once")),
    ({"estimator.nu": 0.005}, "estimator.nu", ("dt = 0.005", "positive definite")),
])
def test_a_scenario_that_breaks_the_estimators_assumptions_runs_with_a_warning_that_says_why(overrides, path, words):
    warnings = [w for w in preflight(claim_runs().scenario(RICH, overrides)) if w.path == path]
    assert warnings and all(word in warnings[0].format() for word in words), [w.format() for w in warnings]
    assert not preflight(claim_runs().scenario(RICH))


@pytest.mark.parametrize("failure", ["nan", "singular"])
def test_an_estimator_that_breaks_down_stops_the_run_cleanly_at_that_sample(monkeypatch, failure):
    """A covariance whose Euler step lost positive definiteness (dt >= nu, which the preflight warns of) ends either
    non-finite or singular in the projection (a ZeroDivisionError there; measured with nu = 0 and Gamma(0) = 1e6 I
    at 0.02 s, though whether it does depends on rounding).  Both are forced here at the 201st step (t = 1 s): the
    run stops there as diverged and says why, its record ends at the last good sample, its payload is strict JSON."""
    from mmlab.control import estimation
    from mmlab.worker import widget_payload
    original = estimation.EnvironmentEstimator.update
    calls = []

    def update(self, *args):
        calls.append(1)
        out = original(self, *args)
        if len(calls) == 201:
            if failure == "singular":
                raise ZeroDivisionError("float division by zero")
            self.lambda_max[0] = float("nan")
        return out

    monkeypatch.setattr(estimation.EnvironmentEstimator, "update", update)
    payload = widget_payload(claim_runs().scenario(RICH))
    assert payload["status"]["diverged"] and payload["status"]["diverged_at"] == pytest.approx(1.005)
    assert "singular or non-finite at t = 1.005 s" in payload["status"]["reason"]
    assert payload["metrics"]["status"] == "diverged" and payload["series"]["t"][-1] == 1.0
    json.dumps(payload, allow_nan=False)


def test_the_payload_draws_each_estimate_against_its_truth_and_thins_a_long_run():
    """The views the chapter names, each curve's series present and as long as time; the poor run's 6001 samples
    thinned to 3001 with its last sample (120 s) kept, its metrics the whole record's."""
    from mmlab.worker import handle_request
    from mmlab.scenarios.load import read_yaml
    from conftest import SCENARIOS
    request = {"scenario": read_yaml(SCENARIOS / POOR), "source": POOR,
               "controls": ["estimator.forgetting", "excitation.axis_1.amplitude", "environment.damping"],
               "views": ["damping", "stiffness", "constant", "covariance", "excitation", "velocity",
                         "prediction_error", "force", "metrics"]}
    response = json.loads(handle_request(json.dumps(request)))
    assert response["ok"], response
    payload = response["payload"]
    series = payload["series"]
    assert len(series["t"]) == 3001 and series["t"][-1] == 120.0
    for name in request["views"]:
        view = payload["views"][name]
        for line in view.get("series", []):
            assert len(series[line["key"]]) == len(series["t"]), (name, line["key"])
    assert payload["views"]["covariance"]["log"] and "stops at 5 s" in payload["views"]["covariance"]["caption"]
    assert series["B1_true"][0] == 50.0 and series["B2_true"][-1] == -30.0
    assert payload["metrics"]["covariance_cap_time"][0] == _run(POOR).metrics["covariance_cap_time"][0]
    assert [c["path"] for c in payload["controls"]] == request["controls"]
    items = {item["key"]: item for item in payload["views"]["metrics"]["items"]}
    assert items["K1_settle"]["value"] is None and items["box_excursion"]["value"] == 0.0


def test_a_run_reports_its_progress_as_it_goes():
    """The page's progress bar: about a hundred increasing fractions, the last 1.0 (measured: 101 calls)."""
    from mmlab.sim import run
    seen = []
    run(claim_runs().scenario(POOR), progress=seen.append)
    assert 90 <= len(seen) <= 110 and seen[0] == 0.0 and seen[-1] == 1.0
    assert all(b > a for a, b in zip(seen, seen[1:]))


@pytest.mark.parametrize("name", ["mmlab.sim.contact_estimation", "mmlab.viz.contact_estimation"])
def test_the_kinds_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0, result
