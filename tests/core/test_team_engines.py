"""Pin grasps for N robots in both planar engines (lab issue 13, the team wing): the model's pin grasp against
central differences and Newton's third law, the link inertias the mass model reads, the world's keys, and a
3- and a 6-robot team round a square plate (tests/core/team_worlds.py) run in the lab engine and in pymunk.

Bounds are measured (the figure next to each) and stated with a margin of about 3x.  The engines' differences
are pymunk's: halving its substep (1 ms to 0.5 ms) halves every one of them (beam path, velocities, pin forces),
while halving the lab engine's step moves the plate by 2e-11 to 6e-11 m.
"""
import math

import numpy as np
import pytest

from mmlab.model import planar_dynamics as dyn
from mmlab.model import planar_manipulator as planar
from mmlab.params import planar_preset
from mmlab.sim.pair_lab_engine import LabPairWorld
from mmlab.sim.pymunk_world import check_config, default_config

from conftest import pymunk_world_class
from team_worlds import PAPER_TORQUES, PRESET_TORQUES, paper_robot_config, ring_config, torque_table

P = planar_preset("planar-thesis")
RNG = np.random.default_rng(13)
H = 1e-6          # central-difference step [m or rad]
FD_TOL = 5e-9     # tests/core/test_planar_manipulator.py's (measured here: 4.5e-10 for the pin's rows)
DURATION = 3.0    # s, the runs under torques

# the four teams: (config, torques) with the preset's robot round a 1 m plate and paper 2's round a 2 m plate
WORLDS = {
    "3 robots, preset": (ring_config(3), PRESET_TORQUES),
    "6 robots, preset": (ring_config(6), PRESET_TORQUES),
    "3 robots, 1.5 m links": (ring_config(3, paper_robot_config(), side=2.0), PAPER_TORQUES),
    "6 robots, 1.5 m links": (ring_config(6, paper_robot_config(), side=2.0), PAPER_TORQUES),
}


def _table(name):
    config, torques = WORLDS[name]
    return torque_table(len(config["robots"]), DURATION, config["dt"], **torques)


@pytest.fixture(scope="module")
def lab_runs():
    return {name: LabPairWorld(config).run(_table(name), DURATION) for name, (config, _) in WORLDS.items()}


@pytest.fixture(scope="module")
def pymunk_runs():
    world = pymunk_world_class()
    return {name: world(config).run(_table(name), DURATION) for name, (config, _) in WORLDS.items()}


def central_difference(f, x, h=H):
    x = np.asarray(x, dtype=float)
    columns = []
    for j in range(x.shape[-1]):
        step = np.zeros(x.shape[-1])
        step[j] = h
        columns.append((np.asarray(f(x + step)) - np.asarray(f(x - step))) / (2 * h))
    return np.stack(columns, axis=-1)


# --- the model: a pin grasp ---------------------------------------------------------------------------------------

def test_a_pins_residual_is_the_end_effector_minus_the_plates_point():
    """By frames: the plate's point is its centre plus the point turned by phi_o; the residual is the end effector
    (planar_manipulator.arm_points' tip) minus it, two rows, batched."""
    q, q_o = RNG.uniform(-2, 2, (50, 5)), RNG.uniform(-2, 2, (50, 3))
    point = (0.31, -0.42)
    residual = planar.grasp_residual(q, q_o, planar.PinGrasp(*point), P)
    assert residual.shape == (50, 2)
    c, s = np.cos(q_o[:, 2]), np.sin(q_o[:, 2])
    by_hand = q_o[:, :2] + np.column_stack((c * point[0] - s * point[1], s * point[0] + c * point[1]))
    np.testing.assert_allclose(planar.object_point(q_o, point), by_hand, atol=1e-15)
    np.testing.assert_allclose(residual, planar.arm_points(q, P)[:, 2] - by_hand, atol=1e-14)


def test_a_pins_jacobians_match_central_differences():
    q, q_o = RNG.uniform(-2, 2, (200, 5)), RNG.uniform(-math.pi, math.pi, (200, 3))
    grasp = planar.PinGrasp(-0.37, 0.26)
    j_q, j_o = planar.grasp_jacobians(q, q_o, grasp, P)
    assert j_q.shape == (200, 2, 5) and j_o.shape == (200, 2, 3)
    error_q = np.abs(j_q - central_difference(lambda x: planar.grasp_residual(x, q_o, grasp, P), q)).max()
    error_o = np.abs(j_o - central_difference(lambda x: planar.grasp_residual(q, x, grasp, P), q_o)).max()
    assert error_q < FD_TOL and error_o < FD_TOL, (error_q, error_o)


def test_a_mixed_chains_rows_and_jacobian():
    """Rows in the robots' order, 3 per rigid grasp and 2 per pin; the Jacobian against central differences, also
    off the constraint, and each robot's rows touch only its own and the plate's columns."""
    grasps = [planar.PinGrasp(0.4, 0.1), planar.Grasp(-0.3, 1.2), planar.PinGrasp(-0.1, -0.45)]
    assert planar.constraint_row_offsets(grasps) == ([0, 2, 5], 7)
    z = RNG.uniform(-1.5, 1.5, 18)
    residual = planar.closed_chain_residual(z, grasps, P)
    robots, q_o = planar.split_chain_coordinates(z, 3)
    np.testing.assert_array_equal(residual, np.concatenate([planar.grasp_residual(q, q_o, g, P)
                                                            for q, g in zip(robots, grasps)]))
    jac = planar.closed_chain_jacobian(z, grasps, P)
    assert jac.shape == (7, 18)
    assert np.abs(jac - central_difference(lambda x: planar.closed_chain_residual(x, grasps, P), z)).max() < FD_TOL
    assert not jac[:2, 5:15].any() and not jac[2:5, :5].any() and not jac[2:5, 10:15].any() and not jac[5:, :10].any()
    laid = planar.rows_per_robot(residual, grasps)
    assert laid.shape == (3, 3) and laid[0, 2] == 0.0 and laid[2, 2] == 0.0
    np.testing.assert_array_equal(laid[1], residual[2:5])


def test_pin_multipliers_are_forces_on_the_end_effectors_and_internal_forces_move_nothing():
    """C^T lambda with pins: robot k gets J_e's position rows^T f_k (virtual work of a force at its end effector),
    the plate the opposite forces at the pins, their moments about its centre (third law).  Forces in the null
    space of the grasp map (dimension 2 N - 3) leave the plate in equilibrium."""
    n = 4
    points = [(0.45, 0.0), (0.0, 0.45), (-0.45, 0.0), (0.0, -0.45)]
    q_o = np.array([0.2, -0.1, 0.3])
    poses = []
    for point in points:
        p = planar.object_point(q_o, point)
        out = (p - q_o[:2]) / np.hypot(*(p - q_o[:2]))
        axle = p + 0.5 * out
        poses.append([axle[0], axle[1], math.atan2(-out[1], -out[0])])
    placed = planar.place_robots_on_points(q_o, points, poses, P)
    z, grasps = placed.coordinates, placed.grasps
    forces = RNG.normal(0.0, 5.0, (n, 2))
    generalized = planar.closed_chain_jacobian(z, grasps, P).T @ forces.reshape(-1)
    on_plate = np.zeros(3)
    for k in range(n):
        fd = central_difference(lambda x: planar.ee_pose(x, P)[:2], z[5 * k:5 * k + 5])
        np.testing.assert_allclose(generalized[5 * k:5 * k + 5], fd.T @ forces[k], atol=1e-8)
        arm = planar.object_point(q_o, points[k]) - q_o[:2]
        f = -forces[k]
        on_plate += [f[0], f[1], arm[0] * f[1] - arm[1] * f[0]]
    np.testing.assert_allclose(generalized[5 * n:], on_plate, atol=1e-12)
    np.testing.assert_allclose(dyn.beam_wrench_from_grasps(q_o, np.column_stack((forces, np.zeros(n))), grasps),
                               on_plate, atol=1e-12)
    plate_map = planar.closed_chain_jacobian(z, grasps, P)[:, 5 * n:].T          # (3, 2 n): the grasp map, negated
    _, singular, right = np.linalg.svd(plate_map)
    assert singular.min() > 0.1                                                    # rank 3
    internal = right[3:]                                                           # 2 n - 3 = 5 of them
    assert internal.shape == (2 * n - 3, 2 * n)
    assert np.abs(plate_map @ internal.T).max() < 1e-14


# --- the mass model: the links' inertias ---------------------------------------------------------------------------

def test_the_mass_model_reads_the_links_inertias():
    """M(q) changes by dI e e^T when a link's yaw inertia changes by dI, e the angles it turns with (link a: theta
    + q1, link b: theta + q1 + q2); and the preset's I_a, I_b are the uniform rods' m l^2 / 12 exactly, so the
    pair's mass model (and its runs) are what they were before the fields were read."""
    config = default_config()
    assert config["I_a"] == dyn.rod_inertia(config["m_a"], config["l_a"])
    assert config["I_b"] == dyn.rod_inertia(config["m_b"], config["l_b"])
    q = RNG.uniform(-2, 2, (7, 5))
    base = dyn.mass_matrix(q, dyn.mass_model(config))
    for key, turns in (("I_a", [0, 0, 1, 1, 0]), ("I_b", [0, 0, 1, 1, 1])):
        changed = dyn.mass_matrix(q, dyn.mass_model(dict(config, **{key: config[key] + 0.5})))
        np.testing.assert_allclose(changed - base, 0.5 * np.outer(turns, turns) + 0.0 * base, atol=1e-14)
    paper = dyn.mass_model(paper_robot_config())
    assert (paper.l_a, paper.m_a, paper.I_a) == (1.5, 3.0, 1.0)
    assert dyn.body_inertias(paper)[2:].tolist() == [1.0, 1.0]


def test_both_engines_build_paper_2s_links_alike():
    """pymunk_world's bodies (link a carries the waist) against the lab model's, each about a point they share, for
    links whose yaw inertia (1 kg m^2) is not a uniform rod's (0.5625 kg m^2)."""
    world = pymunk_world_class()(paper_robot_config())
    model = dyn.mass_model(world.config)
    rob = world.robots[0]
    m, inertia = dyn.body_masses(model), dyn.body_inertias(model)
    q = world.state()["q"][0]
    centres = dyn.body_positions(q, model)
    base, elbow, _ = planar.arm_points(q, model)

    def about(body, point):
        c = np.array(body.local_to_world(body.center_of_gravity))
        return body.mass, body.moment + body.mass * float((c - point) @ (c - point))

    def lab_about(which, point):
        r = centres[which] - point
        return m[which].sum(), float((inertia[which] + m[which] * np.einsum("bi,bi->b", r, r)).sum())

    for body, which, point in ((rob.base, [0], base), (rob.link_a, [1, 2], base), (rob.link_b, [3], elbow)):
        assert np.allclose(about(body, point), lab_about(which, point), rtol=1e-12, atol=0.0)
    assert rob.link_b.moment == 1.0


# --- the world's keys ----------------------------------------------------------------------------------------------

def test_the_config_refuses_bad_pin_robots_naming_the_field():
    config = ring_config(3)
    check_config(config)

    def refused(change, robot=1, drop=()):
        bad = dict(config, robots=[dict(r) for r in config["robots"]])
        bad["robots"][robot].update(change)
        for key in drop:
            del bad["robots"][robot][key]
        with pytest.raises(ValueError) as error:
            check_config(bad)
        with pytest.raises(ValueError):
            LabPairWorld(bad)
        return str(error.value)

    assert refused({}, drop=("q",)).startswith("robots[1].q: missing")
    assert refused({"q": [0.0, 0.0, 1.0]}).startswith("robots[1].q:")
    assert refused({}, drop=("point",)).startswith("robots[1].point: missing")
    assert "half-diagonal" in refused({"point": [0.6, 0.5]})                      # 0.78 m > 0.71 m
    assert refused({"point": [0.1]}).startswith("robots[1].point:")
    assert "not for a pin robot" in refused({"s": 0.2})
    assert refused({"pin": "yes"}).startswith("robots[1].pin:")
    assert "unknown key" in refused({"grip": 1})
    assert refused({"pin": False}).startswith("robots[1].point:")                 # a point without a pin
    with pytest.raises(ValueError, match="I_b: missing"):
        check_config({k: v for k, v in config.items() if k != "I_b"})
    with pytest.raises(ValueError, match="I_a"):
        check_config(dict(config, I_a=0.0))
    # a start whose end effector is not on its point: named by the engine building it
    off = dict(config, robots=[dict(r) for r in config["robots"]])
    off["robots"][2]["q"] = [v + 1e-6 for v in off["robots"][2]["q"]]
    with pytest.raises(ValueError, match=r"robots\[2\]\.q: its end effector is not on the point"):
        LabPairWorld(off)
    # the point may be anywhere on the plate, to its corners
    corner = dict(config, robots=[dict(r) for r in config["robots"]])
    corner["robots"][0]["point"] = [0.5, 0.5]
    check_config(corner)


def test_the_world_refuses_a_pin_start_off_its_point_in_pymunk():
    config = ring_config(3)
    config["robots"][0]["q"] = [v + 1e-6 for v in config["robots"][0]["q"]]
    with pytest.raises(ValueError, match=r"robots\[0\]\.q"):
        pymunk_world_class()(config)


# --- the lab engine ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(WORLDS))
def test_newtons_law_on_the_plate_from_the_lab_engines_own_multipliers(name, lab_runs):
    """m_o a_o = -sum f_k and I_o alpha_o = -sum r_k x f_k: at states of the run (the KKT solve), and over each step
    (the velocity's change over dt against the step's average pin forces); the pins' moments exactly 0."""
    config, _ = WORLDS[name]
    out, world = lab_runs[name], LabPairWorld(config)
    n, beam, tau = world.n, world.beam, _table(name)
    inertia = np.array([beam.mass, beam.mass, beam.inertia])
    worst, scale = 0.0, 0.0
    for i in range(0, len(out["t"]) - 1, 50):
        z = planar.chain_coordinates(list(out["q"][i]), out["beam"][i])
        w = np.concatenate((out["nu"][i].reshape(-1), out["beam_velocity"][i]))
        acc = dyn.chain_accelerations(z, w, tau[i], world.grasps, world.model, beam)
        assert not acc.wrenches[:, 2].any()
        forces = acc.wrenches[:, :2]
        arms = planar.object_point(out["beam"][i], np.array(world.grasps)) - out["beam"][i, :2]
        by_hand = np.array([-forces[:, 0].sum(), -forces[:, 1].sum(),
                            -(arms[:, 0] * forces[:, 1] - arms[:, 1] * forces[:, 0]).sum()])
        worst = max(worst, np.abs(inertia * acc.w_dot[4 * n:] - by_hand).max())
        scale = max(scale, np.abs(by_hand).max())
    assert scale > 0.05 and worst < 1e-9                       # [N, N m] (measured 1.4e-17 to 2.2e-16 of 0.09-0.28)
    assert not out["wrench_world"][1:, :, 2].any() and not out["wrench_wrist"][1:, :, 2].any()
    mid = 0.5 * (out["beam"][1:] + out["beam"][:-1])
    wrench = dyn.beam_wrench_from_grasps(mid, out["wrench_world"][1:], world.grasps)
    newton = inertia * np.diff(out["beam_velocity"], axis=0) / world.dt
    assert np.abs(newton - wrench)[:, :2].max() < 1e-12                 # [N] (measured 6.9e-16 to 3.1e-15)
    # the moment: to the lever arms' change over the step (taken at the midpoint pose)
    assert np.abs(newton - wrench)[:, 2].max() < 6e-6                   # [N m] (measured 9.9e-8 to 1.9e-6 of 0.04-0.39)


@pytest.mark.parametrize("n", [3, 6])
def test_energy_is_conserved_in_a_pinned_team_with_zero_torques(n):
    world = LabPairWorld(ring_config(n))
    world.set_velocity(np.random.RandomState(n).uniform(-0.05, 0.05, 4 * n + 3))
    out = world.run(np.zeros((n, 4)), 1.5)
    energy = out["energy"]
    assert energy[0] > 0.05                                             # [J] (measured 0.11 and 0.18 J)
    assert np.abs(out["nu"][-1] - out["nu"][0]).max() > 0.03           # and it redistributes (0.10, 0.30)
    # RK4 at 5 ms with Baumgarte's terms: measured 2.0e-13 (n = 3) and 1.7e-12 (n = 6) of E0 over 1.5 s.  (Starts
    # four times faster drive elbows through stretched, where the grasp forces spike and RK4 loses 1e-9 to 6e-6.)
    assert np.abs(energy - energy[0]).max() < 6e-12 * energy[0]
    assert np.abs(out["grasp_residual"]).max() < 3e-11                 # [m] (measured 2.5e-12, 8.4e-12)
    assert not out["grasp_residual"][..., 2].any()                    # a pin has no angle row


@pytest.mark.parametrize("name", list(WORLDS))
def test_the_pins_hold_in_both_engines(name, lab_runs, pymunk_runs):
    lab, pm = lab_runs[name], pymunk_runs[name]
    assert np.abs(lab["grasp_residual"]).max() < 3e-10                # [m] (measured 1.7e-11 to 7.8e-11)
    # pymunk's pivots: its first-order position drift (measured 4.4e-6 m (preset), 2e-5 m (1.5 m links))
    assert np.abs(pm["grasp_residual"]).max() < 6e-5
    assert not pm["grasp_residual"][..., 2].any()
    assert np.abs(lab["beam"][:, 2] - lab["beam"][0, 2]).max() > 0.05  # the plate turns (0.067 to 0.16 rad)


# --- pymunk ------------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(WORLDS))
def test_pymunks_momentum_changes_by_the_tracks_and_the_grounds_force(name, pymunk_runs):
    """As for the pair (tests/core/test_pymunk_world.py): the pins are internal, so the momentum of all moving
    bodies changes by the track forces' and the ground's no-slip impulses only."""
    out = pymunk_runs[name]
    gap = np.abs(out["momentum"] - out["momentum"][0] - out["external_impulse"])
    assert gap[:, :2].max() < 1e-9                                      # [N s] (measured 2.7e-14 to 2.7e-13)
    assert gap[:, 2].max() < 1.5e-5                                     # [N m s] (measured 9.8e-8 to 4.1e-6)
    assert np.abs(out["external_impulse"][-1]).max() > 1.0            # (measured 5.4 to 174)
    assert np.nanmax(np.abs(out["slip"])) < 1e-12                     # (measured 7.1e-15 m/s)


@pytest.mark.parametrize("n", [3, 6])
def test_pymunks_pin_readings_are_the_pivots_impulses_and_carry_no_moment(n):
    """The pin forces read from the momentum balance equal pymunk's own pivot impulses over the step (one substep
    per step); no moment is reported, and link b's angular balance about the pin, which a pin leaves at rounding,
    is in reading_residual with link a's."""
    config = ring_config(n)
    config["dt"], config["substeps"] = 0.001, 1
    out = pymunk_world_class()(config).run(torque_table(n, 1.0, 0.001, **PRESET_TORQUES), 1.0)
    wrench, pymunk_force = out["wrench_world"][1:], out["pymunk_force"][1:]
    # rounding: measured 6.3e-13 and 7.6e-13 N, and 1.5e-13 and 1.7e-13 N m
    assert np.abs(np.hypot(wrench[..., 0], wrench[..., 1]) - pymunk_force[..., 0]).max() < 1e-10
    assert not wrench[..., 2].any() and not pymunk_force[..., 1].any()
    assert np.nanmax(out["reading_residual"]) < 1e-10
    assert pymunk_force[..., 0].max() > 0.05                          # [N] (measured 0.15 and 0.18)


# --- the two engines ------------------------------------------------------------------------------------------------

# measured largest differences (lab - pymunk, 3 s) per world: plate centre [m], heading [rad], velocities nu
# [m/s, rad/s], pin forces after the first 5 steps [N], in the wrist frames [N]; each halves with pymunk's substep
MEASURED = {
    "3 robots, preset": (6.4e-6, 3.1e-5, 9.0e-5, 5.3e-5, 1.4e-4),
    "6 robots, preset": (7.3e-6, 3.8e-5, 2.0e-4, 2.6e-4, 2.7e-4),
    "3 robots, 1.5 m links": (3.7e-5, 7.6e-5, 3.4e-4, 5.1e-4, 6.7e-4),
    "6 robots, 1.5 m links": (4.8e-5, 8.8e-5, 4.3e-4, 5.7e-4, 7.3e-4),
}


@pytest.mark.parametrize("name", list(WORLDS))
def test_the_lab_engine_and_pymunk_agree_on_the_plates_path_and_the_pin_forces(name, lab_runs, pymunk_runs):
    lab, pm = lab_runs[name], pymunk_runs[name]
    centre, heading, velocity, force, wrist = (3.0 * v for v in MEASURED[name])
    assert np.allclose(lab["t"], pm["t"]) and np.abs(lab["q"][0] - pm["q"][0]).max() < 1e-12   # the same start
    gap = lab["beam"] - pm["beam"]
    travel = np.hypot(*(lab["beam"][:, :2] - lab["beam"][0, :2]).T).max()
    assert travel > 0.005                                              # [m] (measured 0.0094 to 0.044)
    assert np.hypot(gap[:, 0], gap[:, 1]).max() < centre
    assert np.abs(gap[:, 2]).max() < heading
    assert np.abs(lab["nu"] - pm["nu"]).max() < velocity
    wl, wp = lab["wrench_world"][1:], pm["wrench_world"][1:]
    assert np.abs(wp[..., :2]).max() > 0.2                             # [N] (measured 0.34 to 1.8)
    assert np.abs(wl - wp)[5:, :, :2].max() < force
    assert np.abs(wl - wp)[:5].max() < 1e-5                            # pymunk's cold start (measured 2e-6 N)
    assert np.abs(lab["wrench_wrist"][6:] - pm["wrench_wrist"][6:])[..., :2].max() < wrist
