"""The planar mobile manipulator (lab issue 12's model layer) against independent computations.

Jacobians against central differences (step 1e-6; measured largest errors 8e-11 for the arm, 3e-10 for
position rows, 1.03e-9 for angle rows, where rounding, eps |angle| / h with angles up to 10 rad, dominates;
the tests hold them to 5e-9); the closed chain against rigid motions of the whole chain; the manipulability
against |det J|, the area of a triangle and a grid search; the grasp wrenches against Newton's third law.
"""
import math
from collections import namedtuple

import numpy as np
import pytest

from mmlab.model import planar_manipulator as pm
from mmlab.params import PRESETS, beam_params, planar_preset, preset

P = planar_preset("planar-thesis")
RNG = np.random.default_rng(12)
H = 1e-6          # central-difference step [m or rad]
FD_TOL = 5e-9     # measured largest errors: 8e-11 (arm), 3e-10 (positions), 1.03e-9 (angles; rounding)
Arm = namedtuple("Arm", "arm_offset l_a l_b")   # any object with these three lengths serves as params
ROBOTS = [P, Arm(0.25, 0.3, 0.12)]              # the preset has l_a = l_b, which would hide a swap of the two


def random_q(n):
    return np.column_stack((RNG.uniform(-2, 2, n), RNG.uniform(-2, 2, n), RNG.uniform(-math.pi, math.pi, (n, 3))))


def central_difference(f, x, h=H):
    """d f / d x by central differences, one column per entry of x (x of shape (k,) or (..., k))."""
    x = np.asarray(x, dtype=float)
    columns = []
    for j in range(x.shape[-1]):
        step = np.zeros(x.shape[-1])
        step[j] = h
        columns.append((np.asarray(f(x + step)) - np.asarray(f(x - step))) / (2 * h))
    return np.stack(columns, axis=-1)


def se2(x, y, angle):
    """The homogeneous 3x3 transform of a planar frame at (x, y) turned by angle."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def chain_by_frames(q, params):
    """Arm base, joint 2 and end effector (and the end effector's direction) by composing frames, one q."""
    x, y, theta, q1, q2 = q
    base = se2(x, y, theta) @ se2(params.arm_offset, 0.0, 0.0)
    link_a = base @ se2(0.0, 0.0, q1)
    link_b = link_a @ se2(params.l_a, 0.0, 0.0) @ se2(0.0, 0.0, q2)
    tip = link_b @ se2(params.l_b, 0.0, 0.0)
    return base[:2, 2], link_b[:2, 2], tip[:2, 2], math.atan2(tip[1, 0], tip[0, 0])


def placed_pair(seed=0, robots=(P, P)):
    """A pair holding the default beam from bases in reach, elbows bent outward, with small random offsets."""
    rng = np.random.default_rng(seed)
    beam = beam_params()
    phi = rng.uniform(-math.pi, math.pi)
    q_o = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), phi])
    s = pm.grasp_points(beam.length, beam.grasp_margin)
    heading = phi - math.pi / 2          # both bases face the beam from its right side
    poses = []
    for s_k, robot in zip(s, robots):
        point = q_o[:2] + s_k * np.array([math.cos(phi), math.sin(phi)])
        back = 0.3 + robot.arm_offset + rng.uniform(-0.05, 0.05)   # arm base 0.3 m short of the grasp point
        poses.append([point[0] - back * math.cos(heading), point[1] - back * math.sin(heading),
                      heading + rng.uniform(-0.2, 0.2)])
    return pm.place_robots_on_beam(q_o, s, poses, list(robots), elbows=(-1, 1))


# --- parameters ------------------------------------------------------------------------------------------------

def test_planar_preset_is_the_thesis_robot_re_posed_with_provenance():
    spatial = preset("thesis")
    pairs = {"wheel_radius": "wheel_radius", "track_width": "track_width", "arm_offset": "arm_offset",
             "m_base": "m_base", "I_base": "I_base", "l_a": "l2", "l_b": "l3", "m_a": "m2", "m_b": "m3",
             "I_a": "I2", "I_b": "I3"}
    for planar, name in pairs.items():
        assert getattr(P, planar) == getattr(spatial, name), planar
        assert P.provenance[planar]["source"] == spatial.provenance[name]["source"], planar
    for field, tag in P.provenance.items():
        assert tag["source"] in ("thesis", "paper", "assumed"), field
        assert tag.get("ref" if tag["source"] != "assumed" else "why"), field
    assert "re-posed" in P.provenance["l_a"]["ref"] and "re-posed" in P.provenance["com_a"]["why"]
    assert (P.com_a, P.com_b) == (P.l_a / 2, P.l_b / 2)
    with pytest.raises(ValueError, match="unknown planar preset 'planr'; known planar presets: planar-thesis"):
        planar_preset("planr")


def test_existing_presets_are_unchanged():
    assert list(PRESETS) == ["thesis", "thesis-ugv"]
    t = preset("thesis")
    assert (t.wheel_radius, t.track_width, t.arm_offset, t.l2, t.l3, t.m_base, t.m2, t.m3) == (
        0.06, 0.3, 0.2, 0.2, 0.2, 50.0, 3.0, 2.0)


def test_beam_defaults_and_uniform_bar_inertia():
    beam = beam_params()
    assert (beam.length, beam.mass, beam.grasp_margin) == (1.0, 2.0, 0.1)
    assert beam.inertia == pytest.approx(beam.mass * beam.length ** 2 / 12, rel=1e-15)
    assert all(tag["source"] == "assumed" and tag["why"] for tag in beam.provenance.values())
    longer = beam_params(length=1.5, provenance={"length": {"source": "assumed", "why": "a test"}})
    assert longer.inertia == pytest.approx(2.0 * 1.5 ** 2 / 12) and longer.provenance["length"]["why"] == "a test"
    with pytest.raises(ValueError, match="grasp_margin"):
        beam_params(length=0.2, grasp_margin=0.1)
    with pytest.raises(ValueError, match="mass"):
        beam_params(mass=0.0)


# --- the planar arm --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("lengths", [(0.2, 0.2), (0.3, 0.12)])
def test_arm_jacobian_matches_central_differences(lengths):
    q_arm = RNG.uniform(-math.pi, math.pi, (300, 2))
    fd = central_difference(lambda x: pm.planar_arm_position(x, *lengths), q_arm)
    error = np.abs(pm.planar_arm_jacobian(q_arm, *lengths) - fd).max()
    assert error < FD_TOL, error


@pytest.mark.parametrize("lengths", [(0.2, 0.2), (0.3, 0.12)])
def test_manipulability_is_abs_det_and_the_parallelogram_area(lengths):
    l_a, l_b = lengths
    q_arm = RNG.uniform(-math.pi, math.pi, (300, 2))
    w = pm.planar_manipulability(q_arm, l_a, l_b)
    jac = pm.planar_arm_jacobian(q_arm, l_a, l_b)
    np.testing.assert_allclose(w, np.abs(np.linalg.det(jac)), rtol=0, atol=1e-15)
    # the parallelogram J's columns span, |J1 x J2| (written out), and twice the triangle (arm base, joint 2,
    # tip) by the shoelace formula on the joints' positions
    area = np.abs(jac[..., 0, 0] * jac[..., 1, 1] - jac[..., 1, 0] * jac[..., 0, 1])
    np.testing.assert_allclose(w, area, rtol=0, atol=1e-15)
    elbow = l_a * np.column_stack((np.cos(q_arm[:, 0]), np.sin(q_arm[:, 0])))
    tip = pm.planar_arm_position(q_arm, l_a, l_b)
    twice_triangle = np.abs(elbow[:, 0] * tip[:, 1] - tip[:, 0] * elbow[:, 1])
    np.testing.assert_allclose(w, twice_triangle, rtol=0, atol=1e-15)


@pytest.mark.parametrize("lengths", [(0.2, 0.2), (0.3, 0.12)])
def test_manipulability_max_at_right_angles_by_grid_search(lengths):
    q1, q2 = np.meshgrid(np.linspace(-math.pi, math.pi, 37), np.linspace(-math.pi, math.pi, 3601))
    grid = np.stack((q1, q2), axis=-1)
    w = np.abs(np.linalg.det(pm.planar_arm_jacobian(grid, *lengths)))     # |det J|, not the closed form
    peak = pm.planar_manipulability_max(*lengths)
    assert w.max() == pytest.approx(peak.w, rel=1e-12) and peak.w == pytest.approx(lengths[0] * lengths[1])
    best = np.unique(np.round(np.abs(q2[w >= w.max() * (1 - 1e-12)]), 9))
    assert best == pytest.approx([peak.q2], abs=1e-9) and peak.q2 == pytest.approx(math.pi / 2)


def test_singularities_named_and_degenerate():
    l_a, l_b = 0.3, 0.12
    for q2, name in ((0.0, "stretched"), (2 * math.pi, "stretched"), (math.pi, "folded"), (-math.pi, "folded"),
                     (3 * math.pi, "folded"), (1e-3, None), (math.pi - 1e-3, None), (1.0, None)):
        q_arm = [0.7, q2]
        assert pm.planar_singularity(q_arm) == name, q2
        if name:   # the end effector cannot move along the line from the arm base to it, and w = 0
            tip = pm.planar_arm_position(q_arm, l_a, l_b)
            radial = tip / np.linalg.norm(tip)
            assert np.abs(radial @ pm.planar_arm_jacobian(q_arm, l_a, l_b)).max() < 1e-15
            assert float(pm.planar_manipulability(q_arm, l_a, l_b)) < 1e-15
            assert np.linalg.norm(tip) == pytest.approx(l_a + l_b if name == "stretched" else l_a - l_b)


@pytest.mark.parametrize("elbow", [1, -1])
def test_inverse_kinematics_reaches_the_point(elbow):
    l_a, l_b = 0.3, 0.12
    radius = RNG.uniform(l_a - l_b, l_a + l_b, 200)
    angle = RNG.uniform(-math.pi, math.pi, 200)
    for r, a in zip(radius, angle):
        point = [r * math.cos(a), r * math.sin(a)]
        q_arm = pm.planar_arm_inverse(point, l_a, l_b, elbow)
        np.testing.assert_allclose(pm.planar_arm_position(q_arm, l_a, l_b), point, atol=1e-14)
        assert np.sign(q_arm[1]) == elbow


def test_out_of_reach_is_named():
    with pytest.raises(ValueError, match=r"0\.5 m from the arm base, farther than l_a \+ l_b = 0\.42 m"):
        pm.planar_arm_inverse([0.3, 0.4], 0.3, 0.12)
    with pytest.raises(ValueError, match=r"0\.1 m from the arm base, nearer than \|l_a - l_b\| = 0\.18 m"):
        pm.planar_arm_inverse([0.0, 0.1], 0.3, 0.12)
    with pytest.raises(ValueError, match="elbow: must be"):
        pm.planar_arm_inverse([0.0, 0.3], 0.3, 0.12, elbow=0)
    q_o, s = [0.0, 0.5, 0.0], (-0.4, 0.4)
    far = [[-0.4, 0.0, math.pi / 2], [0.4, -0.2, math.pi / 2]]      # robot 2's arm base 0.5 m from its grasp
    with pytest.raises(ValueError, match=r"robot 2 \(grasp at s = 0\.4 m\): out of reach: the grasp point is 0\.5 m "
                                         r"from the arm base, farther than l_a \+ l_b = 0\.4 m"):
        pm.place_robots_on_beam(q_o, s, far, P)
    near = [[-0.4, 0.2, math.pi / 2], [0.4, 0.0, math.pi / 2]]      # robot 1's arm base 0.1 m from its grasp
    with pytest.raises(ValueError, match=r"robot 1 .*0\.1 m from the arm base, nearer than \|l_a - l_b\| = 0\.18 m"):
        pm.place_robots_on_beam(q_o, s, near, Arm(0.2, 0.3, 0.12))


# --- the whole robot in the world ------------------------------------------------------------------------------

@pytest.mark.parametrize("robot", ROBOTS)
def test_ee_pose_and_arm_points_by_composed_frames(robot):
    q = random_q(50)
    poses, points = pm.ee_pose(q, robot), pm.arm_points(q, robot)
    for k in range(len(q)):
        base, elbow, tip, direction = chain_by_frames(q[k], robot)
        np.testing.assert_allclose(points[k], [base, elbow, tip], atol=1e-15)
        np.testing.assert_allclose(poses[k, :2], tip, atol=1e-15)
        assert float(pm.wrap_angle(poses[k, 2] - direction)) == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("robot", ROBOTS)
def test_ee_pose_jacobian_matches_central_differences(robot):
    q = random_q(300)
    fd = central_difference(lambda x: pm.ee_pose(x, robot), q)
    error = np.abs(pm.ee_pose_jacobian(q, robot) - fd).max()
    assert error < FD_TOL, error


@pytest.mark.parametrize("robot", ROBOTS)
def test_nullspace_satisfies_the_no_slip_constraint_and_gives_the_task_jacobian(robot):
    q = random_q(300)
    a, s = pm.constraint_matrix(q), pm.nullspace(q)
    assert np.abs(a @ s).max() < 1e-15
    assert (np.linalg.matrix_rank(s) == 4).all()
    np.testing.assert_allclose(np.linalg.norm(a, axis=-1), 1.0, atol=1e-15)
    # J_e S column j: the end effector's rate along S's column j, by central differences on p_e
    task = pm.task_jacobian(q, robot)
    for j in range(4):
        along = s[..., j]
        fd = (pm.ee_pose(q + H * along, robot) - pm.ee_pose(q - H * along, robot)) / (2 * H)
        error = np.abs(task[..., j] - fd).max()
        assert error < FD_TOL, (j, error)


def test_the_base_alone_moves_the_arm_base_in_any_direction():
    q = random_q(100)
    directions = RNG.uniform(-math.pi, math.pi, 100)
    velocity = 0.1 * np.column_stack((np.cos(directions), np.sin(directions)))
    nu_base = pm.base_velocity_for_arm_base(q, velocity, P)
    # the arm base's rate when the base drives at nu_base (qdot = S nu, arms still), by central differences
    qdot = (pm.nullspace(q)[..., :2] @ nu_base[..., np.newaxis])[..., 0]
    fd = (pm.arm_base_position(q + H * qdot, P) - pm.arm_base_position(q - H * qdot, P)) / (2 * H)
    np.testing.assert_allclose(fd, velocity, atol=1e-10)
    np.testing.assert_allclose(np.linalg.det(pm.arm_base_jacobian(q, P)), P.arm_offset, atol=1e-15)
    with pytest.raises(ValueError, match="arm_offset"):
        pm.base_velocity_for_arm_base(q[0], [0.0, 0.1], Arm(0.0, 0.2, 0.2))


# --- the grasp and the closed chain ----------------------------------------------------------------------------

def test_wrap_angle_interval():
    angles = np.array([-3 * math.pi, -math.pi, -1e-17, 0.0, math.pi, 3 * math.pi, 7.0, -7.0])
    wrapped = pm.wrap_angle(angles)
    assert ((wrapped > -math.pi) & (wrapped <= math.pi)).all()
    np.testing.assert_allclose(np.cos(wrapped), np.cos(angles), atol=1e-15)
    np.testing.assert_allclose(np.sin(wrapped), np.sin(angles), atol=1e-15)
    assert float(pm.wrap_angle(-math.pi)) == math.pi


def test_placing_zeroes_the_residual():
    for seed in range(20):
        placed = placed_pair(seed)
        residual = pm.closed_chain_residual(placed.coordinates, placed.grasps, P)
        assert np.abs(residual).max() < 1e-14, (seed, residual)
    beam = [0.3, -0.2, 0.8]
    for angle, heading, q2 in ((math.pi / 2, 0.4, 1.0), (-2.5, -1.0, -0.6), (math.pi, 3.0, 2.0)):
        grasp = pm.Grasp(0.35, angle)
        q = pm.robot_for_grasp_pose(pm.beam_grasp_pose(beam, grasp.s, grasp.angle), heading, q2, P)
        assert np.abs(pm.grasp_residual(q, beam, grasp, P)).max() < 1e-15
        assert (q[2], q[4]) == (heading, q2)


def test_grasp_residual_angle_is_wrapped():
    placed = placed_pair(5)
    turned = placed.coordinates.copy()
    turned[3] += 2 * math.pi          # robot 1's joint 1 a full turn on, robot 2's joint 2 two turns back: same grasp
    turned[9] -= 4 * math.pi
    assert np.abs(pm.closed_chain_residual(turned, placed.grasps, P)).max() < 1e-14
    q, q_o = random_q(300) * [1, 1, 3, 3, 3], RNG.uniform(-10, 10, (300, 3))
    angle = pm.grasp_residual(q, q_o, pm.Grasp(0.2, 2.0), P)[:, 2]
    unwrapped = q[:, 2] + q[:, 3] + q[:, 4] - q_o[:, 2] - 2.0
    assert ((angle > -math.pi) & (angle <= math.pi)).all()
    np.testing.assert_allclose(np.exp(1j * angle), np.exp(1j * unwrapped), atol=1e-13)


@pytest.mark.parametrize("robot", ROBOTS)
def test_grasp_jacobians_match_central_differences(robot):
    q, q_o = random_q(300), RNG.uniform(-math.pi, math.pi, (300, 3))
    grasp = pm.Grasp(-0.37, 1.1)
    residual = pm.grasp_residual(q, q_o, grasp, robot)
    keep = np.abs(residual[:, 2]) < math.pi - 1e-3          # away from the wrap's cut
    q, q_o = q[keep], q_o[keep]
    j_q, j_o = pm.grasp_jacobians(q, q_o, grasp, robot)
    error_q = np.abs(j_q - central_difference(lambda x: pm.grasp_residual(x, q_o, grasp, robot), q)).max()
    error_o = np.abs(j_o - central_difference(lambda x: pm.grasp_residual(q, x, grasp, robot), q_o)).max()
    assert error_q < FD_TOL and error_o < FD_TOL, (error_q, error_o)


@pytest.mark.parametrize("robots", [(P, P), tuple(ROBOTS)])
def test_closed_chain_jacobian_matches_central_differences(robots):
    for seed in range(10):
        placed = placed_pair(seed, robots)
        assert np.abs(pm.closed_chain_residual(placed.coordinates, placed.grasps, list(robots))).max() < 1e-14
        z = placed.coordinates + np.random.default_rng(seed).normal(0.0, 0.3, 13)   # off the constraint, too
        jac = pm.closed_chain_jacobian(z, placed.grasps, list(robots))
        assert jac.shape == (6, 13)
        fd = central_difference(lambda x: pm.closed_chain_residual(x, placed.grasps, list(robots)), z)
        error = np.abs(jac - fd).max()
        assert error < FD_TOL, (seed, error)
        assert not jac[:3, 5:10].any() and not jac[3:, :5].any()    # robots touch only through the beam


def rigid_motion_rate(z, n, centre, rate, velocity):
    """The rate of z when the whole chain turns at ``rate`` about ``centre`` and translates at ``velocity``:
    every planar pose (x, y, angle) moves as a point of one rigid body; the joint angles stay."""
    zdot = np.zeros_like(z)
    for start in [5 * k for k in range(n)] + [5 * n]:
        x, y = z[start], z[start + 1]
        zdot[start:start + 3] = [velocity[0] - rate * (y - centre[1]), velocity[1] + rate * (x - centre[0]), rate]
    return zdot


def rigid_motion(z, n, centre, angle, shift):
    """The chain's coordinates after turning it by ``angle`` about ``centre`` and then shifting it by ``shift``."""
    moved = np.array(z, dtype=float)
    c, s = math.cos(angle), math.sin(angle)
    for start in [5 * k for k in range(n)] + [5 * n]:
        dx, dy = z[start] - centre[0], z[start + 1] - centre[1]
        moved[start:start + 3] = [centre[0] + c * dx - s * dy + shift[0], centre[1] + s * dx + c * dy + shift[1],
                                  z[start + 2] + angle]
    return moved


def test_rigid_motions_of_the_closed_chain_keep_the_grasps():
    for seed in range(10):
        placed = placed_pair(seed)
        z, grasps = placed.coordinates, placed.grasps
        rng = np.random.default_rng(100 + seed)
        centre, rate, velocity = rng.uniform(-1, 1, 2), rng.uniform(-1, 1), rng.uniform(-1, 1, 2)
        zdot = rigid_motion_rate(z, 2, centre, rate, velocity)
        # first order: the constraint Jacobian annihilates the rigid motion
        assert np.abs(pm.closed_chain_jacobian(z, grasps, P) @ zdot).max() < 1e-14
        # second order: stepping along it leaves a residual that shrinks as the step squared
        small = [np.abs(pm.closed_chain_residual(z + eps * zdot, grasps, P)).max() for eps in (1e-2, 1e-3)]
        assert small[1] < 2e-6 and small[0] / small[1] > 50, small
        # the finite rigid motion keeps the residual at zero
        moved = rigid_motion(z, 2, centre, rng.uniform(-math.pi, math.pi), rng.uniform(-2, 2, 2))
        assert np.abs(pm.closed_chain_residual(moved, grasps, P)).max() < 1e-14
        # and a motion that leaves a robot behind is seen: the beam and robot 2 move, robot 1 does not
        partial = zdot.copy()
        partial[:5] = 0.0
        assert np.abs(pm.closed_chain_jacobian(z, grasps, P) @ partial).max() > 1e-3 * np.abs(zdot).max()


def test_the_multipliers_are_the_wrenches_on_the_end_effectors():
    """C^T lambda: robot k gets J_e^T lambda_k (the generalized force of a wrench at its end effector, by virtual
    work), the beam the opposite wrenches at the grasp points, summed about its centre (Newton's third law)."""
    placed = placed_pair(3)
    z, grasps = placed.coordinates, placed.grasps
    wrenches = RNG.normal(0.0, 5.0, (2, 3))
    force = pm.closed_chain_jacobian(z, grasps, P).T @ wrenches.reshape(6)
    q_o = z[10:]
    on_beam = np.zeros(3)
    for k in range(2):
        q = z[5 * k:5 * k + 5]
        # virtual work of the wrench through a small motion of each coordinate (central differences on p_e)
        fd = central_difference(lambda x: pm.ee_pose(x, P), q)
        np.testing.assert_allclose(force[5 * k:5 * k + 5], fd.T @ wrenches[k], atol=1e-8)
        arm = grasps[k].s * np.array([math.cos(q_o[2]), math.sin(q_o[2])])       # beam centre to grasp point
        f, m = -wrenches[k, :2], -wrenches[k, 2]
        on_beam += [f[0], f[1], m + arm[0] * f[1] - arm[1] * f[0]]
    np.testing.assert_allclose(force[10:], on_beam, atol=1e-12)
    # a squeeze along the beam's axis (equal and opposite, in line) leaves the beam in equilibrium
    axis = np.array([math.cos(q_o[2]), math.sin(q_o[2])])
    squeeze = np.concatenate((5.0 * axis, [0.0], -5.0 * axis, [0.0]))
    assert np.abs((pm.closed_chain_jacobian(z, grasps, P).T @ squeeze)[10:]).max() < 1e-12


def test_wrench_in_wrist_frame_rotates_the_force_only():
    wrench = RNG.normal(0.0, 3.0, (200, 3))
    phi = RNG.uniform(-4, 4, 200)
    local = pm.wrench_in_wrist_frame(wrench, phi)
    along = np.column_stack((np.cos(phi), np.sin(phi)))          # the wrist's x axis: link b's direction
    left = np.column_stack((-np.sin(phi), np.cos(phi)))
    np.testing.assert_allclose(local[:, 0], np.sum(wrench[:, :2] * along, axis=1), atol=1e-14)
    np.testing.assert_allclose(local[:, 1], np.sum(wrench[:, :2] * left, axis=1), atol=1e-14)
    np.testing.assert_array_equal(local[:, 2], wrench[:, 2])
    # and back: the wrist axes times the local components give the world force
    np.testing.assert_allclose(local[:, :1] * along + local[:, 1:2] * left, wrench[:, :2], atol=1e-14)
    np.testing.assert_allclose(pm.wrench_in_wrist_frame([1.0, 2.0, 3.0], 0.0), [1.0, 2.0, 3.0], atol=0)
