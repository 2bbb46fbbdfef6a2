"""The numbers chapter 11 (a team carrying a payload: paper 2's slave side) states: each computed here with the
lab's code and read out of the page text where the page prints it, so that neither the prose nor the lab can
change alone.  The runs are the session's shared ones (conftest.claim_runs), in the lab's engine without the
comparison unless a check needs pymunk; the sources chapter's team-transport item and the notation table's team
rows are checked against the scenario files and the code they name.
"""
import math
import re

import numpy as np
import pytest

from conftest import ROOT, SCENARIOS, claim_runs, pymunk_world_class
from page_text import NUMBER, ChapterText, find, item, says, shown
from mmlab.control import adaptation, consensus
from mmlab.control import team_transport as law
from mmlab.control.delay import DelayLine
from mmlab.model import planar_dynamics as dyn
from mmlab.params import planar_preset
from mmlab.scenarios import graph, load_file
from mmlab.scenarios.load import ScenarioError
from mmlab.scenarios.team_transport import adjacency, grasp_points, weights
from mmlab.sim import preflight
from mmlab.sim import team_transport as team

CH11 = (ROOT / "pages" / "11-team-transport.md").read_text(encoding="utf-8")
SOURCES = (ROOT / "pages" / "90-sources.md").read_text(encoding="utf-8")
NOTATION = (ROOT / "pages" / "91-notation.md").read_text(encoding="utf-8")
NO_COMPARE = {"simulation.compare_engine": "none"}
DEFAULT, SKEWED, SQUEEZE, NAIVE = ("team_transport.yaml", "team_transport_skewed.yaml", "team_transport_squeeze.yaml",
                                   "team_transport_naive.yaml")
CONSENSUS, PINNED, TURNING, SIX = ("team_transport_consensus.yaml", "team_transport_pinned.yaml",
                                   "team_transport_turning.yaml", "team_transport_six.yaml")


# --- reading the page -----------------------------------------------------------------------------------------

PAGE = ChapterText(CH11)
step, things_to_try, widgets = PAGE.step, PAGE.things_to_try, PAGE.widgets


def sources_item(anchor):
    start = SOURCES.index("{#" + anchor + "}")
    end = re.search(r"\n##", SOURCES[start:])
    return SOURCES[start:] if end is None else SOURCES[start:start + end.start()]


def run(name, overrides=None):
    """The session's shared run of ``name`` with ``overrides``, without the comparison engine."""
    return claim_runs().run(name, dict(NO_COMPARE, **(overrides or {})))


def value(path, name=DEFAULT):
    return load_file(SCENARIOS / name).get(path)


def values(name=DEFAULT, overrides=None):
    return load_file(SCENARIOS / name, overrides).values


def start_terms(name=DEFAULT):
    """(values, params, robots' q, payload pose, operational-space terms at rest) at the start of ``name``."""
    v = values(name)
    params = team.robot_params(v)
    q, pose = team.start(v, params)
    ops, _ = law.operational_space(q, np.zeros((len(q), 4)), params)
    return v, params, q, pose, ops


def rms_force(trace, k, axis=None):
    f = trace.series["force_{}".format(k)]
    return float(np.sqrt(np.mean(f[:, axis] ** 2))) if axis is not None else float(np.sqrt(np.mean(np.sum(f ** 2,
                                                                                                          axis=1))))


# --- the widgets: their scenarios, views and controls exist ------------------------------------------------------

def test_every_widget_names_a_team_scenario_its_views_and_controls_that_exist():
    from mmlab.viz.team_transport import payload
    from mmlab.worker import control_specs

    found = widgets()
    assert set(found) == {"skewed", "squeeze", "naive", "consensus", "pinned", "team", "turning", "six"}
    short = run(DEFAULT, {"simulation.duration": 0.1})
    views = set(payload(claim_runs().scenario(DEFAULT, NO_COMPARE), short)["views"])
    for widget, spec in found.items():
        scenario = load_file(SCENARIOS / spec["scenario"])
        assert scenario.kind == "team_transport"
        assert set(spec["views"]) <= views, (widget, set(spec["views"]) - views)
        specs = control_specs(scenario, spec["controls"])
        assert [s["path"] for s in specs] == spec["controls"]
        # every widget is followed by its predict-observe-explain list
        tries = things_to_try(widget) if widget != "consensus" else things_to_try("consensus")
        assert "*Observe:*" in tries and ("*Why:*" in tries or widget == "pinned"), widget


# --- a team, one payload -------------------------------------------------------------------------------------------

def test_the_default_team_as_the_page_states_it():
    text = step("A team, one payload")
    v, params, q, pose, _ = start_terms()
    paper = planar_preset("planar-paper2")
    assert v["robot"]["preset"] == "planar-paper2" and params == paper
    found = find(r"\$N = (\d)\$ of paper 2's robots \(its Table 1: ([\d.]+) m links of (\d+) kg, a (\d+) kg base on "
                 r"wheels of radius ([\d.]+) m", text)
    assert int(found.group(1)) == v["team"]["count"] == 3
    assert float(found.group(2)) == paper.l_a == paper.l_b and float(found.group(3)) == paper.m_a == paper.m_b
    assert float(found.group(4)) == paper.m_base and float(found.group(5)) == paper.wheel_radius
    found = find(r"hold a (\d+) kg plate ([\d.]+) m across\. The pins sit ([\d.]+) m from the plate's centre, (\d+)° "
                 r"apart, robot 0's at the top", text)
    assert float(found.group(1)) == v["payload"]["mass"] and float(found.group(2)) == v["payload"]["side"]
    points = np.array(grasp_points(v))
    assert np.allclose(np.hypot(points[:, 0], points[:, 1]), float(found.group(3)))
    angles = np.degrees(np.arctan2(points[:, 1], points[:, 0]))
    assert np.allclose(np.diff(angles) % 360.0, float(found.group(4)))
    assert abs(angles[0] - 90.0) < 1e-9                                    # robot 0's pin at the top
    found = find(r"its arm base (\d+) m out, so that every elbow starts bent at \$q_2 = ([\d.]+)°\$", text)
    assert float(found.group(1)) == v["team"]["arm_base_distance"]
    assert all(shown(math.degrees(q2), found.group(2)) for q2 in q[:, 4])
    found = find(r"The plate rests for ([\d.]+) s .*? then follows a path along \$x\$ at ([\d.]+) m/s with a sideways "
                 r"sway of ([\d.]+) m every (\d+) s, reached over a (\d+) s ramp, for (\d+) s in all", text)
    ref = v["reference"]
    assert [float(x) for x in found.groups()] == [ref["start_time"], ref["speed"], ref["amplitude"],
                                                  1.0 / ref["frequency"], ref["ramp"], v["simulation"]["duration"]]
    assert ref["direction"] == 0.0 and ref["heading_amplitude"] == 0.0
    assert float(find(r"one step every (\d+) ms", text).group(1)) / 1000 == v["simulation"]["dt"]
    # the plate's yaw inertia m_o L_o^2 / 6 is the engines' plate's
    world = team.make_world(dict(v, simulation=dict(v["simulation"], engine="lab")), "lab")
    assert abs(world.beam.inertia - v["payload"]["mass"] * v["payload"]["side"] ** 2 / 6.0) < 1e-12
    assert says("whose yaw inertia about its centre is $I_o = m_o L_o^2/6$", text)


# --- the grasp map and the weighted pseudo-inverse ---------------------------------------------------------------

def test_the_grasp_map_its_rank_and_the_pseudo_inverse():
    v, _, _, pose, _ = start_terms()
    points = grasp_points(v)
    grasp = law.grasp_map(pose[2], points)
    assert says("$A$ is the **grasp map**, $3\\times 2N$: six columns for the default team", step("The grasp map"))
    assert grasp.shape == (3, 6) and np.linalg.matrix_rank(grasp) == 3
    # G_k^T maps the plate's twist to the pin's velocity: finite differences of the pin's position
    twist, dt = np.array([0.3, -0.2, 0.7]), 1e-7
    for k, (a, b) in enumerate(points):
        moved = law.grasp_offsets(pose[2] + twist[2] * dt, [(a, b)])[0] + twist[:2] * dt
        assert np.allclose((moved - law.grasp_offsets(pose[2], [(a, b)])[0]) / dt,
                           grasp[:, 2 * k:2 * k + 2].T @ twist, atol=1e-6)
    text = step("The weighted pseudo-inverse")
    sharp = law.weighted_pseudo_inverse(grasp, weights(v))
    assert np.allclose(grasp @ sharp, np.eye(3), atol=1e-12)
    # Q = I and symmetric pins: a force shared in thirds, a moment as forces across each radius
    force = law.distribute([3.0, 0.0, 0.0], pose[2], points, weights(v))
    assert np.allclose(force, [[1.0, 0.0]] * 3, atol=1e-12) and says("a third each", text)
    r = law.grasp_offsets(pose[2], points)
    moment = law.distribute([0.0, 0.0, 2.0], pose[2], points, weights(v))
    assert np.allclose(moment, 2.0 * np.stack((-r[:, 1], r[:, 0]), axis=1) / np.sum(r ** 2), atol=1e-12)
    # the stationarity condition with mu = [F / sum(1/w), 0] for a force through the 1/w-weighted centre
    w = np.array([1.0, 2.0, 0.5])
    centre = np.sum(r / w[:, None], axis=0) / np.sum(1.0 / w)
    f = np.array([2.0, -1.0])
    wrench = np.array([f[0], f[1], centre[0] * f[1] - centre[1] * f[0]])
    u = law.distribute(wrench, pose[2], points, w)
    assert np.allclose(u, np.outer((1.0 / w) / np.sum(1.0 / w), f), atol=1e-12)
    # eq. 72 without its inverse: (A A^T)^2 for Q = I
    found = find(r"\$A A\^T = \\mathrm\{diag\}\((\d), (\d), ([\d.]+)\\ \\mathrm\{m\^2\}\)\$, so \$A A\^\{\\sharp\}\$ has "
                 r"(\d), (\d) and ([\d.]+) on its diagonal: a force would come out nine times too large and a moment at "
                 r"([\d.]+) of what was asked", text)
    gram = grasp @ grasp.T
    assert np.allclose(gram, np.diag(np.diag(gram)), atol=1e-12)
    assert all(shown(x, t) for x, t in zip(np.diag(gram), found.groups()[:3]))
    wrong = grasp @ (grasp.T @ gram)
    assert all(shown(x, t) for x, t in zip(np.diag(wrong), found.groups()[3:6]))
    assert shown(wrong[2, 2], found.group(7)) and shown(wrong[0, 0], "9")


def test_the_grasp_map_figure_is_the_distribution_the_alt_text_states():
    from mmlab.figures import team as figure

    points, offsets, split, squeeze = figure.drawn_distribution()
    assert squeeze == value("distribution.squeeze", SQUEEZE)
    v = values()
    grasp = law.grasp_map(0.0, points)
    assert np.allclose(grasp @ split.forces.reshape(-1), figure.DRAWN_WRENCH, atol=1e-12)
    assert np.abs(grasp @ split.internal.reshape(-1)).max() < 1e-12
    assert np.allclose(np.hypot(*split.internal.T), squeeze)            # symmetric pins: the projection keeps 20 N
    alt = find(r"id: team-grasp-map\n.*?alt: \"(.*?)\"\n", CH11).group(1)
    found = find(r"an arrow shows the wrench asked of the plate, (\d+) N along x, with a curved arrow for its (\d+) N m "
                 r"moment", alt)
    assert (float(found.group(1)), 0.0, float(found.group(2))) == figure.DRAWN_WRENCH
    found = find(r"three pins ([\d.]+) m from the centre", alt)
    assert float(found.group(1)) == v["team"]["grasp_radius"]
    found = find(r"(\d+) N long, points towards the centre", alt)
    assert float(found.group(1)) == squeeze
    found = find(r"each robot's total force, ([\d.]+), ([\d.]+) and ([\d.]+) N", alt)
    assert all(shown(np.hypot(*split.forces[k]), found.group(k + 1)) for k in range(3))
    assert says("the internal forces span 3 dimensions", alt) and 2 * len(points) - 3 == 3
    svg = figure.grasp_map_figure()
    assert "2N − 3 = 3" in svg and "{:.1f} N".format(np.hypot(*split.forces[1])) in svg


# --- the skewed Q ------------------------------------------------------------------------------------------------

def test_the_skewed_widgets_things_to_try():
    tries = things_to_try("skewed")
    skewed = run(SKEWED)
    w = weights(values(SKEWED))
    text = item(tries, "weights Q")
    found = find(r"as in the file, (\d), (\d), (\d)\. Predict each robot's share of the push along \$x\$ from "
                 r"\$1/w_k\$ alone: ([\d.]+), ([\d.]+), ([\d.]+)\. \*Observe:\* the RMS forces along \$x\$ stand as "
                 r"([\d.]+) : 1 : ([\d.]+), robot 1 carrying most and robot 2 a third of it, as \$A\^\{\\sharp\}\$ at the "
                 r"start predicts \(([\d.]+) : 1 : ([\d.]+)\)", text)
    assert [float(x) for x in found.groups()[:3]] == w
    inverse = (1.0 / np.array(w)) / np.sum(1.0 / np.array(w))
    assert all(shown(inverse[k], found.group(4 + k)) for k in range(3))
    measured = np.array([rms_force(skewed, k, 0) for k in range(3)])
    assert np.argmax(measured) == 1 and np.argmin(measured) == 2
    measured /= measured.max()
    predicted = law.distribute([1.0, 0.0, 0.0], 0.0, grasp_points(values(SKEWED)), w)[:, 0]
    predicted /= predicted.max()
    assert shown(measured[0], found.group(7)) and shown(measured[2], found.group(8))
    assert shown(predicted[0], found.group(9)) and shown(predicted[2], found.group(10))
    assert np.allclose(measured, predicted, rtol=1e-3, atol=0.0)           # measured within 4e-5
    # Q = I: a third each, the same path
    text = item(tries, "weights Q", 2)
    even = run(SKEWED, {"distribution.weights": [1.0]})
    shares = np.array([rms_force(even, k, 0) for k in range(3)])
    assert np.allclose(shares / shares.sum(), 1.0 / 3.0, atol=1e-4)
    gap = float(np.abs(even.series["payload"][:, :2] - skewed.series["payload"][:, :2]).max())
    bound = find(r"the plate's path is the same as with 1, 1, 3 to within " + NUMBER + " m", text).group(1)
    assert gap <= float(bound.replace("−", "-"))                         # measured 2.0e-9 m
    # the sway back on
    text = item(tries, "sway amplitude")
    found = find(r"from 0 to ([\d.]+) m\..*?\|u\| RMS ([\d.]+), ([\d.]+) and ([\d.]+) N for robots 0, 1 and 2", text)
    assert value("reference.amplitude", SKEWED) == 0.0
    swaying = run(SKEWED, {"reference.amplitude": float(found.group(1))})
    sizes = [rms_force(swaying, k) for k in range(3)]
    assert all(shown(sizes[k], found.group(2 + k)) for k in range(3))
    assert np.argmin(sizes) == 2 and sizes[0] > sizes[1]


# --- internal forces and the squeeze -----------------------------------------------------------------------------

def test_the_internal_forces_their_dimension_and_the_projector():
    text = step("Internal forces and the squeeze")
    for name, dim in ((DEFAULT, 3), (SIX, 9)):
        v, _, _, pose, _ = start_terms(name)
        grasp = law.grasp_map(pose[2], grasp_points(v))
        assert grasp.shape[1] - np.linalg.matrix_rank(grasp) == dim
    assert says("3 for the default team, 9 for six robots", text)
    # two robots: one direction, along the line joining the pins
    points = [(0.4, 0.1), (-0.3, -0.2)]
    null = np.linalg.svd(law.grasp_map(0.2, points))[2][3]
    r = law.grasp_offsets(0.2, points)
    line = (r[1] - r[0]) / np.linalg.norm(r[1] - r[0])
    assert np.allclose(null[:2], -null[2:], atol=1e-12) and abs(abs(null[:2] @ line) - np.linalg.norm(null[:2])) < 1e-12
    # P's properties, with the skewed weights (oblique)
    v = values(SKEWED)
    grasp = law.grasp_map(0.0, grasp_points(v))
    p = law.internal_projector(grasp, weights(v))
    q = np.diag(np.repeat(weights(v), 2))
    assert np.abs(grasp @ p).max() < 1e-12 and np.allclose(p @ p, p, atol=1e-12)
    assert abs(np.trace(p) - 3.0) < 1e-12 and np.allclose(q @ p, (q @ p).T, atol=1e-12)
    assert not np.allclose(p, p.T, atol=1e-6)
    # eq. 73's alternating signs for three robots: a net push f_d
    f = np.array([1.0, 0.0])
    alternating = np.concatenate((f, -f, f))
    points = grasp_points(values())
    net = law.grasp_map(0.0, points) @ alternating
    assert np.allclose(net[:2], f, atol=1e-12)
    assert says("with three robots the forces add up to $f_d$ itself, a net push on the plate, 1 N of net force for "
                "every newton of $f_d$", text)
    # for symmetric pins the projection of the inward pushes changes nothing; for bunched ones it does
    raw = 5.0 * (-r_unit(points))
    assert np.allclose(law.squeeze_forces(0.0, points, 5.0, [1.0] * 3), raw.reshape(-1), atol=1e-12)
    bunched = [(0.5, 0.0), (0.4, 0.3), (0.4, -0.3)]
    inward = np.mean(bunched, axis=0) - np.array(bunched)
    raw = 5.0 * inward / np.linalg.norm(inward, axis=1)[:, None]
    assert np.abs(law.grasp_map(0.0, bunched) @ raw.reshape(-1)).max() > 0.1
    assert np.abs(law.grasp_map(0.0, bunched) @ law.squeeze_forces(0.0, bunched, 5.0, [1.0] * 3)).max() < 1e-12


def r_unit(points):
    points = np.asarray(points, dtype=float)
    return points / np.linalg.norm(points, axis=1)[:, None]


def test_the_squeeze_widgets_things_to_try():
    tries = things_to_try("squeeze")
    default, squeeze = run(DEFAULT), run(SQUEEZE)
    f_d = value("distribution.squeeze", SQUEEZE)
    text = item(tries, "squeeze f_d")
    found = find(r"as in the file, (\d+) N\..*?the commanded internal force is ([\d.]+) N RMS, \$20\\sqrt3\$, and the "
                 r"engine measures ([\d.]+) N at the pins; the plate's path is the default run's to within " + NUMBER
                 + " m", text)
    assert float(found.group(1)) == f_d
    assert shown(squeeze.metrics["internal_rms_command"], found.group(2)) and shown(f_d * math.sqrt(3), found.group(2))
    assert shown(squeeze.metrics["internal_rms_measured"], found.group(3))
    gap = float(np.abs(squeeze.series["payload"][:, :2] - default.series["payload"][:, :2]).max())
    assert shown(gap, found.group(4))                                        # measured 1.1e-8 m
    text = item(tries, "squeeze f_d", 2)
    found = find(r"to (−\d+) N\..*?the internal force is ([\d.]+) N RMS again", text)
    stretch = run(SQUEEZE, {"distribution.squeeze": float(found.group(1).replace("−", "-"))})
    assert shown(stretch.metrics["internal_rms_measured"], found.group(2))
    assert shown(stretch.metrics["internal_rms_command"], found.group(2))
    assert np.abs(stretch.series["payload"][:, :2] - default.series["payload"][:, :2]).max() < 1e-7
    # outward: the stretch's internal part points away from the centre
    inward = -law.grasp_offsets(0.0, grasp_points(values()))
    assert all(float(stretch.series["internal_command_{}".format(k)][5] @ inward[k]) < 0.0 for k in range(3))
    text = item(tries, "squeeze f_d", 3)
    found = find(r"the robots command none \(" + NUMBER + r" N, rounding\), yet the engine measures ([\d.]+) N RMS at the "
                 r"pins", text)
    assert default.metrics["internal_rms_command"] < 1e-15                 # rounding: measured 3.1e-17 N
    assert shown(default.metrics["internal_rms_command"], found.group(1))
    assert shown(default.metrics["internal_rms_measured"], found.group(2))
    # why: the three end effectors' inertias point three ways, so a share by Q is not a share by Lambda_e
    _, _, _, _, ops = start_terms()
    assert not np.allclose(ops.inertia[0], ops.inertia[1], atol=1e-3)


# --- each robot's own loop: operational space ---------------------------------------------------------------------

def test_the_operational_space_law_makes_the_end_effector_a_mass_pushed_by_its_force():
    """Independently of operational_space_torques' own algebra: its torques put into the reduced model with a
    payload force lambda give the end effector the acceleration Lambda_e^-1 (u_k + lambda) (to 1e-10), and the
    null-space acceleration moves the robot without moving the end effector."""
    params = planar_preset("planar-paper2")
    rng = np.random.RandomState(11)
    for _ in range(5):
        q = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3), rng.uniform(-1, 1),
                      rng.uniform(0.5, 2.5)])
        nu = rng.uniform(-0.5, 0.5, 4)
        u, lam, null = rng.uniform(-5, 5, 2), rng.uniform(-5, 5, 2), rng.uniform(-1, 1, 4)
        tau, ops = law.operational_space_torques(q, nu, u, null, params)
        red = dyn.reduced(q, nu, params)
        jac = ops.jacobian
        nu_dot = np.linalg.solve(red.mass, dyn.reduced_input_matrix(params) @ tau - red.bias + jac.T @ lam)
        ee_acc = jac @ nu_dot + law.ee_acceleration_bias(q, nu, params)
        assert np.allclose(ee_acc, np.linalg.solve(ops.inertia, u + lam), atol=1e-10)
        # dynamically consistent: J Mbar^-1 Pi^T = 0, and Mbar^-1 Pi^T Mbar = Pi
        assert np.abs(jac @ np.linalg.solve(red.mass, ops.projector.T)).max() < 1e-10
        assert np.allclose(np.linalg.solve(red.mass, ops.projector.T @ red.mass), ops.projector, atol=1e-10)
        assert np.abs(jac @ ops.projector).max() < 1e-10
    text = step("Each robot's own loop: operational space")
    _, _, _, _, ops = start_terms()
    eig = np.array([np.linalg.eigvalsh(m) for m in ops.inertia])
    found = find(r"the three \$\\Lambda_e\$ are the same matrix turned three ways, with eigenvalues ([\d.]+) and ([\d.]+) "
                 r"kg", text)
    assert np.allclose(eig, eig[0], atol=1e-9)
    assert shown(eig[0, 0], found.group(1)) and shown(eig[0, 1], found.group(2))
    turn = np.array([[math.cos(2 * math.pi / 3), -math.sin(2 * math.pi / 3)],
                     [math.sin(2 * math.pi / 3), math.cos(2 * math.pi / 3)]])
    assert np.allclose(turn @ ops.inertia[0] @ turn.T, ops.inertia[1], atol=1e-9)
    assert float(find(r"its base's (\d+) kg hidden", text).group(1)) == planar_preset("planar-paper2").m_base


def test_the_team_as_one_body_at_the_default_start():
    v, _, _, pose, ops = start_terms()
    points = grasp_points(v)
    known, _ = law.object_model(pose[2], 0.0, points, ops.inertia)
    pay = v["payload"]
    total, _ = law.object_model(pose[2], 0.0, points, ops.inertia, pay["mass"], pay["mass"] * pay["side"] ** 2 / 6)
    text = step("Each robot's own loop: operational space")
    found = find(r"\$M_S = \\mathrm\{diag\}\(([\d.]+)\\ \\mathrm\{kg\}, ([\d.]+)\\ \\mathrm\{kg\}, ([\d.]+)\\ "
                 r"\\mathrm\{kg\\,m\^2\}\)\$: the (\d+) kg plate plus ([\d.]+) kg of end effectors", text)
    assert np.allclose(total, np.diag(np.diag(total)), atol=1e-9)
    assert all(shown(total[i, i], found.group(i + 1)) for i in range(3))
    assert float(found.group(4)) == pay["mass"] and shown(known[0, 0], found.group(5))
    # c_S from the pins' centripetal accelerations: compare with the code's object_model at a turning plate
    omega = 0.4
    _, bias = law.object_model(0.3, omega, points, ops.inertia)
    expected = np.zeros(3)
    grasp = law.grasp_map(0.3, points)
    r = law.grasp_offsets(0.3, points)
    for k in range(3):
        expected -= omega ** 2 * grasp[:, 2 * k:2 * k + 2] @ ops.inertia[k] @ r[k]
    assert np.allclose(bias, expected, atol=1e-12)


# --- the object-level law -----------------------------------------------------------------------------------------

def test_the_object_laws_values_and_what_the_default_run_gives():
    text = step("The object-level law")
    oc = values()["object_control"]
    found = find(r"\$k_\{s1\} = \\mathrm\{diag\}\((\d+), (\d+)\)\$ s⁻¹ and \$K_d = \\mathrm\{diag\}\((\d+), (\d+)\)\$ N s/m, "
                 r"with (\d+) s⁻¹ and (\d+) N m s/rad on the heading", text)
    assert [float(x) for x in found.groups()] == oc["k_s1"] + oc["K_d"] + [oc["k_s1_heading"], oc["K_d_heading"]]
    gains, initial = team._object_gains(values())
    rest = adaptation.robust_gain(gains.lower, gains.upper, float(np.linalg.norm(law.payload_regressor([0.0] * 3))),
                                  gains.sigma)
    found = find(r"With \$\\sigma_o = (\d+)\$ N m/s its gain is (\d+) N s/m at rest", text)
    assert float(found.group(1)) == oc["robust_sigma"] and shown(rest, found.group(2))
    default = run(DEFAULT)
    m = default.metrics
    found = find(r"keeps the plate within " + NUMBER + r" m of its reference \(" + NUMBER + r" m RMS\)", text)
    assert shown(m["object_error_max"], found.group(1)) and shown(m["object_error_rms"], found.group(2))
    found = find(r"from ([\d.]+) to ([\d.]+) kg against the true (\d+) kg", text)
    assert float(found.group(1)) == initial[0] and shown(m["mass_estimate_end"], found.group(2))
    assert float(found.group(3)) == values()["payload"]["mass"]
    # the run's largest sliding variable on x and y (the error's rate by central differences)
    k_s1 = np.array(oc["k_s1"])
    err = default.series["error"][:, :2]
    s = np.gradient(err, default.series["t"], axis=0) + k_s1 * err
    found = find(r"which the feedback keeps at most " + NUMBER + " m/s", text)
    assert shown(np.abs(s).max(), found.group(1))                            # measured 9.7e-4 m/s


def _staircase_filter(tau, dt, inputs):
    """H_r = 1/(tau s + 1)^2 stepped exactly with each input held over its step (a staircase; the lab's filter ramps
    it): the accelerations at the steps' ends."""
    a = 1.0 / tau
    z = v = 0.0
    out = []
    for u in inputs:
        e0, ed0 = z - u, v
        c = ed0 + a * e0
        decay = math.exp(-a * dt)
        e, ed = (e0 + c * dt) * decay, (c - a * (e0 + c * dt)) * decay
        z, v = u + e, ed
        out.append(-a * a * e - 2.0 * a * ed)
    return out


def test_the_reference_filter_held_as_a_ramp_and_as_a_staircase():
    text = step("The object-level law")
    v = values()
    tau, dt, speed = v["reference"]["filter_time_constant"], v["simulation"]["dt"], v["reference"]["speed"]
    found = find(r"with \$T_r = (\d+)\$ ms, as short as the control step", text)
    assert float(found.group(1)) / 1000 == tau == dt
    ramp = [speed * k * dt for k in range(1, 400)]
    staircase = _staircase_filter(tau, dt, ramp)[-1]
    held = law.ReferenceFilter(tau, [0.0])
    for target in ramp:
        _, _, acceleration = held.step([target], dt)
    assert abs(acceleration[0]) < 1e-10
    found = find(r"the ramp of the default path's ([\d.]+) m/s comes out with an acceleration of (−[\d.]+) m/s² at every "
                 r"sample, where the truth is zero: with \$M_S\$'s ([\d.]+) kg, (\d+) N of wrong feed-forward", text)
    assert float(found.group(1)) == speed
    assert shown(staircase, found.group(2))                                  # −6.77 m/s^2
    _, _, _, _, ops = start_terms()
    m_s = law.object_model(0.0, 0.0, grasp_points(v), ops.inertia, v["payload"]["mass"])[0][0, 0]
    assert shown(m_s, found.group(3)) and shown(m_s * abs(staircase), found.group(4))


# --- the naive split -------------------------------------------------------------------------------------------

def test_the_naive_splits_wrench_and_its_sampled_loop():
    """The naive split's A U is N u_S's force and no moment; its runs as the widget's items state them: the
    per-step factor of the y channel's velocity feedback predicted from the law's gains and M_S, against the growth
    the run measures."""
    v = values(NAIVE)
    points = grasp_points(v)
    u = law.distribute([2.0, -1.0, 0.7], 0.0, points, weights(v), mode="naive")
    wrench = law.grasp_map(0.0, points) @ u.reshape(-1)
    assert np.allclose(wrench, [6.0, -3.0, 0.0], atol=1e-12)                 # N times the force, no moment
    tries = things_to_try("naive")
    naive = run(NAIVE)
    text = item(tries, "mode")
    found = find(r"the run stops at ([\d.]+) s, before the path even starts, with robot (\d)'s arm folded; the wrench "
                 r"grows from rounding noise by a factor of about (−[\d.]+) per step", text)
    assert naive.status["diverged"] and shown(naive.status["diverged_at"], found.group(1))
    assert naive.status["diverged_at"] < v["reference"]["start_time"]
    assert "robot {}'s arm".format(found.group(2)) in naive.status["reason"] and "singular" in naive.status["reason"]
    y = naive.series["wrench"][:, 1]
    t = naive.series["t"]
    window = (t > 0.2) & (t < 0.4)                                             # the growth, before the arm folds
    ratios = y[window][1:] / y[window][:-1]
    growth = -math.exp(np.mean(np.log(np.abs(ratios))))
    assert np.all(ratios < 0.0) and shown(growth, found.group(3))              # measured -1.48
    # the prediction from the law's gains
    _, _, _, _, ops = start_terms(NAIVE)
    known = law.object_model(0.0, 0.0, points, ops.inertia)[0][1, 1]
    true = known + v["payload"]["mass"]
    gains, initial = team._object_gains(v)
    rest = adaptation.robust_gain(gains.lower, gains.upper, float(np.linalg.norm(law.payload_regressor([0.0] * 3))),
                                  gains.sigma)
    c = (known + initial[0]) * gains.k_s1[1] + gains.K_d[1] + rest
    dt = v["simulation"]["dt"]
    found = find(r"is \$c = .*? = (\d+)\$ N s/m, against a true mass of ([\d.]+) kg\..*?: ([\d.]+) with \$N = 1\$, the "
                 r"weighted split, but (−[\d.]+) with \$N = 3\$", text)
    assert shown(c, found.group(1)) and shown(true, found.group(2))
    assert shown(1.0 - dt * c / true, found.group(3)) and shown(1.0 - 3 * dt * c / true, found.group(4))
    assert abs(growth / (1.0 - 3 * dt * c / true) - 1.0) < 0.05               # the estimate within 5 % of the run
    # a finer step
    text = item(tries, "control period")
    found = find(r"to ([\d.]+) ms\..*?the plate within " + NUMBER + r" m of its path, and the internal force at the pins "
                 r"is ([\d.]+) N RMS, the weighted split's\. \*Why:\* at [\d.]+ ms the factor is (−[\d.]+)", text)
    fine_dt = float(found.group(1)) / 1000
    fine = run(NAIVE, {"simulation.dt": fine_dt})
    assert not fine.status["diverged"]
    assert shown(fine.metrics["object_error_max"], found.group(2))
    assert shown(fine.metrics["internal_rms_measured"], found.group(3))
    assert shown(run(DEFAULT).metrics["internal_rms_measured"], found.group(3))
    assert shown(1.0 - 3 * fine_dt * c / true, found.group(4))
    found = find(r"The bound is \$\\Delta t < 2M_\{S,yy\}/\(N c\) = ([\d.]+)\$ ms: at (\d+) ms the naive run completes, at "
                 r"([\d.]+) ms it does not", text)
    assert shown(1000 * 2.0 * true / (3 * c), found.group(1))
    assert not run(NAIVE, {"simulation.dt": float(found.group(2)) / 1000}).status["diverged"]
    assert run(NAIVE, {"simulation.dt": float(found.group(3)) / 1000}).status["diverged"]
    # no moment: the plate does not turn
    text = item(tries, "heading sway")
    found = find(r"to ([\d.]+) rad, at ([\d.]+) ms\..*?the heading error is ([\d.]+) rad, the whole sway.*?turns the same "
                 r"plate within " + NUMBER + " rad", text)
    stiff = run(NAIVE, {"simulation.dt": float(found.group(2)) / 1000,
                        "reference.heading_amplitude": float(found.group(1))})
    assert not stiff.status["diverged"] and shown(stiff.metrics["heading_error_max"], found.group(3))
    turning = run(TURNING)
    assert value("reference.heading_amplitude", TURNING) == float(found.group(1))
    assert shown(turning.metrics["heading_error_max"], found.group(4))
    text = item(tries, "mode", 2)
    assert says("at 5 ms the run completes; it is the default run", text)
    assert not run(NAIVE, {"distribution.mode": "weighted"}).status["diverged"]
    found = find(r"a 15 s run at ([\d.]+) ms takes (\d+) steps", step("Try it: every robot pushes everything"))
    assert float(found.group(2)) == round(v["simulation"]["duration"] / (float(found.group(1)) / 1000))


# --- the bases and the graph -----------------------------------------------------------------------------------

def test_the_bases_look_ahead_point_and_tracking_gains():
    text = step("The bases: a look-ahead point in the null space")
    b = values()["bases"]
    assert float(find(r"The default team uses \$d_p = ([\d.]+)\$ m, the arm base", text).group(1)) == b["look_ahead"]
    assert b["look_ahead"] == planar_preset("planar-paper2").arm_offset
    found = find(r"the paper's \$k_\{pv\} = (\d+)\$ s⁻¹ and \$k_\{bp\} = (\d+)\$ s⁻² its poles are (−[\d.]+) and (−[\d.]+) "
                 r"s⁻¹", text)
    assert float(found.group(1)) == b["k_pv"] and float(found.group(2)) == b["k_bp"]
    poles = sorted(np.roots([1.0, b["k_pv"], b["k_bp"]]).real, reverse=True)
    assert shown(poles[0], found.group(3)) and shown(poles[1], found.group(4))
    # the look-ahead point's map from (v', omega') has determinant d_p; at the axle midpoint it is singular
    q, nu = [0.2, -0.1, 0.8, 0.0, 1.0], [0.3, 0.2, 0.0, 0.0]
    acc = law.base_acceleration_for(q, nu, [0.5, -0.2], 0.5)
    c, s = math.cos(q[2]), math.sin(q[2])
    point = np.array([[c, -0.5 * s], [s, 0.5 * c]]) @ acc[:2] + law.look_ahead(q, nu, 0.5)[2]
    assert np.allclose(point, [0.5, -0.2], atol=1e-12)
    assert abs(np.linalg.det(np.array([[c, -0.5 * s], [s, 0.5 * c]])) - 0.5) < 1e-12
    with pytest.raises(ValueError, match="d_p must not be 0"):
        law.base_acceleration_for(q, nu, [0.5, -0.2], 0.0)


def test_the_graphs_of_the_page_and_its_figure():
    text = step("The communication graph")
    ring = adjacency(values())
    assert ring == graph.topology("ring", 3) and value("communication.topology") == "ring"
    assert says("robot 0 hears robot 2, robot 1 hears 0, robot 2 hears 1, each edge delayed by $T_d = 0.2$ s", text)
    assert ring[0][2] > 0 and ring[1][0] > 0 and ring[2][1] > 0 and sum(map(sum, ring)) == 3
    assert value("communication.delay") == 0.2
    assert consensus.laplacian(ring) == [[1.0, 0.0, -1.0], [-1.0, 1.0, 0.0], [0.0, -1.0, 1.0]]
    assert graph.strongly_connected(ring) and graph.spanning_roots(graph.topology("line", 3)) == [0]
    from mmlab.figures import team as figure

    alt = find(r"id: team-graph\n.*?alt: \"(.*?)\"\n", CH11).group(1)
    panels = figure.graph_panels()
    assert panels[0][1] == ring and panels[0][2] == value("communication.delay")
    assert says("L = [1 0 -1; -1 1 0; 0 -1 1]", alt)
    assert graph.spanning_roots(panels[2][1]) == [] and graph.graph_problem(panels[2][1]) is not None
    assert "robot 2 is never heard" in graph.graph_problem(figure.SPLIT_GRAPH)


def _consensus_end(start_velocities, delay, gain, held, seconds=40.0, dt=0.01):
    """Look-ahead velocities as integrators V' = a_p under eq. 61 on paper 2's ring, each channel a DelayLine holding
    ``held`` ("zero" or "oldest", the oldest sample) before its first packet: the velocities after ``seconds``."""
    ring = graph.topology("ring", len(start_velocities))
    v = [tuple(x) for x in start_velocities]
    lines = [DelayLine(dt, max(delay, dt), (0.0, 0.0) if held == "zero" else v[i]) for i in range(len(v))]
    for k in range(int(round(seconds / dt))):
        for i in range(len(v)):
            lines[i].push(k * dt, v[i])
        acc = []
        for i in range(len(v)):
            heard = [lines[j].read(delay) for j in range(len(v)) if ring[i][j] > 0.0]
            acc.append(consensus.consensus_acceleration(v[i], heard, [1.0] * len(heard), gain))
        v = [(v[i][0] + dt * acc[i][0], v[i][1] + dt * acc[i][1]) for i in range(len(v))]
    return np.array(v)


def test_where_pure_consensus_ends_as_the_page_derives_it():
    text = step("Delayed velocity consensus")
    found = find(r"For the ring with \$k_c = (\d+)\$ s⁻¹ and \$T_d = ([\d.]+)\$ s, started at (\d+), (\d+) and (−[\d.]+) m/s "
                 r"along \$x\$ \(average ([\d.]+) m/s\), the lab's delay lines and law give ([\d.]+) m/s with zero held and "
                 r"([\d.]+) m/s with the oldest sample, after (\d+) s", text)
    gain, delay = float(found.group(1)), float(found.group(2))
    assert gain == value("bases.consensus_gain") and delay == value("communication.delay")
    start = [(float(found.group(k).replace("−", "-")), 0.0) for k in (3, 4, 5)]
    assert shown(np.mean([s[0] for s in start]), found.group(6))
    seconds = float(found.group(9))
    zero, oldest = _consensus_end(start, delay, gain, "zero", seconds), _consensus_end(start, delay, gain, "oldest", seconds)
    mean = np.mean(start, axis=0)
    assert np.allclose(zero, mean / (1.0 + gain * delay), atol=1e-4)     # the conserved bracket's prediction
    assert np.allclose(oldest, mean, atol=1e-4)
    assert all(shown(x, found.group(7)) for x in zero[:, 0]) and all(shown(x, found.group(8)) for x in oldest[:, 0])
    # the scenario runs' channels hold zero before the first packet; the exercise's hold the oldest sample
    v = values(CONSENSUS)
    q, pose = team.start(v, team.robot_params(v))
    lines = team._Bases(v, q, pose, v["simulation"]["dt"]).lines
    assert all(line.initial == (0.0, 0.0) for line in lines)
    statement = (ROOT / "exercises" / "consensus_step" / "statement.md").read_text(encoding="utf-8")
    assert says("it uses the **oldest sample**", statement)
    assert says("In the lab's runs the channel holds zero velocity", text)
    assert says("the exercise below holds the oldest sample instead", text)


# --- consensus and the pinned variant: the widgets --------------------------------------------------------------

def test_the_consensus_widgets_things_to_try():
    tries = things_to_try("consensus")
    plain = run(CONSENSUS)
    text = item(tries, "law")
    found = find(r"within " + NUMBER + r" m/s of each other over the first (\d+) s, on standing still, while the plate "
                 r"moves off at ([\d.]+) m/s; the arms stretch until robot (\d)'s is straight and the run stops at "
                 r"([\d.]+) s, the plate ([\d.]+) m on", text)
    early = plain.series["t"] <= float(found.group(2))
    assert shown(np.max(plain.series["disagreement"][early]), found.group(1))       # measured 7.5e-4 m/s
    assert float(found.group(3)) == value("reference.speed")
    speeds = np.array([plain.series["look_ahead_velocity_{}".format(k)][early][-1] for k in range(3)])
    assert np.abs(speeds).max() < 0.01                                    # the bases stand still
    assert plain.status["diverged"] and "robot {}'s arm".format(found.group(4)) in plain.status["reason"]
    assert shown(plain.status["diverged_at"], found.group(5)) and shown(plain.metrics["payload_travel"], found.group(6))
    text = item(tries, "delay T_d")
    found = find(r"to (\d+)\..*?the run stops at ([\d.]+) s again", text)
    nodelay = run(CONSENSUS, {"communication.delay": float(found.group(1))})
    assert nodelay.status["diverged"] and shown(nodelay.status["diverged_at"], found.group(2))
    text = item(tries, "topology")
    found = find(r"then `custom` with an adjacency such as `([\d, ;]+)`.*?the line runs with a warning that only robot "
                 r"(\d) reaches every robot; the custom graph is refused, naming robot (\d), whom no one hears", text)
    warned = [p.format() for p in preflight(claim_runs().scenario(CONSENSUS, {"communication.topology": "line"}))]
    assert any("not strongly connected" in w and "robot {}".format(found.group(2)) in w for w in warned), warned
    matrix = [[float(x) for x in row.split(",")] for row in found.group(1).split(";")]
    with pytest.raises(ScenarioError) as refused:
        claim_runs().scenario(CONSENSUS, {"communication.topology": "custom", "communication.adjacency": matrix})
    message = "\n".join(p.format() for p in refused.value.problems)
    assert "communication.adjacency" in message and "robot {} is never heard".format(found.group(3)) in message


def test_the_pinned_widgets_things_to_try():
    tries = things_to_try("pinned")
    pinned = run(PINNED)
    reference = value("reference.speed")
    text = item(tries, "law")
    found = find(r"at 15 s the bases move at ([\d.]+), ([\d.]+) and ([\d.]+) m/s, closing on the plate's ([\d.]+) m/s, and "
                 r"no base strays more than ([\d.]+) m from its place", text)
    assert not pinned.status["diverged"] and float(found.group(4)) == reference
    ends = [pinned.series["look_ahead_velocity_{}".format(k)][-1, 0] for k in range(3)]
    assert all(shown(ends[k], found.group(k + 1)) for k in range(3))
    assert shown(pinned.metrics["base_error_max"], found.group(5))
    assert value("bases.pinned_robot", PINNED) == 0 and value("bases.pin_gain", PINNED) == 1.0
    text = item(tries, "pin gain")
    found = find(r"from 1 to (\d+) s⁻¹\..*?the largest drops from ([\d.]+) to ([\d.]+) m, and the speeds at the end are "
                 r"within ([\d.]+) m/s of ([\d.]+) m/s", text)
    stronger = run(PINNED, {"bases.pin_gain": float(found.group(1))})
    assert shown(pinned.metrics["base_error_max"], found.group(2))
    assert shown(stronger.metrics["base_error_max"], found.group(3))
    ends = np.array([stronger.series["look_ahead_velocity_{}".format(k)][-1, 0] for k in range(3)])
    assert np.abs(ends - reference).max() <= float(found.group(4)) and float(found.group(5)) == reference
    text = item(tries, "topology")
    found = find(r"to `line` and \*\*pinned robot\*\* to (\d)\..*?the run stops at ([\d.]+) s, like plain consensus.*?the "
                 r"line works \(its bases end within ([\d.]+) m/s of the reference\)", text)
    leaf = run(PINNED, {"communication.topology": "line", "bases.pinned_robot": int(found.group(1))})
    assert leaf.status["diverged"] and shown(leaf.status["diverged_at"], found.group(2))
    assert graph.spanning_roots(graph.topology("line", 3)) == [0] and int(found.group(1)) != 0
    root = run(PINNED, {"communication.topology": "line"})
    ends = np.array([root.series["look_ahead_velocity_{}".format(k)][-1, 0] for k in range(3)])
    assert not root.status["diverged"] and np.abs(ends - reference).max() <= float(found.group(3))


# --- the whole team -------------------------------------------------------------------------------------------

def test_the_default_widgets_things_to_try():
    tries = things_to_try("team")
    default = run(DEFAULT)
    text = item(tries, "engine")
    found = find(r"by at most " + NUMBER + r" m over (\d+) s, and the forces at the pins by at most ([\d.]+) N", text)
    pymunk_world_class()
    compared = claim_runs().run(DEFAULT)                                    # the file's comparison with pymunk
    assert value("simulation.engine") == "lab" and value("simulation.compare_engine") == "pymunk"
    assert shown(compared.metrics["compare_payload_max"], found.group(1))
    assert float(found.group(2)) == value("simulation.duration")
    assert shown(compared.metrics["compare_force_max"], found.group(3))
    text = item(tries, "robots N")
    found = find(r"from 3 to (\d) \(the single weight stands for every robot\)\..*?the plate within " + NUMBER
                 + r" m, each robot pushing ([\d.]+) N RMS instead of ([\d.]+) N\. \*Why:\* the grasp map grows to "
                 r"\$3\\times(\d+)\$ and its null space to (\d) dimensions", text)
    n = int(found.group(1))
    assert len(value("distribution.weights")) == 1
    four = run(DEFAULT, {"team.count": n})
    assert not four.status["diverged"] and shown(four.metrics["object_error_max"], found.group(2))
    assert all(shown(rms_force(four, k), found.group(3)) for k in range(n))
    assert all(shown(rms_force(default, k), found.group(4)) for k in range(3))
    assert int(found.group(5)) == 2 * n and int(found.group(6)) == 2 * n - 3
    text = item(tries, "payload mass")
    found = find(r"from (\d+) to (\d+) kg\..*?the error grows to " + NUMBER + r" m and the estimate ends at ([\d.]+) kg",
                 text)
    assert float(found.group(1)) == value("payload.mass")
    heavy = run(DEFAULT, {"payload.mass": float(found.group(2))})
    assert shown(heavy.metrics["object_error_max"], found.group(3))
    assert shown(heavy.metrics["mass_estimate_end"], found.group(4))
    text = item(tries, "delay T_d")
    found = find(r"from ([\d.]+) to (\d+) s\..*?nothing, to the last digit", text)
    assert float(found.group(1)) == value("communication.delay") and value("bases.law") == "tracking"
    late = run(DEFAULT, {"communication.delay": float(found.group(2))})
    assert late.metrics == default.metrics
    assert all(np.array_equal(late.series[key], default.series[key]) for key in default.series)


def test_the_turning_widgets_things_to_try():
    tries = things_to_try("turning")
    turning, default = run(TURNING), run(DEFAULT)
    text = item(tries, "heading sway")
    found = find(r"as in the file, ([\d.]+) rad\..*?the largest robot's RMS force is ([\d.]+) times the smallest's, and "
                 r"two robots' forces along \$x\$ correlate by only ([\d.]+); the heading follows within " + NUMBER
                 + r" rad\..*?on the default run the ratio is ([\d.]+) and the correlation ([\d.]+)\.", text)
    assert float(found.group(1)) == value("reference.heading_amplitude", TURNING)
    m = turning.metrics
    assert shown(m["force_rms_ratio"], found.group(2)) and shown(m["force_correlation"], found.group(3))
    assert shown(m["heading_error_max"], found.group(4))
    assert shown(default.metrics["force_rms_ratio"], found.group(5))
    assert shown(default.metrics["force_correlation"], found.group(6))
    text = item(tries, "heading sway", 2)
    found = find(r"to ([\d.]+) rad\..*?the ratio grows to ([\d.]+) and the correlation turns negative, (−[\d.]+); the "
                 r"position error does not change \(" + NUMBER + r" m\)", text)
    wide = run(TURNING, {"reference.heading_amplitude": float(found.group(1))})
    assert shown(wide.metrics["force_rms_ratio"], found.group(2))
    assert shown(wide.metrics["force_correlation"], found.group(3))
    assert shown(wide.metrics["object_error_max"], found.group(4))
    text = item(tries, "mode")
    found = find(r"the run diverges at ([\d.]+) s, as before", text)
    naive_turn = run(TURNING, {"distribution.mode": "naive"})
    assert naive_turn.status["diverged"] and shown(naive_turn.status["diverged_at"], found.group(1))
    assert shown(run(NAIVE).status["diverged_at"], found.group(1))


def test_the_six_widgets_things_to_try():
    tries = things_to_try("six")
    six = run(SIX)
    text = item(tries, "robots N")
    found = find(r"as in the file, (\d)\..*?\*Observe:\* " + NUMBER + r" m, about the same, and the forces again of one "
                 r"level \(ratio ([\d.]+)\)\. \*Why:\* .*?\$A\$ is \$3\\times(\d+)\$, its null space (\d)-dimensional", text)
    assert int(found.group(1)) == value("team.count", SIX) == 6
    assert not six.status["diverged"] and shown(six.metrics["object_error_max"], found.group(2))
    assert shown(six.metrics["force_rms_ratio"], found.group(3))
    assert int(found.group(4)) == 12 and int(found.group(5)) == 9
    assert len(value("distribution.weights", SIX)) == 1
    text = item(tries, "squeeze f_d")
    found = find(r"to (\d+) N\..*?\*Observe:\* ([\d.]+) N, \$20\\sqrt6\$, and the path unchanged", text)
    squeezed = run(SIX, {"distribution.squeeze": float(found.group(1))})
    assert shown(squeezed.metrics["internal_rms_command"], found.group(2))
    assert shown(squeezed.metrics["internal_rms_measured"], found.group(2))
    assert shown(float(found.group(1)) * math.sqrt(6), found.group(2))
    assert np.abs(squeezed.series["payload"][:, :2] - six.series["payload"][:, :2]).max() < 1e-7


def test_the_summary_repeats_the_measured_numbers():
    summary = step("Summary")
    default, squeeze = run(DEFAULT), run(SQUEEZE)
    found = find(r"20 N per robot left its path unchanged to " + NUMBER + " m", summary)
    gap = float(np.abs(squeeze.series["payload"][:, :2] - default.series["payload"][:, :2]).max())
    assert shown(gap, found.group(1))
    found = find(r"keeps within " + NUMBER + " m of its path", summary)
    assert shown(default.metrics["object_error_max"], found.group(1))


# --- the sources chapter and the notation table ------------------------------------------------------------------

def test_the_sources_item_states_the_lab_values():
    text = sources_item("team-transport")
    for phrase in ("Eq. 72's missing inverse", "Eq. 73 is wrong for an odd number of robots", "Eq. 66, the object's law",
                   "Eqs. 33 (the environment's estimator) and 40 (the master's)", "read as a 5 kg body",
                   "Which base law paper 2 ran", "Eq. 61 has no gain", "Before the first packet arrives",
                   "the consensus exercise holds the oldest sample", "The reference filter's first-order hold",
                   "Table 1's gaps"):
        assert says(phrase, text), phrase
    v, paper = values(), planar_preset("planar-paper2")
    found = find(r"\$d_p = ([\d.]+)\$ m in the scenario files", text)
    assert float(found.group(1)) == v["bases"]["look_ahead"] == paper.arm_offset
    assert float(find(r"sets it to (\d+) s⁻¹, which is the printed law", text).group(1)) == v["bases"]["consensus_gain"]
    found = find(r"\(\$k_\{pv\} = (\d+)\$, \$k_\{bp\} = (\d+)\$\)", text)
    assert (float(found.group(1)), float(found.group(2))) == (v["bases"]["k_pv"], v["bases"]["k_bp"])
    found = find(r"the wheels' radius \(([\d.]+) m\), the platform's mass and inertia \((\d+) kg, (\d+) kg m²\) and the "
                 r"links' lengths, masses and inertias \(([\d.]+) m, (\d+) kg, (\d+) kg m²\)\. The lab assumes a wheel "
                 r"separation of (\d+) m, the arm mounted ([\d.]+) m ahead of the axle", text)
    assert [float(x) for x in found.groups()] == [paper.wheel_radius, paper.m_base, paper.I_base, paper.l_a, paper.m_a,
                                                  paper.I_a, paper.track_width, paper.arm_offset]
    assert paper.l_b == paper.l_a and paper.m_b == paper.m_a and paper.I_b == paper.I_a and paper.m_waist == 0.0
    found = find(r"three pins ([\d.]+) m from the centre of a ([\d.]+) m plate, (\d+)° apart, each robot facing the centre "
                 r"with its arm base (\d+) m out \(elbow at ([\d.]+)°\), a path along \$x\$ at ([\d.]+) m/s with a ([\d.]+) m "
                 r"sway, (\d+) s, a (\d+) ms step", text)
    q = team.start(v, paper)[0]
    assert float(found.group(1)) == v["team"]["grasp_radius"] and float(found.group(2)) == v["payload"]["side"]
    assert float(found.group(3)) == 360.0 / v["team"]["count"] and float(found.group(4)) == v["team"]["arm_base_distance"]
    assert shown(math.degrees(q[0, 4]), found.group(5))
    assert [float(found.group(k)) for k in (6, 7, 8)] == [v["reference"]["speed"], v["reference"]["amplitude"],
                                                          v["simulation"]["duration"]]
    assert float(found.group(9)) / 1000 == v["simulation"]["dt"]
    assert float(find(r"and \$\\sigma_o = (\d+)\$ N m/s", text).group(1)) == v["object_control"]["robust_sigma"]
    found = find(r"\(\$k_\{s1\} = (\d+)\$ s⁻¹, \$K_d = (\d+)\$ N m s/rad\)", text)
    assert (float(found.group(1)), float(found.group(2))) == (v["object_control"]["k_s1_heading"],
                                                              v["object_control"]["K_d_heading"])
    assert v["payload"]["mass"] == 5.0 and "diag{5, 1}" in v.get("description", "") + str(
        load_file(SCENARIOS / DEFAULT).provenance["payload.mass"])


def test_the_notation_tables_team_rows_name_code_that_exists():
    """Every code name in backticks of the notation's team table is a function of the team modules, a field path of
    the team scenario schema, or a series of the default run."""
    import mmlab.control.consensus as consensus_module
    import mmlab.scenarios.team_transport as scenario_module

    start = NOTATION.index("{#notation-team}")
    table = NOTATION[start:NOTATION.index("\n## ", start)]
    rows = [line for line in table.splitlines() if line.startswith("| $")]
    assert len(rows) >= 30
    scenario = load_file(SCENARIOS / DEFAULT)
    default = run(DEFAULT)
    series = set(default.series) | {name for columns in default.columns.values() for name, _ in columns}
    missing = []
    for row in rows:
        code = row.rsplit("|", 2)[1]
        for name in re.findall(r"`([^`]+)`", code):
            name = re.sub(r"_k$", "_0", name.split(" ")[0])          # robot k's series: robot 0's
            if "." in name and not name.startswith("OperationalSpace."):
                if scenario.schema_field(name) is None:
                    missing.append(name)
            elif name.startswith("OperationalSpace."):
                if name.split(".")[1] not in law.OperationalSpace._fields:
                    missing.append(name)
            elif name in ("u_N",):
                assert "u_N" in law.operational_space_torques.__doc__
            elif not (hasattr(law, name) or hasattr(consensus_module, name) or hasattr(scenario_module, name)
                      or name in series):
                missing.append(name)
    assert not missing, missing


def test_the_live_rerun_as_the_page_describes_it():
    text = step("Try it: a skewed Q")
    found = find(r"on the file named, at its (\d+) ms step\. In the bundled runtime the page re-runs a changed scenario "
                 r"with the lab's engine at a (\d+) ms step, the files' setting for live runs", text)
    for name in widgets().values():
        scenario = name["scenario"]
        assert float(found.group(1)) / 1000 == value("simulation.dt", scenario)
        assert float(found.group(2)) / 1000 == value("simulation.live.dt", scenario)
        assert value("simulation.live.engine", scenario) == "lab"
        assert value("simulation.live.duration", scenario) == value("simulation.duration", scenario)
    found = find(r"over the full (\d+) s at the (\d+) ms live step", step("The whole team"))
    assert float(found.group(1)) == value("simulation.live.duration") == value("simulation.duration")
    assert float(found.group(2)) / 1000 == value("simulation.live.dt")
    # "a few micrometres": the live step's path against the bake's
    baked, live = run(DEFAULT), run(DEFAULT, {"simulation.dt": value("simulation.live.dt")})
    n = len(live.series["t"])
    coarse = baked.series["payload"][::2][:n, :2]
    assert 1e-6 < np.abs(coarse - live.series["payload"][:, :2]).max() < 1e-5       # measured 4.4e-6 m
