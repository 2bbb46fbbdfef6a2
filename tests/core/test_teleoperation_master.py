"""The master side's laws (mmlab.control.teleoperation, lab issue 14): the master's adaptive robust law tracking its
target model, paper 2's printed adaptation sign against the corrected one, the target model against closed forms,
and the force predicted at the master.

The closed loop here is bench/master_arm.py's (its docstring has the whole dt table): the paper's master and gains
(Gamma_m = diag(2, 2, 4, 4), k_m1 = 150 /s, K_p = (75, 37.5) N s/m), the paper's F_h, the target model M_d = 2 kg,
C_d = 0.4 N s/m, G_d = 0, closed through eq. 36's prediction with T = 0 and the default environment's converged
estimate (B_e = [50, 30] N s/m, K_e = [50, 10] N/m; k_f = 0.1, k_m = 10).  Without that feedback the target leaves
the arm's 0.2 m reach within a second (the arm goes singular at 0.645 s).  Assumed (paper 2 does not state them):
theta_m's box [0.2, 0.1, 0, 0.05] .. [0.8, 0.4, 0.02, 0.3], the off start theta_m_hat(0) = [0.3, 0.15, 0.008, 0.1]
(the truth is [0.415, 0.2025, 0.005, 0.15]), sigma_m = 100 N m/s, q(0) = (pi/4, pi/2).  Bands about twice the
measured values (CPython 3.11, this machine).
"""
import doctest
import math

import numpy as np
import pytest
from scipy.linalg import expm

from mmlab.control import teleoperation as tele
from mmlab.control.delay import DelayLine
from mmlab.model import master_arm as arm
from mmlab.params import master_preset
from mmlab.sim.master_arm import MasterPlant

PARAMS = master_preset("master-paper2")
LOWER = (0.2, 0.1, 0.0, 0.05)
UPPER = (0.8, 0.4, 0.02, 0.3)
OFF = (0.3, 0.15, 0.008, 0.1)
GAINS = dict(gamma=(2.0, 2.0, 4.0, 4.0), k_m1=(150.0, 150.0), K_p=(75.0, 37.5), sigma=100.0)
THETA_E = (50.0, 30.0, 50.0, 10.0, 0.0, 0.0)


def track(dt, initial=None, printed_sign=False, duration=15.0):
    """The closed loop for ``duration`` s: (peak |e_m| [m], every estimate inside the box, the last estimate, the
    target's travel (2,) [m])."""
    plant = MasterPlant(PARAMS, (math.pi / 4, math.pi / 2), dt)
    x0, _ = plant.end_effector()
    target = tele.TargetModel((2.0, 2.0), (0.4, 0.4), (0.0, 0.0), x0)
    control = tele.MasterController(PARAMS, LOWER, UPPER, initial=initial, printed_sign=printed_sign, **GAINS)
    peak, inside = 0.0, True
    for k in range(int(round(duration / dt))):
        f_h = tele.human_force(k * dt)

        def force_of_state(x, v):
            f_e = tele.predicted_force(THETA_E, (x[0] - x0[0], x[1] - x0[1]), v, 10.0)
            return (f_h[0] - 0.1 * f_e[0], f_h[1] - 0.1 * f_e[1])

        a_md = target.acceleration_for(force_of_state(target.position, target.velocity))
        command = control.command(plant.q, plant.qd, target.position, target.velocity, a_md, f_h, dt)
        inside = inside and all(lo <= v <= hi for v, lo, hi in zip(command.estimate, LOWER, UPPER))
        peak = max(peak, math.hypot(*command.error))
        plant.step(command.torque, f_h)
        target.step_with(force_of_state, dt)
    travel = (target.position[0] - x0[0], target.position[1] - x0[1])
    return peak, inside, command.estimate, travel


@pytest.mark.parametrize("dt, start, band", [(0.001, "true", 5e-6), (0.001, "off", 4e-5),
                                             (0.005, "true", 4e-5), (0.005, "off", 1e-4)])
def test_the_master_tracks_its_target_with_the_estimates_in_their_box(dt, start, band):
    """15 s of the paper's F_h: the peak tracking error |x_m - x_md| measured 2.64e-6 m (1 ms, true start),
    2.18e-5 m (1 ms, off start: the wrong gravity estimate's start transient; 3.0e-6 m after 5 s), 2.14e-5 m (5 ms,
    true start) and 5.24e-5 m (5 ms, off start); paper 2 reports about 1e-5 m.  Every estimate inside the box at
    every step.  The target moved (3.05 mm in x, 10.4 mm in y at the end), about 200 times the bands."""
    peak, inside, _, travel = track(dt, None if start == "true" else OFF)
    assert peak < band, peak
    assert inside
    assert abs(travel[0]) > 2e-3 and abs(travel[1]) > 8e-3, travel


def test_paper_2s_printed_adaptation_sign_does_worse_and_pushes_the_estimates_to_their_bounds():
    """At 5 ms from both starts, the printed +phi_m s_m: peak error measured 2.07e-4 m from the true start (the
    corrected law's 2.14e-5, 9.7 times) and 6.58e-4 m from the off one (5.24e-5, 12.6 times); band: 5 times worse.
    It does not diverge (the projection holds the estimates) but drives them onto the box's faces (measured from
    the off start [0.449, 0.1, 0.02, 0.3], from the true start [0.209, 0.120, 0.02, 0.3]: a3 and a4 on their upper
    faces)."""
    for start in (None, OFF):
        corrected, _, _, _ = track(0.005, start)
        printed, inside, printed_estimate, _ = track(0.005, start, printed_sign=True)
        assert inside
        assert printed > 5.0 * corrected, (printed, corrected)
        assert printed_estimate[2] == UPPER[2] and printed_estimate[3] == UPPER[3], printed_estimate


def test_the_controller_cancels_the_arm_when_its_estimate_is_the_truth():
    """One command with theta_m_hat = the truth, on the target (e = 0, e' = 0: s = 0): the torque makes the arm's
    Cartesian acceleration the target's, x'' = J q'' + J' q' = x_md'' (measured worst 1.0e-14 m/s^2 over 20 random
    moving states and forces F_h; band 1e-12); the estimate moves by round-off only (s = 0 to round-off)."""
    rng = np.random.default_rng(3)
    control = tele.MasterController(PARAMS, LOWER, UPPER, **GAINS)
    worst = 0.0
    for _ in range(20):
        q = (rng.uniform(-1.0, 1.0), rng.uniform(0.4, 2.6))
        qd = tuple(rng.normal(0.0, 1.0, 2))
        jac = np.array(arm.jacobian(q, PARAMS))
        x, v = arm.forward_kinematics(q, PARAMS), tuple(float(w) for w in jac @ qd)
        a_md, f_h = tuple(rng.normal(0.0, 1.0, 2)), tuple(rng.normal(0.0, 3.0, 2))
        command = control.command(q, qd, x, v, a_md, f_h, 0.005)
        qdd = np.array(arm.forward_dynamics(q, qd, command.torque, f_h, PARAMS))
        x_dd = jac @ qdd + np.array(arm.jacobian_rate(q, qd, PARAMS)) @ qd
        worst = max(worst, np.abs(x_dd - a_md).max())
        assert np.allclose(command.estimate, arm.true_parameters(PARAMS), rtol=0.0, atol=1e-12)
    assert worst < 1e-12, worst


# --- the target model -------------------------------------------------------------------------------------------

def _exact_step(mass, damping, gravity, x, v, force, dt):
    """(x, v) after dt for m x'' + c x' + g = f held, by the matrix exponential of the augmented system (scipy)."""
    a = np.array([[0.0, 1.0, 0.0], [0.0, -damping / mass, 1.0 / mass], [0.0, 0.0, 0.0]])
    z = expm(a * dt) @ np.array([x, v, force - gravity])
    return z[0], z[1]


def test_the_target_model_steps_exactly_for_a_held_force():
    """step() against the matrix exponential at 300 random models, states, forces and steps (damping 0, tiny, below
    and above the series' switch at C dt / M = 0.01, and large): measured worst 7.7e-15 relative; band 1e-13.  The
    acceleration after the step is the held force's, (F - G_d - C_d x') / M_d."""
    rng = np.random.default_rng(36)
    worst = 0.0
    for k in range(300):
        mass = rng.uniform(0.5, 5.0, 2)
        dt = rng.choice([0.001, 0.005, 0.1, 1.0])
        rate = [0.0, 1e-6, 0.0099 / dt, 0.0101 / dt, rng.uniform(0.0, 20.0)][k % 5]
        damping = mass * rate
        gravity, start, force = rng.normal(0.0, 5.0, 2), rng.normal(0.0, 1.0, 2), rng.normal(0.0, 3.0, 2)
        target = tele.TargetModel(mass, damping, gravity, start)
        target.velocity = tuple(rng.normal(0.0, 1.0, 2))
        v0 = target.velocity
        x, v, a = target.step(force, dt)
        for j in range(2):
            ex, ev = _exact_step(mass[j], damping[j], gravity[j], start[j], v0[j], force[j], dt)
            scale = max(1.0, abs(ex), abs(ev))
            worst = max(worst, abs(x[j] - ex) / scale, abs(v[j] - ev) / scale)
            assert abs(a[j] - (force[j] - gravity[j] - damping[j] * v[j]) / mass[j]) < 1e-12 * max(1.0, abs(a[j]))
    assert worst < 1e-13, worst


def _mass_damper(t, mass, damping, amplitude, omega):
    """x(t), x'(t) of m x'' + c x' = A sin(omega t) from rest at 0 (the closed form)."""
    den = mass * mass * omega * omega + damping * damping
    p, q = -amplitude * mass / den, -amplitude * damping / (omega * den)
    rate = damping / mass
    d2 = p * omega / rate
    d1 = -q - d2
    x = p * math.sin(omega * t) + q * math.cos(omega * t) + d1 + d2 * math.exp(-rate * t)
    v = p * omega * math.cos(omega * t) - q * omega * math.sin(omega * t) - rate * d2 * math.exp(-rate * t)
    return x, v


@pytest.mark.parametrize("dt, sampled_at, band", [(0.001, 0.0, 2.9e-4), (0.005, 0.0, 1.45e-3),
                                                  (0.001, 0.5, 6.6e-7), (0.005, 0.5, 1.65e-5)])
def test_the_target_model_driven_by_the_paper_force_is_the_mass_damper(dt, sampled_at, band):
    """No feedback: 15 s of F_h = [0.5 sin(pi t), sin(pi t)] N, sampled at each step's start (as the loop does) or its
    middle and held, against the closed form of 2 x'' + 0.4 x' = F_h.  The step is exact, so what is left is the
    sampling: measured worst position error 1.45e-4 and 7.26e-4 m at 1 and 5 ms sampled at the start (first order:
    half a step's lag of the force), 3.3e-7 and 8.25e-6 m sampled at the middle (second order); the target drifts
    0.76 m in y.  Bands twice those."""
    target = tele.TargetModel((2.0, 2.0), (0.4, 0.4), (0.0, 0.0), (0.0, 0.0))
    worst = 0.0
    for k in range(int(round(15.0 / dt))):
        target.step(tele.human_force((k + sampled_at) * dt), dt)
        for j, amplitude in enumerate((0.5, 1.0)):
            x, _ = _mass_damper((k + 1) * dt, 2.0, 0.4, amplitude, math.pi)
            worst = max(worst, abs(target.position[j] - x))
    assert target.position[1] > 0.7
    assert worst < band, worst


@pytest.mark.parametrize("dt, band", [(0.001, 4e-13), (0.005, 2.5e-10)])
def test_step_with_follows_the_prediction_loop_to_rk4s_order(dt, band):
    """The prediction mode's local loop, F = F_h(t_k) - k_f F_e_hat(x - x0, x') with B = K = 50, k_m = 10, k_f = 0.1:
    step_with against the matrix exponential of the closed linear loop with F_h held (x axis, 15 s): measured worst
    1.66e-13 m at 1 ms and 1.12e-10 m at 5 ms (dt^4); bands about twice those."""
    mass, damping, k_f, k_m, b_e, k_e = 2.0, 0.4, 0.1, 10.0, 50.0, 50.0
    target = tele.TargetModel((mass, mass), (damping, damping), (0.0, 0.0), (0.0, 0.0))
    theta = (b_e, b_e, k_e, k_e, 0.0, 0.0)
    a = np.array([[0.0, 1.0, 0.0], [-k_f * k_m * k_e / mass, -(damping + k_f * k_m * b_e) / mass, 1.0 / mass],
                  [0.0, 0.0, 0.0]])
    step = expm(a * dt)
    z = np.zeros(3)
    worst = 0.0
    for k in range(int(round(15.0 / dt))):
        f_h = tele.human_force(k * dt)
        target.step_with(lambda x, v: tuple(f_h[j] - k_f * tele.predicted_force(theta, x, v, k_m)[j]
                                            for j in range(2)), dt)
        z[2] = f_h[0]
        z = step @ z
        worst = max(worst, abs(target.position[0] - z[0]))
    assert worst < band, worst


# --- the prediction and the object's target ---------------------------------------------------------------------

def test_with_converged_estimates_and_no_delay_the_predicted_force_is_the_environments():
    """T = 0, the slave exactly on its target x_o = x_o(0) + k_m (x_m - x_m0) moving at k_m x_m', and theta_e_hat the
    environment's [B1, B2, K1, K2, C1, C2] sent through a DelayLine with no delay: eq. 35's prediction equals the
    environment's force F_e = B o x_o' + K o (x_o - x_o(0)) + C (computed in NumPy from the slave's side) to
    round-off, at 200 random states (measured worst 1.3e-15 relative; band 1e-14): B k_m x_m' + K k_m (x_m - x_m0)
    + C."""
    rng = np.random.default_rng(35)
    worst = 0.0
    for _ in range(200):
        theta = rng.uniform(-50.0, 100.0, 6)
        channel = DelayLine(0.005, 0.0, initial=(80.0, 0.0, 80.0, 3.0, 0.0, 0.0))
        channel.push(0.0, tuple(theta))
        received = channel.read(0.0)
        k_m = rng.uniform(1.0, 20.0)
        x_m0, x_o0 = rng.normal(0.0, 0.1, 2), rng.normal(0.0, 2.0, 2)
        x_m, v_m = x_m0 + rng.normal(0.0, 0.02, 2), rng.normal(0.0, 0.1, 2)
        x_o = np.array(tele.object_target(tuple(x_m), tuple(x_m0), tuple(x_o0), k_m))
        assert np.allclose(x_o, x_o0 + k_m * (x_m - x_m0), rtol=0.0, atol=1e-14)
        environment = theta[0:2] * (k_m * v_m) + theta[2:4] * (x_o - x_o0) + theta[4:6]
        predicted = np.array(tele.predicted_force(received, tuple(x_m - x_m0), tuple(v_m), k_m))
        worst = max(worst, np.abs(predicted - environment).max() / max(1.0, np.abs(environment).max()))
    assert worst < 1e-14, worst


def test_the_paper_force_and_bad_inputs():
    for t in np.linspace(0.0, 3.0, 31):
        assert np.allclose(tele.human_force(t, 2.5), [1.25 * math.sin(math.pi * t), 2.5 * math.sin(math.pi * t)],
                           rtol=0.0, atol=1e-15)
        assert np.allclose(tele.human_force(t, 1.0, 2.0), [0.5 * math.sin(4 * math.pi * t), math.sin(4 * math.pi * t)],
                           rtol=0.0, atol=1e-14)
    with pytest.raises(ValueError, match=r"master_control.adaptation.initial\[2\]"):
        tele.MasterController(PARAMS, LOWER, UPPER, initial=(0.4, 0.2, 0.03, 0.1), **GAINS)
    with pytest.raises(ValueError, match="4 parameters"):
        tele.MasterController(PARAMS, LOWER[:3], UPPER[:3], initial=(0.4, 0.2, 0.01), **GAINS)
    with pytest.raises(ValueError, match="sigma"):
        tele.MasterController(PARAMS, LOWER, UPPER, **dict(GAINS, sigma=0.0))
    with pytest.raises(ValueError, match="k_m1"):
        tele.MasterController(PARAMS, LOWER, UPPER, **dict(GAINS, k_m1=(150.0,)))
    with pytest.raises(ValueError, match="target.mass"):
        tele.TargetModel((0.0, 2.0), (0.4, 0.4), (0.0, 0.0), (0.0, 0.0))
    with pytest.raises(ValueError, match="theta_e"):
        tele.predicted_force((1.0, 2.0), (0.0, 0.0), (0.0, 0.0), 10.0)
    control = tele.MasterController(PARAMS, LOWER, UPPER, **GAINS)
    with pytest.raises(ValueError, match="singular"):
        control.command((0.3, 0.0), (0.0, 0.0), (0.2, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), 0.005)


def test_the_docstring_examples_run():
    result = doctest.testmod(tele, optionflags=doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted > 0 and result.failed == 0, result
