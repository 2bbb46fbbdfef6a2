"""Kanayama backstepping (thesis eqs. 7.6-7.7): hand values and closed-loop behaviour."""
import math

import numpy as np
import pytest

from mmlab.control import backstepping as bs
from mmlab.scenarios import load_file
from mmlab.sim import run

from conftest import SCENARIOS


def test_tracking_error_hand_values():
    np.testing.assert_allclose(bs.tracking_error([0, 0, 0], [1.0, 2.0, 0.5]), [1.0, 2.0, 0.5], atol=1e-15)
    # robot heading +y: a reference 1 m ahead in x is 1 m to the robot's right (e2 = -1)
    np.testing.assert_allclose(bs.tracking_error([0, 0, math.pi / 2], [1.0, 0.0, math.pi / 2]),
                               [0.0, -1.0, 0.0], atol=1e-15)
    # the heading error is wrapped: 3 - (-3) = 6 rad is -0.283 rad
    assert bs.tracking_error([0, 0, -3.0], [0, 0, 3.0])[2] == pytest.approx(6.0 - 2 * math.pi, abs=1e-15)


def test_kanayama_command_hand_values():
    # e = (0.1, -0.2, 0.3), v_r = 0.5, omega_r = 0.2, K = (2, 4, 3)
    v_c, omega_c = bs.kanayama_command([0.1, -0.2, 0.3], [0.5, 0.2], (2.0, 4.0, 3.0))
    assert v_c == pytest.approx(0.5 * math.cos(0.3) + 2.0 * 0.1, abs=1e-15)
    assert omega_c == pytest.approx(0.2 + 4.0 * 0.5 * (-0.2) + 3.0 * 0.5 * math.sin(0.3), abs=1e-15)
    # zero error: the command is the reference velocity (feed-forward only)
    np.testing.assert_allclose(bs.kanayama_command([0, 0, 0], [0.5, 0.2], (2, 4, 3)), [0.5, 0.2], atol=1e-15)


def test_default_scenario_converges(default_scenario):
    trace = run(default_scenario)
    m = trace.metrics
    assert not m["diverged"]
    error = trace.series["error"]
    start = math.hypot(error[0, 0], error[0, 1])
    assert start == pytest.approx(math.hypot(0.2, 0.2), rel=1e-12)  # the offset start
    # the thesis claim C6 band (1 cm, 0.01 rad) is reached within 10 s and kept
    assert m["settle_time"] is not None and m["settle_time"] < 10.0
    assert m["tracking_error_final"] < 1e-5 and m["heading_error_final"] < 1e-5
    # claim C7: the run ends at theta = 6.5 rad
    assert trace.series["pose"][-1, 2] == pytest.approx(6.5, abs=1e-4)


def test_lyapunov_function_decays(default_scenario):
    trace = run(default_scenario)
    gains = [default_scenario.get("controller.gains." + k) for k in ("K1", "K2", "K3")]
    v = bs.kanayama_lyapunov(trace.series["error"], gains)
    # continuous-time Vdot <= 0; with a 100 Hz zero-order hold a rise may only be a rounding-level blip
    assert np.all(np.diff(v) <= 1e-9 * v[0])
    assert v[-1] < 1e-12 * v[0]


@pytest.mark.parametrize("radius", [0.5, 1.0, 2.0])
def test_converges_for_several_radii(radius):
    trace = run(load_file(SCENARIOS / "base_circle.yaml", {"reference.radius": radius}))
    assert trace.metrics["settle_time"] is not None
    assert trace.metrics["tracking_error_final"] < 1e-3  # a tenth of the C6 band; small radii are slower (v_r = R w)


def test_nonholonomic_constraint_holds_along_the_path(default_scenario):
    # the run's own poses, not A(q) S(q) nu (zero for any nu): with the command held over a step the base
    # follows an arc, whose chord points along the mean of the step's two headings, so the sideways part of
    # each step, -sin(theta_mid) dx + cos(theta_mid) dy, is zero when the axle never slips sideways
    trace = run(default_scenario)
    pose = trace.series["pose"]
    step = np.diff(pose, axis=0)
    theta_mid = pose[:-1, 2] + 0.5 * step[:, 2]
    sideways = -np.sin(theta_mid) * step[:, 0] + np.cos(theta_mid) * step[:, 1]
    assert np.max(np.hypot(step[:, 0], step[:, 1])) > 5e-3  # steps of up to 7.4 mm: the check has something to see
    # measured 1.2e-16 m (rounding); an explicit Euler step leaves 3.2e-6 m, a 1 mm/s sideways slip 1e-5 m
    assert np.max(np.abs(sideways)) < 1e-12


def test_too_slow_a_control_period_diverges_and_says_when(default_scenario):
    # K1 dt = 8 > 2: the sampled along-track loop is unstable
    trace = run(load_file(SCENARIOS / "base_circle.yaml",
                          {"simulation.dt": 0.4, "controller.gains.K1": 20.0}))
    status = trace.status
    assert status["diverged"] and trace.metrics["diverged"]
    assert 0 < status["diverged_at"] < 26.0
    assert "exceeded the bound" in status["reason"]
    # the trace keeps the good samples only, all finite and within the bound
    assert trace.series["t"][-1] < status["diverged_at"]
    assert np.all(np.isfinite(trace.series["pose"]))
    assert np.max(np.hypot(trace.series["error"][:, 0], trace.series["error"][:, 1])) <= 50.0
