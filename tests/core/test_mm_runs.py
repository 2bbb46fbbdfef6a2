"""Runs of the mobile manipulator's dynamics: PD with gravity compensation, free motion, both presets."""
import copy

import numpy as np
import pytest
import yaml

from mmlab import dynamics
from mmlab.scenarios import ScenarioError, from_dict, load_file
from mmlab.sim import run

from conftest import SCENARIOS


def raw(name):
    with open(SCENARIOS / name) as handle:
        return yaml.safe_load(handle)


def test_pd_with_gravity_compensation_reaches_the_setpoint():
    trace = run(load_file(SCENARIOS / "mm_pd_thesis.yaml"))
    m = trace.metrics
    assert not m["diverged"]
    assert m["setpoint_error_final"] < 1e-4
    # the work-energy balance holds: T + P - work in + friction losses stays constant
    assert m["energy_balance_error"] < 1e-4
    # the arm ends where the setpoint puts it
    q = trace.series["q"][-1]
    np.testing.assert_allclose(q[3:], [0.6, 0.5, 0.8], atol=1e-4)


def test_without_gravity_compensation_the_arm_sags_by_gravity_over_stiffness():
    trace = run(load_file(SCENARIOS / "mm_pd_thesis.yaml", {"controller.gravity_compensation": False,
                                                            "simulation.duration": 20.0}))
    q = trace.series["q"][-1]
    _, gbar, _ = dynamics.reduced(q, np.zeros(5), trace.params)
    # at rest Kp (zeta_d - zeta) = Gbar: the sag of each pitch joint is its gravity torque over its stiffness
    kp = np.array([8.0, 3.0])
    np.testing.assert_allclose(np.array([0.5, 0.8]) - q[4:], gbar[3:] / kp, rtol=1e-3)
    assert 0.5 - q[4] > 0.5  # a real sag: more than half a radian at the shoulder


def test_free_motion_conserves_energy_and_both_models_agree():
    trace = run(load_file(SCENARIOS / "mm_free_motion.yaml"))
    m, s = trace.metrics, trace.series
    assert abs(m["total_energy_change"]) < 1e-4 * np.ptp(s["potential"])
    assert m["max_model_difference"] < 1e-6
    assert m["max_constraint_violation"] < 1e-6
    assert np.ptp(s["potential"]) > 1.0 and np.ptp(s["kinetic"]) > 1.0  # energy moved between the two


def test_torque_pulse_energy_is_the_work_done():
    trace = run(load_file(SCENARIOS / "mm_torque_pulse.yaml"))
    s = trace.series
    assert trace.metrics["energy_balance_error"] < 1e-4
    assert s["work_in"][-1] > 1.0  # the pulse did work
    # after it no actuator works: friction takes the energy out, and only friction
    after = s["t"] > 0.75
    assert np.ptp(s["work_in"][after]) == 0.0
    energy = s["total_energy"][after]
    assert np.all(np.diff(energy) <= 1e-9 * s["work_in"][-1])
    lost = s["work_friction"][after] - s["work_friction"][after][0]
    np.testing.assert_allclose(energy[0] - energy, lost, atol=1e-4 * s["work_in"][-1])
    assert lost[-1] > 0.1 * s["work_in"][-1]  # the friction of this scenario is visible


def test_base_only_preset_keeps_the_massless_arm_still():
    trace = run(load_file(SCENARIOS / "ugv_torque_pulse.yaml"))
    q = trace.series["q"]
    np.testing.assert_array_equal(q[:, 3:], np.broadcast_to(q[0, 3:], q[:, 3:].shape))
    assert q[-1, 2] > 0.5  # it turned left (right track forward, left back)
    assert trace.metrics["max_model_difference"] < 1e-9


def test_impossible_parameters_are_refused_with_the_field_path():
    data = raw("mm_pd_thesis.yaml")
    data["robot"]["parameters"] = {
        "m_base": {"value": -5.0, "source": "assumed", "why": "x"},
        "track_width": {"value": 0.0, "source": "assumed", "why": "x"},
        "mass": {"value": 1.0, "source": "assumed", "why": "x"},
    }
    with pytest.raises(ScenarioError) as info:
        from_dict(data, "bad.yaml")
    found = {p.path: p.message for p in info.value.problems}
    assert "must be > 0" in found["robot.parameters.m_base"]
    assert "must be > 0" in found["robot.parameters.track_width"]
    assert "unknown field" in found["robot.parameters.mass"]


def test_parameter_overrides_reach_the_model_with_their_provenance():
    data = raw("mm_pd_thesis.yaml")
    data["robot"]["parameters"] = {"m3": {"value": 3.5, "source": "assumed", "why": "a 1.5 kg payload"}}
    trace = run(from_dict(data, "payload.yaml"))
    assert trace.params.m3 == 3.5
    assert trace.params.provenance["m3"]["why"] == "a 1.5 kg payload"
    assert trace.params.provenance["m2"]["source"] == "thesis"


def test_controller_fields_must_match_the_controller_type():
    data = raw("mm_pd_thesis.yaml")
    data["controller"]["profile"] = "pulse"
    del data["controller"]["kd"]
    with pytest.raises(ScenarioError) as info:
        from_dict(data, "mixed.yaml")
    found = {p.path: p.message for p in info.value.problems}
    assert "not used by a joint_pd controller" in found["controller.profile"]
    assert "needed by a joint_pd controller" in found["controller.kd"]
    pulse = raw("mm_torque_pulse.yaml")
    del pulse["controller"]["duration"]
    with pytest.raises(ScenarioError, match="controller.duration: \\(missing\\): needed by a open_loop controller with a pulse profile"):
        from_dict(pulse, "pulse.yaml")


def test_a_diverging_run_stops_and_says_when():
    data = raw("mm_pd_thesis.yaml")
    data["controller"]["kp"]["q3"]["value"] = 1.0e5  # far too stiff for a 2 ms step on a 0.1 kg m^2 joint
    trace = run(from_dict(data, "stiff.yaml"))
    assert trace.status["diverged"] and "beyond the bound" in trace.status["reason"]
    assert np.all(np.isfinite(trace.series["q"]))
