"""The numbers chapters 9 (the closed chain and its grasp forces) and 10 (the leader-follower controller) state:
each computed here with the lab's code and read out of the page text where the page prints it, so that neither
the prose nor the lab can change alone.
"""
import math
import re

import numpy as np
import pytest

from mmlab.model import planar_dynamics as dyn
from mmlab.model import planar_manipulator as planar
from mmlab.params import beam_params, planar_preset
from mmlab.scenarios import load_file
from mmlab.sim.pair_lab_engine import LabPairWorld
from mmlab.sim.pymunk_world import default_config

from conftest import ROOT, SCENARIOS, pymunk_world_class

CH9 = (ROOT / "pages" / "09-closed-chain.md").read_text(encoding="utf-8")
SOURCES = (ROOT / "pages" / "90-sources.md").read_text(encoding="utf-8")
PLANAR_TEST = (ROOT / "tests" / "core" / "test_planar_dynamics.py").read_text(encoding="utf-8")
# the cross-engine run of tests/core/test_planar_dynamics.py: its torques and duration, read from that file
ASYMMETRIC = np.array([[0.6, 0.4, 0.05, -0.03], [0.5, 0.55, -0.02, 0.04]])
DURATION = 3.0


def find(pattern, text):
    """re.search with every space of ``pattern`` standing for any run of white space (the page's line breaks)."""
    found = re.search(pattern.replace(" ", r"\s+"), text, re.S)
    assert found, "the page no longer says: " + pattern
    return found


def shown(value, text):
    """Whether ``text`` (a number as the page prints it, '−' or '-' for minus) is ``value`` rounded to the digits
    printed."""
    text = text.replace("−", "-")
    digits = len(text.split(".")[1]) if "." in text else 0
    return abs(value - float(text)) <= 0.5 * 10 ** -digits + 1e-12


def says(phrase, text):
    """Whether ``text`` contains ``phrase``, any run of white space standing for each of its spaces."""
    return re.search(r"\s+".join(re.escape(word) for word in phrase.split(" ")), text) is not None


def step(text, heading):
    """The text of the step under ``## heading`` (to the next ## heading)."""
    start = text.index("## " + heading + "\n")
    end = text.find("\n## ", start + 3)
    return text[start:] if end < 0 else text[start:end]


def sources_item(anchor):
    """The text of the sources chapter's item ``{#anchor}`` (to the next ### or ## heading)."""
    start = SOURCES.index("{#" + anchor + "}")
    end = re.search(r"\n##", SOURCES[start:])
    return SOURCES[start:] if end is None else SOURCES[start:start + end.start()]


@pytest.fixture(scope="module")
def start():
    """The default run's start (scenarios/pair_transport.yaml), placed as its run places it."""
    from mmlab.figures.pair import chain_start

    return chain_start()


# --- chapter 9: the planar robot and its arm ---------------------------------------------------------------------

def test_the_planar_robots_values_are_the_presets():
    p = planar_preset()
    text = step(CH9, "The planar robot")
    found = find(r"radius \$r = ([\d.]+)\$ m, the track width \$W = ([\d.]+)\$ m, and the arm base \$d = ([\d.]+)\$ m",
                 text)
    assert [float(v) for v in found.groups()] == [p.wheel_radius, p.track_width, p.arm_offset]
    found = find(r"\$l_a = l_b = ([\d.]+)\$ m, and their masses its \$m_2\$ and \$m_3\$, (\d+) and (\d+) kg", text)
    assert float(found.group(1)) == p.l_a == p.l_b
    assert (float(found.group(2)), float(found.group(3))) == (p.m_a, p.m_b)
    assert float(find(r"The waist link's \$m_1 = (\d+)\$ kg", text).group(1)) == p.m_waist
    assert "$3\\times4$" in text  # the task Jacobian's size
    q = np.array([0.3, -0.2, 0.7, 0.4, -1.1])
    assert planar.task_jacobian(q, p).shape == (3, 4) and np.linalg.matrix_rank(planar.task_jacobian(q, p)) == 3


def test_the_planar_arms_manipulability_and_its_peak():
    p = planar_preset()
    text = step(CH9, "The arm's kinematics and manipulability")
    peak = planar.planar_manipulability_max(p.l_a, p.l_b)
    found = find(r"\$w_\{\\max\} = l_a l_b = ([\d.]+)\$ m² at \$q_2 = \\pm (\d+)°\$", text)
    assert shown(peak.w, found.group(1)) and shown(math.degrees(peak.q2), found.group(2))
    grid = np.linspace(-math.pi, math.pi, 2001)
    w = planar.planar_manipulability(np.stack((0.4 * np.ones_like(grid), grid), axis=-1), p.l_a, p.l_b)
    assert abs(w.max() - peak.w) < 1e-9 and abs(abs(grid[np.argmax(w)]) - math.pi / 2) < 1e-2
    # det J = l_a l_b sin q2 whatever q1 (the two-line derivation)
    for q1, q2 in ((0.0, 0.3), (1.2, -2.0), (-2.5, 1.4)):
        jac = planar.planar_arm_jacobian([q1, q2], p.l_a, p.l_b)
        assert abs(np.linalg.det(jac) - p.l_a * p.l_b * math.sin(q2)) < 1e-15
    summary = step(CH9, "Summary")
    assert shown(peak.w, find(r"largest \(\$([\d.]+)\$ m²\) at right angles", summary).group(1))


# --- chapter 9: the grasp and the default start ------------------------------------------------------------------

def test_the_default_start_as_the_page_states_it(start):
    world, robots, beam_pose = start
    cfg = world.config
    values = load_file(SCENARIOS / "pair_transport.yaml").values
    text = step(CH9, "The grasp: three equations per robot")
    assert says("`scenarios/pair_transport.yaml`, takes its beam from the lab's defaults", text)
    found = find(r"\$L_o = ([\d.]+)\$ m and \$m_o = ([\d.]+)\$ kg, (\d+) cm wide, so that \$I_o = ([\d.]+)\$ kg m²", text)
    beam = beam_params()
    assert float(found.group(1)) == cfg["beam_length"] == values["object"]["length"] == beam.length
    assert float(found.group(2)) == cfg["beam_mass"] == values["object"]["mass"] == beam.mass
    assert float(found.group(3)) / 100.0 == cfg["beam_width"] == values["object"]["width"] == beam.width
    assert shown(world.beam.inertia, found.group(4)) and shown(beam.inertia, found.group(4))
    found = find(r"held at \$\\ell\^\{\(1\)\} = (-?[\d.]+)\$ m and \$\\ell\^\{\(2\)\} = ([\d.]+)\$ m, ([\d.]+) m in from each",
                 text)
    assert [float(found.group(1)), float(found.group(2))] == [g.s for g in world.grasps]
    assert float(found.group(3)) == values["object"]["grasp_margin"]
    found = find(r"both arm bases ([\d.]+) m behind the beam's axis and ([\d.]+) m apart", text)
    assert float(found.group(1)) == values["initial"]["arm_base_distance"]
    assert float(found.group(2)) == values["initial"]["arm_base_spacing"]
    bases = [planar.arm_base_position(q, world.model) for q in robots]
    assert all(shown(beam_pose[1] - b[1], found.group(1)) for b in bases)
    assert shown(bases[1][0] - bases[0][0], found.group(2))
    assert all(abs(q[2] - math.pi / 2) < 1e-12 for q in robots)
    found = find(r"gives \$q_1 = \\pm ([\d.]+)\$ rad and \$q_2 = \\mp ([\d.]+)\$ rad", text)
    assert shown(robots[0][3], found.group(1)) and shown(-robots[1][3], found.group(1))
    assert shown(-robots[0][4], found.group(2)) and shown(robots[1][4], found.group(2))
    mu = [planar.planar_manipulability(q[3:], world.model.l_a, world.model.l_b)
          / planar.planar_manipulability_max(world.model.l_a, world.model.l_b).w for q in robots]
    stated = find(r"each arm starts at \$\\mu = \\lvert\\sin q_2\\rvert = ([\d.]+)\$", text).group(1)
    assert all(shown(m, stated) for m in mu)
    found = find(r"\$\\phi_g\^\{\(1\)\} = ([\d.]+)°\$ and \$\\phi_g\^\{\(2\)\} = ([\d.]+)°\$", text)
    assert all(shown(math.degrees(g.angle), found.group(k + 1)) for k, g in enumerate(world.grasps))
    assert np.abs(planar.closed_chain_residual(world.z, world.grasps, world.model)).max() < 1e-15


# --- chapter 9: counting the freedoms -----------------------------------------------------------------------------

def _no_slip_rows(z):
    rows = np.zeros((2, 13))
    rows[0, :5] = planar.constraint_matrix(z[:5])[0]
    rows[1, 5:10] = planar.constraint_matrix(z[5:10])[0]
    return rows


def test_the_count_of_the_closed_chains_freedoms(start):
    world, _, _ = start
    z = world.z
    text = step(CH9, "Counting the closed chain's freedoms")
    found = find(r"The chain has \$2\\cdot5 \+ 3 = (\d+)\$ coordinates", text)
    assert int(found.group(1)) == z.size == 13
    phi_z = planar.closed_chain_jacobian(z, world.grasps, world.model)
    found = find(r"\(\$6\\times13\$\) has rank (\d), and stacked with the two rows of the bases' \$A\$ the rank is (\d+), "
                 r"so (\d) velocities are free", text)
    rank_phi = np.linalg.matrix_rank(phi_z)
    rank_all = np.linalg.matrix_rank(np.vstack((_no_slip_rows(z), phi_z)))
    assert phi_z.shape == (6, 13)
    assert (int(found.group(1)), int(found.group(2)), int(found.group(3))) == (rank_phi, rank_all, 13 - rank_all)
    assert 13 - rank_all == 5
    g = dyn.chain_constraint_jacobian(z, world.grasps, world.model)
    found = find(r"It has rank (\d), which leaves \$11 - 6 = (\d)\$", text)
    assert g.shape == (6, 11) and int(found.group(1)) == np.linalg.matrix_rank(g)
    assert int(found.group(2)) == 11 - np.linalg.matrix_rank(g)
    assert int(find(r"a set of \$13 - 6 = (\d)\$ dimensions", text).group(1)) == 13 - rank_phi
    # the leader held still (nu^(1) = 0): the follower's rates and the beam's twist keep one freedom
    held = g[:, 4:]
    free = held.shape[1] - np.linalg.matrix_rank(held)
    assert int(find(r"with the leader held still confirms it: (\d) freedom", text).group(1)) == free == 1
    # that freedom moves neither the beam nor the follower's end effector: the self-motion
    direction = np.linalg.svd(held)[2][-1]
    assert np.abs(direction[4:]).max() < 1e-12                                     # the beam stays still
    follower = z[5:10]
    assert np.abs(planar.task_jacobian(follower, world.model) @ direction[:4]).max() < 1e-12
    assert abs(direction[0]) > 0.01 and abs(direction[1]) > 0.01                   # and the base moves
    summary = step(CH9, "Summary")
    found = find(r"Its (\d+) coordinates, minus (\d) no-slip and (\d) grasp constraints, leave (\d) velocities", summary)
    assert [int(v) for v in found.groups()] == [13, 2, rank_phi, 13 - rank_all]


# --- chapter 9: the multipliers and what a sensor reads ----------------------------------------------------------

def _beam_map(world, q_o):
    """The beam's 3 x 6 map from the grasp multipliers to its net wrench (planar_dynamics.beam_wrench_from_grasps)."""
    out = np.zeros((3, 6))
    for j in range(6):
        unit = np.zeros(6)
        unit[j] = 1.0
        out[:, j] = dyn.beam_wrench_from_grasps(q_o, unit.reshape(2, 3), world.grasps)
    return out


def test_at_rest_the_sensors_read_zero(start):
    world, _, _ = start
    acc = dyn.chain_accelerations(world.z, np.zeros(11), np.zeros((2, 4)), world.grasps, world.model, world.beam)
    assert np.abs(acc.wrenches).max() < 1e-12 and np.abs(acc.w_dot).max() < 1e-12
    assert says("The lab's solve gives zero to rounding", step(CH9, "What a wrist sensor measures"))


def test_the_kkt_system_has_the_size_and_the_rank_the_page_states(start):
    world, _, _ = start
    text = step(CH9, "The closed chain's dynamics")
    assert int(find(r"That makes (\d+) equations in \d+ unknowns", text).group(1)) == 11 + 6
    mbar = dyn.chain_mass_matrix(world.z, 2, world.model, world.beam)
    g = dyn.chain_constraint_jacobian(world.z, world.grasps, world.model)
    kkt = np.block([[mbar, -g.T], [g, np.zeros((6, 6))]])
    assert np.linalg.eigvalsh(mbar).min() > 0.0 and np.linalg.matrix_rank(kkt) == 17
    found = find(r"The lab uses \$\\omega_B = (\d+)\$ rad/s, critically damped", text)
    assert float(found.group(1)) == dyn.DEFAULT_GAINS.omega and dyn.DEFAULT_GAINS.zeta == 1.0


def test_baumgartes_terms_hold_the_grasps_where_without_them_they_drift():
    text = step(CH9, "The closed chain's dynamics")
    found = find(r"residual then stays below \$10\^\{(-\d+)\}\$ m over (\d+) s, where without the terms it grows "
                 r"steadily, to \$(\d+)\\times10\^\{(-\d+)\}\$ m", text)
    bound, seconds = 10.0 ** int(found.group(1)), float(found.group(2))
    without = float(found.group(3)) * 10.0 ** int(found.group(4))
    residuals = []
    for gains in (dyn.DEFAULT_GAINS, dyn.BaumgarteGains(0.0, 0.0)):
        world = LabPairWorld(gains=gains)
        world.set_velocity(np.random.RandomState(3).uniform(-0.5, 0.5, 11))
        out = world.run(ASYMMETRIC, seconds)
        residuals.append(np.abs(out["grasp_residual"]).max(axis=(1, 2)))
    held, drifting = residuals
    assert held.max() < bound                                                  # measured 4.7e-9 m
    assert shown(drifting.max() / 10.0 ** int(found.group(4)), found.group(3))  # measured 6.6e-8 m
    assert drifting[-1] == drifting.max() and drifting[-1] > 100 * drifting[len(drifting) // 2 - 100] > 0.0
    assert without > 5 * bound


def test_a_squeeze_moves_nothing_and_the_wrists_read_it(start):
    world, robots, beam_pose = start
    text = step(CH9, "Internal force: a squeeze that does not move the beam")
    beam_map = _beam_map(world, beam_pose)
    found = find(r"That \$3\\times6\$ matrix has rank (\d), so a three-dimensional set", text)
    assert int(found.group(1)) == np.linalg.matrix_rank(beam_map) == 3
    # the three internal wrenches the page lists lie in the map's null space
    lever = float(find(r"with \$\\lambda_z\^\{\(1\)\} \+ \\lambda_z\^\{\(2\)\} = ([\d.]+)\\,\\mathrm\{m\}", text).group(1))
    squeeze, twist = np.array([1.0, 0, 0, -1.0, 0, 0]), np.array([0, 0, 1.0, 0, 0, -1.0])
    shear = np.array([0, 1.0, 0.5 * lever, 0, -1.0, 0.5 * lever])
    assert lever == world.grasps[1].s - world.grasps[0].s
    for internal in (squeeze, twist, shear):
        assert np.abs(beam_map @ internal).max() < 1e-15
    # the 10 N squeeze, held by torques that balance it
    force = float(find(r"press the beam together with (\d+) N", text).group(1))
    wrench = np.array([[-force, 0.0, 0.0], [force, 0.0, 0.0]])
    inverse_input = np.linalg.inv(dyn.reduced_input_matrix(world.model))
    tau = np.array([-inverse_input @ planar.task_jacobian(q, world.model).T @ wrench[k] for k, q in enumerate(robots)])
    found = find(r"\$\\tau_R = ([−-]?[\d.]+)\$ N m and \$\\tau_L = ([−-]?[\d.]+)\$ N m on the tracks \(a yaw moment\), and "
                 r"\$\\tau_1 = ([−-]?[\d.]+)\$ N m, \$\\tau_2 = ([−-]?[\d.]+)\$ N m at the joints", text)
    assert all(shown(tau[0, i], found.group(i + 1)) for i in range(4))
    assert np.abs(tau[1] + tau[0]).max() < 1e-12                            # robot 2's: the mirror image
    acc = dyn.chain_accelerations(world.z, np.zeros(11), tau, world.grasps, world.model, world.beam)
    assert np.abs(acc.w_dot).max() < 10.0 ** int(find(r"accelerations of at most \$10\^\{(-\d+)\}\$", text).group(1))
    assert np.abs(acc.wrenches - wrench).max() < 1e-12
    phi_e = [float(planar.ee_pose(q, world.model)[2]) for q in robots]
    wrist = [planar.wrench_in_wrist_frame(acc.wrenches[k], phi_e[k]) for k in range(2)]
    found = find(r"The wrists read \$\\mathcal F\^\{\(1\)\} = \[([−-]?[\d.]+), ([−-]?[\d.]+), 0\]\$ and "
                 r"\$\\mathcal F\^\{\(2\)\} = \[([−-]?[\d.]+), ([−-]?[\d.]+), 0\]\$", text)
    assert all(shown(wrist[k][i], found.group(2 * k + i + 1)) for k in range(2) for i in range(2))
    assert all(abs(wrist[k][2]) < 1e-12 for k in range(2))
    off = find(r"each end effector points ([\d.]+)° off the beam's normal", text).group(1)
    assert all(shown(abs(math.degrees(g.angle) - 90.0), off) for g in world.grasps)
    # the levers: the beam's axis ahead of the axle and of the arm base, and the tracks' yaw moment
    found = find(r"runs ([\d.]+) m ahead of the axle and ([\d.]+) m ahead of the arm base", text)
    q = robots[0]
    assert shown(beam_pose[1] - q[1], found.group(1))
    assert shown(beam_pose[1] - planar.arm_base_position(q, world.model)[1], found.group(2))
    yaw = dyn.reduced_input_matrix(world.model)[1] @ tau[0]
    assert shown(yaw, find(r"\\tfrac\{W\}\{2r\}\(\\tau_R - \\tau_L\) = ([−-]?[\d.]+)\$ N m", text).group(1))
    assert abs(dyn.reduced_input_matrix(world.model)[0] @ tau[0]) < 1e-12     # nothing pushed forward
    seconds = float(find(r"Run for (\d+) s in the lab's engine, nothing moves", text).group(1))
    out = LabPairWorld(world.config).run(tau, seconds)
    assert np.abs(out["q"] - out["q"][0]).max() < 1e-12 and np.abs(out["beam"] - out["beam"][0]).max() < 1e-12


# --- chapter 9: the two engines -----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def engines():
    world = pymunk_world_class()
    lab = LabPairWorld().run(ASYMMETRIC, DURATION)
    pm = world(default_config()).run(ASYMMETRIC, DURATION)
    finer = default_config()
    finer["substeps"] *= 2
    return lab, pm, world(finer).run(ASYMMETRIC, DURATION)


def test_the_cross_engine_run_is_the_tests(engines):
    """The page quotes tests/core/test_planar_dynamics.py's run: its torques, its duration and its bounds."""
    assert says("ASYMMETRIC = np.array([[0.6, 0.4, 0.05, -0.03], [0.5, 0.55, -0.02, 0.04]])", PLANAR_TEST)
    assert re.search(r"DURATION = 3\.0\b", PLANAR_TEST)
    text = step(CH9, "Two engines for one world")
    assert float(find(r"torques for (\d+) s in both engines", text).group(1)) == DURATION


def test_the_engines_agree_as_the_page_states(engines):
    lab, pm, finer = engines
    text = step(CH9, "Two engines for one world")
    travel = np.hypot(*(lab["beam"][-1, :2] - lab["beam"][0, :2]))
    assert shown(travel, find(r"The beam travels ([\d.]+) m", text).group(1))
    gap = np.hypot(*(lab["beam"][:, :2] - pm["beam"][:, :2]).T).max()
    found = find(r"paths differ by at most ([\d.]+) mm \(the test's bound is ([\d.]+) mm\)", text)
    assert shown(1000 * gap, found.group(1))
    path_bound = float(re.search(r"np\.hypot\(gap\[:, 0\], gap\[:, 1\]\)\.max\(\) < ([\d.e-]+)", PLANAR_TEST).group(1))
    assert shown(1000 * path_bound, found.group(2)) and gap < path_bound
    heading = np.abs(lab["beam"][:, 2] - pm["beam"][:, 2]).max()
    assert shown(heading, find(r"its two headings by ([\d.]+) rad", text).group(1))
    diff = np.abs(lab["wrench_world"][1:] - pm["wrench_world"][1:])
    scale = np.abs(pm["wrench_world"][1:]).max()
    found = find(r"grasp forces differ by at most ([\d.]+) N out of ([\d.]+) N \(bound ([\d.]+) N\)", text)
    force_bound = float(re.search(r"diff\[5:, :, :2\]\.max\(\) < ([\d.e-]+)", PLANAR_TEST).group(1))
    assert shown(diff[5:, :, :2].max(), found.group(1)) and shown(scale, found.group(2))
    assert shown(force_bound, found.group(3)) and diff[5:, :, :2].max() < force_bound
    assert shown(diff[5:, :, 2].max(), find(r"grasp moments by ([\d.]+) N m", text).group(1))
    # halving pymunk's substep halves the differences: its first-order error
    assert says("Halving pymunk's substep halves these differences", text)
    finer_gap = np.hypot(*(lab["beam"][:, :2] - finer["beam"][:, :2]).T).max()
    finer_force = np.abs(lab["wrench_world"][1:] - finer["wrench_world"][1:])[5:, :, :2].max()
    assert 0.4 < finer_gap / gap < 0.6 and 0.4 < finer_force / diff[5:, :, :2].max() < 0.6
    # each engine's own constraint error
    found = find(r"the lab's grasp residual stays below \$10\^\{(-\d+)\}\$ m, and pymunk's reaches ([\d.]+) mm", text)
    assert np.abs(lab["grasp_residual"]).max() < 10.0 ** int(found.group(1))
    assert shown(1000 * np.abs(pm["grasp_residual"]).max(), found.group(2))
    slip = np.nanmax(np.abs(pm["slip_step"]))
    assert shown(1000 * slip, find(r"pymunk's axles slip sideways by up to ([\d.]+) mm/s", text).group(1))
    assert not lab["slip"].any()
    summary = step(CH9, "Summary")
    found = find(r"they agree to ([\d.]+) mm in the beam's path and ([\d.]+) N in the grasp forces", summary)
    assert shown(1000 * gap, found.group(1)) and shown(diff[5:, :, :2].max(), found.group(2))


# --- the sources chapter's items of the two-robot wing ------------------------------------------------------------

def test_the_sources_items_state_the_lab_values():
    beam = sources_item("beam-values")
    world = LabPairWorld()
    assert shown(world.beam.inertia, find(r"\)\^2\)/12 = ([\d.]+)\$ kg m²", beam).group(1))
    w_max = sources_item("planar-w-max")
    p = planar_preset()
    found = find(r"\$q_2 = \\pm90°\$ with any \$q_1\$: ([\d.]+) m² for the ([\d.]+) m links", w_max)
    assert shown(planar.planar_manipulability_max(p.l_a, p.l_b).w, found.group(1)) and float(found.group(2)) == p.l_a


# --- the runs of chapters 9 and 10 --------------------------------------------------------------------------------
# The claims' runs (the scenario's engine, pymunk, no comparison) come from mmlab.claims, as the claims table's do;
# the "Things to try" variants run in the lab's engine (the bundled runtime's; pymunk's agree to the digits shown,
# as test_the_engine_changes_nothing_the_page_shows checks on the default run).

CH10 = (ROOT / "pages" / "10-leader-follower.md").read_text(encoding="utf-8")
PAIR, TURN = "pair_transport.yaml", "pair_transport_turn.yaml"
LAB = {"simulation.engine": "lab", "simulation.compare_engine": "none"}
_RUNS = {}


@pytest.fixture(scope="module")
def claim_runs():
    pymunk_world_class()
    from mmlab.claims import Runs

    return Runs(SCENARIOS)


def lab_run(name, overrides=None):
    """A run of scenario ``name`` with ``overrides`` in the lab's engine, once for this module."""
    from mmlab.sim import run

    values = dict(LAB)
    values.update(overrides or {})
    key = (name, tuple(sorted(values.items())))
    if key not in _RUNS:
        _RUNS[key] = run(load_file(SCENARIOS / name, values))
    return _RUNS[key]


def scenario_value(path, name=PAIR):
    return load_file(SCENARIOS / name).get(path)


def things_to_try(text, widget_id):
    """The "Things to try" list after the widget ``widget_id`` (to the next ## heading or widget)."""
    start = text.index("id: " + widget_id + "\n")
    start = text.index("Things to try", start)
    end = min(i for i in (text.find("\n## ", start), text.find("```widget", start), len(text)) if i >= 0)
    return text[start:end]


def item(text, control):
    """One "Things to try" item, the one that begins with ``- **control**`` (the first such)."""
    start = text.index("- **" + control + "**")
    end = text.find("\n- **", start + 3)
    return text[start:] if end < 0 else text[start:end]


# --- chapter 10: the laws' values, from the scenario file --------------------------------------------------------

def test_the_leaders_values_are_the_scenario_files():
    text = step(CH10, "The leader's law")
    found = find(r"drives at \$v_r = ([\d.]+)\$ m/s, and its end effector sways with an amplitude of ([\d.]+) m at "
                 r"([\d.]+) Hz, one sway every (\d+) s", text)
    assert float(found.group(1)) == scenario_value("leader.speed")
    assert float(found.group(2)) == scenario_value("leader.amplitude")
    assert float(found.group(3)) == scenario_value("leader.frequency")
    assert float(found.group(4)) == 1.0 / scenario_value("leader.frequency")
    found = find(r"with \$K_p = (\d+)\$ s⁻¹ and \$\\mu_d = ([\d.]+)\$ m", text)
    assert float(found.group(1)) == scenario_value("leader.ee_gain")
    assert float(found.group(2)) == scenario_value("leader.damping")
    summary = step(CH10, "Summary")
    found = find(r"\((\d+) cm, ([\d.]+) Hz, (\d+) cm/s\)", summary)
    assert float(found.group(1)) / 100 == scenario_value("leader.amplitude")
    assert float(found.group(2)) == scenario_value("leader.frequency")
    assert float(found.group(3)) / 100 == scenario_value("leader.speed")
    source = sources_item("leader-sinusoid")
    found = find(r"drives at ([\d.]+) m/s \(([\d.]+) m in the (\d+) s run\)", source)
    assert float(found.group(1)) == scenario_value("leader.speed")
    assert shown(scenario_value("leader.speed") * scenario_value("simulation.duration"), found.group(2))
    assert float(found.group(3)) == scenario_value("simulation.duration")
    found = find(r"amplitude of ([\d.]+) m \(an eighth of the arm's reach\) at ([\d.]+) Hz, one sway every\s(\d+) s", source)
    p = planar_preset()
    assert float(found.group(1)) == scenario_value("leader.amplitude") == (p.l_a + p.l_b) / 8.0
    assert float(found.group(2)) == scenario_value("leader.frequency")


def test_the_followers_values_are_the_scenario_files():
    text = step(CH10, "The admittance: from a force to a twist")
    found = find(r"The file's are \$K_F = ([\d.]+)\$ m/\(N s\), (\d+) mm/s per newton, and \$K_M = ([\d.]+)\$ rad/\(N m s\)",
                 text)
    assert float(found.group(1)) == scenario_value("follower.force_gain")
    assert shown(1000 * scenario_value("follower.force_gain"), found.group(2))
    assert float(found.group(3)) == scenario_value("follower.moment_gain")
    source = sources_item("admittance-gains")
    found = find(r"with \$K_F = ([\d.]+)\$ m/\(N s\) and \$K_M = ([\d.]+)\$ rad/\(N m s\)", source)
    assert float(found.group(1)) == scenario_value("follower.force_gain")
    assert float(found.group(2)) == scenario_value("follower.moment_gain")
    text = step(CH10, "Sharing the twist: the split by manipulability")
    found = find(r"The file sets \$k_\{\\mathrm\{post\}\} = ([\d.]+)\$ s⁻¹", text)
    assert float(found.group(1)) == scenario_value("follower.posture_gain")
    assert float(find(r"chapter 7's \(\$\\mu_d = ([\d.]+)\$ m\)", text).group(1)) == scenario_value("follower.damping")
    posture = sources_item("posture-term")
    assert float(find(r"The file's \$k_\{\\mathrm\{post\}\} = ([\d.]+)\$ s⁻¹", posture).group(1)) == \
        scenario_value("follower.posture_gain")


def test_the_servos_values_are_the_scenario_files():
    for text in (step(CH10, "The velocity servo"), sources_item("velocity-servo")):
        found = find(r"clipped to (\d+) N m per sprocket and (\d+) N m per joint", text)
        assert float(found.group(1)) == scenario_value("servo.torque_limit.tracks")
        assert float(found.group(2)) == scenario_value("servo.torque_limit.joints")
        leader = find(r"stiff, \$K_\\nu = \\mathrm\{diag\}\((\d+), (\d+),\s(\d+), (\d+)\)\$", text)
        follower = find(r"\$\\mathrm\{diag\}\((\d+), (\d+), (\d+), (\d+)\)\$", text[leader.end():])
        for found, who in ((leader, "leader"), (follower, "follower")):
            values = [scenario_value("servo.{}.{}".format(who, k)) for k in ("D_v", "D_omega", "D_q", "D_q")]
            assert [float(v) for v in found.groups()] == values


def test_the_sampled_loops_pole_as_chapter_10_states_it():
    from mmlab.control import pair_transport as law
    from mmlab.sim import pair_transport as pt

    values = load_file(SCENARIOS / PAIR).values
    params = pt.robot_params(values)
    q = pt.start(values, params).coordinates[5:10]
    gains = law.ServoGains(*(values["servo"]["follower"][k] for k in ("D_v", "D_omega", "D_q")))
    k_m = values["follower"]["moment_gain"]

    def rho(k_f):
        return law.admittance_loop_radius(q, gains, params, k_f, k_m)

    text = step(CH10, "The admittance: from a force to a twist")
    found = find(r"with the file's gains, \$\\mathrm\{sr\} = ([\d.]+)\$, and it reaches 1 at \$K_F = ([\d.]+)\$ m/\(N s\)", text)
    assert shown(rho(values["follower"]["force_gain"]), found.group(1))
    low, high = values["follower"]["force_gain"], 1.0
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if rho(mid) < 1.0 else (low, mid)
    assert shown(low, found.group(2))
    stable = find(r"The default run is still stable at \$K_F = ([\d.]+)\$ m/\(N s\), where \$\\mathrm\{sr\} = ([\d.]+)\$", text)
    assert shown(rho(float(stable.group(1))), stable.group(2))
    trace = lab_run(PAIR, {"follower.force_gain": float(stable.group(1))})
    assert not trace.status["diverged"] and not trace.metrics["dropped"]
    unstable = float(find(r"At \$K_F = ([\d.]+)\$ m/\(N s\) the wrist force flips sign", text).group(1))
    assert_rings_and_drops(unstable)


def assert_rings_and_drops(k_f):
    from mmlab.sim import pair_transport as pt

    trace = lab_run(PAIR, {"follower.force_gain": k_f})
    d = trace.series["dF"][1:, :2]
    flips = float(np.mean(np.sum(d[1:] * d[:-1], axis=1) < 0.0))
    assert flips > 0.5                                              # measured 0.73 of the steps
    assert trace.metrics["dropped"]
    warned = pt.preflight(load_file(SCENARIOS / PAIR, {"follower.force_gain": k_f}))
    assert any("follower.force_gain" in str(w) for w in warned)
    return trace


# --- chapter 10: the claims and the baselines ---------------------------------------------------------------------

def _claim(runs, label):
    from mmlab.claims import measure

    m = measure(label, runs)
    assert m.holds, m.failed
    return m.values


def test_the_claims_table_as_chapter_10_states_it(claim_runs):
    text = step(CH10, "What the thesis claims, and what the lab measures")
    c1 = _claim(claim_runs, "C1")
    found = find(r"\| C1 \|[^|]+\| the leader's end effector ([\d.]+) cm RMS from its reference, ([\d.]+) of the "
                 r"sinusoid's amplitude; the follower's base as C21 \|", text)
    assert shown(100 * c1["leader_ee_error_rms"], found.group(1))
    assert shown(c1["leader_ee_error_rms"] / c1["amplitude"], found.group(2))
    for label, same in (("C2", "C20"), ("C4", "C18")):
        assert _claim(claim_runs, label) == _claim(claim_runs, same)
        assert find(r"\| " + label + r" \|[^|]+\| as " + same, text)
    c18 = _claim(claim_runs, "C18")
    found = find(r"\| C18 \|[^|]+\| \$\\lvert\\Delta F\\rvert\$ RMS ([\d.]+) N, peak ([\d.]+) N, against the leader's "
                 r"pull, RMS ([\d.]+) N, peak ([\d.]+) N \|", text)
    for key, value in zip(("dF_rms", "dF_peak", "leader_pull_rms", "leader_pull_peak"), found.groups()):
        assert shown(c18[key], value), key
    c19 = _claim(claim_runs, "C19")
    found = find(r"\| C19 \|[^|]+\| largest grasp force ([\d.]+) N against the (\d+) N drop limit; grasp residual at "
                 r"most ([\d.]+) mm \|", text)
    assert shown(c19["wrench_peak"], found.group(1)) and float(found.group(2)) == c19["drop_force"]
    assert shown(1000 * c19["grasp_residual_max"], found.group(3)) and not c19["dropped"]
    assert c19["drop_force"] == scenario_value("simulation.drop_force")
    c20 = _claim(claim_runs, "C20")
    found = find(r"corr\(\$\\mu\$, arm speed\) = ([−-]?[\d.]+), corr\(\$\\mu\$, base speed\) = ([−-]?[\d.]+) \|", text)
    assert shown(c20["corr_mu_arm"], found.group(1)) and shown(c20["corr_mu_base"], found.group(2))
    c21 = _claim(claim_runs, "C21")
    found = find(r"after 5 s, RMS heading difference ([\d.]+) rad, RMS yaw-rate difference ([\d.]+) rad/s \|", text)
    assert shown(c21["heading"], found.group(1)) and shown(c21["omega"], found.group(2))
    # the prose under the table
    share = find(r"about ([\d.]+) of the (\d+) N it counts as a drop", text)
    assert shown(c18["dF_peak"] / c19["drop_force"], share.group(1)) and float(share.group(2)) == c19["drop_force"]
    assert says("equals the leader's pull, to the digits shown", text)
    assert shown(c18["dF_rms"], "{:.2f}".format(c18["leader_pull_rms"]))
    mu = claim_runs.run(PAIR, {"simulation.compare_engine": "none"}).series["mu"]
    found = find(r"\$\\mu\$ stays between ([\d.]+) and ([\d.]+)", text)
    assert shown(mu.min(), found.group(1)) and shown(mu.max(), found.group(2))
    # the leader's error (the leader's law)
    m = claim_runs.run(PAIR, {"simulation.compare_engine": "none"}).metrics
    found = find(r"stays within ([\d.]+) cm of its reference, ([\d.]+) cm RMS", step(CH10, "The leader's law"))
    assert shown(100 * m["leader_ee_error_max"], found.group(1)) and shown(100 * m["leader_ee_error_rms"], found.group(2))


def test_the_baselines_as_chapter_10_states_them(claim_runs):
    c22 = _claim(claim_runs, "C22")
    text = step(CH10, "The baselines: arm only, base only")
    for label, key in (("the split", "split"), ("arm only", "arm_only"), ("base only", "base_only")):
        found = find(r"\| " + label + r" \| ([\d.]+) \| ([\d.]+) N \| ([\d.]+) rad \| (no|yes) \|", text)
        v = c22[key]
        assert shown(v["mu_min"], found.group(1)) and shown(v["dF_rms"], found.group(2))
        assert shown(v["follower_heading_oscillation"], found.group(3))
        assert found.group(4) == ("yes" if v["dropped"] else "no")
    found = find(r"With the arm only, the arm stretches towards its singularity: \$\\mu\$ falls to (\d+\.\d+)", text)
    assert shown(c22["arm_only"]["mu_min"], found.group(1))
    assert shown(c22["base_only"]["mu_min"], find(r"and \$\\mu\$ falls to ([\d.]+)\. Either way", text).group(1))
    worst = max(c22[k]["follower_heading_oscillation"] for k in ("arm_only", "base_only"))
    best = min(c22[k]["follower_heading_oscillation"] for k in ("arm_only", "base_only"))
    assert says("heading wanders almost twice as much", text)
    assert 1.6 < best / c22["split"]["follower_heading_oscillation"] and worst / c22["split"]["follower_heading_oscillation"] < 2.0
    within = float(find(r"\$\\lvert\\Delta F\\rvert\$ is within (\d+) % in all three runs", text).group(1)) / 100
    for key in ("arm_only", "base_only"):
        assert abs(c22[key]["dF_rms"] / c22["split"]["dF_rms"] - 1.0) < within
    summary = step(CH10, "Summary")
    found = find(r"\(\$\\mu \\ge ([\d.]+)\$ against ([\d.]+) and ([\d.]+)\)", summary)
    assert shown(c22["split"]["mu_min"], found.group(1)) and shown(c22["arm_only"]["mu_min"], found.group(2))
    assert shown(c22["base_only"]["mu_min"], found.group(3))
    assert says("nearly halves the heading oscillation", summary)
    assert 0.5 < c22["split"]["follower_heading_oscillation"] / best < 0.65


# --- chapter 10: the "Things to try" --------------------------------------------------------------------------------

def test_the_pair_widgets_things_to_try():
    tries = things_to_try(CH10, "pair")
    default = lab_run(PAIR).metrics
    # the admittance gain halved: the force rises a little
    text = item(tries, "admittance gain")
    found = find(r"from 0.003 to ([\d.]+) m/\(N s\).*?its RMS rises by only about (\d+) %, from ([\d.]+) to ([\d.]+) N", text)
    assert scenario_value("follower.force_gain") == 0.003
    half = lab_run(PAIR, {"follower.force_gain": float(found.group(1))}).metrics
    assert shown(default["dF_rms"], found.group(3)) and shown(half["dF_rms"], found.group(4))
    assert shown(100 * (half["dF_rms"] / default["dF_rms"] - 1.0), found.group(2))
    # the admittance gain far beyond the bound: the beam is dropped
    second = tries[tries.index(text) + len(text):]
    found = find(r"\*\*admittance gain\*\* to ([\d.]+) m/\(N s\).*?within a fifth of a second it passes the (\d+) N drop "
                 r"limit", second)
    trace = assert_rings_and_drops(float(found.group(1)))
    assert trace.metrics["dropped_at"] < 0.2 and float(found.group(2)) == scenario_value("simulation.drop_force")
    # and so in the bundled runtime's live re-run (the scenario's simulation.live step and horizon)
    live = lab_run(PAIR, {"follower.force_gain": float(found.group(1)), "simulation.dt": scenario_value("simulation.live.dt"),
                          "simulation.duration": scenario_value("simulation.live.duration")})
    assert live.metrics["dropped"] and live.metrics["dropped_at"] < 0.2
    # the amplitude doubled
    text = item(tries, "sinusoid amplitude")
    found = find(r"from ([\d.]+) to ([\d.]+) m\..*?RMS grows from ([\d.]+) to ([\d.]+) N \(peak ([\d.]+) N\), the lowest "
                 r"\$\\mu\$ falls from ([\d.]+) to ([\d.]+), and the follower's heading wanders almost three times as much",
                 text)
    assert float(found.group(1)) == scenario_value("leader.amplitude")
    wide = lab_run(PAIR, {"leader.amplitude": float(found.group(2))}).metrics
    assert shown(default["dF_rms"], found.group(3)) and shown(wide["dF_rms"], found.group(4))
    assert shown(wide["dF_peak"], found.group(5))
    assert shown(default["mu_min"], found.group(6)) and shown(wide["mu_min"], found.group(7))
    assert 2.5 < wide["follower_heading_oscillation"] / default["follower_heading_oscillation"] < 3.0
    # ten times the mass
    text = item(tries, "object mass")
    found = find(r"from (\d+) to (\d+) kg.*?almost none: RMS ([\d.]+) N, peak ([\d.]+) N", text)
    assert float(found.group(1)) == scenario_value("object.mass")
    heavy = lab_run(PAIR, {"object.mass": float(found.group(2))}).metrics
    assert shown(heavy["dF_rms"], found.group(3)) and shown(heavy["dF_peak"], found.group(4))
    assert abs(heavy["dF_rms"] / default["dF_rms"] - 1.0) < 0.02
    # the baselines
    text = item(tries, "redundancy")
    bound = float(find(r"in both, \$\\mu\$ falls below ([\d.]+)", text).group(1))
    for redundancy in ("arm_only", "base_only"):
        m = lab_run(PAIR, {"follower.redundancy": redundancy}).metrics
        assert m["mu_min"] < bound
        assert 1.6 < m["follower_heading_oscillation"] / default["follower_heading_oscillation"] < 2.0
    # the thesis's pure split
    text = item(tries, "posture gain")
    found = find(r"from ([\d.]+) to 0, the thesis's pure split.*?lowest \$\\mu\$ falls from ([\d.]+) to ([\d.]+)\. The "
                 r"correlation of \$\\mu\$ with the base's speed even turns positive \(([\d.]+)\)", text)
    assert float(found.group(1)) == scenario_value("follower.posture_gain")
    pure = lab_run(PAIR, {"follower.posture_gain": 0.0}).metrics
    assert shown(default["mu_min"], found.group(2)) and shown(pure["mu_min"], found.group(3))
    assert pure["corr_mu_base"] > 0.0 and shown(pure["corr_mu_base"], found.group(4))
    summary = step(CH10, "Summary")
    found = find(r"without it the lowest \$\\mu\$ falls from ([\d.]+) to ([\d.]+)", summary)
    assert shown(default["mu_min"], found.group(1)) and shown(pure["mu_min"], found.group(2))


def test_the_engine_changes_nothing_the_page_shows(claim_runs):
    """The default run in pymunk (the claims' run) and in the lab's engine agree to the digits chapter 10 prints."""
    assert says("the metrics agree to the digits shown", item(things_to_try(CH10, "pair"), "engine"))
    pymunk, lab = claim_runs.run(PAIR, {"simulation.compare_engine": "none"}).metrics, lab_run(PAIR).metrics
    for key, digits in (("dF_rms", 2), ("dF_peak", 1), ("leader_pull_rms", 2), ("wrench_peak", 1), ("mu_min", 2),
                        ("corr_mu_arm", 2), ("corr_mu_base", 2), ("follower_heading_oscillation", 3)):
        assert round(pymunk[key], digits) == round(lab[key], digits), key


def test_the_turning_widgets_things_to_try():
    tries = things_to_try(CH10, "pair-turn")
    turn = lab_run(TURN).metrics
    text = item(tries, "leader turn rate")
    found = find(r"from ([\d.]+) to ([\d.]+) rad/s.*?from ([\d.]+) to ([\d.]+) rad RMS", text)
    assert float(found.group(1)) == scenario_value("leader.turn_rate", TURN)
    sharper = lab_run(TURN, {"leader.turn_rate": float(found.group(2))}).metrics
    assert shown(turn["follower_heading_oscillation"], found.group(3))
    assert shown(sharper["follower_heading_oscillation"], found.group(4))
    assert not sharper["dropped"]
    text = item(tries, "redundancy")
    arm = lab_run(TURN, {"follower.redundancy": "arm_only"}).metrics
    assert says("$\\mu$ reaches 0", text) and arm["mu_min"] < 0.005
    assert shown(arm["follower_heading_oscillation"], find(r"the heading difference grows to ([\d.]+) rad", text).group(1))
    text = item(tries, "admittance gain")
    found = find(r"halved, to ([\d.]+) m/\(N s\)", text)
    half = lab_run(TURN, {"follower.force_gain": float(found.group(1))}).metrics
    assert float(found.group(1)) == 0.5 * scenario_value("follower.force_gain", TURN)
    assert 1.0 < half["dF_rms"] / turn["dF_rms"] < 1.05                     # "only slightly"


# --- chapter 9's widget -------------------------------------------------------------------------------------------

def test_the_chain_widgets_things_to_try():
    pymunk_world_class()
    from mmlab.sim import run

    trace = run(load_file(SCENARIOS / PAIR))                            # pymunk, with the lab's engine beside it
    assert scenario_value("simulation.engine") == "pymunk" and scenario_value("simulation.compare_engine") == "lab"
    s, other = trace.series, trace.details["compare"]
    n = min(len(s["t"]), len(other["t"]))
    gap = np.abs(np.concatenate((s["wrench_follower"][:n, :2] - other["wrench_follower"][:n, :2],
                                 s["wrench_leader"][:n, :2] - other["wrench_leader"][:n, :2]), axis=1)).max(axis=1)
    tries = things_to_try(CH9, "chain")
    text = item(tries, "engine")
    found = find(r"differ by up to ([\d.]+) N, but only at ([\d.]+) s, in the first steps; after the first second they "
                 r"differ by at most ([\d.]+) N, and the beams' paths by at most ([\d.]+) mm over the whole run", text)
    assert shown(trace.metrics["compare_wrench_max"], found.group(1)) and shown(gap.max(), found.group(1))
    assert shown(s["t"][int(np.argmax(gap))], found.group(2))
    late = gap[s["t"][:n] > 1.0].max()
    assert late <= float(found.group(3)) and shown(late, found.group(3))
    assert shown(1000 * trace.metrics["compare_beam_max"], found.group(4))
    text = item(tries, "object mass")
    found = find(r"from (\d+) to (\d+) kg.*?the largest grasp force goes from ([\d.]+) N to ([\d.]+) N", text)
    assert float(found.group(1)) == scenario_value("object.mass")
    assert shown(trace.metrics["wrench_peak"], found.group(3))
    heavy = lab_run(PAIR, {"object.mass": float(found.group(2))}).metrics
    assert shown(heavy["wrench_peak"], found.group(4))


def test_the_steps_and_limits_quoted_from_the_scenario_file():
    caption = find(r"caption: \"One control step of the follower, every (\d+) ms", CH10).group(1)
    assert float(caption) / 1000 == scenario_value("simulation.dt")
    assert float(find(r"The default run, (\d+) s as in the thesis's Fig\. 6\.8", CH10).group(1)) == \
        scenario_value("simulation.duration")
    assert float(find(r"`scenarios/pair_transport.yaml`, for (\d+) s", step(CH9, "Try it: the grasp wrenches, in two engines"))
                 .group(1)) == scenario_value("simulation.duration")
    drop = sources_item("drop-limit")
    assert float(find(r"`simulation.drop_force`, (\d+) N in `scenarios/pair_transport.yaml`", drop).group(1)) == \
        scenario_value("simulation.drop_force")
    times = find(r"at (\d+), (\d+) and (\d+) s \(Fig\. 6\.8\)", step(CH10, "The run, from above")).groups()
    assert [float(v) for v in times] == [scenario_value("simulation.snapshots." + k) for k in ("first", "second", "third")]


def test_the_live_rerun_as_the_pages_describe_it():
    assert scenario_value("simulation.live.engine") == "lab"
    for text in (step(CH9, "Try it: the grasp wrenches, in two engines"), step(CH10, "Try it: the pair carries the beam")):
        found = find(r"the first (\d+) s with a (\d+) ms step", text)
        assert float(found.group(1)) == scenario_value("simulation.live.duration")
        assert float(found.group(2)) / 1000 == scenario_value("simulation.live.dt")
    turn = step(CH10, "The baselines: arm only, base only")
    found = find(r"after (\d+) s its reference bends into an arc.*?its live re-run covers the first (\d+) s, the first (\d+) s "
                 r"of the turn", turn)
    assert float(found.group(1)) == scenario_value("leader.turn_start", TURN)
    assert float(found.group(2)) == scenario_value("simulation.live.duration", TURN)
    assert float(found.group(3)) == scenario_value("simulation.live.duration", TURN) - scenario_value("leader.turn_start", TURN)
