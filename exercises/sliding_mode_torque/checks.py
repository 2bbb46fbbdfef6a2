"""Checks of the exercise "the sliding-mode torque law" against mmlab.control.sliding_mode and the base's actuator map."""
import math
from types import SimpleNamespace

import numpy as np

from mmlab.control import sliding_mode
from mmlab.grading import CheckFailed, as_array, call_text, check, expect, expect_close, random_inputs
from mmlab.model.base import compose_pose
from mmlab import dynamics
from mmlab.control import backstepping
from mmlab.sim.integrate import rk4_step
from mmlab.sim.plant import locked_base, locked_base_rate
from mmlab.params import preset
from mmlab.sim.base_dynamic import unknown_dynamics
from mmlab.sim.reference import circle

TITLE = "The sliding-mode torque law of the tracked base"
FUNCTIONS = ("sliding_surface", "robust_term", "track_torques", "surface_time_constants")

UGV = preset("thesis-ugv")  # Table 8.1: 50 kg, r = 0.06 m, W = 0.3 m; yaw inertia assumed (mmlab.params)
ROBOT = {"wheel_radius": UGV.wheel_radius, "track_width": UGV.track_width}
# The controller of scenarios/base_smc_cmac_circle.yaml (every value "assumed" there, sources.html#controller-defaults),
# and the offset start of base_smc_cmac_circle_offset.yaml, at rest.
SLOPE = [5.0, 5.0]           # Lambda [1/s]
FEEDBACK_GAIN = [250.0, 17.0]  # K_s: 5 1/s times the nominal mass [kg] and yaw inertia [kg m^2]
D_MAX, BOUNDARY = 2.0, 0.05  # N (N m), m/s (rad/s)
KINEMATIC_GAINS = (2.0, 4.0, 4.0)
RADIUS, ANGULAR_RATE = 1.0, 0.25
OFFSET = [-0.2, -0.2, 0.3]
# The check's choices: the scenario's 100 Hz loop for 6 s; V_s may rise by rounding only.
DT, DURATION = 0.01, 6.0
RISE_ALLOWED, FINAL_RATIO = 1e-9, 1e-9  # both relative to V_s at the start


def _shown(values):
    """Values to 6 significant digits, for messages about the loop's state (the call got them whole)."""
    return [float("{:.6g}".format(v)) for v in values]



def _reference_torques(feedforward, s, gains, d_max, boundary, robot):
    force, _ = sliding_mode.sliding_mode_force(feedforward, s, gains, d_max, boundary)
    actuators = SimpleNamespace(wheel_radius=robot["wheel_radius"], track_width=robot["track_width"])
    return dynamics.actuator_torques([force[0], force[1], 0.0, 0.0, 0.0], actuators)[:2]


@check("sliding_surface: a hand case and 30 random errors and slopes", points=1,
       hint="s_i = slope_i * velocity_error_integral_i + velocity_error_i, channel by channel "
            "(the integral is multiplied by the slope, not the error itself)")
def surface_values(student):
    cases = [([0.1, -0.2], [0.3, 0.05], [5.0, 5.0]), ([0.0, 0.0], [0.25, -0.1], [5.0, 2.0])]
    draws = random_inputs(31, 30, [-0.5, -0.5, -1.0, -1.0, 0.1, 0.1], [0.5, 0.5, 1.0, 1.0, 10.0, 10.0], decimals=4)
    cases += [(row[0:2], row[2:4], row[4:6]) for row in draws.tolist()]
    for integral, error, slope in cases:
        expect_close(student.sliding_surface(integral, error, slope),
                     sliding_mode.sliding_surface(integral, error, slope),
                     call_text("sliding_surface", integral, error, slope))


@check("robust_term: 40 random surfaces, bounds and boundary layers (some with no layer)", points=2,
       hint="the term is d_max s / (||s|| + delta), ||s|| the Euclidean norm of the whole vector s; "
            "return zeros at s = 0")
def robust_values(student):
    draws = random_inputs(32, 40, [-1.0, -1.0, 0.0, 0.0], [1.0, 1.0, 5.0, 0.2], decimals=4)
    cases = [([0.3, -0.4], 2.0, 0.05), ([0.3, -0.4], 2.0, 0.0), ([0.0, 0.0], 2.0, 0.05)]
    for k, row in enumerate(draws.tolist()):
        cases.append((row[0:2], row[2], 0.0 if k % 4 == 0 else row[3]))
    for s, d_max, boundary in cases:
        expect_close(student.robust_term(s, d_max, boundary), sliding_mode.robust_term(s, d_max, boundary),
                     call_text("robust_term", s, d_max, boundary))


@check("robust_term: never larger than d_max, along s, zero at s = 0, fading inside the boundary layer", points=2,
       hint="for ||s|| >> delta the term has size close to d_max; for ||s|| << delta it shrinks like "
            "d_max ||s|| / delta (that is what the boundary layer is for); it always points along s")
def robust_properties(student):
    d_max = D_MAX
    for size in (1, 2, 5):  # s = 0 gives zeros, with a boundary layer and without one
        zero = [0.0] * size
        for boundary in (BOUNDARY, 0.0):
            call = call_text("robust_term", zero, d_max, boundary)
            expect_close(student.robust_term(zero, d_max, boundary), [0.0] * len(zero), call, rtol=0.0, atol=1e-12)
    generator = np.random.RandomState(33)
    for k in range(40):
        n = 2 if k < 30 else 5  # the term is defined for any number of channels
        direction = generator.normal(size=n)
        direction /= np.linalg.norm(direction)
        size = 10.0 ** generator.uniform(-6.0, 3.0)
        s = [float("{:.6g}".format(x)) for x in size * direction]  # (6 digits: readable messages)
        direction = np.array(s) / np.linalg.norm(s)
        boundary = BOUNDARY if k % 3 else 0.0
        call = call_text("robust_term", s, d_max, boundary)
        term = as_array(student.robust_term(s, d_max, boundary), (n,), call)
        norm = float(np.linalg.norm(term))
        expect(np.all(np.isfinite(term)), "{} returned {}, which is not finite".format(call, term.tolist()))
        expect(norm <= d_max * (1.0 + 1e-12),
               "{} has size {:.6g}; the robust term's size must never exceed d_max = {:g}".format(call, norm, d_max))
        across = term - np.dot(term, direction) * direction
        expect(np.dot(term, direction) >= 0.0 and np.linalg.norm(across) <= 1e-9 * d_max,
               "{} returned {}, which does not point along s (s / ||s|| = {})".format(
                   call, term.tolist(), np.round(direction, 6).tolist()))
    for size in (1e-6, 1e-4, 1e-3):
        s = [0.6 * size, -0.8 * size]
        call = call_text("robust_term", s, d_max, BOUNDARY)
        norm = float(np.linalg.norm(as_array(student.robust_term(s, d_max, BOUNDARY), (2,), call)))
        bound = d_max * size / BOUNDARY
        expect(norm <= bound * (1.0 + 1e-9),
               "{} has size {:.6g} at ||s|| = {:g}; inside the boundary layer (delta = {:g}) it must be at most "
               "d_max ||s|| / delta = {:.6g}".format(call, norm, size, BOUNDARY, bound))
    s = [0.6 * 1000 * BOUNDARY, 0.8 * 1000 * BOUNDARY]
    call = call_text("robust_term", s, d_max, BOUNDARY)
    norm = float(np.linalg.norm(as_array(student.robust_term(s, d_max, BOUNDARY), (2,), call)))
    expect(norm >= 0.99 * d_max, "{} has size {:.6g}; far outside the boundary layer it must be close to d_max = {:g}"
           .format(call, norm, d_max))


@check("track_torques: a pure push, a pure turn, and the feed-forward alone", points=1,
       hint="Ebar tau = [(tau_R + tau_L) / r, W (tau_R - tau_L) / (2 r)]; a push alone needs equal torques "
            "r taubar_v / 2, a moment alone opposite ones, +-r taubar_omega / W")
def torques_fixed(student):
    cases = [
        ([10.0, 0.0], [0.0, 0.0], FEEDBACK_GAIN, D_MAX, BOUNDARY),   # 10 N ahead: 0.3 N m on each sprocket
        ([0.0, 1.5], [0.0, 0.0], FEEDBACK_GAIN, D_MAX, BOUNDARY),    # 1.5 N m of yaw: +-0.3 N m
        ([0.0, 0.0], [0.04, 0.0], FEEDBACK_GAIN, D_MAX, BOUNDARY),   # feedback on s_v only
        ([0.0, 0.0], [0.0, -0.3], FEEDBACK_GAIN, D_MAX, BOUNDARY),   # feedback on s_omega only
        ([5.0, -0.5], [0.02, 0.01], FEEDBACK_GAIN, 0.0, BOUNDARY),   # no robust term
    ]
    for feedforward, s, gains, d_max, boundary in cases:
        want = _reference_torques(feedforward, s, gains, d_max, boundary, ROBOT)
        expect_close(student.track_torques(feedforward, s, gains, d_max, boundary, ROBOT), want,
                     call_text("track_torques", feedforward, s, gains, d_max, boundary, ROBOT))


@check("track_torques: 40 random feed-forwards, surfaces, gains and robots", points=2,
       hint="add the three parts first (f_hat + K_s s + robust term, channel by channel), then apply Ebar^-1: "
            "tau_R = r (taubar_v + 2 taubar_omega / W) / 2, tau_L = r (taubar_v - 2 taubar_omega / W) / 2")
def torques_random(student):
    draws = random_inputs(34, 40, [-50.0, -5.0, -0.5, -0.5, 10.0, 1.0, 0.0, 0.0, 0.03, 0.2],
                                   [50.0, 5.0, 0.5, 0.5, 400.0, 40.0, 5.0, 0.2, 0.15, 0.8], decimals=4)
    for row in draws.tolist():
        feedforward, s, gains, d_max, boundary = row[0:2], row[2:4], row[4:6], row[6], row[7]
        robot = {"wheel_radius": row[8], "track_width": row[9]}
        want = _reference_torques(feedforward, s, gains, d_max, boundary, robot)
        expect_close(student.track_torques(feedforward, s, gains, d_max, boundary, robot), want,
                     call_text("track_torques", feedforward, s, gains, d_max, boundary, robot))


@check("closed loop on the base's dynamics: V = s^T M s / 2 never rises and falls below 1e-9 of its start in 6 s",
       points=3, time_limit=10.0,
       hint="the check gives you the exact unknown dynamics as the feed-forward: with your surface and torques "
            "V can only fall; if it rises, look at the signs (s = Lambda e + e_dot with e_dot = nu_c - nu, "
            "a positive s_v must push forward) and at the boundary layer")
def closed_loop(student):
    model = locked_base(UGV)
    rate = locked_base_rate(model)  # no friction in this preset, no disturbance
    steps = int(round(DURATION / DT))
    t = np.arange(steps + 1) * DT
    ref = circle(t, RADIUS, ANGULAR_RATE)
    ref_pose, ref_velocity, ref_acceleration = ref.pose.tolist(), ref.velocity.tolist(), ref.acceleration.tolist()
    start = compose_pose(ref.pose[0], OFFSET).tolist()
    state = start + [0.0, 0.0]  # [x, y, theta, v, omega]: the check's state
    integral = [0.0, 0.0]
    history = []
    for k in range(steps + 1):
        if not all(math.isfinite(x) for x in state):
            raise CheckFailed("the robot's state became non-finite at t = {:.2f} s".format(t[k]))
        pose, nu = state[:3], state[3:]
        error = backstepping.tracking_error(pose, ref_pose[k])
        command = backstepping.kanayama_command(error, ref_velocity[k], KINEMATIC_GAINS)
        command_rate = backstepping.kanayama_command_rate_unchecked(error, np.array(nu), np.array(ref_velocity[k]),
                                                                    np.array(ref_acceleration[k]), KINEMATIC_GAINS)
        velocity_error = [command[0] - nu[0], command[1] - nu[1]]
        judged = sliding_mode.sliding_surface(integral, velocity_error, SLOPE)  # the check's own s, for V
        v_s = sliding_mode.lyapunov_surface(judged, model.mass_matrix)
        history.append(v_s)
        if k > 0 and v_s > history[k - 1] + RISE_ALLOWED * history[0]:
            raise CheckFailed("V = s^T M s / 2 rose from {:.6g} to {:.6g} between t = {:.2f} s and {:.2f} s (it started "
                              "at {:.6g}); with the exact feed-forward it must fall at every step".format(
                                  history[k - 1], v_s, t[k - 1], t[k], history[0]))
        if k == steps:
            break
        call = call_text("sliding_surface", _shown(integral), _shown(velocity_error), SLOPE)
        s = as_array(student.sliding_surface(integral, velocity_error, SLOPE), (2,), call)
        expect(np.all(np.isfinite(s)), "{} returned {}, which is not finite (t = {:.2f} s)".format(
            call, s.tolist(), t[k]))
        feedforward = unknown_dynamics(model, nu, command_rate, velocity_error, SLOPE)
        call = call_text("track_torques", _shown(feedforward), _shown(s), FEEDBACK_GAIN, D_MAX, BOUNDARY, ROBOT)
        tau = as_array(student.track_torques(feedforward, s.tolist(), FEEDBACK_GAIN, D_MAX, BOUNDARY, ROBOT), (2,),
                       call)
        expect(np.all(np.isfinite(tau)), "{} returned {}, which is not finite (t = {:.2f} s)".format(
            call, tau.tolist(), t[k]))
        integral = [integral[0] + velocity_error[0] * DT, integral[1] + velocity_error[1] * DT]
        held = (float(tau[0]), float(tau[1]))
        state = rk4_step(lambda time, x: np.array(rate(time, x, held)), t[k], state, DT).tolist()
    final = history[-1]
    position = math.hypot(error[0], error[1])
    summary = "V fell from {:.4g} to {:.3g}; position error {:.3g} m at {:g} s".format(
        history[0], final, position, DURATION)
    expect(final <= FINAL_RATIO * history[0],
           "after {:g} s V = s^T M s / 2 is {:.3g}, {:.3g} of its start {:.4g}; expected at most {:g} of it".format(
               DURATION, final, final / history[0], history[0], FINAL_RATIO))
    return summary


@check("surface_time_constants: Mbar_ii / K_s,i of the lab's base model, for the thesis base and 20 random bases and "
       "gains", points=2,
       hint="with the exact feed-forward and d_max = 0, Mbar s_dot = -K_s s; the base alone has Mbar = "
            "diag(m_c, I_c + m_c d^2) (chapter 4): the mass ahead of the axle adds m_c d^2 to the turning inertia, "
            "not to the push")
def time_constant_values(student):
    cases = [(FEEDBACK_GAIN, {"m_base": UGV.m_base, "I_base": UGV.I_base, "arm_offset": UGV.arm_offset}),
             ([100.0, 10.0], {"m_base": 40.0, "I_base": 2.0, "arm_offset": 0.0})]
    draws = random_inputs(35, 20, [10.0, 1.0, 10.0, 0.5, 0.0], [400.0, 40.0, 100.0, 5.0, 0.5], decimals=4)
    cases += [(row[0:2], {"m_base": row[2], "I_base": row[3], "arm_offset": row[4]}) for row in draws.tolist()]
    for gains, bare in cases:
        mass = dynamics.reduced(np.zeros(6), np.zeros(5), UGV.replace(**bare))[0]
        want = [mass[0, 0] / gains[0], mass[1, 1] / gains[1]]
        expect_close(student.surface_time_constants(gains, bare), want,
                     call_text("surface_time_constants", gains, bare))
