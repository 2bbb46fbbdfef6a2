"""Chapters 3 and 4 state numbers and facts the lab computes: the task Jacobian's rank at the arm's
singularities, which base motions the arm can undo there, the bare base's accelerations and sideways
force, the sign of its m_c d v omega term, the power balance of E-bar, and what the widgets' runs show
when a control is changed.  Each test computes the value with the lab's code and holds it to the
number the page prints (read out of the page text), so that neither can change alone."""
import math
import re

import numpy as np
import pytest

from mmlab import dynamics, kinematics
from mmlab.model import redundancy
from mmlab.params import preset
from mmlab.scenarios import load_file
from mmlab.sim import run

from conftest import ROOT, SCENARIOS

THESIS = preset("thesis")
UGV = preset("thesis-ugv")
RNG_SEED = 20240611


def page(name):
    """The Markdown of a chapter, with typographic minus signs made ASCII."""
    return (ROOT / "pages" / name).read_text(encoding="utf-8").replace("\u2212", "-")


def number(text, pattern):
    """The first group of ``pattern`` in ``text`` as a float; fails the test if the page lost the phrase."""
    match = re.search(pattern, text, re.DOTALL)
    assert match, "the page no longer says: {}".format(pattern)
    return float(match.group(1))


def decimals(printed):
    """Half a unit of the last printed digit: the tolerance of a rounded number."""
    text = str(printed)
    places = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** -places


def assert_printed(value, pattern, text):
    match = re.search(pattern, text, re.DOTALL)
    assert match, "the page no longer says: {}".format(pattern)
    printed = match.group(1)
    assert abs(value - float(printed)) <= decimals(printed) + 1e-12, "{} printed, the lab computes {}".format(
        printed, value)


def task_jacobian(q_arm, theta=0.0):
    return kinematics.task_jacobian(np.array([0.0, 0.0, theta] + list(q_arm), dtype=float), THESIS)


def smallest_eigenvalue(q_arm):
    jac = task_jacobian(q_arm)
    return float(np.linalg.eigvalsh(jac @ jac.T)[0])


def null_basis(q_arm, q1_theta=0.0):
    return redundancy.null_space_basis(task_jacobian(q_arm, q1_theta))


# --- chapter 3: the task Jacobian's rank -------------------------------------------------------------

CH3 = page("03-whole-robot.md")


def test_the_smallest_eigenvalues_the_page_prints_at_the_arm_singularities():
    assert_printed(smallest_eigenvalue((0.0, 0.0, 0.0)), r"- ([\d.]+) at the elbow singularity", CH3)
    assert_printed(smallest_eigenvalue((0.0, math.pi / 4, math.pi / 2)), r"- ([\d.]+) at the shoulder singularity",
                   CH3)
    assert_printed(smallest_eigenvalue((0.0, math.pi / 2, 0.0)), r"- ([\d.]+) only with the arm vertical", CH3)
    # the arm alone is singular at the first two, and the task Jacobian still has rank 3 there
    for q_arm in ((0.0, 0.0, 0.0), (0.0, math.pi / 4, math.pi / 2)):
        assert kinematics.manipulability(np.array(q_arm), THESIS) < 1e-12
        assert np.linalg.matrix_rank(task_jacobian(q_arm)) == 3
    assert np.linalg.matrix_rank(task_jacobian((0.0, math.pi / 2, 0.0))) == 2
    assert re.search(r"where the rank is 2", CH3)


def test_the_task_jacobian_loses_rank_only_with_the_arm_vertical():
    """rank 3 unless rho = 0 and c23 = 0: at random poses, at every arm singularity, and rank 2 exactly
    at the vertical arm (q2 = +-pi/2 with q3 = 0 or pi), for any heading and waist angle."""
    rng = np.random.default_rng(RNG_SEED)
    l2, l3 = THESIS.l2, THESIS.l3
    for _ in range(300):
        theta, q1, q2, q3 = rng.uniform(-math.pi, math.pi, 4)
        rho = l2 * math.cos(q2) + l3 * math.cos(q2 + q3)
        if abs(rho) < 1e-3 and abs(math.cos(q2 + q3)) < 1e-3:
            continue
        assert np.linalg.matrix_rank(task_jacobian((q1, q2, q3), theta)) == 3
        # elbow singularity at this pose, and shoulder singularity (rho = 0) through q2
        assert np.linalg.matrix_rank(task_jacobian((q1, q2, 0.0), theta)) == 3 or abs(math.cos(q2)) < 1e-3
        shoulder = 0.5 * (math.pi - q3)  # l2 = l3: c2 = -c23 when q2 = (pi - q3) / 2
        if abs(math.sin(q3)) > 1e-2:
            assert np.linalg.matrix_rank(task_jacobian((q1, shoulder, q3), theta)) == 3
    for q2 in (math.pi / 2, -math.pi / 2):
        for q3 in (0.0, math.pi):
            for theta, q1 in ((0.0, 0.0), (1.0, -0.7)):
                assert np.linalg.matrix_rank(task_jacobian((q1, q2, q3), theta), tol=1e-9) == 2


def test_which_base_motions_the_arm_can_undo_at_its_singularities():
    """Elbow stretched: every null motion has v cos q1 + d omega sin q1 = 0 (v = 0 with q1 = 0);
    end effector on the waist axis: -v sin q1 + d omega cos q1 = 0 (omega = 0 with q1 = 0)."""
    d = THESIS.arm_offset
    rng = np.random.default_rng(RNG_SEED + 1)
    for _ in range(50):
        q1, q2, q3 = rng.uniform(-1.4, 1.4), rng.uniform(-1.2, 1.2), rng.uniform(0.3, 2.8)
        basis = null_basis((q1, q2, 0.0))
        assert basis.shape[1] == 2
        assert np.allclose(basis[0] * math.cos(q1) + d * basis[1] * math.sin(q1), 0.0, atol=1e-9)
        basis = null_basis((q1, 0.5 * (math.pi - q3), q3))
        assert basis.shape[1] == 2
        assert np.allclose(-basis[0] * math.sin(q1) + d * basis[1] * math.cos(q1), 0.0, atol=1e-9)
    assert np.allclose(null_basis((0.0, -0.5, 0.0))[0], 0.0, atol=1e-12)
    assert np.allclose(null_basis((0.0, math.pi / 4, math.pi / 2))[1], 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="cannot compensate"):
        redundancy.null_direction(np.array([0.0, 0.0, 0.0, 0.0, -0.5, 0.0]), THESIS, "drive")
    assert "v\\cos q_1 + d\\,\\omega\\sin q_1 = 0" in CH3 and "-v\\sin q_1 + d\\,\\omega\\cos q_1 = 0" in CH3


def test_the_arm_base_moves_in_any_horizontal_direction():
    """v = u . pdot, omega = n . pdot / d reproduce any horizontal velocity of the arm base (J_c S nu)."""
    from mmlab.model.dynamics import point_mass_jacobians_unchecked

    rng = np.random.default_rng(RNG_SEED + 2)
    d = THESIS.arm_offset
    for _ in range(20):
        theta = rng.uniform(-math.pi, math.pi)
        wanted = rng.normal(size=2)
        u, n = np.array([math.cos(theta), math.sin(theta)]), np.array([-math.sin(theta), math.cos(theta)])
        q = np.array([0.3, -0.2, theta, 0.1, 0.2, 0.3])
        nu = np.array([u @ wanted, n @ wanted / d, 0.0, 0.0, 0.0])
        moved = (point_mass_jacobians_unchecked(q, THESIS)[0] @ dynamics.nullspace(q) @ nu)[:2]
        assert np.allclose(moved, wanted, atol=1e-12)
    assert "v = u(\\theta)\\cdot\\dot p_1" in CH3 and "\\omega = n(\\theta)\\cdot\\dot p_1 / d" in CH3


# --- chapter 3: what the redundancy widget shows -------------------------------------------------------

def redundancy_run(**changes):
    overrides = {"configuration." + key: value for key, value in changes.items()}
    return run(load_file(SCENARIOS / "mm_redundancy.yaml", overrides))


def test_the_things_to_try_of_the_redundancy_widget():
    text = CH3.split("## Try it: move while the hand stays still")[1].split("## What redundancy is for")[0]
    # elbow stretched, arm ahead: rank 3, smallest singular value above the printed bound, no drive
    trace = redundancy_run(q1=0.0, q3=0.0)
    bound = number(text, r"smallest\s+singular value stays above ([\d.]+)")
    assert trace.metrics["rank"] == 3 and min(trace.metrics["singular_values"]) > bound
    assert "cannot compensate the base's driving" in trace.status["reason"]
    # the waist back to the scenario's 0.4: the drive direction turns at -1/(d tan q1) per metre
    q1 = load_file(SCENARIOS / "mm_redundancy.yaml").values["configuration"]["q1"]
    assert number(text, r"\*\*q1 waist\*\* back to ([\d.]+)") == q1
    trace = redundancy_run(q3=0.0)
    turn = trace.metrics["null_direction"][1]
    assert trace.status["reason"] is None and trace.metrics["rank"] == 3
    assert abs(turn + 1.0 / (THESIS.arm_offset * math.tan(q1))) < 1e-9
    assert_printed(turn, r"about (-[\d.]+) rad per metre of driving", text)
    # the shoulder singularity, with the sliders' values: drive survives, no turning in it, rank 3
    trace = redundancy_run(q1=0.0, q2=0.79, q3=1.57)
    direction = trace.metrics["null_direction"]
    assert trace.status["reason"] is None and trace.metrics["rank"] == 3
    assert direction[0] == 1.0 and abs(direction[1]) < 1e-9 and direction[3] > 1.0
    # the arm straight up, with the sliders' values: the smallest singular value nearly vanishes
    trace = redundancy_run(q1=0.0, q2=1.57, q3=0.0)
    smallest = min(trace.metrics["singular_values"])
    printed = number(text, r"falls to about ([\d.]+)")
    assert abs(smallest - printed) < 0.5e-4, (smallest, printed)
    # a longer null motion backwards: the drift stays below a micrometre
    trace = run(load_file(SCENARIOS / "mm_redundancy.yaml", {"null_motion.amount": -0.3}))
    assert "amount** to -0.3" in text and "below a micrometre" in text
    assert trace.metrics["ee_drift_max"] < 1e-6


# --- chapter 4: the bare base ---------------------------------------------------------------------------

CH4 = page("04-dynamics.md")
BASE = CH4.split("## The base alone")[1].split("## Energies of the robot")[0]


def base_rates(v, omega, tau=(0.0, 0.0), params=UGV):
    q = np.zeros(6)
    nu = np.array([v, omega, 0.0, 0.0, 0.0])
    torques = np.array([tau[0], tau[1], 0.0, 0.0, 0.0])
    nu_dot = dynamics.forward(q, nu, torques, params)
    _, lam = dynamics.constrained_accelerations(q, dynamics.nullspace(q) @ nu, torques, params)
    return nu_dot[0], nu_dot[1], float(lam)


def closed_form_lambda(v, omega, tau, params):
    m, inertia, d, r, w = params.m_base, params.I_base, params.arm_offset, params.wheel_radius, params.track_width
    moment = w / (2.0 * r) * (tau[0] - tau[1])
    return m * (inertia * v * omega + d * moment) / (inertia + m * d * d)


def test_the_bare_base_numbers_the_page_prints():
    v = number(BASE, r"driving at \$v = ([\d.]+)\$ m/s")
    omega = number(BASE, r"turning at \$\\omega = ([\d.]+)\$ rad/s with no")
    v_dot, omega_dot, lam = base_rates(v, omega)
    assert_printed(omega_dot, r"gives \$\\dot\\omega = (-[\d.]+)\$ rad/s", BASE)
    assert_printed(-omega_dot, r"and \$\+([\d.]+)\$ rad/s² at", BASE)
    assert_printed(base_rates(-v, omega)[1], r"and \$\+([\d.]+)\$ rad/s² at", BASE)
    assert number(BASE, r"rad/s² at\s+\$v = (-[\d.]+)\$ m/s") == -v
    assert_printed(v_dot, r"\$\\dot v = ([\d.]+)\$ m/s²", BASE)
    assert_printed(lam, r"\$\\lambda = ([\d.]+)\$ N, against", BASE)
    assert_printed(UGV.m_base * v * omega, r"against the\s+([\d.]+) N the same motion", BASE)
    # the page's parameters are the preset's
    assert_printed(UGV.I_base, r"yaw inertia \$I_c = ([\d.]+)\$ kg m²", BASE)
    assert number(BASE, r"mass \$m_c = ([\d.]+)\$ kg") == UGV.m_base
    assert number(BASE, r"\$d = ([\d.]+)\$ m ahead") == UGV.arm_offset


def test_the_m_c_d_v_omega_term_resists_the_turn_driving_forward():
    """The sign the page states: with no track moment, omega decays when v omega > 0 and grows when
    v omega < 0, exactly at the rate -m_c d v omega / (I_c + m_c d^2) of the reduced model."""
    rng = np.random.default_rng(RNG_SEED + 3)
    m, inertia, d = UGV.m_base, UGV.I_base, UGV.arm_offset
    for _ in range(30):
        v, omega = rng.uniform(0.05, 2.0), rng.uniform(0.05, 2.0)
        forward_turn = base_rates(v, omega)[1]
        reverse_turn = base_rates(-v, omega)[1]
        assert forward_turn < 0.0 < reverse_turn
        assert abs(forward_turn + m * d * v * omega / (inertia + m * d * d)) < 1e-9
        assert abs(base_rates(0.0, omega)[0] - d * omega ** 2) < 1e-9  # turning pulls the base forward
    assert "(I_c + m_c d^2)\\,\\dot\\omega + m_c d\\, v\\,\\omega" in BASE
    assert "driving forward resists the turn" in BASE and "pushes it round" not in CH4


def test_the_closed_form_multiplier_is_the_constrained_model_s():
    rng = np.random.default_rng(RNG_SEED + 4)
    centred = UGV.replace(arm_offset=0.0)
    for _ in range(30):
        v, omega = rng.uniform(-2.0, 2.0, 2)
        tau = rng.uniform(-5.0, 5.0, 2)
        assert abs(base_rates(v, omega, tau)[2] - closed_form_lambda(v, omega, tau, UGV)) < 1e-9
        # on the axle: the centripetal force m_c v omega, whatever the torques
        assert abs(base_rates(v, omega, tau, centred)[2] - UGV.m_base * v * omega) < 1e-9
    assert "\\frac{I_c\\, v\\,\\omega + d\\,\\bar\\tau_\\omega}{I_c + m_c d^2}" in BASE


def test_the_steady_turn_of_the_figure_and_its_alt_text():
    """The figure holds v = 0.5 m/s, omega = 1 rad/s steady; its alt text quotes the forces."""
    q = np.zeros(6)
    nu = np.array([0.5, 1.0, 0.0, 0.0, 0.0])
    _, hbar, _ = dynamics.reduced(q, nu, UGV)
    tau = dynamics.actuator_torques(hbar, UGV)
    _, lam = dynamics.constrained_accelerations(q, dynamics.nullspace(q) @ nu, tau, UGV)
    r = UGV.wheel_radius
    alt = re.search(r"id: bare-base-forces.*?alt: \"(.*?)\"\n", CH4, re.DOTALL).group(1)
    assert_printed(tau[0] / r, r"pushes forward with ([\d.]+) N", alt)
    assert_printed(-tau[1] / r, r"backward with ([\d.]+) N", alt)
    assert_printed(float(lam), r"arrow of ([\d.]+) N points left", alt)
    assert_printed(UGV.m_base * nu[0] * nu[1], r"arrow of ([\d.]+) N points left", alt)
    total = (tau[0] + tau[1]) / r
    assert_printed(total, r"\((-[\d.]+), [\d.]+\) N", alt)
    caption = re.search(r"id: bare-base-forces.*?caption: \"(.*?)\"\n", CH4, re.DOTALL).group(1)
    assert "$v = 0.5$ m/s" in caption and "$\\\\omega = 1$ rad/s" in caption


def test_the_power_balance_of_e_bar():
    """E-bar^T nu is the actuator rates (sprockets and joints): power in equals power delivered."""
    rng = np.random.default_rng(RNG_SEED + 5)
    ebar = dynamics.reduced_input_matrix(THESIS)
    for _ in range(10):
        q = rng.uniform(-2.0, 2.0, 6)
        nu, tau = rng.normal(size=5), rng.normal(size=5)
        assert np.allclose(ebar.T @ nu, dynamics.actuator_rates(nu, THESIS), atol=1e-12)
        assert np.allclose(dynamics.nullspace(q).T @ dynamics.input_matrix(q, THESIS), ebar, atol=1e-12)
        power_in = tau @ dynamics.actuator_rates(nu, THESIS)
        power_delivered = (dynamics.input_matrix(q, THESIS) @ tau) @ (dynamics.nullspace(q) @ nu)
        assert abs(power_in - power_delivered) < 1e-9
    assert "W/(2r)" in CH4 and "W/2r" not in CH4


# --- chapter 4: what the widgets show ------------------------------------------------------------------

def dynamic_run(name, overrides=None):
    return run(load_file(SCENARIOS / name, overrides or {}))


def test_the_things_to_try_of_the_free_motion_widget():
    text = CH4.split("## Try it: free motion")[1].split("## Try it: a torque pulse")[0]
    baked, coarse = dynamic_run("mm_free_motion.yaml"), dynamic_run("mm_free_motion.yaml", {"simulation.dt": 0.04})
    before = number(text, r"from about \$([\d.]+)\\times10\^\{-6\}\$ J") * 1e-6
    after = number(text, r"J to about ([\d.]+) J")
    assert abs(abs(baked.metrics["total_energy_change"]) - before) < 0.5e-6
    assert abs(abs(coarse.metrics["total_energy_change"]) - after) < 0.05
    assert coarse.metrics["max_constraint_violation"] > 1000 * baked.metrics["max_constraint_violation"]
    assert number(text, r"\*\*time step\*\* to ([\d.]+) s") == 0.04
    still = dynamic_run("mm_free_motion.yaml", {"initial.nu.omega": 0.0, "initial.nu.dq1": 0.0})
    assert still.metrics["max_constraint_force"] == 0.0 and "exactly\n  0 N" in text
    # backing up feeds the turn: the yaw rate after 1 s, backing and driving forward
    v = number(text, r"\*\*initial v\*\* to (-[\d.]+) m/s")
    scenario = load_file(SCENARIOS / "mm_free_motion.yaml")
    assert v == -scenario.values["initial"]["nu"]["v"]
    assert number(text, r"grown from ([\d.]+) to") == scenario.values["initial"]["nu"]["omega"]
    for trace, pattern in ((dynamic_run("mm_free_motion.yaml", {"initial.nu.v": v}), r"to about ([\d.]+) rad/s, where"),
                           (baked, r"fallen to about\s+([\d.]+) rad/s")):
        t = trace.series["t"]
        omega = float(np.interp(1.0, t, trace.series["nu"][:, 1]))
        assert_printed(omega, pattern, text)


def test_the_things_to_try_of_the_torque_pulse_widget():
    text = CH4.split("## Try it: a torque pulse")[1].split("## Limits of the model")[0]
    scenario = load_file(SCENARIOS / "mm_torque_pulse.yaml")
    parameters = scenario.values["robot"]["parameters"]
    assert number(text, r"adds ([\d.]+) N m s/rad at each\s+joint") == parameters["joint_viscous"]
    assert number(text, r"and ([\d.]+) N m s/rad at each sprocket") == parameters["track_viscous"]
    equal = number(text, r"\*\*tau_R\*\* and \*\*tau_L\*\* both to ([\d.]+) N m")
    trace = dynamic_run("mm_torque_pulse.yaml", {"controller.amplitude.tau_R": equal,
                                                 "controller.amplitude.tau_L": equal})
    assert trace.metrics["max_constraint_force"] == 0.0
    assert np.allclose(trace.series["nu"][:, 1], 0.0)
    amplitude = scenario.values["controller"]["amplitude"]
    baked = dynamic_run("mm_torque_pulse.yaml")
    swapped = dynamic_run("mm_torque_pulse.yaml", {"controller.amplitude.tau_R": amplitude["tau_L"],
                                                   "controller.amplitude.tau_L": amplitude["tau_R"]})
    assert "**tau_R** to {:g} and **tau_L** to {:g} N m".format(amplitude["tau_L"], amplitude["tau_R"]) in text
    assert abs(swapped.metrics["max_constraint_force"] - baked.metrics["max_constraint_force"]) < 1e-9
    assert np.allclose(swapped.series["lambda"], -baked.series["lambda"], atol=1e-9)
    assert np.allclose(swapped.series["ee"][:, 1], -baked.series["ee"][:, 1], atol=1e-9)
    assert_printed(swapped.metrics["max_constraint_force"], r"same largest\s+sideways force, ([\d.]+) N", text)
    no_shoulder = dynamic_run("mm_torque_pulse.yaml", {"controller.amplitude.tau2": 0.0})
    assert no_shoulder.metrics["energy_balance_error"] < 1e-4


def test_both_chapters_end_with_limits_and_a_summary_before_the_numbers():
    for text in (CH3, CH4):
        headings = re.findall(r"^## (.+)$", text, re.MULTILINE)
        tail = [h for h in headings if h in ("Limits of the model", "Summary", "Where each number comes from")]
        assert tail[:2] == ["Limits of the model", "Summary"], headings
        bullets = re.findall(r"^- ", text.split("## Summary")[1].split("## Where")[0], re.MULTILINE)
        assert 4 <= len(bullets) <= 7
        assert text.count("Things to try") == text.count("type: scenario")
