"""The pair_transport kind (lab issue 12): two planar mobile manipulators carry a beam, leader and follower
(thesis sections 6.2-6.3).  The laws, the file format's refusals, the runs in both engines, the claims C18-C22.

Measured on the default scenario (pair_transport.yaml, 50 s, pymunk; the claims' bands in mmlab.claims hold these
with margins): |dF| RMS 6.36 N, peak 15.5 N; the leader's pull RMS 6.36 N, peak 15.5 N; |dM| RMS 0.94 N m; the
largest grasp force 15.5 N (limit 100 N); grasp residual 5.9e-6 m; corr(mu, arm speed) +0.14, corr(mu, base speed)
-0.26; after 5 s the heading difference RMS 0.055 rad, the yaw-rate difference 0.015 rad/s; lowest mu 0.76 (the
arm-only baseline 0.072, base-only 0.064, posture_gain 0 0.13).  The long runs are shared through one
module-scoped claims.Runs; the cross-engine bound uses a 5 s run (the lab engine is the slow one).
"""
import copy
import math
import re

import numpy as np
import pytest
import yaml

from mmlab import claims
from mmlab.control import pair_transport as law
from mmlab.model import planar_manipulator as planar
from mmlab.params import planar_preset
from mmlab.scenarios import ScenarioError, from_dict, load_file
from mmlab.sim import pair_transport as sim
from mmlab.sim.pymunk_world import default_config

from conftest import SCENARIOS, claim_runs, pymunk_world_class

P = planar_preset()
DEFAULT = "pair_transport.yaml"


def raw(name=DEFAULT):
    with open(SCENARIOS / name) as handle:
        return yaml.safe_load(handle)


@pytest.fixture(scope="module")
def runs():
    return claim_runs()


@pytest.fixture(scope="module")
def default_run(runs):
    return runs.run(DEFAULT, claims.NO_COMPARE)


# --- the robot and the laws ------------------------------------------------------------------------------------

def test_the_planar_preset_holds_the_waist_and_the_engines_read_it():
    assert (P.m_waist, P.I_waist) == (2.0, 0.5 * 2.0 * 0.03 ** 2)
    assert "waist" in P.provenance["m_waist"]["ref"] and P.provenance["I_waist"]["source"] == "assumed"
    cfg = default_config(P)
    assert (cfg["m_waist"], cfg["I_waist"], cfg["l_a"], cfg["m_a"]) == (P.m_waist, P.I_waist, P.l_a, P.m_a)


def test_the_float_kinematics_equal_planar_manipulators():
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-2.0, 2.0, 5)
        ee, jac = law.task_kinematics(q, P)
        np.testing.assert_allclose(ee, planar.ee_pose(q, P), atol=1e-14)
        np.testing.assert_allclose(jac, planar.task_jacobian(q, P), atol=1e-14)


def test_the_servo_inverts_the_input_map_and_clips():
    inverse = law.servo_matrix(P)
    from mmlab.model.planar_dynamics import reduced_input_matrix
    np.testing.assert_allclose(reduced_input_matrix(P) @ inverse, np.eye(4), atol=1e-12)
    gains, limits = law.ServoGains(100.0, 10.0, 1.0), law.TorqueLimits(20.0, 30.0)
    tau, saturated = law.servo_torques([0.1, 0.0, 0.0, 0.0], [0.0] * 4, gains, limits, inverse)
    assert not saturated and tau[0] == pytest.approx(0.5 * 0.06 * 10.0) and tau[0] == tau[1]
    tau, saturated = law.servo_torques([100.0, 0.0, 50.0, 0.0], [0.0] * 4, gains, limits, inverse)
    assert saturated and tau[0] == 20.0 and tau[2] == 30.0


def test_the_follower_splits_by_mu_and_its_baselines_hold_what_they_say():
    q = np.array([0.3, -0.5, math.pi / 2, -0.98, 1.32])
    reading = np.array([2.0, -1.0, 0.3])
    for mode in law.REDUNDANCY:
        follower = law.Follower(q, P, law.FollowerSpec(0.003, 0.05, mode, 0.01, 0.0))
        assert np.all(follower.command(q, np.zeros(3)).nu_ref == 0.0)  # F0 is taken at the first step
        step = follower.command(q, reading)
        np.testing.assert_allclose(step.dF, reading)
        assert step.mu == pytest.approx(abs(math.sin(q[4])))
        _, jac = law.task_kinematics(q, P)
        done = np.array(jac) @ step.nu_ref
        if mode == "split":  # the base moves the arm base at (1 - mu) of the twist's velocity, the arm the rest
            mount = planar.arm_base_jacobian(q, P) @ step.nu_ref[:2]
            np.testing.assert_allclose(mount, (1.0 - step.mu) * step.twist[:2], atol=1e-12)
            # the arm's rates: the damped least squares of all three rows (x, y, phi_e: two joints, so a compromise)
            rest = step.twist - np.array(jac)[:, :2] @ step.nu_ref[:2]
            arm = np.array(jac)[:, 2:]
            np.testing.assert_allclose(step.nu_ref[2:], np.linalg.solve(arm.T @ arm + 1e-4 * np.eye(2), arm.T @ rest),
                                       atol=1e-9)
        elif mode == "arm_only":
            assert step.nu_ref[0] == step.nu_ref[1] == 0.0
        else:
            assert step.nu_ref[2] == step.nu_ref[3] == 0.0
            np.testing.assert_allclose(done[:2], step.twist[:2], atol=1e-3)


def test_the_posture_term_moves_the_base_and_leaves_the_end_effector_twist():
    q0 = np.array([0.3, -0.5, math.pi / 2, -0.98, 1.32])
    q = q0 + np.array([0.0, -0.05, 0.0, 0.1, -0.1])  # the base behind its home
    plain = law.Follower(q0, P, law.FollowerSpec(0.003, 0.05, "split", 0.01, 0.0))
    posture = law.Follower(q0, P, law.FollowerSpec(0.003, 0.05, "split", 0.01, 0.5))
    for f in (plain, posture):
        f.command(q0, np.zeros(3))
    a, b = plain.command(q, [1.0, 0.0, 0.0]), posture.command(q, [1.0, 0.0, 0.0])
    _, jac = law.task_kinematics(q, P)
    assert b.nu_ref[0] > a.nu_ref[0] + 0.005  # the base drives forward to its home (0.0082 against 0.0002 m/s)
    np.testing.assert_allclose(np.array(jac)[:2] @ b.nu_ref, np.array(jac)[:2] @ a.nu_ref, atol=5e-3)


def test_the_leaders_reference_starts_at_its_grasp_and_its_rate_is_the_derivative():
    q0 = np.array([-0.3, -0.5, math.pi / 2, 0.98, -1.32])
    leader = law.Leader(q0, P, law.LeaderSpec(0.05, 0.05, 0.05, 0.02, 3.0, (2.0, 100.0, 20.0), 10.0, 0.01))
    p0, _ = leader.ee_reference(0.0)
    np.testing.assert_allclose(p0, planar.ee_pose(q0, P)[:2], atol=1e-15)
    for t in (1.0, 2.9, 5.0, 12.0):
        h = 1e-6
        numeric = (np.array(leader.ee_reference(t + h)[0]) - np.array(leader.ee_reference(t - h)[0])) / (2 * h)
        np.testing.assert_allclose(leader.ee_reference(t)[1], numeric, atol=1e-7)


# --- the file format's refusals and the preflight's warnings -----------------------------------------------------

def refused(data, field, words):
    with pytest.raises(ScenarioError) as caught:
        from_dict(data, "hostile.yaml")
    paths = [p.path for p in caught.value.problems]
    assert field in paths, paths
    message = [p.message for p in caught.value.problems if p.path == field][0]
    for word in words:
        assert word in message, message
    return message


@pytest.mark.parametrize("length, what", [(1.6, "too long"), (0.25, "too short")])
def test_an_object_out_of_reach_is_refused_naming_its_length_and_the_reach(length, what):
    data = raw()
    data["object"]["length"]["value"] = length
    message = refused(data, "object.length", [what, "l_a + l_b = 0.4 m", "from 0.271 to 1.33 m"])
    assert "reach" in message


def test_grasp_points_off_the_object_are_refused():
    data = raw()
    data["object"]["grasp_margin"]["value"] = 0.5
    refused(data, "object.grasp_margin", ["off the object"])
    data["object"]["grasp_margin"]["value"] = -0.1
    refused(data, "object.grasp_margin", [">= 0"])


@pytest.mark.parametrize("mass", [0.0, -2.0])
def test_a_non_positive_mass_is_refused(mass):
    data = raw()
    data["object"]["mass"]["value"] = mass
    refused(data, "object.mass", ["> 0"])


def test_an_unstable_admittance_gain_is_warned_with_both_bounds():
    quiet = load_file(SCENARIOS / DEFAULT)
    assert sim.preflight(quiet) == []
    params = sim.robot_params(quiet.values)
    q0 = planar.split_chain_coordinates(sim.start(quiet.values, params).coordinates, 2)[0][1]
    gains = law.ServoGains(100.0, 10.0, 1.0)
    # the derived quasi-static bound: rho(K D_ee) = 1 between K_F = 0.003 and 0.004 (K_M at its default 0.05)
    assert law.admittance_loop_radius(q0, gains, params, 0.003, 0.05) < 1.0 < law.admittance_loop_radius(
        q0, gains, params, 0.004, 0.05)
    loud = load_file(SCENARIOS / DEFAULT, {"follower.force_gain": 0.01})
    (warning,) = sim.preflight(loud)
    assert warning.path == "follower.force_gain"
    assert "between 0.03 and 0.05 m/(N s)" in warning.message and "rho(K D_ee) = 2.17" in warning.message
    (warning,) = sim.preflight(load_file(SCENARIOS / DEFAULT, {"follower.moment_gain": 0.5}))
    assert warning.path == "follower.moment_gain" and "between 0.4 and 0.8" in warning.message
    (warning,) = sim.preflight(load_file(SCENARIOS / DEFAULT, {"servo.leader.D_q": 200.0}))
    assert warning.path == "servo.leader.D_q"


def test_the_measured_instability_bound_holds():
    """Below the measured band the run holds the beam; at its top it drops it within a tenth of a second."""
    low, high, _ = sim.MEASURED_UNSTABLE["force_gain"]
    held = sim.run(load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{
        "follower.force_gain": low, "simulation.duration": 1.0})))
    lost = sim.run(load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{
        "follower.force_gain": high, "simulation.duration": 1.0})))
    assert not held.metrics["dropped"]
    assert lost.metrics["dropped"] and lost.metrics["dropped_at"] < 0.2


def test_a_run_that_loses_the_object_says_when():
    trace = sim.run(load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{
        "simulation.drop_force": 3.0, "simulation.duration": 5.0})))
    status = trace.status
    assert status["diverged"] and trace.metrics["dropped"]
    assert status["diverged_at"] == trace.metrics["dropped_at"] == pytest.approx(trace.series["t"][-1])
    assert 0.0 < status["diverged_at"] < 5.0
    assert "the object was dropped at t = {:.3f} s".format(status["diverged_at"]) in status["reason"]
    assert "limit 3 N" in status["reason"]
    assert all(np.all(np.isfinite(v)) for v in trace.series.values())


# --- the runs -------------------------------------------------------------------------------------------------

def test_the_default_run_has_the_contracts_series(default_run):
    s, n = default_run.series, len(default_run.series["t"])
    assert n == 10001 and s["t"][-1] == pytest.approx(50.0)
    shapes = {"q_leader": 5, "q_follower": 5, "nu_leader": 4, "nu_follower": 4, "beam": 3, "ee_leader": 3,
              "ee_follower": 3, "wrench_leader": 3, "wrench_follower": 3, "wrench_world_leader": 3,
              "wrench_world_follower": 3, "dF": 3, "nu_ref_follower": 4, "nu_ref_leader": 4, "tau_leader": 4,
              "tau_follower": 4, "slip": 2, "ee_ref_leader": 2}
    for name, width in shapes.items():
        assert s[name].shape == (n, width), name
    for name in ("mu", "w", "arm_speed", "base_speed", "grasp_residual"):
        assert s[name].shape == (n,), name
    assert np.all(s["wrench_leader"][0] == 0.0) and np.all(s["dF"][0] == 0.0)
    np.testing.assert_allclose(s["wrench_world_follower"][1:, :2], planar.wrench_in_wrist_frame(
        s["wrench_follower"][1:], -s["ee_follower"][1:, 2])[:, :2], atol=1e-9)
    assert default_run.details["snapshots"] == [0.0, 13.0, 50.0] and default_run.metrics["engine"] == "pymunk"


def test_the_payload_is_json_and_has_the_views(default_run):
    import json
    from mmlab.viz.registry import payload_builder
    scenario = load_file(SCENARIOS / DEFAULT, claims.NO_COMPARE)
    out = payload_builder("pair_transport")(scenario, default_run)
    json.dumps(out, allow_nan=False)
    assert {"topdown", "3d", "dF", "mu", "metrics"} <= set(out["views"])
    assert out["views"]["topdown"]["snapshots"] == [0.0, 13.0, 50.0]
    assert all("pymunk" in item["label"] for item in out["views"]["metrics"]["items"])


def test_the_posture_term_keeps_the_arm_from_stretching_and_the_thesis_law_still_runs(default_run):
    """20 s with posture_gain 0 (the thesis's law) against the default's 50 s: lowest mu 0.13 and 0.76 (measured)."""
    plain = sim.run(load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{
        "follower.posture_gain": 0.0, "simulation.duration": 20.0})))
    assert not plain.metrics["dropped"]
    assert plain.metrics["mu_min"] < 0.5 < 0.7 < default_run.metrics["mu_min"]


def test_both_engines_agree_on_the_beams_path_and_the_wrenches():
    """The default scenario, 5 s, in both engines (compare_engine).  Measured: the beam 3.9e-4 m apart after 0.25 m,
    the grasp forces at most 1.3 N apart (in the first steps, where pymunk's substeps and RK4's stages see the
    servo's first command differently; 0.06 N after the first second); bounds: 3x those."""
    trace = sim.run(load_file(SCENARIOS / DEFAULT, {"simulation.duration": 5.0}))
    m, c = trace.metrics, trace.details["compare"]
    assert c["engine"] == "lab" and len(c["t"]) == len(trace.series["t"])
    assert m["compare_beam_max"] < 1.2e-3
    assert m["compare_wrench_max"] < 4.0
    late = trace.series["t"] >= 1.0
    assert np.max(np.abs(trace.series["wrench_follower"][late, :2] - c["wrench_follower"][late, :2])) < 0.2
    moved = np.hypot(*(trace.series["beam"][-1, :2] - trace.series["beam"][0, :2]))
    assert moved > 0.2


def test_a_missing_comparison_engine_is_a_warning(monkeypatch):
    from mmlab.sim import pymunk_world
    data = raw()
    data["simulation"]["engine"], data["simulation"]["compare_engine"] = "lab", "pymunk"
    data["simulation"]["duration"]["value"] = 0.05

    def missing(config=None):
        raise pymunk_world.PymunkMissing("no pymunk here")

    monkeypatch.setattr(sim, "PymunkPairWorld", missing)
    trace = sim.run(from_dict(data))
    assert "compare" not in trace.details
    assert [w.path for w in trace.warnings] == ["simulation.compare_engine"]


def test_the_variants_run_and_refuse_what_they_should():
    for name in ("pair_transport_turn.yaml", "pair_transport_arm_only.yaml", "pair_transport_base_only.yaml"):
        scenario = load_file(SCENARIOS / name, {"simulation.duration": 0.05})
        assert scenario.kind == "pair_transport"
    data = copy.deepcopy(raw())
    data["simulation"]["compare_engine"] = "pymunk"
    refused(data, "simulation.compare_engine", ["same engine"])


# --- the claims C18-C22 ---------------------------------------------------------------------------------------

def test_c18_the_follower_keeps_df_bounded(runs):
    m = claims.measure("C18", runs)
    assert m.holds, m.failed
    assert 4.0 < m.values["dF_rms"] < 9.0 and m.values["dF_peak"] < claims.DF_PEAK_BOUND  # 6.36 N, 15.5 N


def test_c19_the_object_is_never_dropped(runs):
    m = claims.measure("C19", runs)
    assert m.holds, m.failed
    assert m.values["wrench_peak"] < 0.3 * m.values["drop_force"]


def test_c20_mu_goes_with_the_arm_and_against_the_base(runs):
    m = claims.measure("C20", runs)
    assert m.holds, m.failed
    assert m.values["corr_mu_arm"] > 0.05 and m.values["corr_mu_base"] < -0.1  # +0.14, -0.26


def test_c21_the_followers_base_follows_the_leaders(runs):
    m = claims.measure("C21", runs)
    assert m.holds, m.failed


def test_c22_what_the_split_buys(runs):
    m = claims.measure("C22", runs)
    assert m.holds, m.failed
    assert not any(m.values[k]["dropped"] for k in ("split", "arm_only", "base_only"))


# --- the fast path and the page's live settings (lab issue 12, "Performance") ------------------------------------

def test_the_float_twins_equal_the_laws():
    """Each law's float twin (command_floats, servo_torques_floats, the written-out DLS and split) against its
    NumPy form over random states and readings: the same arithmetic, so equal to rounding (1e-13)."""
    from mmlab.control.resolved_rate import dls_rates, split_rates
    rng = np.random.default_rng(12)
    inverse, rows = law.servo_matrix(P), law.servo_rows(P)
    limits = law.TorqueLimits(20.0, 30.0)
    for _ in range(40):
        q0 = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3), -0.98, 1.32])
        q = (q0 + rng.uniform(-0.3, 0.3, 5)).tolist()
        spec = law.LeaderSpec(0.05, 0.05, 0.05, float(rng.choice([0.0, 0.02])), 2.0, (2.0, 100.0, 20.0), 10.0, 0.01)
        leader_a, leader_b = law.Leader(q0, P, spec), law.Leader(q0, P, spec)
        t = float(rng.uniform(0.0, 5.0))
        nu_a, p_a = leader_a.command(t, np.array(q))
        nu_b, p_b = leader_b.command_floats(t, q)
        np.testing.assert_allclose(nu_b, nu_a, rtol=0, atol=1e-13)
        np.testing.assert_allclose(p_b, p_a, rtol=0, atol=1e-13)
        assert all(type(v) is float for v in nu_b + tuple(p_b))  # NumPy scalars would slow the loop several times
        reading = rng.uniform(-5, 5, 3).tolist()
        for mode in law.REDUNDANCY:
            fspec = law.FollowerSpec(0.003, 0.05, mode, 0.01, float(rng.choice([0.0, 0.5])))
            follower_a, follower_b = law.Follower(q0, P, fspec), law.Follower(q0, P, fspec)
            follower_a.command(np.array(q), [0.5, -0.2, 0.1])  # F0
            follower_b.command_floats(q, [0.5, -0.2, 0.1])
            step = follower_a.command(np.array(q), reading)
            nu_f, df, twist, mu, w = follower_b.command_floats(q, reading)
            np.testing.assert_allclose(nu_f, step.nu_ref, rtol=0, atol=1e-13)
            np.testing.assert_allclose(df, step.dF, rtol=0, atol=1e-13)
            np.testing.assert_allclose(twist, step.twist, rtol=0, atol=1e-13)
            assert (mu, w) == pytest.approx((step.mu, step.w), abs=1e-15)
        gains = law.ServoGains(1000.0, 100.0, 20.0)
        nu_ref, nu = rng.uniform(-0.05, 0.05, 4), rng.uniform(-0.05, 0.05, 4)
        tau_a, sat_a = law.servo_torques(nu_ref, nu, gains, limits, inverse)
        tau_b, sat_b = law.servo_torques_floats(nu_ref.tolist(), nu.tolist(), gains, limits, rows)
        np.testing.assert_allclose(tau_b, tau_a, rtol=0, atol=1e-13)
        assert sat_a == sat_b
        _, jac = law.task_kinematics(q, P)
        velocity = tuple(rng.uniform(-0.1, 0.1, 3))
        arm = tuple(row[2:] for row in jac)
        np.testing.assert_allclose(law._dls_3x2(arm, velocity, 0.01), dls_rates(arm, velocity, 0.01), atol=1e-13)
        np.testing.assert_allclose(law._split_floats(q[2], jac, velocity, 0.7, 0.01, P.arm_offset),
                                   split_rates(q, jac, velocity, 0.7, 0.01, P.arm_offset), atol=1e-13)
    tau, saturated = law.servo_torques_floats([100.0, 0.0, 50.0, 0.0], [0.0] * 4, gains, limits, rows)
    assert saturated and tau[0] == 20.0 and tau[2] == 30.0


def _recorded_difference(a, b):
    assert set(a) == set(b)
    for key in a:
        assert a[key].shape == b[key].shape, key
    return max(float(np.max(np.abs(a[key].astype(float) - b[key].astype(float)))) for key in a)


def test_the_fast_path_reproduces_the_numpy_path():
    """The default scenario's whole 50 s lab-engine run (the page's engine) on the fast path against the NumPy
    reference path (simulate_reference: the laws' NumPy forms, the engine's step()): every recorded series equal
    to 1e-9 (measured: 0, the same arithmetic); the variants and pymunk (the bake's engine) over 5 s likewise."""
    values = load_file(SCENARIOS / DEFAULT, claims.NO_COMPARE).values
    fast, slow = sim.simulate(values, "lab"), sim.simulate(values, "lab", fast=False)
    assert len(fast[0]["t"]) == 10001 and fast[1:] == slow[1:]
    assert _recorded_difference(fast[0], slow[0]) < 1e-9
    for name in ("pair_transport_turn.yaml", "pair_transport_arm_only.yaml", "pair_transport_base_only.yaml"):
        values = load_file(SCENARIOS / name, dict(claims.NO_COMPARE, **{"simulation.duration": 5.0})).values
        assert _recorded_difference(sim.simulate(values, "lab")[0], sim.simulate(values, "lab", fast=False)[0]) < 1e-9
    pymunk_world_class()  # pymunk needed (under CI: must be there)
    values = load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{"simulation.duration": 5.0})).values
    fast, slow = sim.simulate(values, "pymunk"), sim.simulate(values, "pymunk", fast=False)
    assert np.max(np.abs(fast[0]["slip"])) > 0.0  # pymunk's measured slip, recorded the same way
    assert _recorded_difference(fast[0], slow[0]) < 1e-9


def test_the_fast_path_refuses_a_non_finite_command_as_the_reference_does():
    values = load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{"simulation.duration": 0.1})).values
    values = copy.deepcopy(values)
    values["leader"]["ee_gain"] = float("nan")
    for fast in (True, False):  # a NaN command reaches the engine, which refuses it, on both paths
        with pytest.raises(ValueError, match="tau: every entry must be finite"):
            sim.simulate(values, "lab", fast=fast)


LIVE_NOTE = re.compile(r"measured on (\S+) over its first ([0-9.]+) s, the ([0-9.]+) ms step moves the beam's path by "
                       r"at most ([0-9.]+) mm and the follower's \|dF\| by ([0-9.]+) N RMS against the ([0-9.]+) ms step "
                       r"\(both in the lab engine\)")


def _decimals(text):
    return len(text.split(".")[1]) if "." in text else 0


@pytest.mark.parametrize("name", [DEFAULT, "pair_transport_turn.yaml"])
def test_the_live_settings_cost_what_their_note_says(name):
    """simulation.live's note: its figures measured again with the lab's code (the real controller, the lab
    engine at the live step against the baked 5 ms step, over the live horizon).  Measured: the default 0.079 mm
    and 0.064 N RMS over 20 s, the turn 0.079 mm and 0.053 N RMS over 30 s; the metrics move by at most 0.017 N
    (dF_peak), a 1e-3 fraction of the 6.4 N RMS."""
    scenario = load_file(SCENARIOS / name)
    live, own = scenario.get("simulation.live"), scenario.get("simulation")
    found = LIVE_NOTE.fullmatch(live["note"])
    assert found, live["note"]
    file, horizon, step, path_mm, df_rms, baked_step = found.groups()
    assert file == name and float(horizon) == live["duration"] and float(step) == live["dt"] * 1e3
    assert float(baked_step) == own["dt"] * 1e3 == 5.0  # the baked run's own step is left as it was
    lab = dict(claims.NO_COMPARE, **{"simulation.engine": "lab", "simulation.duration": live["duration"]})
    fine = sim.run(load_file(SCENARIOS / name, lab))
    coarse = sim.run(load_file(SCENARIOS / name, dict(lab, **{"simulation.dt": live["dt"]})))
    assert not coarse.status["diverged"] and coarse.series["t"][-1] == pytest.approx(live["duration"])
    assert not [w for w in coarse.warnings if w.path.startswith("servo.")]  # the servos' sampled loop: stable
    cost = sim.step_accuracy(fine, coarse)
    assert cost["ratio"] == 2 and cost["horizon"] == pytest.approx(live["duration"])
    assert round(cost["beam_path_max"] * 1e3, _decimals(path_mm)) == float(path_mm)
    assert round(cost["dF_rms_difference"], _decimals(df_rms)) == float(df_rms)
    assert abs(cost["metrics"]["dF_rms"]) < 2e-3 and abs(cost["metrics"]["dF_peak"]) < 0.02
    assert abs(cost["metrics"]["follower_heading_oscillation"]) < 1e-4 and abs(cost["metrics"]["mu_min"]) < 1e-4


def test_the_next_step_up_is_unstable_which_is_why_the_live_step_is_10_ms():
    """simulation.live.dt's provenance: at 12.5 ms the beam drops after about 15 s; at 15 and 20 ms the servo warning (2.04,
    2.73); pymunk at 10 ms drops the beam at 0.12 s (so the live settings are the lab engine's only)."""
    scenario = load_file(SCENARIOS / DEFAULT)
    why = scenario.provenance["simulation.live.dt"]["why"]
    lab = dict(claims.NO_COMPARE, **{"simulation.engine": "lab"})
    trace = sim.run(load_file(SCENARIOS / DEFAULT, dict(lab, **{"simulation.dt": 0.0125, "simulation.duration": 20.0})))
    assert trace.metrics["dropped"]
    # an unstable run's drop time moves with the last bits of rounding (15.50 s and 15.55 s were both seen as the
    # kernel's sums were regrouped): the provenance says "about 15 s", held here to the second
    assert "at 12.5 ms the beam drops after about 15 s" in why and 14.5 < trace.metrics["dropped_at"] < 16.5
    for dt in (0.015, 0.02):
        warned = [w for w in sim.preflight(load_file(SCENARIOS / DEFAULT, dict(lab, **{"simulation.dt": dt})))
                  if w.path.startswith("servo.leader")]
        gain = float(re.search(r"dt W D = ([0-9.]+)", warned[0].message).group(1))
        assert "at {:g} ms".format(dt * 1e3) in why and "{:.2f}".format(gain) in why
    pymunk_world_class()  # pymunk needed (under CI: must be there)
    trace = sim.run(load_file(SCENARIOS / DEFAULT, dict(claims.NO_COMPARE, **{"simulation.dt": 0.01,
                                                                             "simulation.duration": 1.0})))
    assert trace.metrics["dropped"]
    assert "pymunk at 10 ms drops the beam at {:.2f} s".format(trace.metrics["dropped_at"]) in why
    assert scenario.get("simulation.live.engine") == "lab"
