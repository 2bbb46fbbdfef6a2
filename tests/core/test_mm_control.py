"""The mobile manipulator's tracking controller: redundancy resolution, and the thesis's claims C3, C11-C14.

Claims as labelled in the sources chapter (sources.html#claims-as-tests); the bands are the lab's (the thesis reports
no numbers). C11-C14's quantities are measured by mmlab.claims, which gives the results chapter's verdicts from the
same functions; the bands are asserted here.
"""
import math

import numpy as np
import pytest

from mmlab import claims, kinematics
from mmlab.control.resolved_rate import dls_rates, null_space_motion, pseudo_inverse_rates, split_rates
from mmlab.sim._kernel import manipulability_and_gradient, task_kinematics_floats
from mmlab.model import arm
from mmlab.params import preset
from mmlab.scenarios import ScenarioError, load_file
from mmlab.sim.ee_reference import cornered_path, smooth_curve
from mmlab.sim import preflight, run

from conftest import SCENARIOS, claim_runs

PARAMS = preset("thesis")
CASE_I = SCENARIOS / "mm_case1_smooth.yaml"
CASE_II = SCENARIOS / "mm_case2_corners.yaml"


def random_q(rng):
    return np.concatenate((rng.uniform(-2, 2, 2), rng.uniform(-math.pi, math.pi, 1), rng.uniform(-1, 1, 1),
                           rng.uniform(0.2, 1.4, 1), rng.uniform(-2.5, -0.3, 1)))


def test_float_task_kinematics_equal_the_model():
    rng = np.random.RandomState(3)
    for _ in range(30):
        q = random_q(rng)
        ee, jac = task_kinematics_floats(q, PARAMS)
        np.testing.assert_allclose(ee, kinematics.ee_position(q, PARAMS), rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(jac, kinematics.task_jacobian(q, PARAMS), rtol=1e-12, atol=1e-14)


def test_least_squares_rates_produce_the_velocity_and_null_motion_does_not():
    rng = np.random.RandomState(4)
    for _ in range(20):
        q = random_q(rng)
        _, jac = task_kinematics_floats(q, PARAMS)
        jac_array = np.array(jac)
        wanted = rng.normal(size=3) * 0.1
        np.testing.assert_allclose(jac_array @ dls_rates(jac, wanted, 0.0), wanted, atol=1e-12)
        z = rng.normal(size=5)
        np.testing.assert_allclose(jac_array @ null_space_motion(jac, z, 0.0), 0.0, atol=1e-12)
        # damping bounds the rates: at most |v| / (2 damping) whatever the configuration
        assert np.linalg.norm(dls_rates(jac, wanted, 0.05)) <= np.linalg.norm(wanted) / (2 * 0.05) + 1e-12


def test_manipulability_gradient_is_the_derivative():
    rng = np.random.RandomState(5)
    for _ in range(20):
        q2, q3 = rng.uniform(0.1, 1.4), rng.uniform(-2.5, -0.3)
        w, (d2, d3) = manipulability_and_gradient(q2, q3, PARAMS)
        assert w == pytest.approx(float(arm.manipulability(np.array([0.0, q2, q3]), PARAMS)), rel=1e-12)
        h = 1e-6
        assert d2 == pytest.approx((manipulability_and_gradient(q2 + h, q3, PARAMS)[0]
                                    - manipulability_and_gradient(q2 - h, q3, PARAMS)[0]) / (2 * h), rel=1e-6)
        assert d3 == pytest.approx((manipulability_and_gradient(q2, q3 + h, PARAMS)[0]
                                    - manipulability_and_gradient(q2, q3 - h, PARAMS)[0]) / (2 * h), rel=1e-6)
    q = np.array([0, 0, 0, 0, 0.6, -1.0])
    _, jac = task_kinematics_floats(q, PARAMS)
    w, gradient = manipulability_and_gradient(q[4], q[5], PARAMS)
    rates = pseudo_inverse_rates(jac, (0.0, 0.0, 0.0), 0.0, 1.0, gradient)
    assert rates[3] * gradient[0] + rates[4] * gradient[1] > 0.0  # the null motion climbs the manipulability


def test_the_chapter_6_split_gives_the_whole_velocity_and_leaves_z_to_the_arm():
    rng = np.random.RandomState(6)
    for share in (0.0, 0.3, 1.0):
        q = random_q(rng)
        _, jac = task_kinematics_floats(q, PARAMS)
        wanted = (0.05, -0.03, 0.02)
        rates = split_rates(q, jac, wanted, share, 0.0, PARAMS.arm_offset)
        np.testing.assert_allclose(np.array(jac) @ rates, wanted, atol=1e-12)
        # the base moves the arm's mount at (1 - share) of the planar velocity (C3: the base adds nothing in z)
        v, omega, theta, d = rates[0], rates[1], q[2], PARAMS.arm_offset
        mount = (v * math.cos(theta) - d * omega * math.sin(theta), v * math.sin(theta) + d * omega * math.cos(theta))
        np.testing.assert_allclose(mount, [(1 - share) * wanted[0], (1 - share) * wanted[1]], atol=1e-12)
        assert jac[2][0] == 0.0 and jac[2][1] == 0.0


def test_reference_paths_velocities_are_their_derivatives():
    t = np.linspace(0.0, 39.99, 40000)
    for position, velocity in (smooth_curve(t, (1.0, 0.5, 1.0), 0.04, 0.25, 0.05, 30.0),
                               cornered_path(t, (3.0, 3.0, 1.0), 1.0, -0.1, 10.0)):
        numeric = np.gradient(position, t, axis=0)
        smooth = np.all(np.abs(np.diff(velocity, axis=0)) < 1e-3, axis=1)  # away from the corners
        inner = np.concatenate(([False], smooth[1:] & smooth[:-1], [False]))
        np.testing.assert_allclose(numeric[inner], velocity[inner], atol=1e-6)
    corners, _ = cornered_path(np.array([0.0, 10.0, 20.0, 30.0, 40.0]), (3.0, 3.0, 1.0), 1.0, -0.1, 10.0)
    np.testing.assert_allclose(corners, [[3, 3, 1], [4, 3, 0.9], [4, 4, 1], [3, 4, 0.9], [3, 3, 1]], atol=1e-12)


RUNS = claim_runs()  # shared by the session; each scenario run once for this module's claims (C11 and C12 share Case I)


def test_c11_case_i_end_effector_tracks_the_smooth_curve():
    measured = claims.measure("C11", RUNS)
    m = measured.values
    assert not m["diverged"] and m["saturated_share"] == 0.0
    assert m["ee_error_rms_after_transient"] < 0.01  # below 1 cm after the first tenth of the run
    assert m["ee_error_max"] < 0.02
    assert m["ee_error_z_rms"] < 0.002
    assert m["cmac_clipped_share"] == 0.0
    # the CMAC helps: sliding mode alone does worse, the exact model (the best case) better
    assert m["exact_rms"] < m["ee_error_rms"] < m["alone_rms"]
    assert measured.holds, measured.failed  # the results chapter's verdict rests on the same band


def test_c13_case_ii_z_error_stays_below_half_the_xy_error():
    measured = claims.measure("C13", RUNS)
    m = measured.values
    assert not m["diverged"]
    assert m["ee_error_xy_rms"] < 0.02  # the corners cost centimetres at most (measured 6.68 mm)
    # the arm alone keeps the height. Measured: z 2.26 mm RMS against 6.68 mm in x-y, a ratio of 0.34 (0.26
    # with the boundary layer at 1.0, where the elbow chatters in Case II; 0.27 at 1.15 with a roughness of
    # 0.12; with the joints' disturbances in phase at half the frequency, before each actuator had its own
    # phase: 0.39, and 0.32 at 1.0, hence the earlier third). The z error comes at the corners, where the
    # height's rate flips too (0.27 with the 0.5 s around each corner left out); with the shoulder's gain cut
    # to 2 the ratio is 2.0
    assert m["ee_error_z_rms"] < m["ee_error_xy_rms"] / 2.0
    assert measured.holds, measured.failed


def test_c14_an_unreachable_path_stays_bounded():
    measured = claims.measure("C14", RUNS)
    v = measured.values
    assert v["warnings"] == ["reference.start.z"]
    assert not v["diverged"]
    assert v["finite"]  # every series
    limits = [20.0, 20.0, 30.0, 30.0, 30.0]
    assert np.all(v["tau_abs_max"] <= np.array(limits) + 1e-9)
    assert v["saturated_share"] > 0.0 and "torque limits clipped" in v["saturation_note"]
    # the weights do not grow (e-modification): the last quarter's peak against the first quarter's
    assert v["weights_late_peak"] <= 1.01 * v["weights_early_peak"]
    # best effort: the arm reaches as high as it can, and x-y keeps within a fraction of the square
    top = PARAMS.platform_height + PARAMS.l1 + PARAMS.l2 + PARAMS.l3
    assert v["ee_z_max"] > top - 0.05
    assert v["ee_error_xy_rms"] < 0.5
    assert measured.holds, measured.failed


def test_variant_b_backstepping_base_channels_track(tmp_path):
    (tmp_path / CASE_I.name).write_bytes(CASE_I.read_bytes())  # extends names a file in the variant's folder
    variant = tmp_path / "variant_b.yaml"
    variant.write_text("extends: {}\ntitle: Variant B\nchanges:\n  controller.base_channels: backstepping\n"
                       "  controller.gains:\n"
                       "    K1: {{value: 2.0, source: assumed, why: test}}\n"
                       "    K2: {{value: 4.0, source: assumed, why: test}}\n"
                       "    K3: {{value: 4.0, source: assumed, why: test}}\n".format(CASE_I.name))
    m = run(load_file(variant)).metrics
    assert not m["diverged"] and m["ee_error_rms_after_transient"] < 0.01


def test_mm_scenarios_refuse_what_does_not_fit():
    with pytest.raises(ScenarioError) as caught:
        load_file(CASE_I, {"reference.side": 1.0})
    assert [(p.path, p.message) for p in caught.value.problems] == [
        ("reference.side", "not used by a smooth_curve reference; remove it")]
    with pytest.raises(ScenarioError) as caught:
        load_file(CASE_I, {"controller.base_channels": "backstepping"})
    assert caught.value.problems[0].path == "controller.gains"
    with pytest.raises(ScenarioError) as caught:
        load_file(CASE_I, {"robot.preset": "thesis-ugv"})
    assert caught.value.problems[0].path == "robot.preset"


def test_a_sliding_gain_past_the_sampled_loop_limit_is_warned():
    scenario = load_file(CASE_I, {"controller.feedback_gain.q3": 20.0})
    message = next(w.message for w in preflight(scenario) if w.path == "controller.feedback_gain.q3")
    # the coupled arm's lightest mode, not the elbow's diagonal inertia, sets the limit
    assert message.startswith("the sampled loop's gain dt M^-1 K reaches 6.17 (with the robust term's slope "
                              "d_max/delta = 1)")
    assert not preflight(load_file(CASE_I))


@pytest.mark.parametrize("path", [CASE_I, CASE_II])
def test_c12_joint_motion_is_smooth_without_chattering(path):
    measured = claims.measure("C12", RUNS)
    m = measured.values[path.name]
    assert not m["chatters"]
    if path == CASE_I:  # the claim's case
        assert m["roughness"] < 0.05  # measured 0.0002; chattering is 2-4
    else:
        # measured 0.100: the elbow's rate bends at each corner, where the reference's velocity turns at
        # once (99.8 % of its squared second difference lies within 0.5 s of a corner); between them, 0.0042
        # (with the boundary layer at 1.0, chattering: 3.54 in all, 3.37 between the corners)
        assert m["roughness"] < 0.2
        assert m["between_corners"] < 0.05  # the roughness with 0.5 s around each corner left out
    assert measured.holds, measured.failed
    # the base runs' boundary layer (0.05) makes the elbow's sampled loop chatter, and the warning says so
    thin = load_file(path, {"controller.boundary_layer": 0.05})
    assert any(w.path == "controller.feedback_gain.q3" and "d_max/delta = 40" in w.message for w in preflight(thin))
    chattering = run(thin).metrics
    assert chattering["joint_rate_roughness"] > 2.0 and "chatters" in chattering["chattering_note"]


def test_float_friction_equals_the_model():
    from mmlab import dynamics
    from mmlab.sim._kernel import reduced_friction as friction_force

    params = PARAMS.replace(track_viscous=0.02, track_coulomb=0.3, joint_viscous=0.05, joint_coulomb=0.1)
    nu = np.random.RandomState(1).normal(size=(30, 5))
    ebar = dynamics.reduced_input_matrix(params)
    expected = dynamics.actuator_friction(nu @ ebar, params) @ ebar.T
    np.testing.assert_allclose([friction_force(row, params) for row in nu], expected, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("name", ["mm_case1_smooth_offset.yaml", "mm_case2_corners_offset.yaml"])
def test_from_an_offset_start_the_end_effector_converges(name):
    trace = run(load_file(SCENARIOS / name))
    error = np.linalg.norm(trace.series["ee_error"], axis=-1)
    assert error[0] > 0.1  # it starts well off the reference
    assert trace.metrics["ee_error_rms_after_transient"] < 0.01 and error[-1] < 0.015
