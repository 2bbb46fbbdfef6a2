"""The fast twins in :mod:`mmlab.sim._kernel` equal the formulas they copy, to 1e-12, over random
states, for every preset: the closed-loop runs use the twins, the MuJoCo tests check the NumPy
model, so this is what ties the runs to the checked model."""
import numpy as np
import pytest

from mmlab import dynamics, kinematics
from mmlab.model import planar_dynamics as dyn
from mmlab.control.backstepping import (kanayama_command_rate_unchecked, kanayama_command_unchecked,
                                        tracking_error_unchecked)
from mmlab.params import PRESETS
from mmlab.sim import _kernel
from mmlab.sim.integrate import rk4_step
from mmlab.sim.mm_tracking import ACTUATORS, _plant_rate

TOLERANCE = dict(rtol=1e-12, atol=1e-12)
SAMPLES = 40


def _states(seed, count=SAMPLES):
    """Random configurations (the arm anywhere in its range), velocities and torques."""
    rng = np.random.RandomState(seed)
    q = np.column_stack([rng.uniform(-2, 2, count), rng.uniform(-2, 2, count), rng.uniform(-np.pi, np.pi, count),
                         rng.uniform(-np.pi, np.pi, count), rng.uniform(-1.5, 1.5, count), rng.uniform(-2.5, 2.5, count)])
    nu = rng.uniform(-1.0, 1.0, (count, 5))
    tau = rng.uniform(-20.0, 20.0, (count, 5))
    return q, nu, tau


def _disturbances(seed, count=SAMPLES):
    """Random times, and per actuator amplitudes and phases, with one angular frequency per sample."""
    rng = np.random.RandomState(100 + seed)
    return (rng.uniform(0.0, 30.0, count), rng.uniform(0.0, 5.0, (count, 5)), rng.uniform(-np.pi, np.pi, (count, 5)),
            rng.uniform(0.0, 10.0, count))


def _with_friction(params):
    """The preset, and the preset with friction on every actuator (the kernels branch on it)."""
    return [params, params.replace(track_viscous=0.8, track_coulomb=1.5, joint_viscous=0.3, joint_coulomb=0.2)]


PRESET_NAMES = sorted(PRESETS)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_reduced_and_forward_floats_are_the_reduced_model(name):
    for params in _with_friction(PRESETS[name]):
        q, nu, tau = _states(1)
        mbar, hbar, _ = dynamics.reduced(q, nu, params)
        nu_dot = dynamics.forward(q, nu, tau, params)
        for k in range(SAMPLES):
            fast_m, fast_h = _kernel.reduced_floats(q[k], nu[k], params)
            np.testing.assert_allclose(fast_m, mbar[k], **TOLERANCE)
            np.testing.assert_allclose(fast_h, hbar[k], **TOLERANCE)
            np.testing.assert_allclose(_kernel.forward_floats(q[k], nu[k], tau[k], params), nu_dot[k], **TOLERANCE)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_the_actuator_twins_are_the_input_matrix_and_friction(name):
    for params in _with_friction(PRESETS[name]):
        _, nu, tau = _states(2)
        ebar = dynamics.reduced_input_matrix(params)
        friction = dynamics.actuator_friction(dynamics.actuator_rates(nu, params), params) @ ebar.T
        for k in range(SAMPLES):
            force = _kernel.reduced_generalized_force(tau[k], params)
            np.testing.assert_allclose(force, ebar @ tau[k], **TOLERANCE)
            np.testing.assert_allclose(_kernel.reduced_actuator_torques(force, params), tau[k], **TOLERANCE)
            np.testing.assert_allclose(_kernel.reduced_friction(nu[k], params), friction[k], **TOLERANCE)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_the_locked_base_is_the_reduced_model_with_the_arm_held(name):
    times, disturbances, phases_all, frequencies = _disturbances(3)
    for params in _with_friction(PRESETS[name]):
        q, nu, tau = _states(3)
        ebar = dynamics.reduced_input_matrix(params)
        for k in range(SAMPLES):
            arm = tuple(q[k, 3:])
            model = _kernel.locked_base(params, arm)
            state = np.concatenate(([0.0, 0.0, q[k, 2]], arm))
            velocity = np.array([nu[k, 0], nu[k, 1], 0.0, 0.0, 0.0])
            mbar, hbar, _ = dynamics.reduced(state, velocity, params)
            drive = np.array([tau[k, 0], tau[k, 1], 0.0, 0.0, 0.0])
            friction = dynamics.actuator_friction(dynamics.actuator_rates(velocity, params), params) @ ebar.T
            rhs = (ebar @ drive - hbar - friction)[:2]
            expected = np.linalg.solve(mbar[:2, :2], rhs)
            np.testing.assert_allclose(model.mass_matrix, mbar[:2, :2], **TOLERANCE)
            np.testing.assert_allclose(_kernel.base_bias(model, nu[k, 0], nu[k, 1]), hbar[:2], **TOLERANCE)
            np.testing.assert_allclose(_kernel.base_friction(model, nu[k, 0], nu[k, 1]), friction[:2], **TOLERANCE)
            np.testing.assert_allclose(_kernel.base_acceleration(model, nu[k, 0], nu[k, 1], tau[k, 0], tau[k, 1]),
                                       expected, **TOLERANCE)
            rate = _kernel.closed_form_rate(model)(0.0, [0.0, 0.0, q[k, 2], nu[k, 0], nu[k, 1]], tau[k, :2])
            np.testing.assert_allclose(rate[3:], expected, **TOLERANCE)
            np.testing.assert_allclose(rate[:3], [nu[k, 0] * np.cos(q[k, 2]), nu[k, 0] * np.sin(q[k, 2]), nu[k, 1]],
                                       **TOLERANCE)
            # with each sprocket's own sinusoid: the disturbance is added to the drive (eq. 5.53's tau + tau_d)
            t, amplitudes, phases, frequency = times[k], disturbances[k, :2], phases_all[k, :2], frequencies[k]
            tau_d = np.concatenate((dynamics.sinusoidal_torques(t, amplitudes, phases, frequency), [0.0, 0.0, 0.0]))
            disturbed = np.linalg.solve(mbar[:2, :2], (ebar @ (drive + tau_d) - hbar - friction)[:2])
            rate = _kernel.closed_form_rate(model, tuple(amplitudes), tuple(phases), frequency)(
                t, [0.0, 0.0, q[k, 2], nu[k, 0], nu[k, 1]], tau[k, :2])
            np.testing.assert_allclose(rate[3:], disturbed, **TOLERANCE)
            np.testing.assert_allclose(_kernel.sprocket_rates(model, nu[k, 0], nu[k, 1]),
                                       dynamics.actuator_rates(velocity, params)[:2], **TOLERANCE)
            force = _kernel.base_generalized_force(model, tau[k, 0], tau[k, 1])
            np.testing.assert_allclose(force, (ebar @ drive)[:2], **TOLERANCE)
            np.testing.assert_allclose(_kernel.sprocket_torques(model, force[0], force[1]), tau[k, :2], **TOLERANCE)


def test_sinusoid_floats_are_the_sinusoidal_torques():
    times, amplitudes, phases, frequencies = _disturbances(6)
    for k in range(SAMPLES):
        torques = _kernel.sinusoid_floats(amplitudes[k], phases[k], frequencies[k])
        wanted = dynamics.sinusoidal_torques(times[k], amplitudes[k], phases[k], frequencies[k])
        np.testing.assert_allclose(torques(times[k]), wanted, **TOLERANCE)
    assert _kernel.sinusoid_floats((0.0, 0.0), (1.0, 2.0), 3.0) is None  # no amplitude: no disturbance to add
    # one frequency for all: equal phases on the sprockets push the base, opposite phases only turn it
    push = dynamics.generalized_force(dynamics.sinusoidal_torques(0.7, [0.5] * 5, [0.4] * 5, 2.0), PRESETS["thesis"])
    turn = dynamics.generalized_force(dynamics.sinusoidal_torques(0.7, [0.5] * 5, [0.4, 0.4 + np.pi, 0.0, 0.0, 0.0],
                                                                  2.0), PRESETS["thesis"])
    assert push[1] == pytest.approx(0.0, abs=1e-12) and turn[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_the_mm_plant_rate_is_the_reduced_model_with_its_disturbance(name):
    # the mm_tracking runs' plant: the kernel's forward_floats with each actuator's own sinusoid added
    times, amplitudes, phases, frequencies = _disturbances(7)
    for params in _with_friction(PRESETS[name]):
        q, nu, tau = _states(7)
        for k in range(SAMPLES):
            section = {"angular_frequency": frequencies[k], "amplitude": dict(zip(ACTUATORS, amplitudes[k])),
                       "phase": dict(zip(ACTUATORS, phases[k]))}
            state = np.concatenate((q[k], nu[k]))
            tau_d = dynamics.sinusoidal_torques(times[k], amplitudes[k], phases[k], frequencies[k])
            rate = _plant_rate(params, section)(times[k], list(state) + [0.0], list(tau[k]))
            np.testing.assert_allclose(rate[:11], dynamics.state_rate(state, tau[k], params, disturbance=tau_d),
                                       **TOLERANCE)
            assert rate[11] == nu[k, 0]  # the distance driven
            quiet = _plant_rate(params, dict(section, amplitude=dict.fromkeys(ACTUATORS, 0.0)))
            np.testing.assert_allclose(quiet(times[k], list(state) + [0.0], list(tau[k]))[:11],
                                       dynamics.state_rate(state, tau[k], params), **TOLERANCE)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_task_kinematics_and_manipulability_floats_are_the_kinematics(name):
    params = PRESETS[name]
    q, _, _ = _states(4)
    ee, jac = kinematics.ee_position(q, params), kinematics.task_jacobian(q, params)
    w = kinematics.manipulability(q[:, 3:], params)
    step = 1e-6
    for k in range(SAMPLES):
        fast_ee, fast_jac = _kernel.task_kinematics_floats(q[k], params)
        np.testing.assert_allclose(fast_ee, ee[k], **TOLERANCE)
        np.testing.assert_allclose(fast_jac, jac[k], **TOLERANCE)
        fast_w, gradient = _kernel.manipulability_and_gradient(q[k, 4], q[k, 5], params)
        assert fast_w == pytest.approx(float(w[k]), rel=1e-12, abs=1e-12)
        for index in (4, 5):  # the gradient against central differences of the NumPy manipulability
            ahead, behind = q[k].copy(), q[k].copy()
            ahead[index] += step
            behind[index] -= step
            numeric = (kinematics.manipulability(ahead[3:], params) - kinematics.manipulability(behind[3:], params)) / (
                2 * step)
            assert gradient[index - 4] == pytest.approx(float(numeric), rel=1e-6, abs=1e-9)


def test_backstepping_floats_are_kanayamas_law():
    rng = np.random.RandomState(5)
    for _ in range(SAMPLES):
        pose, reference = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
        velocity, reference_velocity = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
        reference_acceleration, gains = rng.uniform(-1, 1, 2), rng.uniform(0.5, 5.0, 3)
        error, command, command_rate = _kernel.backstepping_floats(pose, velocity, reference, reference_velocity,
                                                                   reference_acceleration, gains)
        want_error = tracking_error_unchecked(pose, reference)
        np.testing.assert_allclose(error, want_error, **TOLERANCE)
        np.testing.assert_allclose(command, kanayama_command_unchecked(want_error, reference_velocity, gains),
                                   **TOLERANCE)
        np.testing.assert_allclose(command_rate, kanayama_command_rate_unchecked(
            want_error, velocity, reference_velocity, reference_acceleration, gains), **TOLERANCE)


def test_rk4_step_floats_is_rk4_step():
    def rate(t, x, control):
        return [x[1], -control * x[0] + np.sin(t)]

    state = [0.3, -0.2]
    fast = _kernel.rk4_step_floats(rate, 0.1, state, 0.05, 2.0)
    slow = rk4_step(lambda t, x: np.array(rate(t, x, 2.0)), 0.1, np.array(state), 0.05)
    np.testing.assert_allclose(fast, slow, **TOLERANCE)


# --- the closed chain of planar robots and a beam (lab issue 12's lab engine) -----------------------------------

CHAIN_TOLERANCE = 1e-10  # relative to each compared vector's largest entry: the twin reorders the KKT solve
RUN_TOLERANCE = 1e-9     # a 2 s run of both paths


def _chain_models():
    """The default world's mass model, and one whose lengths and masses all differ (d = l_a = l_b in the default
    would hide a length used in the wrong place)."""
    from mmlab.sim.pymunk_world import default_config

    default = default_config()
    distinct = dict(default, arm_offset=0.17, l_a=0.23, l_b=0.19, m_base=31.0, I_base=1.3, m_waist=1.7,
                    I_waist=0.011, m_a=2.3, m_b=1.1)
    return [(dyn.mass_model(cfg), dyn.beam_mass(cfg)) for cfg in (default, dict(distinct, beam_mass=3.5))]


def _chain_states(n, model, seed, count=12):
    """Random closed chains of n robots that hold their grasps (planar_manipulator.place_robots_on_beam: each arm
    base at a random distance and direction from its grasp point, a random heading and elbow), then the same
    coordinates nudged off the grasps (so Baumgarte's position term and the angle's wrap enter), with random
    velocities and torques."""
    from mmlab.model import planar_manipulator as planar

    rng = np.random.RandomState(seed)
    out = []
    reach = model.l_a + model.l_b
    for _ in range(count):
        q_o = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi)])
        s = np.sort(rng.uniform(-0.5, 0.5, n))
        poses = []
        for s_k in s:
            point = q_o[:2] + s_k * np.array([np.cos(q_o[2]), np.sin(q_o[2])])
            r, alpha, theta = rng.uniform(0.3, 0.9) * reach, rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)
            arm_base = point - r * np.array([np.cos(alpha), np.sin(alpha)])
            poses.append([arm_base[0] - model.arm_offset * np.cos(theta),
                          arm_base[1] - model.arm_offset * np.sin(theta), theta])
        placed = planar.place_robots_on_beam(q_o, s, poses, model, elbows=rng.choice([-1, 1], n))
        assert np.abs(planar.closed_chain_residual(placed.coordinates, placed.grasps, model)).max() < 1e-12
        w = rng.uniform(-1.0, 1.0, 4 * n + 3)
        tau = rng.uniform(-3.0, 3.0, (n, 4))
        out.append((placed.coordinates, w, tau, placed.grasps))
        out.append((placed.coordinates + rng.uniform(-1e-3, 1e-3, 5 * n + 3), w, tau, placed.grasps))
    return out


def _close(fast, reference, tolerance=CHAIN_TOLERANCE):
    reference = np.asarray(reference, dtype=float).ravel()
    np.testing.assert_allclose(np.asarray(fast, dtype=float), reference, rtol=tolerance,
                               atol=tolerance * max(1.0, np.abs(reference).max()))


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_chain_twin_is_chain_accelerations(n):
    from mmlab.model import planar_manipulator as planar

    for index, (model, beam) in enumerate(_chain_models()):
        for gains in (dyn.DEFAULT_GAINS, dyn.BaumgarteGains(3.0, 0.7)):
            for z, w, tau, grasps in _chain_states(n, model, seed=10 * n + index):
                c = _kernel.chain_constants(model, beam, grasps, gains)
                ref = dyn.chain_accelerations(z, w, tau, grasps, model, beam, gains)
                s = z.tolist() + w.tolist()
                sdot, wrenches, residual, velocity = _kernel.chain_derivatives_floats(s, tau.ravel().tolist(), c)
                _close(sdot[:5 * n + 3], dyn.chain_rate(z, w, n))
                _close(sdot[5 * n + 3:], ref.w_dot)
                _close(wrenches, ref.wrenches)
                _close(residual, ref.residual)
                _close(velocity, ref.constraint_velocity)
                _close(_kernel.chain_residual_floats(s, c), planar.closed_chain_residual(z, grasps, model))
                _close([_kernel.chain_energy_floats(s, c)], [dyn.chain_energy(z, w, n, model, beam)])
                phi_e = z[:5 * n].reshape(n, 5)[:, 2:].sum(axis=1)
                _close(_kernel.wrist_wrenches_floats(wrenches, phi_e.tolist()),
                       planar.wrench_in_wrist_frame(ref.wrenches, phi_e))


def _chain_config(n):
    """The default world, or with a third robot holding the beam's middle from the front (n = 3)."""
    from mmlab.sim.pymunk_world import default_config

    config = default_config()
    if n == 3:
        config["robots"].append({"s": 0.05, "grasp_angle": -np.pi / 2, "theta": -np.pi / 2, "q1": 0.3})
    return config


@pytest.mark.parametrize("n, duration", [(2, 2.0), (3, 0.5)])
def test_the_lab_engines_fast_path_runs_as_its_reference(n, duration):
    from mmlab.sim.pair_lab_engine import LabPairWorld

    config = _chain_config(n)
    rng = np.random.RandomState(20 + n)
    start = rng.uniform(-0.3, 0.3, 4 * n + 3)
    steps = int(round(duration / config["dt"]))
    torques = rng.uniform(-0.6, 0.6, (n, 4)) * np.sign(np.sin(np.arange(steps) * 0.02))[:, None, None]
    runs = []
    for fast in (True, False):
        world = LabPairWorld(config, fast=fast)
        world.set_velocity(start)
        runs.append(world.run(torques, duration))
    fast_run, reference = runs
    assert sorted(fast_run) == sorted(reference)
    for key in reference:
        assert fast_run[key].shape == reference[key].shape, key
        np.testing.assert_allclose(fast_run[key][1:], reference[key][1:], rtol=RUN_TOLERANCE, atol=RUN_TOLERANCE,
                                   err_msg=key)
    assert np.isnan(fast_run["wrench_world"][0]).all()
    assert np.abs(fast_run["beam"][-1] - fast_run["beam"][0]).max() > 0.01  # the beam moved
    # step() and run() with a controller (a callable reading the state) take the same path
    worlds = [LabPairWorld(config, fast=fast) for fast in (True, False)]
    states = [world.run(lambda t, state: -0.5 * state["nu"], 0.1) for world in worlds]
    for key in states[1]:
        np.testing.assert_allclose(states[0][key][1:], states[1][key][1:], rtol=RUN_TOLERANCE, atol=RUN_TOLERANCE)
    last = [world.step(torques[0]) for world in worlds]
    assert sorted(last[0]) == sorted(last[1])
    for key in last[1]:
        np.testing.assert_allclose(last[0][key], last[1][key], rtol=RUN_TOLERANCE, atol=RUN_TOLERANCE, err_msg=key)


def test_the_fast_path_follows_replaced_gains_and_refuses_non_finite_torques():
    from mmlab.sim.pair_lab_engine import LabPairWorld

    worlds = [LabPairWorld(fast=fast) for fast in (True, False)]
    for world in worlds:
        world.set_velocity(np.full(11, 0.2))
        world.z = world.z + 1e-3  # off the grasps, so that Baumgarte's terms matter
        world.step(np.full((2, 4), 0.3))
        world.gains = dyn.BaumgarteGains(0.0, 0.0)  # Baumgarte's terms off from here on
    after = [world.step(np.full((2, 4), 0.3)) for world in worlds]
    for key in after[1]:
        np.testing.assert_allclose(after[0][key], after[1][key], rtol=RUN_TOLERANCE, atol=RUN_TOLERANCE, err_msg=key)
    with pytest.raises(ValueError, match="tau"):
        worlds[0].step(np.full((2, 4), np.nan))
    with pytest.raises(ValueError, match="tau"):
        worlds[0].run(np.full((2, 4), np.inf), 0.01)


# --- pin grasps (lab issue 13, the team wing): N robots pinned to points of one plate ----------------------------

def _pin_chain_states(n, model, seed, count=6, mixed=False):
    """Random closed chains of n robots pinned to random points of a square plate of side 1 m (planar_manipulator
    .place_robots_on_points: each arm base at a random distance and direction from its pin, a random heading and
    elbow) or, ``mixed``, every other robot's grasp rigid at its point's projection on the plate's x axis (its angle
    read off the placed end effector); then the same coordinates nudged off the grasps, random velocities and
    torques."""
    from mmlab.model import planar_manipulator as planar

    rng = np.random.RandomState(seed)
    out = []
    reach = model.l_a + model.l_b
    for _ in range(count):
        q_o = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi)])
        points = rng.uniform(-0.5, 0.5, (n, 2))
        if mixed:
            points[::2, 1] = 0.0
        poses = []
        for point in points:
            world = planar.object_point(q_o, point)
            r, alpha, theta = rng.uniform(0.3, 0.9) * reach, rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)
            arm_base = world - r * np.array([np.cos(alpha), np.sin(alpha)])
            poses.append([arm_base[0] - model.arm_offset * np.cos(theta),
                          arm_base[1] - model.arm_offset * np.sin(theta), theta])
        placed = planar.place_robots_on_points(q_o, points, poses, model, elbows=rng.choice([-1, 1], n))
        grasps = list(placed.grasps)
        if mixed:
            robots, _ = planar.split_chain_coordinates(placed.coordinates, n)
            for k in range(0, n, 2):
                angle = float(planar.wrap_angle(planar.ee_pose(robots[k], model)[2] - q_o[2]))
                grasps[k] = planar.Grasp(float(points[k, 0]), angle)
        assert np.abs(planar.closed_chain_residual(placed.coordinates, grasps, model)).max() < 1e-12
        w = rng.uniform(-1.0, 1.0, 4 * n + 3)
        tau = rng.uniform(-3.0, 3.0, (n, 4))
        out.append((placed.coordinates, w, tau, grasps))
        out.append((placed.coordinates + rng.uniform(-1e-3, 1e-3, 5 * n + 3), w, tau, grasps))
    return out


def _pin_models():
    """_chain_models() with the links' yaw inertias set apart from the rods' m l^2 / 12 (so a twin that still
    assumed a uniform rod would be seen), and paper 2's links (3 kg, 1.5 m, 1 kg m^2)."""
    from team_worlds import paper_robot_config

    default, distinct = _chain_models()
    models = [default, (distinct[0]._replace(I_a=0.07, I_b=0.03), distinct[1])]
    paper = paper_robot_config()
    return models + [(dyn.mass_model(paper), dyn.beam_mass(dict(paper, beam_length=2.0, beam_width=2.0)))]


@pytest.mark.parametrize("n, mixed", [(3, False), (6, False), (3, True), (4, True)])
def test_the_chain_twin_holds_pin_grasps(n, mixed):
    """Pin grasps (2 rows each, a force and no moment) in the float twin equal chain_accelerations (its rows laid
    out 3 per robot, a pin's angle entries 0), alone and mixed with rigid grasps (measured: 2.7e-13 of the largest
    entry at most, for accelerations and multipliers)."""
    from mmlab.model import planar_manipulator as planar

    for index, (model, beam) in enumerate(_pin_models()):
        for gains in (dyn.DEFAULT_GAINS, dyn.BaumgarteGains(3.0, 0.7)):
            for z, w, tau, grasps in _pin_chain_states(n, model, seed=100 + 10 * n + index, mixed=mixed):
                c = _kernel.chain_constants(model, beam, grasps, gains)
                ref = dyn.chain_accelerations(z, w, tau, grasps, model, beam, gains)
                s = z.tolist() + w.tolist()
                sdot, wrenches, residual, velocity = _kernel.chain_derivatives_floats(s, tau.ravel().tolist(), c)
                _close(sdot[:5 * n + 3], dyn.chain_rate(z, w, n))
                _close(sdot[5 * n + 3:], ref.w_dot)
                _close(wrenches, ref.wrenches)
                _close(residual, planar.rows_per_robot(ref.residual, grasps))
                _close(velocity, planar.rows_per_robot(ref.constraint_velocity, grasps))
                _close(_kernel.chain_residual_floats(s, c),
                       planar.rows_per_robot(planar.closed_chain_residual(z, grasps, model), grasps))
                _close([_kernel.chain_energy_floats(s, c)], [dyn.chain_energy(z, w, n, model, beam)])
                pins = [k for k, g in enumerate(grasps) if planar.is_pin(g)]
                assert all(wrenches[3 * k + 2] == 0.0 for k in pins) and not ref.wrenches[pins, 2].any()


@pytest.mark.parametrize("n", [3, 6])
def test_the_lab_engines_fast_path_runs_as_its_reference_with_pin_grasps(n):
    """A 2 s run of a pin-grasp team (tests/core/team_worlds.ring_config, a random start velocity, torques whose
    sign flips) on both paths: equal to 1e-9."""
    from mmlab.sim.pair_lab_engine import LabPairWorld
    from team_worlds import ring_config

    config, duration = ring_config(n), 2.0
    rng = np.random.RandomState(40 + n)
    start = rng.uniform(-0.05, 0.05, 4 * n + 3)
    steps = int(round(duration / config["dt"]))
    torques = rng.uniform(-0.1, 0.1, (n, 4)) * np.sign(np.sin(np.arange(steps) * 0.02))[:, None, None]
    runs = []
    for fast in (True, False):
        world = LabPairWorld(config, fast=fast)
        world.set_velocity(start)
        runs.append(world.run(torques, duration))
    fast_run, reference = runs
    assert sorted(fast_run) == sorted(reference)
    for key in reference:
        assert fast_run[key].shape == reference[key].shape, key
        np.testing.assert_allclose(fast_run[key][1:], reference[key][1:], rtol=RUN_TOLERANCE, atol=RUN_TOLERANCE,
                                   err_msg=key)
    # measured: the paths differ by 1.1e-14 (n = 3) and 3.5e-14 (n = 6) at most; the plate moves 0.036 m and the
    # largest pin force is 1.2 N (n = 3) and 5.0 N (n = 6: an elbow passes through stretched)
    assert np.abs(fast_run["beam"][-1] - fast_run["beam"][0]).max() > 0.01
    assert np.abs(fast_run["wrench_world"][1:, :, :2]).max() > 0.5
