"""Paper 2's claims about its whole system (one master, three slaves, delayed channels), as the lab reproduces them
with its own parameters (scenarios/teleoperation*.yaml; the decisions: sources.html#teleoperation).

Figures measured on the development container, scenarios/teleoperation.yaml (prediction, T = 0.5 s, 15 s, lab
engine, 5 ms step):
- the master's peak tracking error 1.2e-4 m, RMS 1.8e-5 m (paper 2: about 1e-5 m in its Fig. 4);
- the payload's peak tracking error 2.1e-4 m (paper 2: about 1e-3 m, its Fig. 7);
- the estimates stay in their box; at 15 s B_2 = 29.86 (30), K_2 = 9.96 (10), B_1 = 55.3 (50), K_1 = 70.9 (50): axis 1,
  the less excited (the operator's force on it is half, the environment four times stiffer), the slowest;
- the prediction leads the measured force by 0.51 s (axis 1) and 0.505 s (axis 2) at T = 0.5 s; 0.01 and 0.005 s at
  T = 0; 1.01 and 1.005 s at T = 1 s (the extra 5 to 10 ms: the reference filter's lag 2 tau_r and one step);
- the payload moves by 1e-18 m before T;
- force reflection: bounded at T = 0; from T = 0.05 s the master diverges; the felt-force error over the first second
  0.093 N at T = 0, 0.75 N at 0.05 s, 2.45 N at 0.1 s, 2.64 N at 0.2 s.
"""
import os

import numpy as np
import pytest

from conftest import claim_runs
from mmlab.control import estimation
from mmlab.scenarios.load import load_file
from mmlab.sim import teleoperation as sim

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
NO_COMPARE = {"simulation.compare_engine": "none"}


def _run(name="teleoperation.yaml", **changes):
    overrides = dict(NO_COMPARE)
    overrides.update({key.replace("__", "."): value for key, value in changes.items()})
    return claim_runs().run(name, overrides)


def _window_felt_error(trace, until):
    """The felt-force error (sim.teleoperation.felt_force_error's measure) over t < until."""
    s = {key: np.asarray(value)[np.asarray(trace.series["t"]) < until] for key, value in trace.series.items()
         if key in ("t", "master_position", "master_velocity", "feedback_force")}
    scenario = claim_runs().scenario("teleoperation_reflection.yaml", NO_COMPARE)
    return sim.felt_force_error(s, scenario.values)


def test_the_master_tracks_its_target_closely():
    """Paper 2's Fig. 4: the master follows the target model's trajectory with an error of about 1e-5 m.  Measured:
    peak 1.2e-4 m, RMS 1.8e-5 m; the bounds are about 2.5 times those."""
    m = _run().metrics
    assert m["status"] == "ok"
    assert m["master_error_max"] < 3e-4, m["master_error_max"]
    assert m["master_error_rms"] < 5e-5, m["master_error_rms"]


def test_the_payload_follows_the_delayed_master_and_holds_still_before_the_first_packet():
    m = _run().metrics
    assert m["object_error_max"] < 1e-3, m["object_error_max"]     # measured 2.1e-4 m; paper 2: about 1e-3 m
    assert m["object_still_before_delay"] < 1e-12                   # measured 1e-18 m
    assert m["target_excursion"] > 0.02                              # the operator did move the master (5.5 cm)


def test_the_estimates_stay_in_their_bounds_and_approach_the_truth_the_least_excited_the_slowest():
    trace = _run()
    est = trace.series["environment_estimate"]
    truth = np.array(sim.true_parameters(claim_runs().scenario("teleoperation.yaml", NO_COMPARE).values))
    m = trace.metrics
    assert m["estimate_outside_bounds"] == 0.0
    start_error, end_error = np.abs(est[0] - truth), np.abs(est[-1] - truth)
    for k in range(4):                                              # B1, B2, K1, K2 (the C's are pinned at 0)
        assert end_error[k] < 0.7 * start_error[k], (k, est[0, k], est[-1, k], truth[k])
    assert m["B2_settled_at"] is not None and m["B2_settled_at"] < 3.0   # measured 1.09 s
    assert m["K2_settled_at"] is not None and m["K2_settled_at"] < 3.0   # measured 1.71 s
    relative = end_error[:4] / np.abs(truth[:4])
    assert np.argmax(relative) in (0, 2) and relative[2] > 3 * max(relative[1], relative[3])  # axis 1 lags
    assert np.all(est[:, 4:] == 0.0)                                 # C_e pinned by its bounds [0, 0]


@pytest.mark.parametrize("delay", [0.0, 0.5, 1.0])
def test_the_prediction_leads_the_measured_force_by_the_delay_and_everything_stays_bounded(delay):
    """Remark 2 of paper 2: F_e_hat(t) is about F_e(t + T).  Measured leads: T + 0.005 to 0.01 s on both axes."""
    m = _run(channel__delay=delay).metrics
    assert m["status"] == "ok", m
    for axis in (1, 2):
        assert abs(m["prediction_lead_{}".format(axis)] - delay) <= 0.02, (axis, m["prediction_lead_{}".format(axis)])
    assert m["master_error_max"] < 3e-4 and m["object_error_max"] < 1.5e-3


def test_delayed_force_reflection_degrades_as_the_delay_grows_while_prediction_stays_bounded():
    """The reflected damping k_f k_m B_1 = 50 N s/m acts on the 2 kg target a round trip 2T late: stable only while
    b 2T / m < pi / 2, i.e. 2T < 63 ms.  Measured: bounded at T = 0, the master loses its target from T = 0.05 s; the
    felt-force error over the first second grows 0.093, 0.75, 2.45, 2.64 N for T = 0, 0.05, 0.1, 0.2 s."""
    errors = []
    for delay in (0.0, 0.05, 0.1, 0.2):
        trace = _run("teleoperation_reflection.yaml", channel__delay=delay)
        errors.append(_window_felt_error(trace, 1.0))
        if delay == 0.0:
            assert trace.status["diverged"] is False, trace.status
        else:
            assert trace.status["diverged"] and "master" in trace.status["reason"], trace.status
    assert all(b > a for a, b in zip(errors, errors[1:])), errors      # grows with T
    assert errors[1] > 5.0 * errors[0], errors                         # and is bounded only without delay
    for delay in (0.5, 1.0):
        assert _run("teleoperation_reflection.yaml", channel__delay=delay).status["diverged"]
        assert _run(channel__delay=delay).status["diverged"] is False


def test_the_active_environment_diverges_as_the_runs_outcome_with_its_reason():
    """Paper 2's printed B_e(2) = -30: the master's target inherits the negative damping (roots +14.7 and +0.34 1/s
    with the converged estimate) and runs away, whatever the delay; reported, not raised."""
    scenario = claim_runs().scenario("teleoperation_active.yaml", NO_COMPARE)
    warnings = sim.preflight(scenario)
    assert any(w.path == "environment.damping" and "active" in w.message for w in warnings)
    for delay in (0.0, 0.5):
        trace = _run("teleoperation_active.yaml", channel__delay=delay)
        assert trace.status["diverged"] and "target" in trace.status["reason"], trace.status
        assert trace.series["environment_estimate"][-1, 1] < -15.0   # the estimate found the negative damping
        assert all(np.all(np.isfinite(np.asarray(v, dtype=float))) for v in trace.series.values())


def test_the_online_estimate_against_the_bounded_batch_fit_of_the_whole_record():
    """scipy's lsq_linear (bounded least squares) on the run's whole record, filtered by the estimator's own H_f:
    the batch fit finds the true environment on both axes (the record is informative enough); the online estimate,
    which forgets (alpha) and adapts at a finite rate, agrees with it on axis 2 and still lags on axis 1.  Measured:
    batch within 0.05 % of the truth; online axis 2 within 0.5 % of the batch, axis 1 B 11 % and K 42 % off."""
    if os.environ.get("CI"):
        import scipy.optimize as optimize
    else:
        optimize = pytest.importorskip("scipy.optimize")
    trace = _run()
    values = claim_runs().scenario("teleoperation.yaml", NO_COMPARE).values
    est = values["estimator"]
    truth = sim.true_parameters(values)
    s = trace.series
    dt = float(s["t"][1] - s["t"][0])
    p0 = s["payload"][0, :2]
    online = s["environment_estimate"][-1]
    for axis in range(2):
        filt = estimation.ContactFilter(est["filter_time_constant"])
        rows, forces = [], []
        for pose, velocity, force in zip(s["payload"], s["payload_velocity"], s["environment_force"]):
            phi, measured = filt.step(velocity[axis], pose[axis] - p0[axis], force[axis], dt)
            rows.append(phi)
            forces.append(measured)
        index = [axis, 2 + axis, 4 + axis]
        lower = np.array(est["min"])[index]
        upper = np.array(est["max"])[index]
        upper = np.where(upper > lower, upper, lower + 1e-12)          # lsq_linear wants lower < upper (C pinned at 0)
        fit = optimize.lsq_linear(np.array(rows), np.array(forces), bounds=(lower, upper)).x
        for k in range(2):
            assert abs(fit[k] - truth[index[k]]) < 5e-3 * abs(truth[index[k]]), (axis, k, fit, truth)
        gap = np.abs(online[index[:2]] - fit[:2]) / np.abs(fit[:2])
        if axis == 1:
            assert np.all(gap < 0.02), gap
        else:
            assert np.any(gap > 0.05), gap    # axis 1: the online law has not got there yet (the chapter says so)


def test_the_payload_sensor_reads_the_environment_model():
    """The recorded F_e is the environment's B x' + K (x - x_0) + C at the recorded payload state."""
    trace = _run()
    s = trace.series
    theta = sim.true_parameters(claim_runs().scenario("teleoperation.yaml", NO_COMPARE).values)
    p0 = s["payload"][0, :2]
    for k in range(0, len(s["t"]), 97):
        expected = estimation.environment_force(theta, (s["payload"][k] - np.r_[p0, 0.0])[:2].tolist(),
                                                s["payload_velocity"][k, :2].tolist())
        assert np.allclose(s["environment_force"][k], expected, atol=1e-12), k


def test_a_master_starting_stretched_is_refused_naming_the_field(tmp_path):
    from mmlab.scenarios.load import ScenarioError
    with pytest.raises(ScenarioError) as caught:
        load_file(os.path.join(REPO, "scenarios", "teleoperation.yaml"), {"master.start.q2": 0.0})
    assert "master.start.q2" in str(caught.value)
    with pytest.raises(ScenarioError) as caught:
        load_file(os.path.join(REPO, "scenarios", "teleoperation.yaml"), {"estimator.initial": [80, 0, 90, 3, 0, 0]})
    assert "estimator.initial" in str(caught.value) and "K1" in str(caught.value)


def test_both_engines_carry_the_payload_against_the_environment_alike():
    """The default run in pymunk beside the lab engine (simulation.compare_engine: pymunk, the file's own setting).
    Measured: the payload paths within 1.3e-3 m, the environment forces within 3.1 N of a 25.7 N peak.  Open
    loop the engines agree to 3e-4 N (tests/core/test_environment_engines.py); closed through the slaves' and the
    master's laws for 15 s, small differences grow (the run's peak errors move by tens of per cent for a 1e-12
    change of the operator's force, chapter 12 notes).  The bounds are about twice the measured values."""
    from conftest import pymunk_world_class
    pymunk_world_class()
    m = claim_runs().run("teleoperation.yaml").metrics
    assert m["compare_engine"] == "pymunk"
    assert m["compare_payload_max"] < 3e-3, m["compare_payload_max"]
    assert m["compare_environment_force_max"] < 6.0, m["compare_environment_force_max"]
