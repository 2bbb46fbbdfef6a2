"""The base's torque-level controllers: the model they run on, their parts, and the thesis's claims C6-C10, C16.

Claims are numbered as in the sources chapter (sources.html#claims-as-tests); the tolerances are the lab's
suggested checks (not thesis numbers: the thesis reports none). A claim's quantities are measured by
mmlab.claims, which gives the results chapter's verdicts from the same functions; the bands are asserted here.
"""
import math

import numpy as np
import pytest

from mmlab import claims, dynamics
from mmlab.control.backstepping import (kanayama_command_rate_unchecked,
                                        kanayama_command_unchecked, tracking_error_unchecked)
from mmlab.control.sliding_mode import robust_term, sliding_mode_force
from mmlab.sim._kernel import backstepping_floats, base_acceleration, closed_form_rate, locked_base
from mmlab.params import preset
from mmlab.scenarios import ScenarioError, load_file
from mmlab.sim import reference
from mmlab.sim import preflight, run

from conftest import SCENARIOS, claim_runs

CIRCLE = SCENARIOS / "base_smc_cmac_circle.yaml"
OFFSET = {"initial_offset.along": -0.2, "initial_offset.lateral": -0.2, "initial_offset.heading": 0.3}


def circle_run(**overrides):
    return run(load_file(CIRCLE, overrides))


# --- the plant -------------------------------------------------------------------------------

@pytest.mark.parametrize("name, arm", [("thesis-ugv", (0.0, 0.0, 0.0)), ("thesis", (0.4, 0.7, -1.1))])
def test_locked_base_equals_the_full_model_with_the_arm_held(name, arm):
    params = preset(name).replace(track_viscous=0.02, track_coulomb=0.3)
    model = locked_base(params, arm)
    rng = np.random.RandomState(5)
    for _ in range(20):
        v, omega = rng.uniform(-1, 1, 2)
        tau = rng.uniform(-5, 5, 2)
        q = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)] + list(arm))
        nu = np.array([v, omega, 0.0, 0.0, 0.0])
        # the arm held: solve the first two rows of the reduced model with dq = 0
        mbar, hbar, ebar = dynamics.reduced(q, nu, params)
        rates = dynamics.actuator_rates(nu, params)
        friction = ebar @ dynamics.actuator_friction(rates, params)
        rhs = (ebar[:2, :2] @ tau) - hbar[:2] - friction[:2]
        expected = np.linalg.solve(mbar[:2, :2], rhs)
        np.testing.assert_allclose(base_acceleration(model, v, omega, tau[0], tau[1]), expected, rtol=1e-10,
                                   atol=1e-12)
        fast = closed_form_rate(model)(0.0, [0.0, 0.0, q[2], v, omega], tau)
        np.testing.assert_allclose(fast[3:], expected, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(fast[:3], [v * math.cos(q[2]), v * math.sin(q[2]), omega], rtol=1e-15)


def test_bare_base_matches_the_digest_closed_form():
    # the bare base (sources.html#base-dynamics): Mbar = [[m, 0], [0, I + m d^2]], hbar = [-m d omega^2, m d v omega]
    params = preset("thesis-ugv")
    model = locked_base(params)
    m, d = params.m_base, params.arm_offset
    np.testing.assert_allclose(model.mass_matrix, [[m, 0.0], [0.0, params.I_base + m * d * d]], rtol=1e-14)
    np.testing.assert_allclose(model.bias_ww, [-m * d, 0.0], atol=1e-12)
    np.testing.assert_allclose(model.bias_vw, [0.0, m * d], atol=1e-12)
    np.testing.assert_allclose(model.bias_vv, [0.0, 0.0], atol=1e-12)


# --- the reference and the backstepping command's rate ---------------------------------------

def test_spiral_reference_derivatives_and_end_point():
    t = np.linspace(0.0, 26.0, 26001)
    ref = reference.spiral(t, 0.462, 4.467 / 26.0)
    dt = t[1] - t[0]
    x, y, theta = ref.pose.T
    xdot, ydot = np.gradient(x, dt), np.gradient(y, dt)
    inner = slice(5, -5)
    np.testing.assert_allclose(np.hypot(xdot, ydot)[inner], ref.velocity[inner, 0], rtol=1e-5, atol=1e-8)
    np.testing.assert_allclose(np.gradient(theta, dt)[inner], ref.velocity[inner, 1], rtol=1e-5)
    np.testing.assert_allclose(np.gradient(ref.velocity[:, 0], dt)[inner], ref.acceleration[inner, 0], rtol=1e-4,
                               atol=1e-8)
    np.testing.assert_allclose(np.gradient(ref.velocity[:, 1], dt)[inner], ref.acceleration[inner, 1], rtol=1e-4,
                               atol=1e-8)
    # the heading is the direction of travel
    np.testing.assert_allclose(np.cos(theta[inner]) * ydot[inner] - np.sin(theta[inner]) * xdot[inner], 0.0,
                               atol=1e-6)
    # sources.html#spiral-reference: ends at the thesis's (-0.5, -2) m
    np.testing.assert_allclose(ref.pose[-1, :2], [-0.500, -2.002], atol=2e-3)


def test_command_rate_is_the_time_derivative_of_the_command_along_a_run():
    scenario = load_file(SCENARIOS / "base_smc_cmac_spiral.yaml", OFFSET)
    s = run(scenario).series
    gains = (2.0, 4.0, 4.0)
    t = s["t"]
    ref = reference.spiral(t, scenario.get("reference.pitch"), scenario.get("reference.angle_rate"))
    command = kanayama_command_unchecked(s["error"], s["reference_velocity"], gains)
    rate = kanayama_command_rate_unchecked(s["error"], s["nu"], s["reference_velocity"], ref.acceleration, gains)
    numeric = np.gradient(command, t, axis=0)
    inner = slice(10, -10)
    scale = np.max(np.abs(rate[inner]), axis=0)
    assert np.max(np.abs(numeric[inner] - rate[inner]) / scale) < 0.02  # a 10 ms grid's difference quotient


def test_float_backstepping_equals_the_array_functions():
    rng = np.random.RandomState(8)
    for _ in range(50):
        pose, ref_pose = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
        nu, ref_v, ref_a = rng.uniform(-1, 1, 2), rng.uniform(0, 1, 2), rng.uniform(-1, 1, 2)
        gains = tuple(rng.uniform(0.5, 5, 3))
        error, command, rate = backstepping_floats(pose, nu, ref_pose, ref_v, ref_a, gains)
        e = tracking_error_unchecked(pose, ref_pose)
        np.testing.assert_allclose(error, e, rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(command, kanayama_command_unchecked(e, ref_v, gains), rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(rate, kanayama_command_rate_unchecked(e, nu, ref_v, ref_a, gains), rtol=1e-12,
                                   atol=1e-13)


def test_robust_term_and_its_boundary_layer():
    s = [0.3, -0.4]
    assert robust_term(s, 2.0, 0.0) == pytest.approx([1.2, -1.6])  # d_max s/|s|: magnitude d_max
    inside = robust_term([0.003, -0.004], 2.0, 0.05)
    assert math.hypot(*inside) == pytest.approx(2.0 * 0.005 / 0.055)  # linear inside the layer: no chattering
    assert robust_term([0.0, 0.0], 2.0, 0.05) == [0.0, 0.0]
    total, feedback = sliding_mode_force([1.0, 2.0], s, [10.0, 20.0], 0.0, 0.05)
    assert total == pytest.approx([4.0, -6.0]) and feedback == pytest.approx([3.0, -8.0])


# --- the thesis's claims: measured by mmlab.claims (the results chapter's verdicts), banded here --------------

RUNS = claim_runs()  # shared by the session; each scenario run once for this module's claims (C7 and C10 share S8-1)


@pytest.mark.parametrize("radius", [0.5, 1.0, 2.0])
def test_c6_sliding_mode_with_the_cmac_settles_below_1cm_and_001rad_with_disturbances(radius):
    # C6: S8-1's controller (sliding mode with the CMAC) converges on the circle at every radius tried,
    # with the disturbances and the heavier real robot on; the lab's band: 1 cm, 0.01 rad after a 10 s transient
    measured = claims.circle_at(RUNS, radius)
    v = measured.values
    assert v["disturbs_push_and_turn"] and v["mass_scale"] != 1.0
    assert v["feedforward"] == "cmac"
    assert not v["diverged"]
    # measured after 10 s (R = 0.5, 1, 2 m): 8.54, 8.17, 8.21 mm and 7.72, 3.10, 3.32 mrad (with the tracks'
    # sines in phase, a push and no turn: 9.32, 8.99, 8.91 mm and 4.70, 1.15, 0.75 mrad; a quarter period
    # apart, 12.4 mrad at R = 0.5 m, outside the band)
    assert v["position_max"] < 0.01 and v["heading_max"] < 0.01
    # the band alone does not need the CMAC: sliding mode alone stays in it too (8.93, 8.64, 8.76 mm and
    # 8.73, 6.54, 6.53 mrad). What the CMAC adds, at every radius: after the transient its position RMS is
    # 0.937, 0.938, 0.938 of sliding mode alone's (seeds 2 and 3 of its hash: 0.84-0.93) and its largest
    # heading error 0.885, 0.474, 0.509 (seeds 2, 3: 0.40-0.85); with the CMAC off both ratios are 1
    assert v["rms"] < 0.98 * v["alone_rms"]
    assert v["heading_max"] < 0.9 * v["alone_heading_max"]
    assert measured.holds, measured.failed  # the results chapter's verdict rests on the same band


def test_c7_circle_completes_the_turn_to_the_stated_final_pose():
    measured = claims.measure("C7", RUNS)
    v = measured.values
    assert v["reference_final_heading"] == pytest.approx(6.5, abs=1e-9)  # thesis: final theta = 6.5 rad
    assert v["final_heading"] == pytest.approx(6.5, abs=0.01)
    # (0, 0) "about the origin": the reference at 6.5 rad is 0.22 m past it; the base is within 1 cm of it
    assert v["end_off_reference"] < 0.01
    assert v["end_off_origin"] < 0.25
    assert measured.holds, measured.failed


def test_c8_spiral_errors_bounded_and_orientation_error_the_largest():
    measured = claims.measure("C8", RUNS)
    v = measured.values
    assert not v["diverged"]
    ex, ey = v["ex"], v["ey"]
    assert max(ex, ey) < 0.03  # bounded: a few centimetres on a 2 m spiral (measured 9.15 and 9.45 mm)
    # like with like: each error as the length it weighs in Kanayama's V = (e_x^2 + e_y^2)/2 + (1 - cos e3)/K2
    # [m^2], the measure the backstepping design drives down; its heading term is l^2/2 with
    # l = 2 sin(|e3|/2)/sqrt(K2), 0.5 m per rad at K2 = 4 1/m^2 (the thesis's Fig. 8.7 plots rad against m)
    heading_length = v["heading_length"]
    # measured: 12.37 mm (24.7 mrad, at the spiral's tight start) against 9.15 and 9.45 mm, x 1.31; with the
    # along-track gain K1 halved to 1 the margin falls to x 1.09 (12.24 against 10.85 and 11.27 mm), which rad
    # against m (24.5 against 11.3, x 2.2) hardly shows (with the tracks' disturbances in phase, a push and no
    # turn, the position errors dominated there: 11.28 against 12.05 mm)
    assert heading_length > ex and heading_length > ey
    assert v["end_off"] < 0.02  # it arrives at the stated (-0.5, -2)
    assert measured.holds, measured.failed


def test_c9_lap_error_falls_lap_by_lap_while_the_cmac_learns():
    measured = claims.measure("C9", RUNS)  # three laps from the offset start, the CMAC from zero
    laps = measured.values["laps"]
    assert len(laps) == 3
    # lap 0 holds the start transient (38.2 mm RMS against 5.5 mm after it), so it is not compared; the laps
    # after it repeat the same reference and disturbance, and differ by what the CMAC has learned.
    # measured: 5.581 then 5.432 mm, x 0.973 (seeds 2-5 of the CMAC's hash: x 0.959-0.969; over six laps it
    # keeps falling, x 0.97-0.98 a lap); with the CMAC off the two laps repeat to 3e-9 m (x 1.0000005). With the
    # tracks' sines a quarter period apart (more turn) the ratio is 0.983, over the 0.98 below
    assert laps[2] < 0.98 * laps[1]
    # and what it learned is an improvement: sliding mode alone repeats 6.180 mm a lap; the CMAC's second
    # lap is 0.879 of it
    alone = measured.values["alone"]
    assert laps[2] < 0.95 * alone[2]
    assert measured.values["weight_norm_final"] > 0.0 and measured.values["cmac_clipped_share"] == 0.0
    assert measured.holds, measured.failed


def test_c10_the_cmac_pretrained_offline_beats_sliding_mode_alone_and_the_kinematic_baseline():
    # C10 as the lab shows it: for the CMAC pretrained on the nominal model before the run (S8-1's setting).
    # measured RMS against sliding mode alone: 0.773 pretrained and learning online, 0.769 pretrained and
    # frozen, 0.954 for a CMAC that starts from zero and learns only online (which the 5 % below fails)
    measured = claims.measure("C10", RUNS)
    v = measured.values
    assert v["mass_scale"] != 1.0 and v["disturbs_push_and_turn"]
    assert v["same_disturbance"]  # like for like: the kinematic baseline has the same disturbance
    assert v["with_cmac"] < 0.95 * v["alone"]  # at least 5 % better (measured 5.73 mm against 7.41 mm)
    assert v["alone"] < 0.5 * v["kinematic"]  # measured 7.41 mm against 38.4 mm (x 0.19)
    assert v["exact"] <= v["with_cmac"]  # the exact model is the best case
    assert v["pretraining"] == "nominal_model"  # the claim's CMAC
    assert measured.holds, measured.failed
    # where the claim stops (the results chapter's "partly"): the CMAC from zero, and the spiral
    assert v["from_zero"] > 0.95 * v["alone"] and v["spiral_with_cmac"] > 0.95 * v["spiral_alone"]


def test_c16_lyapunov_decreases_wherever_s_is_outside_its_ultimate_bound():
    measured = claims.measure("C16", RUNS)
    v = measured.values
    assert v["outside"] > 20  # the check bites: the start and the disturbance peaks
    assert v["falls"] == v["outside"]  # V_s falls at every step where |s| exceeds 1.2 times its bound
    assert measured.holds, measured.failed


def test_saturation_is_reported():
    trace = circle_run(**dict(OFFSET, **{"controller.torque_limit": 1.0}))
    m = trace.metrics
    assert m["saturated_share"] > 0.0 and "torque limit clipped" in m["saturation_note"]
    assert m["torque_max"] <= 1.0 + 1e-12


def test_cmac_inputs_outside_their_ranges_are_counted():
    trace = circle_run(**{"controller.cmac.input_range.speed": 0.1})
    assert trace.metrics["cmac_clipped_share"] > 0.9  # v_c is about 0.25 m/s throughout


# --- bad input ---------------------------------------------------------------------------------

def problems_of(overrides, path=CIRCLE):
    with pytest.raises(ScenarioError) as caught:
        load_file(path, overrides)
    return [(p.path, p.message) for p in caught.value.problems]


def test_a_circle_reference_refuses_spiral_fields():
    found = problems_of({"reference.pitch": 0.4})
    assert ("reference.pitch", "not used by a circle reference; remove it") in found


def test_the_cmac_section_is_needed_for_a_cmac_feedforward(tmp_path):
    text = CIRCLE.read_text()
    start = text.index("  cmac:\n")
    end = text.index("  torque_limit:")
    broken = tmp_path / "no_cmac.yaml"
    broken.write_text(text[:start] + text[end:])
    with pytest.raises(ScenarioError) as caught:
        load_file(broken)
    assert [p.path for p in caught.value.problems] == ["controller.cmac"]
    assert "needed by a sliding_mode controller" in caught.value.problems[0].message


def test_an_arm_with_mass_must_say_where_it_is_locked():
    found = problems_of({"robot.preset": "thesis"})
    assert found == [("locked_arm", "needed: the thesis preset's arm has mass, and where it is held changes the "
                                    "base's inertia")]


def test_stability_conditions_give_warnings():
    scenario = load_file(CIRCLE, {"controller.feedback_gain.v": 12000.0, "controller.boundary_layer": 0.0})
    paths = [w.path for w in preflight(scenario)]
    assert "controller.feedback_gain.v" in paths and "controller.boundary_layer" in paths
    message = next(w.message for w in preflight(scenario) if w.path == "controller.feedback_gain.v")
    # 12000 N s/m x 0.01 s over the nominal 50 kg
    assert message.startswith("the sampled loop's gain dt M^-1 K reaches 2.40 with the control period 0.01 s, "
                              "mostly in the v channel")
    assert not preflight(load_file(CIRCLE))


def test_the_pretraining_cache_changes_nothing_but_the_time():
    from mmlab.sim import pretraining

    pretraining.clear()
    circle_run()  # trains, and caches for the same designer's setup
    changed = {"disturbance.amplitude.tau_L": 1.0, "disturbance.phase.tau_L": 3.0, "plant.mass_scale": 1.5}
    cached = circle_run(**changed).metrics
    pretraining.clear()
    fresh = circle_run(**changed).metrics
    assert cached == fresh
    # a change the designer would see (the gains) trains again
    retrained = circle_run(**{"controller.gains.K1": 1.0}).metrics
    pretraining.clear()
    assert retrained == circle_run(**{"controller.gains.K1": 1.0}).metrics
