"""The team wing (lab issue 13): the grasp map and its distribution, the object-level law, the delay lines, the
bases' consensus, and paper 2's slave-side claims measured on the lab's runs (scenarios/team_transport*.yaml).

Every band below comes from a measurement on this machine (CPython 3.11, NumPy 2, the lab engine at 5 ms unless
said); the measured value is in each test's docstring.
"""
import math

import numpy as np
import pytest

from conftest import claim_runs, pymunk_world_class
from mmlab.control import adaptation, consensus
from mmlab.control import team_transport as law
from mmlab.control.delay import DelayLine
from mmlab.scenarios import graph
from mmlab.scenarios.load import ScenarioError

NO_COMPARE = {"simulation.compare_engine": "none"}


def _random_team(rng, n):
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
    radii = rng.uniform(0.2, 1.5, n)
    points = np.stack((radii * np.cos(angles), radii * np.sin(angles)), axis=-1) + rng.normal(0.0, 0.1, 2)
    return rng.uniform(-math.pi, math.pi), points, rng.uniform(0.2, 5.0, n)


# --- the grasp map and the distribution -------------------------------------------------------------------------

@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_the_weighted_pseudo_inverse_inverts_the_grasp_map_and_its_internal_forces_move_nothing(n):
    """For 50 random geometries and weights per N: A A# = I and A F_int = 0 to 1e-12 (measured: below 4e-15 for
    A A#, below 2e-14 N m for the internal forces of a 100 N squeeze); the squeeze adds no wrench to A U."""
    rng = np.random.default_rng(n)
    for _ in range(50):
        phi, points, weights = _random_team(rng, n)
        grasp = law.grasp_map(phi, points)
        sharp = law.weighted_pseudo_inverse(grasp, weights)
        assert np.allclose(grasp @ sharp, np.eye(3), rtol=0.0, atol=1e-12)
        f_int = law.squeeze_forces(phi, points, 100.0, weights)
        assert np.abs(grasp @ f_int).max() < 1e-12
        wrench = rng.normal(0.0, 10.0, 3)
        u = law.distribute(wrench, phi, points, weights, squeeze=100.0).reshape(-1)
        assert np.allclose(grasp @ u, wrench, rtol=0.0, atol=1e-11)


def test_the_distribution_is_the_least_weighted_norm_input_and_shares_a_force_by_one_over_the_weights():
    """A# u_S minimises U^T Q U among the inputs that give u_S (checked against scipy's constrained solution, the
    KKT system, to 1e-12); where the 1/w-weighted centroid of the grasps is the payload's centre, a pure force is
    shared as (1/w_k) / sum (1/w_j)."""
    rng = np.random.default_rng(7)
    for n in (2, 3, 5):
        phi, points, weights = _random_team(rng, n)
        grasp = law.grasp_map(phi, points)
        wrench = rng.normal(0.0, 5.0, 3)
        q = np.diag(np.repeat(weights, 2))
        kkt = np.block([[q, grasp.T], [grasp, np.zeros((3, 3))]])
        solution = np.linalg.solve(kkt, np.concatenate((np.zeros(2 * n), wrench)))[:2 * n]
        assert np.allclose(law.weighted_pseudo_inverse(grasp, weights) @ wrench, solution, rtol=0.0, atol=1e-12)
    # four grasps at the corners of a square, opposite ones weighted alike: the 1/w-weighted centroid is the centre,
    # so sharing a force by 1/w leaves no moment and is the least-norm input (otherwise A# also balances the moment)
    points = [(0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5)]
    weights = np.array([1.0, 3.0, 1.0, 3.0])
    shares = law.distribute([10.0, 0.0, 0.0], 0.0, points, weights)[:, 0]
    expected = (1.0 / weights) / np.sum(1.0 / weights) * 10.0
    assert np.allclose(shares, expected, rtol=0.0, atol=1e-12)


def test_two_robots_have_one_internal_force_the_squeeze_along_the_line_joining_them():
    """N = 2: the null space of A (3 x 4) has dimension 1, spanned by equal and opposite forces along the line
    through the grasps (the classic squeeze)."""
    points = [(0.7, 0.2), (-0.3, -0.4)]
    grasp = law.grasp_map(0.3, points)
    _, singular, vt = np.linalg.svd(grasp)
    assert np.sum(singular > 1e-12) == 3
    null = vt[3]
    r = law.grasp_offsets(0.3, points)
    line = (r[1] - r[0]) / np.linalg.norm(r[1] - r[0])
    f0, f1 = null[:2], null[2:]
    assert np.allclose(f0, -f1, atol=1e-12)
    assert abs(abs(f0 @ line) - np.linalg.norm(f0)) < 1e-12


def test_coincident_grasps_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="coincide"):
        law.weighted_pseudo_inverse(law.grasp_map(0.0, [(0.5, 0.0), (0.5, 0.0)]), [1.0, 1.0])
    with pytest.raises(ValueError, match="one weight per robot"):
        law.check_weights([1.0, 2.0], 3)
    with pytest.raises(ValueError, match="> 0"):
        law.check_weights([1.0, 0.0, 2.0], 3)


# --- the delay line, the filter, the adaptation ----------------------------------------------------------------

def test_a_delay_line_returns_the_signal_as_it_was_sent_and_its_initial_value_before_the_first_packet():
    """A sinusoid sent every 1 ms and read 0.2 s late equals sin(t - 0.2) (to the interpolation's 1e-7); before
    0.2 s has passed the line gives its initial value; a delay changing from read to read (0.1 to 0.4 s) reads the
    signal at t - T(t)."""
    dt = 0.001
    line = DelayLine(dt, 0.5, initial=(9.0,))
    for k in range(1001):
        t = k * dt
        line.push(t, (math.sin(t),))
        late = line.read(0.2)
        if t < 0.2 - 1e-9:
            assert late == (9.0,)
        else:
            assert abs(late[0] - math.sin(t - 0.2)) < 1e-12
        varying = 0.1 + 0.3 * t
        if varying <= 0.5 and t >= varying + dt:
            assert abs(line.read(varying)[0] - math.sin(t - varying)) < 2e-7
    with pytest.raises(ValueError, match="outside"):
        line.read(-0.01)
    with pytest.raises(ValueError, match="outside"):
        line.read(0.6)
    with pytest.raises(ValueError, match="every dt"):
        line.push(5.0, (0.0,))


def test_the_reference_filter_is_exact_for_an_input_ramped_over_each_step():
    """H_r stepped in closed form against a fine RK4 integration of z'' = (u - z - 2 tau z') / tau^2 with the same
    piecewise-linear input (measured difference below 1e-9); a ramp in gives the ramp out, 2 tau late, with zero
    acceleration (to 1e-12)."""
    tau, dt = 0.05, 0.01
    filt = law.ReferenceFilter(tau, [0.0])
    z, v, previous = 0.0, 0.0, 0.0
    h = dt / 200

    def rate(state, u):
        return state[1], (u - state[0] - 2.0 * tau * state[1]) / tau ** 2

    for k in range(1, 101):
        target = math.sin(0.3 * k)
        for j in range(200):
            u0 = previous + (target - previous) * j / 200.0
            u1 = previous + (target - previous) * (j + 0.5) / 200.0
            u2 = previous + (target - previous) * (j + 1) / 200.0
            s = (z, v)
            k1 = rate(s, u0)
            k2 = rate((z + 0.5 * h * k1[0], v + 0.5 * h * k1[1]), u1)
            k3 = rate((z + 0.5 * h * k2[0], v + 0.5 * h * k2[1]), u1)
            k4 = rate((z + h * k3[0], v + h * k3[1]), u2)
            z += h * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]) / 6.0
            v += h * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]) / 6.0
        previous = target
        position, velocity, _ = filt.step([target], dt)
        assert abs(position[0] - z) < 1e-9 and abs(velocity[0] - v) < 1e-8
    ramp = law.ReferenceFilter(tau, [0.0])
    for k in range(1, 400):
        position, velocity, acceleration = ramp.step([0.1 * k * dt], dt)
    assert abs(position[0] - 0.1 * (k * dt - 2.0 * tau)) < 1e-12
    assert abs(velocity[0] - 0.1) < 1e-12 and abs(acceleration[0]) < 1e-10


def test_the_projection_keeps_every_estimate_within_its_bounds():
    """1000 random adaptation steps from random starts inside the box: every estimate stays inside (paper 2's
    Property 4); inside the box the step is the plain gradient step."""
    rng = np.random.default_rng(3)
    lower, upper = [-1.0, 0.0, 2.0], [1.0, 5.0, 2.5]
    estimate = [0.0, 2.5, 2.2]
    for _ in range(1000):
        push = rng.normal(0.0, 50.0, 3).tolist()
        new = adaptation.adapt(estimate, [1.0, 2.0, 3.0], push, lower, upper, 0.01)
        assert all(lo <= x <= hi for x, lo, hi in zip(new, lower, upper))
        inside = [lo < x + 0.01 * g * p < hi for x, g, p, lo, hi in zip(estimate, [1.0, 2.0, 3.0], push, lower, upper)]
        for k in range(3):
            if inside[k]:
                assert abs(new[k] - (estimate[k] + 0.01 * [1.0, 2.0, 3.0][k] * push[k])) < 1e-12
        estimate = new


# --- graphs and consensus --------------------------------------------------------------------------------------

def test_a_graph_without_a_spanning_tree_is_refused_naming_who_cannot_hear_whom():
    problem = graph.graph_problem([[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 1, 0]])
    assert problem and "never heard" in problem and "robot" in problem
    assert graph.graph_problem(graph.topology("ring", 5)) is None
    assert graph.graph_warning(graph.topology("line", 4)) is not None  # a spanning tree, not strongly connected
    assert graph.graph_warning(graph.topology("all", 4)) is None
    assert graph.spanning_roots(graph.topology("line", 4)) == [0]
    assert graph.strongly_connected(graph.topology("ring", 6))


def _consensus_run(adjacency, delay, v0, duration=20.0, dt=0.01, gain=1.0, pinned=None, reference=(0.0, 0.0)):
    """Look-ahead points as double integrators V' = u under paper 2's eq. 61 (and the pinning term): what the bases'
    velocities do when nothing else moves them.  Returns the disagreement and the velocities over time."""
    n = len(adjacency)
    lines = [DelayLine(dt, max(delay, dt), (0.0, 0.0)) for _ in range(n)]
    v = [tuple(x) for x in v0]
    spread, history = [], []
    for k in range(int(round(duration / dt))):
        t = k * dt
        for i in range(n):
            lines[i].push(t, v[i])
        acc = []
        for i in range(n):
            heard = [lines[j].read(delay) for j in range(n) if adjacency[i][j] > 0.0]
            weights = [adjacency[i][j] for j in range(n) if adjacency[i][j] > 0.0]
            a = consensus.consensus_acceleration(v[i], heard, weights, gain)
            if pinned == i:
                p = consensus.pinned_acceleration(v[i], reference, 1.0)
                a = (a[0] + p[0], a[1] + p[1])
            acc.append(a)
        v = [(v[i][0] + dt * acc[i][0], v[i][1] + dt * acc[i][1]) for i in range(n)]
        spread.append(consensus.velocity_disagreement(v))
        history.append(v)
    return np.array(spread), np.array(history)


@pytest.mark.parametrize("delay, decayed_by", [(0.0, 1e-12), (0.2, 1e-12), (1.0, 1e-4)])
def test_delayed_velocity_consensus_on_paper_2s_ring_decays_to_the_initial_average_not_to_a_reference(delay,
                                                                                                     decayed_by):
    """Paper 2's ring of three, k_c = 1/s, from velocities 1, 0 and -0.4 m/s apart: after 40 s the disagreement is
    below ``decayed_by`` of its start (measured: 1.5e-15, 1.4e-15 and 8.9e-6 of it for T_d = 0, 0.2 and 1 s; after
    20 s: 8e-14, 1.9e-12 and 2.1e-3: the longer delay slows the decay, and at 1 s it rings), and the common velocity is set by the start, not by any reference: on a
    balanced graph sum_i V_i + k_c sum_i (1/d_i) sum_j w_ij int_{t-T_d}^t V_j is conserved, so with the channel
    holding zero before the first packet the team ends at mean V(0) / (1 + k_c T_d) (0.2, 0.167 and 0.1 m/s along x
    here; measured within 7e-6 m/s)."""
    v0 = [(1.0, 0.2), (0.0, 0.0), (-0.4, 0.5)]
    spread, history = _consensus_run(graph.topology("ring", 3), delay, v0, duration=40.0)
    start = consensus.velocity_disagreement(v0)
    assert spread[-1] < decayed_by * start
    predicted = np.mean(v0, axis=0) / (1.0 + 1.0 * delay)
    assert np.allclose(history[-1], predicted, rtol=0.0, atol=1e-4), (history[-1], predicted)


def test_pinning_one_robot_brings_the_whole_ring_to_the_reference_velocity():
    """The pinned variant: robot 0 pulled to V_ref = (0.1, 0) m/s; after 60 s every robot moves at it (measured
    error 1e-6 m/s with T_d = 0.2 s; 4.6e-4 after 30 s), from the same start whose plain consensus ends at
    0.167 m/s."""
    v0 = [(1.0, 0.2), (0.0, 0.0), (-0.4, 0.5)]
    _, history = _consensus_run(graph.topology("ring", 3), 0.2, v0, duration=60.0, pinned=0, reference=(0.1, 0.0))
    assert np.abs(history[-1] - np.array([0.1, 0.0])).max() < 1e-5


# --- the scenario format -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("overrides, path, words", [
    ({"distribution.weights": [1.0, 1.0]}, "distribution.weights", "one weight per robot, or one for all"),
    ({"team.count": 4, "distribution.weights": [1.0, 1.0, 3.0]}, "distribution.weights", "4 robots"),
    ({"communication.topology": "custom", "bases.law": "consensus",
      "communication.adjacency": [[0, 1, 0], [1, 0, 0], [0, 0, 0]]}, "communication.adjacency", "never heard"),
    ({"communication.topology": "custom", "communication.adjacency": [[1, 1, 0], [1, 0, 0], [0, 1, 0]]},
     "communication.adjacency", "diagonal"),
    ({"team.grasp_radius": 1.0}, "team.grasp_radius", "off the"),
    ({"team.arm_base_distance": 3.0}, "team.arm_base_distance", "reach"),
    ({"bases.pinned_robot": 4}, "bases.pinned_robot", "no robot 4"),
    ({"team.grasp_angles": [0.0, 1.0]}, "team.grasp_angles", "one per robot"),
    ({"team.grasp_angles": [0.0, 1.0, 1.0]}, "team.grasp_angles", "same point"),
    ({"object_control.adaptation.mass.initial": 30.0}, "object_control.adaptation.mass", "outside"),
    ({"object_control.k_s1": [50.0]}, "object_control.k_s1", "2 numbers"),
    ({"object_control.k_s1": [50.0, -1.0]}, "object_control.k_s1", "entry 1"),
])
def test_a_bad_team_scenario_is_refused_naming_the_field_and_why(overrides, path, words):
    with pytest.raises(ScenarioError) as caught:
        claim_runs().scenario("team_transport.yaml", overrides)
    text = "\n".join(p.format() for p in caught.value.problems)
    assert path in text and words in text, text


def test_an_adjacency_that_another_topology_overrides_is_reported_not_silently_dropped():
    from mmlab.sim import preflight
    scenario = claim_runs().scenario("team_transport.yaml", {"communication.adjacency": [[0, 1, 0], [1, 0, 0],
                                                                                         [0, 0, 0]]})
    assert any("not used" in p.format() and "custom" in p.format() for p in preflight(scenario))
    same = claim_runs().scenario("team_transport.yaml")  # the file's adjacency is the ring's own: nothing to say
    assert not any("not used" in p.format() for p in preflight(same))


def test_a_line_graph_under_consensus_runs_with_a_warning_that_says_why():
    scenario = claim_runs().scenario("team_transport.yaml", {"communication.topology": "line",
                                                             "bases.law": "consensus"})
    from mmlab.sim import preflight
    warnings = [p.format() for p in preflight(scenario)]
    assert any("not strongly connected" in w and "robot 0" in w for w in warnings), warnings


# --- paper 2's slave-side claims, on the lab's runs ---------------------------------------------------------------

def _run(name, overrides=None):
    return claim_runs().run(name, dict(NO_COMPARE, **(overrides or {})))


def test_claim_the_object_follows_its_path_within_a_stated_bound():
    """Paper 2 (its Fig. 7) shows the object error within about 1e-3 m.  The lab's default run: largest position
    error 8.9e-6 m, heading 1.8e-9 rad (measured; the payload translates, as paper 2's); the band: 5e-5 m and
    1e-4 rad.  Paper 2's claim holds with
    room: the lab's model of the robots is exact, its printed law is not."""
    trace = _run("team_transport.yaml")
    assert not trace.status["diverged"], trace.status
    assert trace.metrics["object_error_max"] < 5e-5
    assert trace.metrics["heading_error_max"] < 1e-4
    assert trace.metrics["payload_travel"] > 1.3  # it was carried: 1.35 m


def test_claim_with_q_identity_the_robots_forces_are_of_one_level_and_in_phase():
    """Paper 2 (its Fig. 8): with Q = I the slaves' forces are "almost of the same level" and synchronous.  Measured
    on the default run (the payload translates, as paper 2's): the largest robot's RMS commanded force over the
    smallest is 1.00004 and the smallest correlation of two robots' x forces 0.99999999; the band: ratio < 1.01,
    correlation > 0.999.  When the payload also turns (team_transport_turning.yaml) each robot adds its share of the
    moment across its own radius, and the forces part (measured ratio 1.86): the claim is a translating object's."""
    m = _run("team_transport.yaml").metrics
    assert m["force_rms_ratio"] < 1.01
    assert m["force_correlation"] > 0.999
    turning = _run("team_transport_turning.yaml").metrics
    assert turning["force_rms_ratio"] > 1.5
    assert turning["object_error_max"] < 5e-5


def test_claim_a_skewed_q_shifts_the_load_in_the_ratio_the_weights_predict():
    """Robot 2 weighted 3 on a straight carry (scenarios/team_transport_skewed.yaml): the robots' RMS forces along
    the path stand in the ratio the weighted pseudo-inverse gives a pure force along x at the start geometry
    (0.788 : 1 : 0.333; measured within 4e-5), robot 2 carrying least; and the payload's path is the same straight
    carry's with Q = I (measured: 9e-12 m apart)."""
    skewed = _run("team_transport_skewed.yaml")
    even = _run("team_transport_skewed.yaml", {"distribution.weights": [1.0, 1.0, 1.0]})
    points = skewed.details["grasp_points"]
    predicted = law.distribute([1.0, 0.0, 0.0], 0.0, points, [1.0, 1.0, 3.0])[:, 0]
    rms = np.array([float(np.sqrt(np.mean(skewed.series["force_{}".format(k)][:, 0] ** 2))) for k in range(3)])
    assert np.allclose(rms / rms.max(), predicted / predicted.max(), rtol=1e-3, atol=0.0), (rms, predicted)
    assert np.argmin(rms) == 2
    assert np.abs(skewed.series["payload"] - even.series["payload"]).max() < 1e-7


def test_claim_a_squeeze_changes_the_internal_force_and_not_the_objects_path():
    """f_d = 20 N (scenarios/team_transport_squeeze.yaml): the commanded internal force's RMS is 20 N per robot
    (34.64 N over three, measured), the forces at the grasps carry it (34.63 N measured), and the payload's path is
    the default's to 1e-7 m (measured: 2.5e-9 m; the lab engine's exact model, so only round-off and its Baumgarte
    terms part them)."""
    squeeze = _run("team_transport_squeeze.yaml")
    default = _run("team_transport.yaml")
    assert abs(squeeze.metrics["internal_rms_command"] - 20.0 * math.sqrt(3.0)) < 1e-6
    assert abs(squeeze.metrics["internal_rms_measured"] - 20.0 * math.sqrt(3.0)) < 0.5
    assert default.metrics["internal_rms_measured"] < 1.0
    assert np.abs(squeeze.series["payload"] - default.series["payload"]).max() < 1e-7


def test_claim_the_naive_distribution_is_the_wrong_gain_not_an_internal_force():
    """Every robot pushing the whole force command (scenarios/team_transport_naive.yaml).  The issue expected
    internal forces; the lab measures otherwise.  A uniform force lies in the range of A^T, so the naive command has
    no internal part (its commanded internal force is 0 to 1e-12 of the command); what is wrong is that the team pushes three times
    the command and nobody turns the payload.  At the 5 ms step the tripled gain makes the sampled loop unstable from
    rest: the forces at the grasps grow from rounding noise (sevenfold every 25 ms, measured) to kilonewtons until an
    arm folds at 0.48 s (RMS internal force over the run 1.3 kN; the weighted split's 0.12 N).  At a 2 ms step the
    naive run survives, with the weighted split's internal forces to 1 % (0.1168 against 0.1169 N, measured) and its
    heading left to drift (9.3e-5 rad against 5.6e-10 rad)."""
    naive = _run("team_transport_naive.yaml")
    default = _run("team_transport.yaml")
    assert naive.status["diverged"] and naive.series["t"][-1] < 1.0
    commanded = np.stack([naive.series["force_{}".format(k)] for k in range(3)], axis=1)
    assert naive.metrics["internal_rms_command"] < 1e-12 * float(np.sqrt(np.mean(np.sum(commanded ** 2, axis=(1, 2)))))
    assert naive.metrics["internal_rms_measured"] > 100.0 * default.metrics["internal_rms_measured"]
    fine = {"simulation.dt": 0.002}
    naive_fine, weighted_fine = _run("team_transport_naive.yaml", fine), _run("team_transport.yaml", fine)
    assert not naive_fine.status["diverged"]
    assert abs(naive_fine.metrics["internal_rms_measured"] / weighted_fine.metrics["internal_rms_measured"] - 1) < 0.01
    assert naive_fine.metrics["heading_error_max"] > 100.0 * weighted_fine.metrics["heading_error_max"]


def test_claim_pure_consensus_agrees_on_the_start_velocity_and_the_pinned_variant_on_the_reference():
    """The bases on delayed consensus (paper 2 eq. 61, its ring, T_d = 0.2 s; scenarios/team_transport_consensus.yaml):
    over the first 10 s they agree (disagreement below 5e-3 m/s, measured 7.5e-4) on the velocity they started with,
    zero, not the payload's 0.1 m/s, so the arms stretch until one is singular (measured at 12.4 s: the run stops,
    diverged; near it the disagreement grows to 0.06 m/s).  Pinned to the reference through robot 0
    (team_transport_pinned.yaml), the bases move at the payload's speed (0.097 m/s at the end, measured) and the run
    completes."""
    plain = _run("team_transport_consensus.yaml")
    pinned = _run("team_transport_pinned.yaml")
    assert plain.status["diverged"] and "singular" in plain.status["reason"]
    early = plain.series["t"] <= 10.0
    assert np.max(plain.series["disagreement"][early]) < 5e-3
    assert abs(plain.series["look_ahead_velocity_0"][early][-1, 0]) < 0.02
    assert not pinned.status["diverged"], pinned.status
    assert abs(pinned.series["look_ahead_velocity_0"][-1, 0] - 0.1) < 0.01


def test_six_robots_carry_the_payload_too():
    """N = 6 round a 2 m plate (scenarios/team_transport_six.yaml): the run completes, the object error within the
    default's band (measured 1.1e-5 m), the forces of one level (measured ratio 1.00005)."""
    six = _run("team_transport_six.yaml")
    assert not six.status["diverged"], six.status
    assert six.metrics["object_error_max"] < 5e-5
    assert six.metrics["force_rms_ratio"] < 1.01


def test_the_team_runs_alike_in_both_engines():
    """The closed loop in the lab engine and in pymunk (the default file compares them): the payloads part by at most
    2.2e-6 m over the 15 s run and the grasp forces by 6.0e-3 N (measured; six robots: 3.4e-6 m and 2.9e-3 N, a 20 N
    squeeze: the same 2.2e-6 m and 6.0e-3 N, the squeeze carried alike); bands 3 times those.  The payload moves
    1.35 m and the forces reach 0.54 N (20.3 N with the squeeze), so the engines agree far below what the chapter
    shows."""
    pymunk_world_class()
    for name, path, force in (("team_transport.yaml", 2.2e-6, 6.1e-3), ("team_transport_squeeze.yaml", 2.2e-6, 6.1e-3),
                              ("team_transport_six.yaml", 3.4e-6, 2.9e-3)):
        trace = claim_runs().run(name)
        assert trace.details["compare"]["engine"] == "pymunk" and trace.details["compare"]["reason"] is None
        assert trace.metrics["compare_payload_max"] < 3.0 * path, (name, trace.metrics["compare_payload_max"])
        assert trace.metrics["compare_force_max"] < 3.0 * force, (name, trace.metrics["compare_force_max"])


def test_a_short_or_diverging_team_run_gives_a_clean_payload():
    """A run shorter than the consensus measure's settling time leaves that measure undefined (None, not NaN), and the
    naive split's blow-up, compared in pymunk too, is reported as the run's outcome: the page's worker sends the
    payload as strict JSON (no NaN), so a NaN here would fail the page's re-run instead of reporting it."""
    import json

    from mmlab.worker import widget_payload
    pymunk_world_class()
    short = widget_payload(claim_runs().scenario("team_transport.yaml", {"simulation.duration": 1.0,
                                                                         "simulation.compare_engine": "none"}))
    assert short["metrics"]["velocity_disagreement_max"] is None
    json.dumps(short, allow_nan=False)
    naive = widget_payload(claim_runs().scenario("team_transport_naive.yaml", {"simulation.compare_engine": "pymunk"}))
    assert naive["status"]["diverged"] and "singular" in naive["status"]["reason"]
    json.dumps(naive, allow_nan=False)
