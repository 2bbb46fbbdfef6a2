"""The team run's fast path (lab issue 13): the float twins of the team laws in :mod:`mmlab.sim._kernel` equal the
NumPy laws of :mod:`mmlab.control.team_transport` over random states of both planar presets, and
:func:`mmlab.sim.team_transport.simulate_fast` equals :func:`mmlab.sim.team_transport.simulate` over whole runs.

"Equal" is relative to each array's size: ``|fast - reference| <= tolerance * max(1, max |reference|)``, so a
2 x 2 inertia of 30 kg and a torque of 1e10 N m are held to the same number of digits as a force of 1 N.
"""
import math
import re

import numpy as np
import pytest

from mmlab.control import team_transport as law
from mmlab.params import planar_preset
from mmlab.scenarios import load_file
from mmlab.sim import _kernel
from mmlab.sim import team_transport as sim

from conftest import SCENARIOS, pymunk_world_class

PRESETS = ("planar-thesis", "planar-paper2")
# measured: 7.1e-15 at most (Lambda), 1.4e-13 for the internal part of forces (two grasps 0.1 m apart: the grasp
# map's Gram matrix is ill-conditioned, and NumPy's own rounding is as large)
TWIN_TOLERANCE = 1e-12
RUN_TOLERANCE = 1e-9     # measured: the runs below differ by 5.3e-12 at most (the torques, pinned consensus)
SCENARIO = "team_transport.yaml"


def _close(fast, reference, tolerance=TWIN_TOLERANCE, what="", scale=1.0):
    fast, reference = np.asarray(fast, dtype=float), np.asarray(reference, dtype=float)
    assert fast.shape == reference.shape, what
    scale = max(scale, float(np.max(np.abs(reference)))) if reference.size else scale
    worst = float(np.max(np.abs(fast - reference))) if reference.size else 0.0
    assert worst <= tolerance * scale, "{}: differs by {:.3g} (scale {:.3g})".format(what, worst, scale)


def _robot_states(seed, count=60):
    """Random robot states (q, nu): anywhere in the plane, any heading and shoulder, the elbow away from its
    singular postures (|sin q2| >= 0.2, where Lambda stays below 1e3 kg)."""
    rng = np.random.RandomState(seed)
    out = []
    for _ in range(count):
        elbow = rng.choice([-1.0, 1.0]) * rng.uniform(0.2, math.pi - 0.2)
        q = [rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
             elbow]
        out.append((q, rng.uniform(-1.5, 1.5, 4).tolist()))
    return out


# --- the twins ----------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("preset", PRESETS)
def test_the_operational_space_twin_is_operational_space(preset):
    """Mbar, hbar, J, Jdot nu, Lambda, J_dc and N of one robot, and its torques for a force and a null-space
    acceleration (a base's [v', omega', 0, 0] and a general one), against the NumPy law."""
    params = planar_preset(preset)
    robot = _kernel.team_robot(params)
    rng = np.random.RandomState(7)
    for k, (q, nu) in enumerate(_robot_states(11 if preset == "planar-thesis" else 12)):
        ops, hbar = law.operational_space(np.array(q), np.array(nu), params)
        terms = _kernel.operational_space_floats(q, nu, robot)
        mass, h, jacobian, bias, inertia, inverse = terms
        for name, fast, ref in (("Mbar", mass, ops.mass), ("hbar", h, hbar), ("J", jacobian, ops.jacobian),
                                ("Jdot nu", bias, ops.bias), ("Lambda", inertia, ops.inertia),
                                ("J_dc", inverse, ops.inverse),
                                ("N", _kernel.nullspace_projector_floats(inverse, jacobian), ops.projector)):
            _close(fast, ref, what="{} {}".format(name, k))
        force = rng.uniform(-80.0, 80.0, 2)
        for null in ([rng.uniform(-2, 2), rng.uniform(-2, 2), 0.0, 0.0], rng.uniform(-2, 2, 4).tolist()):
            tau = law.operational_space_torques(np.array(q), np.array(nu), force, np.array(null), params)[0]
            _close(_kernel.operational_space_torques_floats(terms, force.tolist(), null, robot), tau,
                   what="tau {}".format(k))


@pytest.mark.parametrize("preset", PRESETS)
def test_the_object_model_twin_is_object_model(preset):
    """M_S and c_S with the robots' Lambda_k at 2 to 6 grasp points, with and without the payload's own terms."""
    params = planar_preset(preset)
    robot = _kernel.team_robot(params)
    rng = np.random.RandomState(21)
    states = _robot_states(22)
    for k in range(30):
        n = 2 + k % 5
        points = [tuple(p) for p in rng.uniform(-0.6, 0.6, (n, 2)).tolist()]
        inertias = [_kernel.operational_space_floats(q, nu, robot)[4]
                    for q, nu in (states[i] for i in rng.choice(len(states), n, replace=False))]
        phi, omega = rng.uniform(-math.pi, math.pi), rng.uniform(-2.0, 2.0)
        payload = (0.0, 0.0) if k % 2 else (rng.uniform(0.5, 10.0), rng.uniform(0.1, 3.0))
        mass, bias = law.object_model(phi, omega, points, np.array(inertias), *payload)
        fast_mass, fast_bias = _kernel.object_model_floats(phi, omega, points, inertias, *payload)
        _close(fast_mass, mass, what="M_S {}".format(k))
        _close(fast_bias, bias, what="c_S {}".format(k))


def _gains(rng):
    lower = rng.uniform(-5.0, 1.0, 5)
    upper = lower + rng.uniform(0.5, 20.0, 5)
    return law.ObjectGains(rng.uniform(1.0, 150.0, 3).tolist(), rng.uniform(10.0, 400.0, 3).tolist(),
                           rng.uniform(0.0, 500.0, 5).tolist(), lower.tolist(), upper.tolist(),
                           rng.uniform(1.0, 200.0)), lower, upper


def test_the_object_controller_twin_is_the_controllers_step():
    """Paper 2's object-level law (eqs. 64-66): the wrench, error (headings apart by more than pi, wrapped), sliding
    variable, robust gain and the estimate after the step, with estimates inside their box and on its faces
    (where the projection stops the rate pointing out)."""
    rng = np.random.RandomState(31)
    projected = 0
    for k in range(200):
        gains, lower, upper = _gains(rng)
        estimate = rng.uniform(lower, upper)
        on_face = rng.rand(5) < 0.4
        estimate[on_face] = np.where(rng.rand(5) < 0.5, lower, upper)[on_face]
        controller = law.ObjectController(gains, estimate.tolist())
        x_o, x_d = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        x_d[2] = x_o[2] + rng.uniform(-2.0 * math.pi, 2.0 * math.pi)
        v_o, v_d, a_d = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 3)
        m = rng.uniform(-1, 1, (3, 3))
        known_mass, known_bias = m @ m.T + np.diag(rng.uniform(1.0, 60.0, 3)), rng.uniform(-5, 5, 3)
        environment, dt = rng.uniform(-10, 10, 3), rng.choice([0.001, 0.005, 0.02])
        command = controller.command(x_o, v_o, x_d, v_d, a_d, known_mass, known_bias, environment, dt)
        wrench, error, sliding, adapted, gain = _kernel.object_command_floats(
            tuple(estimate.tolist()), x_o.tolist(), v_o.tolist(), x_d.tolist(), v_d.tolist(), a_d.tolist(),
            known_mass.tolist(), known_bias.tolist(), environment.tolist(), dt, _kernel.object_gains_floats(gains))
        for name, fast, ref in (("wrench", wrench, command.wrench), ("error", error, command.error),
                                ("sliding", sliding, command.sliding), ("estimate", adapted, command.estimate),
                                ("robust gain", [gain], [command.robust_gain])):
            _close(fast, ref, what="{} {}".format(name, k))
        rate = np.asarray(gains.gamma) * -(law.payload_regressor(a_d - np.asarray(gains.k_s1) * (v_o - v_d))
                                            @ command.sliding)
        projected += int(np.any(((estimate <= lower) & (rate < 0.0)) | ((estimate >= upper) & (rate > 0.0))))
    # the states include estimates on a face with the rate pointing out, where the projection zeroes it (measured:
    # in 137 of the 200 steps)
    assert projected > 20


def _grasps(rng, n):
    """n grasp points on a 1.2 m plate, at least 0.1 m apart."""
    while True:
        points = rng.uniform(-0.6, 0.6, (n, 2))
        gaps = [np.hypot(*(points[i] - points[j])) for i in range(n) for j in range(i)]
        if min(gaps) > 0.1:
            return [tuple(p) for p in points.tolist()]


def test_the_distribution_twins_are_distribute_and_split_forces():
    """The weighted pseudo-inverse distribution with and without a squeeze, the naive one, the squeeze alone and the
    split of any forces into their moving and internal parts, for 2 to 6 robots with uneven weights."""
    rng = np.random.RandomState(41)
    for k in range(150):
        n = 2 + k % 5
        points, weights = _grasps(rng, n), rng.uniform(0.3, 4.0, n).tolist()
        phi, wrench = rng.uniform(-math.pi, math.pi), rng.uniform(-50.0, 50.0, 3)
        squeeze = 0.0 if k % 3 == 0 else rng.uniform(-40.0, 40.0)
        frame = _kernel.grasp_frame_floats(phi, points, weights)
        for mode in law.DISTRIBUTIONS:
            reference = law.distribute(wrench, phi, points, weights, squeeze, mode).reshape(-1)
            fast = _kernel.distribute_floats(frame, wrench.tolist(), squeeze, mode == "naive")
            _close(fast, reference, what="{} {}".format(mode, k))
        _close(_kernel.squeeze_floats(frame, squeeze), law.squeeze_forces(phi, points, squeeze, weights),
               what="squeeze {}".format(k))
        forces = rng.uniform(-30.0, 30.0, 2 * n)
        _close(_kernel.internal_part_floats(frame, forces.tolist()),
               law.split_forces(forces.reshape(n, 2), phi, points, weights).internal.reshape(-1),
               what="internal {}".format(k))
        _close(_kernel.grasp_wrench_floats(frame, forces.tolist()), law.grasp_map(phi, points) @ forces,
               what="A U {}".format(k))


def test_the_base_twins_are_the_base_laws():
    """The look-ahead point, a base's formation reference, paper 2's tracking law (eq. 60) and the null-space
    command that gives the look-ahead point an acceleration; d_p = 0 refused as the law refuses it."""
    rng = np.random.RandomState(51)
    for k in range(200):
        q, nu = rng.uniform(-3, 3, 5), rng.uniform(-2, 2, 4)
        distance = rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 1.5)
        point = _kernel.look_ahead_floats(q.tolist(), nu.tolist(), distance)
        for fast, ref in zip(point, law.look_ahead(q, nu, distance)):
            _close(fast, ref, what="look-ahead {}".format(k))
        x_d, v_d, a_d = (rng.uniform(-2, 2, 3) for _ in range(3))
        offset = rng.uniform(-3, 3, 2)
        reference = law.formation_reference(x_d, v_d, a_d, offset)
        fast_reference = _kernel.formation_reference_floats(x_d.tolist(), v_d.tolist(), a_d.tolist(), offset.tolist())
        for fast, ref in zip(fast_reference, reference):
            _close(fast, ref, what="formation {}".format(k))
        k_pv, k_bp = rng.uniform(0.0, 20.0, 2)
        track = law.tracking_acceleration(point[0], point[1], reference, k_pv, k_bp)
        _close(_kernel.tracking_acceleration_floats(point[0], point[1], fast_reference, k_pv, k_bp), track,
               what="tracking {}".format(k))
        acc = rng.uniform(-3, 3, 2)
        _close(_kernel.base_acceleration_floats(q[2], point[2], acc.tolist(), distance) + (0.0, 0.0),
               law.base_acceleration_for(q, nu, acc, distance), what="u_N {}".format(k))
    with pytest.raises(ValueError, match="d_p must not be 0"):
        _kernel.base_acceleration_floats(0.0, (0.0, 0.0), (1.0, 0.0), 0.0)


# --- the whole loop -----------------------------------------------------------------------------------------------

# the internal parts are projections of the forces: their rounding is relative to the forces' size
PROJECTED_FROM = {"internal_command": "forces", "internal_measured": "grasp_forces"}


def _close_records(recorded, expected):
    for key in expected:
        assert recorded[key].dtype == expected[key].dtype, key
        source = expected[PROJECTED_FROM.get(key, key)]
        _close(recorded[key], expected[key], RUN_TOLERANCE, what=key, scale=max(1.0, float(np.max(np.abs(source)))))


def _runs(overrides, engine="lab"):
    values = load_file(SCENARIOS / SCENARIO, overrides).values
    return sim.simulate_fast(values, engine), sim.simulate(values, engine)


def _same_runs(fast, reference):
    (recorded, reason, stop), (expected, expected_reason, expected_stop) = fast, reference
    assert sorted(recorded) == sorted(expected) == sorted(sim.RECORD)
    _close_records(recorded, expected)
    assert (reason, stop) == (expected_reason, expected_stop)


def test_the_fast_path_runs_the_default_scenario_as_simulate():
    """The default run (three of paper 2's robots, 15 s): every recorded array to 1e-9 of its size (measured
    3.6e-12, the robots' forces), the same end."""
    fast, reference = _runs({})
    assert reference[1] is None and len(reference[0]["t"]) == 3001
    _same_runs(fast, reference)


THREE_SECONDS = {"simulation.duration": 3.0}
VARIANTS = {
    # measured differences (relative to each array's size), at most: 2.3e-12
    "six robots": {"team.count": 6, "distribution.weights": [1.0, 2.0, 1.0, 0.5, 1.0, 1.5]},
    # 2.7e-12
    "a squeeze and uneven weights": {"distribution.squeeze": 20.0, "distribution.weights": [1.0, 2.0, 0.5]},
    # 1.1e-12: the naive distribution with gentler object gains (at the default ones its sampled loop is unstable,
    # the next test)
    "the naive distribution": {"distribution.mode": "naive", "object_control.k_s1": [10.0, 10.0],
                               "object_control.k_s1_heading": 10.0},
    # 5.3e-12, 5.1e-12, 3.4e-12
    "delayed consensus": {"bases.law": "consensus", "communication.delay": 0.2},
    "pinned consensus": {"bases.law": "pinned", "communication.delay": 0.2, "bases.pinned_robot": 1},
    "tracking mixed with consensus": {"bases.law": "mix", "communication.delay": 0.2, "bases.mix_weight": 0.3},
}


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_the_fast_path_runs_each_law_as_simulate(name):
    fast, reference = _runs(dict(THREE_SECONDS, **VARIANTS[name]))
    assert reference[1] is None
    _same_runs(fast, reference)


def test_a_diverging_run_stops_at_the_same_sample():
    """The naive distribution at the default gains: every robot pushes the whole command, so the object loop's
    gain is N times the weighted one's and the sampled loop (5 ms) is unstable; from rest, the rounding noise grows
    seven-fold every 25 ms until an arm reaches a singular posture at 0.475 s.  Both paths record the same samples
    (measured: 7.6e-13 of their size, the torques reaching 4e10 N m) and stop at the same sample for the same robot;
    the |sin q2| the reason quotes comes from a step taken with those torques and agrees only to a few digits."""
    (recorded, reason, stop), (expected, expected_reason, expected_stop) = _runs(
        dict(THREE_SECONDS, **{"distribution.mode": "naive"}))
    assert expected_reason is not None and "singular posture" in expected_reason
    assert stop == expected_stop and len(recorded["t"]) == len(expected["t"])
    number = re.compile(r"\|sin q2\| = [0-9.]+")
    assert number.sub("", reason) == number.sub("", expected_reason)
    _close_records(recorded, expected)


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning", "ignore:invalid value:RuntimeWarning")
def test_a_run_whose_torques_blow_up_stops_at_the_same_sample():
    """A step too coarse for the object loop (20 ms: k_s1 dt = 3 on the second axis): the torques grow about 2.8-fold
    per step from rest and the run stops at the sample whose torques are non-finite (0.74 s).  Both paths stop
    there for the same reason and record the same samples up to the one before the last two (measured: 8.3e-14 of
    their size, the torques at 1.7e6 N m; the last two are taken with torques of 1e40 N m and more and agree in no
    digit)."""
    (recorded, reason, stop), (expected, expected_reason, expected_stop) = _runs(
        dict(THREE_SECONDS, **{"simulation.dt": 0.02}))
    assert expected_reason is not None and "torques became non-finite" in expected_reason
    assert (reason, stop) == (expected_reason, expected_stop) and len(recorded["t"]) == len(expected["t"])
    _close_records({key: value[:-2] for key, value in recorded.items()},
                   {key: value[:-2] for key, value in expected.items()})
    assert np.max(np.abs(expected["tau"][-3])) > 1e5


def test_the_fast_path_runs_pymunk_as_simulate():
    """pymunk through its world's step() (measured: 2.8e-12 over 3 s)."""
    pymunk_world_class()
    fast, reference = _runs(dict(THREE_SECONDS, **{"simulation.compare_engine": "none"}), "pymunk")
    assert reference[1] is None
    _same_runs(fast, reference)


def test_the_fast_path_refuses_what_the_laws_refuse():
    """Checks the NumPy laws make at every step, made once before the first: the same errors."""
    values = load_file(SCENARIOS / SCENARIO, THREE_SECONDS).values
    for change, message in ((lambda v: v["distribution"].update(weights=[1.0, 0.0, 1.0]), "weights"),
                            (lambda v: v["distribution"].update(mode="fair"), "mode"),
                            (lambda v: v["bases"].update(look_ahead=0.0), "d_p must not be 0")):
        broken = {key: dict(section) if isinstance(section, dict) else section for key, section in values.items()}
        change(broken)
        for run in (sim.simulate, sim.simulate_fast):
            with pytest.raises(ValueError, match=message):
                run(broken, "lab")
