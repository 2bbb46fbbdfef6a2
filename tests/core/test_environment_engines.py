"""The payload's environment in both planar engines (lab issue 14): a visco-elastic contact per world axis whose
force on the payload is -F_e, F_e = B o v + K o (p - p_0) + C (mmlab.model.planar_dynamics.environment_force), in a
3-robot pin-grasp team round a square plate (tests/core/team_worlds.py).

Physical checks, each of which fails if the force is missing or has the wrong sign, and the lab engine's energy
balance also if it were evaluated once per step instead of at every RK4 stage:

* energy: with the robots' torques zero the chain is lossless (the pins and the no-slip constraint do no work), so
  E = T + sum_j (K_j d_j^2 / 2 + C_j d_j) (d = p - p_0) changes at the rate -sum_j B_j v_j^2;
* the period of a spring along one axis: 2 pi sqrt(m_eff / K), m_eff = 1 / (M_S^-1)_jj from the object-level
  inertia M_S = diag(m_o, m_o, I_o) + sum G_k Lambda_k G_k^T (mmlab.control.team_transport, the robots'
  operational-space inertias: an independent computation);
* pymunk against the lab engine (the differences halve with pymunk's substep);
* a negative damping feeds energy in.

Bounds are measured (the figure next to each) and stated with a margin of about 3x.
"""
import math

import numpy as np
import pytest

from mmlab.control import team_transport as law
from mmlab.model import planar_dynamics as dyn
from mmlab.sim import _kernel
from mmlab.sim.pair_lab_engine import LabPairWorld
from mmlab.sim.pymunk_world import check_config, default_config, payload_environment

from conftest import pymunk_world_class
from team_worlds import PAPER_TORQUES, PRESET_TORQUES, paper_robot_config, ring_config, torque_table

N = 3
# paper 2's environment, its B_2 made passive as the default scenario does (sources.html#teleoperation):
# B [N s/m], K [N/m], C [N]
PAPER_ENVIRONMENT = {"damping": [50.0, 30.0], "stiffness": [50.0, 10.0], "offset": [0.0, 0.0]}


def with_environment(config, environment):
    out = dict(config)
    out["environment"] = environment
    return out


def simpson(values, dt):
    """The running integral of samples ``values`` (an odd count) at the even samples, by Simpson's rule."""
    values = np.asarray(values, dtype=float)
    pieces = dt / 3.0 * (values[:-2:2] + 4.0 * values[1:-1:2] + values[2::2])
    return np.concatenate(([0.0], np.cumsum(pieces)))


def energy_balance(run, env, kinetic):
    """(E, dissipated, balance) at the even samples for an :class:`mmlab.model.planar_dynamics.Environment` ``env``:
    E = kinetic + the spring's and the bias's potential, the dissipated energy int sum_j B_j v_j^2 dt, and
    E - E_0 + dissipated (zero for an exact run)."""
    d = run["beam"][:, :2] - np.array(env.origin)
    v = run["beam_velocity"][:, :2]
    total = kinetic + (0.5 * np.array(env.stiffness) * d * d + np.array(env.offset) * d).sum(axis=1)
    dt = run["t"][1] - run["t"][0]
    dissipated = simpson((np.array(env.damping) * v * v).sum(axis=1), dt)
    total = total[::2]
    return total, dissipated, total - total[0] + dissipated


def pymunk_kinetic_energy(world):
    return sum(0.5 * b.mass * (b.velocity[0] ** 2 + b.velocity[1] ** 2) + 0.5 * b.moment * b.angular_velocity ** 2
               for b in world._moving_bodies())


def run_with_energy(world, duration):
    """Zero torques for ``duration`` [s], one step at a time: (run arrays, kinetic energy per sample [J]); pymunk's
    kinetic energy from its bodies (its world reports none), the lab engine's its own."""
    steps = int(round(duration / world.dt))
    states, kinetic = [world.state()], []
    pymunk = not isinstance(world, LabPairWorld)
    kinetic.append(pymunk_kinetic_energy(world) if pymunk else states[0]["energy"])
    for _ in range(steps):
        states.append(world.step(np.zeros((N, 4))))
        kinetic.append(pymunk_kinetic_energy(world) if pymunk else states[-1]["energy"])
    run = {key: np.array([s[key] for s in states]) for key in ("beam", "beam_velocity", "environment_force")}
    run["t"] = np.arange(steps + 1) * world.dt
    return run, np.array(kinetic)


# --- the world's key ------------------------------------------------------------------------------------------------

def test_the_config_takes_an_environment_and_refuses_bad_ones_naming_the_key():
    config = ring_config(N)
    active = with_environment(config, {"origin": [0.1, -0.2], "damping": [50.0, -30.0], "stiffness": [-5.0, 10.0],
                                       "offset": [1.0, -2.0]})
    check_config(active)                                  # negative damping and stiffness are allowed
    env = payload_environment(active)
    assert env == dyn.Environment((0.1, -0.2), (50.0, -30.0), (-5.0, 10.0), (1.0, -2.0))
    assert LabPairWorld(active).environment == env
    assert payload_environment(config) is None and payload_environment(with_environment(config, None)) is None
    moved = dict(config, beam_pose=[0.3, -0.4, 0.2])
    assert payload_environment(with_environment(moved, {"stiffness": [1.0, 2.0]})) == dyn.Environment(
        (0.3, -0.4), (0.0, 0.0), (1.0, 2.0), (0.0, 0.0))  # unset: at rest at the payload's start, no B, no C

    def refused(environment):
        bad = with_environment(config, environment)
        with pytest.raises(ValueError) as error:
            check_config(bad)
        with pytest.raises(ValueError):
            LabPairWorld(bad)
        return str(error.value)

    assert refused([50.0, 30.0]).startswith("environment: [50.0, 30.0] must be a dict")
    assert refused({"mass": 1.0, "damping": [1.0, 1.0]}).startswith("environment: unknown key(s) mass; known: origin")
    assert refused({"damping": [1.0]}).startswith("environment.damping: [1.0] must be two finite numbers")
    assert refused({"stiffness": [1.0, float("nan")]}).startswith("environment.stiffness:")
    assert refused({"offset": [1.0, 2.0, 3.0]}).startswith("environment.offset:")
    assert refused({"origin": "ab"}).startswith("environment.origin:")
    assert refused({"origin": [0.0, float("inf")]}).startswith("environment.origin:")
    assert "[N s/m]" in refused({"damping": None})


def test_the_environment_force_in_numpy_and_in_floats():
    rng = np.random.RandomState(14)
    env = dyn.Environment(tuple(rng.uniform(-1, 1, 2)), tuple(rng.uniform(-60, 60, 2)), tuple(rng.uniform(-60, 60, 2)),
                          tuple(rng.uniform(-5, 5, 2)))
    poses, velocities = rng.uniform(-2, 2, (20, 3)), rng.uniform(-1, 1, (20, 3))
    by_hand = (np.array(env.damping) * velocities[:, :2] + np.array(env.stiffness) * (poses[:, :2] - env.origin)
               + np.array(env.offset))
    np.testing.assert_allclose(dyn.environment_force(poses, velocities, env), by_hand, rtol=1e-14, atol=1e-13)
    for pose, velocity, row in zip(poses, velocities, by_hand):
        np.testing.assert_allclose(_kernel.environment_force_floats(pose.tolist(), velocity.tolist(), env), row,
                                   rtol=1e-14, atol=1e-13)
    assert _kernel.environment_force_floats((1.0, 2.0, 0.0), (3.0, 4.0, 0.0), None) == (0.0, 0.0)
    assert not dyn.environment_force(poses, velocities, None).any()


# --- the model and its float twin -----------------------------------------------------------------------------------

def _chain_states(seed, count=6):
    """Random states near the starts of ring_config(3) (pins) and of the pair's default world (rigid grasps): the
    coordinates nudged off the grasps, random velocities and torques, and a random environment with every sign."""
    rng = np.random.RandomState(seed)
    out = []
    for config in (ring_config(N), ring_config(N, paper_robot_config(), side=2.0), default_config()):
        world = LabPairWorld(config)
        n = world.n
        for _ in range(count):
            env = dyn.Environment(tuple(rng.uniform(-0.2, 0.2, 2)), tuple(rng.uniform(-60, 60, 2)),
                                  tuple(rng.uniform(-60, 60, 2)), tuple(rng.uniform(-5, 5, 2)))
            z = world.z + rng.uniform(-1e-3, 1e-3, 5 * n + 3)
            out.append((world, z, rng.uniform(-0.5, 0.5, 4 * n + 3), rng.uniform(-3.0, 3.0, (n, 4)), env))
    return out


def test_the_environment_pushes_the_payload_in_the_model_and_its_twin():
    """At random states: the float twin equals chain_accelerations with the environment (1e-10 of the largest entry,
    as tests/core/test_kernel.py holds them without one; measured 6.1e-13); Newton's law on the payload from the
    model's own multipliers, m_o a_o = -sum f_k - F_e and I_o alpha_o = -sum r_k x f_k (the environment acts at the
    centre: a force missing from both the model and its twin would pass the first check, not this one); and the
    environment changes the payload's acceleration."""
    worst_newton, least_change = 0.0, np.inf
    for world, z, w, tau, env in _chain_states(140):
        n, beam = world.n, world.beam
        ref = dyn.chain_accelerations(z, w, tau, world.grasps, world.model, beam, world.gains, env)
        free = dyn.chain_accelerations(z, w, tau, world.grasps, world.model, beam, world.gains)
        c = _kernel.chain_constants(world.model, beam, world.grasps, world.gains, env)
        sdot, wrenches, _, _ = _kernel.chain_derivatives_floats(z.tolist() + w.tolist(), tau.ravel().tolist(), c)
        scale = np.abs(ref.w_dot).max()
        np.testing.assert_allclose(sdot[5 * n + 3:], ref.w_dot, rtol=1e-10, atol=1e-10 * scale)
        np.testing.assert_allclose(wrenches, ref.wrenches.ravel(), rtol=1e-10,
                                   atol=1e-10 * np.abs(ref.wrenches).max())
        push = dyn.environment_force(z[5 * n:], w[4 * n:], env)
        on_payload = -dyn.beam_wrench_from_grasps(z[5 * n:], -ref.wrenches, world.grasps)  # sum of the grasps'
        newton = np.array([beam.mass, beam.mass, beam.inertia]) * ref.w_dot[4 * n:]
        worst_newton = max(worst_newton, np.abs(newton - (on_payload - np.append(push, 0.0))).max())
        least_change = min(least_change, np.abs(ref.w_dot[4 * n:4 * n + 2] - free.w_dot[4 * n:4 * n + 2]).max())
    assert worst_newton < 1e-10                   # [N, N m] (measured 3.6e-15)
    assert least_change > 0.03                    # [m/s^2] (measured 0.13)


def test_the_lab_engines_fast_path_steps_and_runs_as_its_reference_with_an_environment():
    """One RK4 step from random states to 1e-10 (relative) and a 2 s run to 1e-9, an environment with a negative
    damping and a bias, a random start velocity and torques whose sign flips (as tests/core/test_kernel.py's run
    without an environment); the readings F_e too.  Measured 2.2e-15 (a step) and 2.9e-14 (the run)."""
    environment = {"origin": [0.01, -0.02], "damping": [40.0, -10.0], "stiffness": [50.0, 20.0], "offset": [0.3, -0.2]}
    config = with_environment(ring_config(N), environment)
    rng = np.random.RandomState(41)
    for _ in range(3):
        start = rng.uniform(-0.05, 0.05, 4 * N + 3)
        tau = rng.uniform(-0.5, 0.5, (N, 4))
        steps = []
        for fast in (True, False):
            world = LabPairWorld(config, fast=fast)
            world.set_velocity(start)
            steps.append(world.step(tau))
        for key in steps[1]:
            np.testing.assert_allclose(steps[0][key], steps[1][key], rtol=1e-10,
                                       atol=1e-10 * max(1.0, np.abs(steps[1][key]).max()), err_msg=key)
    duration = 2.0
    count = int(round(duration / config["dt"]))
    torques = rng.uniform(-0.1, 0.1, (N, 4)) * np.sign(np.sin(np.arange(count) * 0.02))[:, None, None]
    start = rng.uniform(-0.05, 0.05, 4 * N + 3)
    runs = []
    for fast in (True, False):
        world = LabPairWorld(config, fast=fast)
        world.set_velocity(start)
        runs.append(world.run(torques, duration))
    fast_run, reference = runs
    assert sorted(fast_run) == sorted(reference)
    for key in reference:
        np.testing.assert_allclose(fast_run[key][1:], reference[key][1:], rtol=1e-9, atol=1e-9, err_msg=key)
    np.testing.assert_allclose(fast_run["environment_force"],
                               dyn.environment_force(fast_run["beam"], fast_run["beam_velocity"],
                                                     payload_environment(config)), rtol=1e-13, atol=1e-13)
    assert np.abs(fast_run["environment_force"]).max() > 0.3     # [N] (measured 1.29)


# --- the lab engine: energy ------------------------------------------------------------------------------------------

def test_the_lab_engine_dissipates_what_the_damping_takes():
    """A free payload pushed by an initial velocity, the robots' torques zero, 4 s: E - E_0 = -int sum B_j v_j^2 dt
    (Simpson's rule at the engine's samples).  Measured 8.3e-12 J of E_0 = 0.0105 J (8e-10 relative, fourth order:
    5.2e-13 J at half the step), while 0.0144 J is dissipated; the force held over each step from its start instead
    of evaluated at every RK4 stage: 4.6e-5 J (4e-3 relative)."""
    environment = {"damping": [20.0, 10.0], "stiffness": [50.0, 30.0], "offset": [0.5, -0.3]}
    world = LabPairWorld(with_environment(ring_config(N), environment))
    velocity = np.zeros(4 * N + 3)
    velocity[4 * N:] = [0.1, -0.05, 0.0]
    world.set_velocity(velocity)
    run = world.run(np.zeros((N, 4)), 4.0)
    total, dissipated, balance = energy_balance(run, world.environment, run["energy"])
    assert total[0] > 0.005 and dissipated[-1] > total[0]           # [J] (measured 0.0105 and 0.0144)
    assert np.abs(balance).max() < 2.5e-9 * total[0]
    assert np.abs(run["grasp_residual"]).max() < 3e-11              # [m] (measured 2.5e-12)


# --- both engines ----------------------------------------------------------------------------------------------------

def _stretched(config, environment, stretch=(0.004, -0.003)):
    """The environment at rest ``stretch`` [m] off the payload's start: released from rest, the spring pulls."""
    return with_environment(config, dict(environment, origin=list(stretch)))


ENGINES = ["lab", "pymunk"]


def _world(engine, config):
    return LabPairWorld(config) if engine == "lab" else pymunk_world_class()(config)


# measured largest |E - E_0 + int B v^2 dt| over 6 s, relative to the largest E of the run: lab, pymunk.  pymunk's
# is its first-order error, and it stays bounded (the force from the payload's moved position: symplectic Euler);
# with the force set before space.step from the substep's start (explicit in the spring) it grows, to 2.8e-2
# (undamped), 9.4e-3 (damped) and 9.9e-3 (active) in 6 s.  The lab engine's, fourth order, with the force held over
# each step instead of evaluated at every RK4 stage: test_the_lab_engine_dissipates_what_the_damping_takes
ENERGY = {
    "undamped": ({"stiffness": [50.0, 30.0]}, 3.0e-11, 1.1e-3),
    "damped": ({"stiffness": [50.0, 30.0], "damping": [5.0, 3.0]}, 6.0e-10, 1.1e-3),
    "active": ({"stiffness": [50.0, 30.0], "damping": [-5.0, -3.0]}, 5.9e-10, 9.6e-4),
}


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("case", list(ENERGY))
def test_the_energy_balance_in_both_engines_and_a_negative_damping_feeds_energy_in(engine, case):
    environment, lab_bound, pymunk_bound = ENERGY[case]
    world = _world(engine, _stretched(ring_config(N), environment))
    run, kinetic = run_with_energy(world, 6.0)
    total, dissipated, balance = energy_balance(run, world.environment, kinetic)
    bound = 3.0 * (lab_bound if engine == "lab" else pymunk_bound)
    assert np.abs(balance).max() < bound * total.max()
    assert kinetic.max() > 0.5 * total[0]                           # it moves (measured 0.71 to 15.6 E_0)
    if case == "damped":
        assert total[-1] < 0.3 * total[0]                           # (measured 0.077)
    if case == "active":
        assert total[-1] > 10.0 * total[0] and dissipated[-1] < -10.0 * total[0]   # (measured 17.9 and -16.9)


def _effective_mass(config, axis):
    """1 / (M_S^-1)_jj: the object-level inertia (payload plus the robots' end-effector inertias Lambda_k at their
    pins, mmlab.control.team_transport.object_model) seen along world axis j at the start [kg]."""
    world = LabPairWorld(config)
    model = dyn.mass_model(config)
    ops, _ = law.operational_space(world.z[:5 * N].reshape(N, 5), np.zeros((N, 4)), model)
    points = [robot["point"] for robot in config["robots"]]
    mass, _ = law.object_model(world.z[-1], 0.0, points, ops.inertia, world.beam.mass, world.beam.inertia)
    return 1.0 / np.linalg.inv(mass)[axis, axis], world.beam.mass


def _periods(t, x):
    """The times between upward zero crossings of x(t) (linear interpolation) [s]."""
    up = np.where((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    crossings = t[up] - x[up] / (x[up + 1] - x[up]) * (t[up + 1] - t[up])
    return np.diff(crossings)


# measured largest |period / prediction - 1| (the same in both engines to 1e-6): it grows with the amplitude (1 mm
# here: 4.6e-4; 4 mm: 1.7e-3; 0.25 mm: 1.2e-4), the configuration's change over a swing
PERIOD_WORLDS = {"preset, x": (ring_config(N), 0, 4.6e-4), "preset, y": (ring_config(N), 1, 5.3e-4),
                 "1.5 m links, x": (ring_config(N, paper_robot_config(), side=2.0), 0, 7.0e-5)}


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("name", list(PERIOD_WORLDS))
def test_a_spring_along_one_axis_swings_the_team_at_the_chains_effective_mass(engine, name):
    """K along one world axis only, released from rest 1 mm off the rest point, the robots passive: the payload
    swings with the period 2 pi sqrt(m_eff / K) (measured 2.746 s for the preset's robots; the payload's own 4 kg
    would give 1.78 s)."""
    base, axis, measured = PERIOD_WORLDS[name]
    stiffness, stretch = [0.0, 0.0], [0.0, 0.0]
    stiffness[axis], stretch[axis] = 50.0, 0.001
    config = _stretched(base, {"stiffness": stiffness}, stretch)
    m_eff, m_o = _effective_mass(config, axis)
    assert m_eff > 2.0 * m_o                                         # [kg] (measured 9.57 and 12.1 of 4)
    period = 2.0 * math.pi * math.sqrt(m_eff / stiffness[axis])
    world = _world(engine, config)
    run = world.run(np.zeros((N, 4)), round(3.3 * period / world.dt) * world.dt)
    swing = run["beam"][:, axis] - stretch[axis]
    periods = _periods(run["t"], swing)
    assert len(periods) == 3
    assert np.abs(periods / period - 1.0).max() < 3.0 * measured
    assert np.abs(swing).max() < 1.05 * stretch[axis]               # no growth (a wrong sign diverges)


# --- pymunk against the lab engine, under torques ------------------------------------------------------------------

DURATION = 3.0
COMPARED = {
    "3 robots, preset": (ring_config(N), PRESET_TORQUES),
    "3 robots, 1.5 m links": (ring_config(N, paper_robot_config(), side=2.0), PAPER_TORQUES),
}
# measured largest differences (lab - pymunk, 3 s, paper 2's environment): plate centre [m], heading [rad], nu
# [m/s, rad/s], pin forces after the first 5 steps [N], in the wrist frames [N], F_e [N], pin forces in the first 5
# steps [N]; each halves with pymunk's substep (1 ms, 0.5 ms, 0.25 ms: centre 2.4e-6, 1.2e-6, 5.9e-7 m; F_e 3.0e-4,
# 1.5e-4, 7.4e-5 N for the preset's robots)
MEASURED = {
    "3 robots, preset": (2.4e-6, 2.9e-5, 2.6e-4, 3.7e-4, 3.8e-4, 3.0e-4, 7.4e-5),
    "3 robots, 1.5 m links": (9.6e-6, 7.5e-5, 3.4e-4, 1.0e-3, 1.1e-3, 6.7e-4, 2.1e-4),
}


@pytest.fixture(scope="module")
def compared_runs():
    out = {}
    for name, (config, torques) in COMPARED.items():
        table = torque_table(N, DURATION, config["dt"], **torques)
        env = with_environment(config, PAPER_ENVIRONMENT)
        out[name] = (LabPairWorld(env).run(table, DURATION), pymunk_world_class()(env).run(table, DURATION),
                     LabPairWorld(config).run(table, DURATION))
    return out


@pytest.mark.parametrize("name", list(COMPARED))
def test_pymunk_and_the_lab_engine_agree_with_an_environment(name, compared_runs):
    lab, pm, free = compared_runs[name]
    centre, heading, velocity, force, wrist, push, cold = (3.0 * v for v in MEASURED[name])
    gap = lab["beam"] - pm["beam"]
    assert np.hypot(gap[:, 0], gap[:, 1]).max() < centre
    assert np.abs(gap[:, 2]).max() < heading
    assert np.abs(lab["nu"] - pm["nu"]).max() < velocity
    wl, wp = lab["wrench_world"][1:], pm["wrench_world"][1:]
    assert np.abs(wl - wp)[5:, :, :2].max() < force
    assert np.abs(wl - wp)[:5].max() < cold
    assert np.abs(lab["wrench_wrist"][6:] - pm["wrench_wrist"][6:])[..., :2].max() < wrist
    assert np.abs(lab["environment_force"] - pm["environment_force"]).max() < push
    assert np.abs(pm["environment_force"]).max() > 0.3               # [N] (measured 0.34 and 1.07)
    # the environment matters: the plate's path with it and without it differ by far more than the engines do
    # (measured 9.5e-3 m and 2.4e-2 m)
    moved = free["beam"][:, :2] - lab["beam"][:, :2]
    assert np.hypot(moved[:, 0], moved[:, 1]).max() > 300.0 * centre
    # each engine's reading is F_e at its own state
    for run, config in ((lab, COMPARED[name][0]), (pm, COMPARED[name][0])):
        env = payload_environment(with_environment(config, PAPER_ENVIRONMENT))
        np.testing.assert_allclose(run["environment_force"],
                                   dyn.environment_force(run["beam"], run["beam_velocity"], env), rtol=1e-13,
                                   atol=1e-13)


@pytest.mark.parametrize("name", list(COMPARED))
def test_pymunks_momentum_changes_by_the_tracks_the_ground_and_the_environment(name, compared_runs):
    """As tests/core/test_team_engines.py's balance, the environment's impulse on the payload (at its centre) counted
    in external_impulse: left out, the gap would be the environment's whole impulse (measured 0.062 and 0.32 N s)."""
    _, pm, _ = compared_runs[name]
    gap = np.abs(pm["momentum"] - pm["momentum"][0] - pm["external_impulse"])
    assert gap[:, :2].max() < 1e-9                                   # [N s] (measured 5.7e-14 and 4.2e-13)
    assert gap[:, 2].max() < 6e-6                                    # [N m s] (measured 7.8e-8 and 1.9e-6)
    dt = pm["t"][1] - pm["t"][0]
    push = pm["environment_force"]
    impulse = np.abs(0.5 * dt * (push[1:] + push[:-1]).sum(axis=0)).max()
    assert impulse > 0.03                                            # [N s]


# --- no environment: what it was ------------------------------------------------------------------------------------

@pytest.mark.parametrize("engine", ENGINES)
def test_a_zero_environment_is_no_environment_to_the_last_bit(engine):
    """An environment of zeros runs bit for bit as none (absent or None): the environment's path adds nothing but its
    force; the readings are zeros."""
    config = ring_config(N)
    table = torque_table(N, 0.5, config["dt"], **PRESET_TORQUES)
    zero = {"origin": [0.0, 0.0], "damping": [0.0, 0.0], "stiffness": [0.0, 0.0], "offset": [0.0, 0.0]}
    runs = [_world(engine, c).run(table, 0.5)
            for c in (config, with_environment(config, None), with_environment(config, zero))]
    for run in runs[1:]:
        assert sorted(run) == sorted(runs[0])
        for key in runs[0]:
            np.testing.assert_array_equal(run[key], runs[0][key], err_msg=key)
    assert not runs[0]["environment_force"].any() and runs[0]["environment_force"].shape == (len(table) + 1, 2)
