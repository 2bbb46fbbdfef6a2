"""The thesis's claims C1-C22, each with the lab's test of it, measured, and a verdict (``mmlab claims``).

The thesis reports no error sizes, only plots and sentences; the lab turns each sentence into a test
with a band of its own choosing (sources.html#claims-as-tests).  A :class:`Claim` holds what the
thesis says, the lab's test and its scope; a claim in the lab has a ``measure(runs)`` that runs the
scenarios and computes the quantities its test in ``tests/core`` checks (the tests call these same
functions), returning a :class:`Measurement`: the values, the band's checks, and a short text with
units for the results chapter's table.  Nothing here is typed in from a run: every number shown is
measured when the table is made.

The verdict (:func:`verdict`):

* ``reproduced``: the band holds, and the band says what the thesis says;
* ``partly``: the band holds, but the thesis claims more than any band could show (an error of zero,
  where any controller under disturbances leaves a small one), or the claim holds only where the lab
  tried it and fails where it also tried it (a measured limit: C10 on the spiral);
* ``not reproduced``: the band fails;
* ``not yet in the lab``: the claim is about a study the lab does not cover;
* ``not testable``: the thesis shows nothing to test.
"""
from __future__ import annotations

import json
import math
import os
import time

import numpy as np

from . import dynamics, kinematics
from .control.resolved_rate import split_rates
from .control.sliding_mode import ultimate_bound
from .params import preset
from .scenarios import load_file
from .sim import preflight, run

IN_THE_LAB = "in the lab"
NOT_YET = "not yet in the lab"
REPRODUCED, PARTLY, NOT_REPRODUCED, NOT_TESTABLE = "reproduced", "partly", "not reproduced", "not testable"
VERDICTS = (REPRODUCED, PARTLY, NOT_REPRODUCED, NOT_YET, NOT_TESTABLE)

CIRCLE = "base_smc_cmac_circle.yaml"
SPIRAL = "base_smc_cmac_spiral.yaml"
LAPS = "base_smc_cmac_laps.yaml"
KINEMATIC = "base_kinematic_pd_circle.yaml"
CASE_I = "mm_case1_smooth.yaml"
CASE_II = "mm_case2_corners.yaml"
INFEASIBLE = "mm_case2_infeasible.yaml"
PAIR = "pair_transport.yaml"
PAIR_ARM_ONLY = "pair_transport_arm_only.yaml"
PAIR_BASE_ONLY = "pair_transport_base_only.yaml"
NO_COMPARE = {"simulation.compare_engine": "none"}  # the claims measure one engine (the cross-engine bound: its test)
# the offset start of the base runs (sources.html#offset-starts)
OFFSET = {"initial_offset.along": -0.2, "initial_offset.lateral": -0.2, "initial_offset.heading": 0.3}
RADII = (0.5, 1.0, 2.0)  # C6's circles [m]
FIELDS = ("label", "thesis", "test", "scope", "measured", "verdict", "note")


class Runs(object):
    """The claims' scenarios from ``folder``, each run once: one claim's runs are often another's.

    ``scenario(name, overrides)`` loads a file; ``run(name, overrides)`` its finished Trace, kept for
    the next claim that asks for the same values (whatever file they came from).
    """

    def __init__(self, folder):
        self.folder = str(folder)
        self._traces = {}

    def scenario(self, name, overrides=None):
        return load_file(os.path.join(self.folder, name), dict(overrides or {}))

    def run(self, name, overrides=None):
        scenario = self.scenario(name, overrides)
        key = json.dumps({k: v for k, v in scenario.values.items() if k not in ("title", "description")},
                         sort_keys=True)
        if key not in self._traces:
            self._traces[key] = run(scenario)
        return self._traces[key]


class Measurement(object):
    """What a claim's runs gave.

    text: the measured values, short, with units; values: name -> value (what the tests check);
    checks: (what, holds) pairs, the lab's band; limits: (what, holds) pairs where the claim was also
    tried outside its band's setting, each named as "where" it was tried ("on the spiral"); a failing one
    makes a holding band's verdict ``partly``.
    """

    def __init__(self, text, values, checks, limits=()):
        self.text = text
        self.values = values
        self.checks = [(what, bool(ok)) for what, ok in checks]
        self.limits = [(what, bool(ok)) for what, ok in limits]

    @property
    def holds(self):
        return all(ok for _, ok in self.checks)

    @property
    def failed(self):
        """The band's checks that fail."""
        return [what for what, ok in self.checks if not ok]

    @property
    def short_of(self):
        """The limits that fail: where the claim, tried beyond the band, does not hold."""
        return [what for what, ok in self.limits if not ok]


class Claim(object):
    """One of the thesis's claims.

    label ("C6"); thesis: what it says, in the lab's words; test: the lab's band; scope: ``IN_THE_LAB``
    or ``"not yet in the lab: ..."``; measure: ``measure(runs) -> Measurement`` (None when nothing is
    measured); claims_more: what the thesis claims beyond any band (a holding band is then ``partly``);
    note: said beside the verdict.
    """

    def __init__(self, label, thesis, test, scope=IN_THE_LAB, measure=None, claims_more=None, note=""):
        self.label = label
        self.thesis = thesis
        self.test = test
        self.scope = scope
        self.measure = measure
        self.claims_more = claims_more
        self.note = note

    @property
    def in_the_lab(self):
        return self.scope == IN_THE_LAB


def _mm(x):
    return "{:.3g} mm".format(1000.0 * x)


def _mms(values):
    return ", ".join("{:.3g}".format(1000.0 * x) for x in values) + " mm"


def _mrads(values):
    return ", ".join("{:.3g}".format(1000.0 * x) for x in values) + " mrad"


def _ratio(a, b):
    return "x{:.3g}".format(a / b) if b else "x inf"


# --- what the base's claims measure -----------------------------------------------------------

def sprocket_disturbance(scenario, t):
    """The scenario's disturbance at the sprockets over t: (..., 2) [N m] (tau_R, tau_L)."""
    names = ("tau_R", "tau_L")
    return dynamics.sinusoidal_torques(t, [scenario.get("disturbance.amplitude." + k) for k in names],
                                       [scenario.get("disturbance.phase." + k) for k in names],
                                       scenario.get("disturbance.angular_frequency"))


def disturbs_push_and_turn(scenario):
    """Whether the sprockets' disturbance both pushes the base and turns it (Ebar tau_d over a period)."""
    params = preset(scenario.get("robot.preset"))
    t = np.linspace(0.0, 2.0 * math.pi / scenario.get("disturbance.angular_frequency"), 200)
    tau_d = sprocket_disturbance(scenario, t)
    force = (tau_d[:, 0] + tau_d[:, 1]) / params.wheel_radius
    moment = 0.5 * params.track_width * (tau_d[:, 0] - tau_d[:, 1]) / params.wheel_radius
    return bool(np.max(np.abs(force)) > 0.0 and np.max(np.abs(moment)) > 0.0)


def after_transient(trace, start=10.0):
    """Position error RMS and max [m], heading error max [rad] of a base run from ``start`` [s] on."""
    after = trace.series["t"] >= start
    position = np.hypot(*trace.series["error"][after, :2].T)
    return (float(np.sqrt(np.mean(position ** 2))), float(np.max(position)),
            float(np.max(np.abs(trace.series["error"][after, 2]))))


def circle_at(runs, radius):
    """C6 at one radius: S8-1's controller from the offset start, against sliding mode alone."""
    overrides = dict(OFFSET, **{"reference.radius": radius})
    scenario = runs.scenario(CIRCLE, overrides)
    trace = runs.run(CIRCLE, overrides)
    rms, position_max, heading_max = after_transient(trace)
    alone_rms, _, alone_heading_max = after_transient(runs.run(CIRCLE, dict(overrides, **{
        "controller.feedforward": "none"})))
    values = {"disturbs_push_and_turn": disturbs_push_and_turn(scenario),
              "mass_scale": scenario.get("plant.mass_scale"), "feedforward": scenario.get("controller.feedforward"),
              "diverged": bool(trace.metrics["diverged"]), "rms": rms, "position_max": position_max,
              "heading_max": heading_max, "alone_rms": alone_rms, "alone_heading_max": alone_heading_max}
    at = "R = {:g} m: ".format(radius)
    checks = [
        (at + "the disturbances push and turn the base, which is heavier than the controller assumes",
         values["disturbs_push_and_turn"] and values["mass_scale"] != 1.0),
        (at + "the run is S8-1's, sliding mode with the CMAC", values["feedforward"] == "cmac"),
        (at + "no divergence", not values["diverged"]),
        (at + "position error below 1 cm after 10 s", position_max < 0.01),
        (at + "heading error below 0.01 rad after 10 s", heading_max < 0.01),
        (at + "position RMS below 0.98 of sliding mode alone's", rms < 0.98 * alone_rms),
        (at + "largest heading error below 0.9 of sliding mode alone's", heading_max < 0.9 * alone_heading_max),
    ]
    return Measurement("", values, checks)


def _c6(runs):
    each = [circle_at(runs, radius) for radius in RADII]
    text = "after 10 s, at R = {} m: position error at most {}, heading error at most {}".format(
        ", ".join("{:g}".format(r) for r in RADII), _mms([m.values["position_max"] for m in each]),
        _mrads([m.values["heading_max"] for m in each]))
    return Measurement(text, dict(zip(RADII, (m.values for m in each))), [c for m in each for c in m.checks])


def _c7(runs):
    s = runs.run(CIRCLE).series
    values = {"reference_final_heading": float(s["reference_pose"][-1, 2]), "final_heading": float(s["pose"][-1, 2]),
              "end_off_reference": float(np.hypot(*(s["pose"][-1, :2] - s["reference_pose"][-1, :2]))),
              "end_off_origin": float(np.hypot(*s["pose"][-1, :2]))}
    checks = [("the reference's heading ends at 6.5 rad",
               math.isclose(values["reference_final_heading"], 6.5, rel_tol=1e-6, abs_tol=1e-9)),
              ("the base's final heading within 0.01 rad of 6.5 rad",
               math.isclose(values["final_heading"], 6.5, rel_tol=1e-6, abs_tol=0.01)),
              ("the base ends within 1 cm of the reference", values["end_off_reference"] < 0.01),
              ("the base ends within 0.25 m of the origin", values["end_off_origin"] < 0.25)]
    text = "final heading {:.4f} rad; the base {} from the reference's end, {:.3g} m from the origin".format(
        values["final_heading"], _mm(values["end_off_reference"]), values["end_off_origin"])
    return Measurement(text, values, checks)


def _c8(runs):
    scenario = runs.scenario(SPIRAL)
    trace = runs.run(SPIRAL)
    m = trace.metrics
    ex, ey, etheta = (float(v) for v in m["world_error_max"])
    # each error as the length it weighs in Kanayama's V = (e_x^2 + e_y^2)/2 + (1 - cos e3)/K2: l^2/2 with
    # l = 2 sin(|e3|/2)/sqrt(K2) (sources.html#claims-as-tests; the thesis's Fig. 8.7 plots rad against m)
    heading_length = 2.0 * math.sin(0.5 * etheta) / math.sqrt(scenario.get("controller.gains.K2"))
    end = trace.series["pose"][-1, :2]
    values = {"diverged": bool(m["diverged"]), "ex": ex, "ey": ey, "etheta": etheta, "heading_length": heading_length,
              "end_off": float(np.hypot(end[0] + 0.5, end[1] + 2.0))}
    checks = [("no divergence", not values["diverged"]), ("x and y errors below 3 cm", max(ex, ey) < 0.03),
              ("the heading error, as a length, larger than the x and y errors",
               heading_length > ex and heading_length > ey),
              ("the end within 2 cm of (-0.5, -2) m", values["end_off"] < 0.02)]
    text = "largest errors: x {}, y {}, heading {:.3g} mrad ({} as a length); the end {} from (-0.5, -2)".format(
        _mm(ex), _mm(ey), 1000.0 * etheta, _mm(heading_length), _mm(values["end_off"]))
    return Measurement(text, values, checks)


def _c9(runs):
    trace = runs.run(LAPS)  # three laps from the offset start, the CMAC from zero
    laps = [float(v) for v in trace.metrics["lap_error_rms"]]
    alone = [float(v) for v in runs.run(LAPS, {"controller.feedforward": "none"}).metrics["lap_error_rms"]]
    values = {"laps": laps, "alone": alone, "weight_norm_final": float(trace.series["weight_norm"][-1]),
              "cmac_clipped_share": float(trace.metrics["cmac_clipped_share"])}
    # lap 0 holds the start transient, so it is not compared; the laps after it differ by what the CMAC learned
    checks = [("three laps", len(laps) == 3 and len(alone) == 3),
              ("the third lap's RMS error below 0.98 of the second's", len(laps) == 3 and laps[2] < 0.98 * laps[1]),
              ("the third lap's RMS error below 0.95 of sliding mode alone's",
               len(laps) == 3 and len(alone) == 3 and laps[2] < 0.95 * alone[2]),
              ("the CMAC learned (its weights are not zero), inside its input ranges",
               values["weight_norm_final"] > 0.0 and values["cmac_clipped_share"] == 0.0)]
    text = "lap RMS errors {} ({} from the second lap to the third); sliding mode alone {} a lap".format(
        _mms(laps), _ratio(laps[2], laps[1]) if len(laps) == 3 else "-", _mm(alone[-1]))
    return Measurement(text, values, checks)


def _c10(runs):
    scenario = runs.scenario(CIRCLE)
    baseline = runs.scenario(KINEMATIC)

    def rms(name, overrides=None):
        return float(runs.run(name, overrides).metrics["tracking_error_rms"])
    values = {"mass_scale": scenario.get("plant.mass_scale"), "disturbs_push_and_turn": disturbs_push_and_turn(scenario),
              "same_disturbance": baseline.values["disturbance"] == scenario.values["disturbance"],
              "pretraining": scenario.get("controller.cmac.pretraining"),
              "with_cmac": rms(CIRCLE), "alone": rms(CIRCLE, {"controller.feedforward": "none"}),
              "kinematic": rms(KINEMATIC), "exact": rms(CIRCLE, {"controller.feedforward": "exact_model"}),
              # where the claim is tried beyond the band: a CMAC without the offline training, and the spiral
              "from_zero": rms(CIRCLE, {"controller.cmac.pretraining": "none"}),
              "spiral_with_cmac": rms(SPIRAL), "spiral_alone": rms(SPIRAL, {"controller.feedforward": "none"})}
    v = values
    checks = [("the robot heavier than the controller assumes, the disturbances pushing and turning it",
               v["mass_scale"] != 1.0 and v["disturbs_push_and_turn"]),
              ("the kinematic baseline has the same disturbance", v["same_disturbance"]),
              ("the CMAC's RMS error at least 5 % below sliding mode alone's", v["with_cmac"] < 0.95 * v["alone"]),
              ("sliding mode alone at most half the kinematic baseline's", v["alone"] < 0.5 * v["kinematic"]),
              ("the exact model the best", v["exact"] <= v["with_cmac"]),
              ("the CMAC pretrained offline, as S8-1's", v["pretraining"] == "nominal_model")]
    limits = [("with a CMAC that starts from zero and learns only online (5 % below sliding mode alone)",
               v["from_zero"] < 0.95 * v["alone"]),
              ("on the spiral, where its RMS error must also be 5 % below sliding mode alone's",
               v["spiral_with_cmac"] < 0.95 * v["spiral_alone"])]
    text = ("circle RMS errors: CMAC {}, sliding mode alone {} ({}), kinematic baseline {}, exact model {}; "
            "a CMAC from zero {} of sliding mode alone; on the spiral the CMAC {} of it").format(
        _mm(v["with_cmac"]), _mm(v["alone"]), _ratio(v["with_cmac"], v["alone"]), _mm(v["kinematic"]), _mm(v["exact"]),
        _ratio(v["from_zero"], v["alone"]), _ratio(v["spiral_with_cmac"], v["spiral_alone"]))
    return Measurement(text, values, checks, limits)


def _c16(runs):
    scenario = runs.scenario(CIRCLE, OFFSET)
    s = runs.run(CIRCLE, OFFSET).series
    t = s["t"]
    tau_d = sprocket_disturbance(scenario, t)
    params = preset(scenario.get("robot.preset"))
    disturbance = dynamics.generalized_force(np.concatenate((tau_d, np.zeros((len(t), 3))), axis=-1),
                                             params)[:, :2]  # Ebar tau_d: the push [N] and the yaw moment [N m]
    # V_s_dot = s^T (f - f_hat - Ebar tau_d) - s^T K_s s - d_max |s|^2/(|s| + delta): negative beyond the bound
    uncertainty = np.linalg.norm(s["f_true"] - s["feedforward"] - disturbance, axis=-1)
    k_min = min(scenario.get("controller.feedback_gain.v"), scenario.get("controller.feedback_gain.omega"))
    bound = np.array([ultimate_bound(u, k_min, scenario.get("controller.d_max"),
                                     scenario.get("controller.boundary_layer")) for u in uncertainty])
    size = np.linalg.norm(s["s"], axis=-1)
    outside = size[:-1] > 1.2 * bound[:-1]
    falls = np.diff(s["lyapunov_surface"])[outside] < 0.0
    values = {"steps": int(len(outside)), "outside": int(outside.sum()), "falls": int(falls.sum())}
    checks = [("more than 20 steps with |s| outside 1.2 times its bound (the check bites)", values["outside"] > 20),
              ("V_s falls at every one of them", values["falls"] == values["outside"])]
    text = "V_s fell at {} of the {} steps (of {}) where |s| was outside 1.2 times its bound".format(
        values["falls"], values["outside"], values["steps"])
    return Measurement(text, values, checks)


# --- what the mobile manipulator's claims measure -----------------------------------------------

def random_q(rng):
    """A configuration of the mobile manipulator drawn from ``rng`` (the arm within its usual range)."""
    return np.concatenate((rng.uniform(-2, 2, 2), rng.uniform(-math.pi, math.pi, 1), rng.uniform(-1, 1, 1),
                           rng.uniform(0.2, 1.4, 1), rng.uniform(-2.5, -0.3, 1)))


def _c3(runs):
    scenario = runs.scenario(CASE_I)
    params = preset(scenario.get("robot.preset"))
    jac = kinematics.task_jacobian(runs.run(CASE_I).series["q"], params)
    along_run = float(np.max(np.abs(jac[:, 2, :2])))  # the base's columns of the height row, along Case I
    rng = np.random.RandomState(6)
    residual = mount = row = 0.0
    wanted = (0.05, -0.03, 0.02)
    shares = (0.0, 0.3, 1.0)
    for share in shares:  # chapter 6's split: the base takes (1 - share) of the planar velocity at the mount
        q = random_q(rng)
        j = kinematics.task_jacobian(q, params)
        rates = split_rates(q, j.tolist(), wanted, share, 0.0, params.arm_offset)
        residual = max(residual, float(np.max(np.abs(j @ np.array(rates) - wanted))))
        v, omega, theta, d = rates[0], rates[1], q[2], params.arm_offset
        moved = (v * math.cos(theta) - d * omega * math.sin(theta), v * math.sin(theta) + d * omega * math.cos(theta))
        mount = max(mount, abs(moved[0] - (1 - share) * wanted[0]), abs(moved[1] - (1 - share) * wanted[1]))
        row = max(row, float(np.max(np.abs(j[2, :2]))))
    values = {"height_row_along_run": along_run, "height_row_split": row, "split_residual": residual,
              "mount_residual": mount}
    checks = [("the height row's base entries are zero along Case I's run", along_run == 0.0),
              ("and at the split's configurations", row == 0.0),
              ("the split gives the end effector the whole velocity, z by the arm", residual < 1e-12),
              ("the base moves the arm's mount at its share of the planar velocity", mount < 1e-12)]
    text = ("height row's base entries: {:g} along Case I's {} steps; chapter 6's split at {} configurations: "
            "the end effector's velocity met to {:.1g} m/s, the base's share to {:.1g} m/s").format(
        max(along_run, row), len(jac), len(shares), residual, mount)
    return Measurement(text, values, checks)


def _c11(runs):
    m = runs.run(CASE_I).metrics
    values = dict((k, m[k]) for k in ("diverged", "saturated_share", "ee_error_rms", "ee_error_rms_after_transient",
                                      "ee_error_max", "ee_error_z_rms", "cmac_clipped_share"))
    values["alone_rms"] = runs.run(CASE_I, {"controller.feedforward": "none"}).metrics["ee_error_rms"]
    values["exact_rms"] = runs.run(CASE_I, {"controller.feedforward": "exact_model"}).metrics["ee_error_rms"]
    v = values
    checks = [("no divergence, no torque saturation", not v["diverged"] and v["saturated_share"] == 0.0),
              ("RMS error below 1 cm after the first tenth of the run", v["ee_error_rms_after_transient"] < 0.01),
              ("largest error below 2 cm", v["ee_error_max"] < 0.02),
              ("height RMS error below 2 mm", v["ee_error_z_rms"] < 0.002),
              ("the CMAC's inputs within their ranges", v["cmac_clipped_share"] == 0.0),
              ("the CMAC between the exact model and sliding mode alone",
               v["exact_rms"] < v["ee_error_rms"] < v["alone_rms"])]
    text = "after the first tenth: RMS error {}; largest {}; height RMS {}".format(
        _mm(v["ee_error_rms_after_transient"]), _mm(v["ee_error_max"]), _mm(v["ee_error_z_rms"]))
    return Measurement(text, values, checks)


def roughness_away_from_corners(trace, leg_time, window=0.5):
    """joint_rate_roughness with the second differences within ``window`` [s] of a corner left out."""
    t, rates = trace.series["t"], trace.series["nu"][:, 2:]
    late = slice(len(t) // 10, None)  # as the metric: after the first tenth of the run
    t, rates = t[late], rates[late]
    corners = np.arange(leg_time, t[-1] + 1e-9, leg_time)
    far = np.min(np.abs(t[1:-1, None] - corners[None, :]), axis=1) > window
    second = np.diff(rates, 2, axis=0)[far]
    return float(np.max(np.sqrt(np.mean(second ** 2, axis=0)) / np.sqrt(np.mean(rates ** 2, axis=0))))


def _c12(runs):
    case_i, case_ii = runs.run(CASE_I).metrics, runs.run(CASE_II)
    between = roughness_away_from_corners(case_ii, runs.scenario(CASE_II).get("reference.leg_time"))
    values = {CASE_I: {"roughness": case_i["joint_rate_roughness"], "chatters": "chattering_note" in case_i},
              CASE_II: {"roughness": case_ii.metrics["joint_rate_roughness"],
                        "chatters": "chattering_note" in case_ii.metrics, "between_corners": between}}
    one, two = values[CASE_I], values[CASE_II]
    checks = [("no chattering noted in either case", not one["chatters"] and not two["chatters"]),
              ("Case I's joint-rate roughness below 0.05", one["roughness"] < 0.05),
              ("Case II's below 0.2 over the run", two["roughness"] < 0.2),
              ("and below 0.05 between its corners", between < 0.05)]
    text = "joint-rate roughness: Case I {:.2g}; Case II {:.3g}, {:.2g} between its corners".format(
        one["roughness"], two["roughness"], between)
    return Measurement(text, values, checks)


def _c13(runs):
    m = runs.run(CASE_II).metrics
    values = {"diverged": m["diverged"], "ee_error_xy_rms": m["ee_error_xy_rms"], "ee_error_z_rms": m["ee_error_z_rms"]}
    checks = [("no divergence", not m["diverged"]), ("horizontal RMS error below 2 cm", m["ee_error_xy_rms"] < 0.02),
              ("height RMS error below half the horizontal", m["ee_error_z_rms"] < m["ee_error_xy_rms"] / 2.0)]
    text = "RMS errors: horizontal {}, height {} ({} of the horizontal)".format(
        _mm(m["ee_error_xy_rms"]), _mm(m["ee_error_z_rms"]), _ratio(m["ee_error_z_rms"], m["ee_error_xy_rms"]))
    return Measurement(text, values, checks)


def _c15(runs):
    """Section 8.6's summary: the claims it restates (C6, C8, C11-C13), their bands all holding."""
    parts = [("C6", _c6(runs)), ("C8", _c8(runs)), ("C11", _c11(runs)), ("C12", _c12(runs)), ("C13", _c13(runs))]
    values = dict((label, m.values) for label, m in parts)
    checks = [("{}: {}".format(label, what), ok) for label, m in parts for what, ok in m.checks]
    text = "the bands of {} all hold".format(", ".join(label for label, _ in parts))
    return Measurement(text, values, checks)


def _c14(runs):
    scenario = runs.scenario(INFEASIBLE)
    trace = runs.run(INFEASIBLE)
    s, m = trace.series, trace.metrics
    params = preset(scenario.get("robot.preset"))
    limits = [scenario.get("controller.torque_limit.tracks")] * 2 + [scenario.get("controller.torque_limit.joints")] * 3
    norm = s["weight_norm"]
    quarter = len(norm) // 4
    top = params.platform_height + params.l1 + params.l2 + params.l3  # the top of the arm's reach
    values = {"warnings": [w.path for w in preflight(scenario)], "diverged": m["diverged"],
              "finite": all(bool(np.all(np.isfinite(v))) for v in s.values()),
              "tau_abs_max": np.max(np.abs(s["tau"]), axis=0), "saturated_share": m["saturated_share"],
              "saturation_note": m.get("saturation_note", ""), "weights_early_peak": float(np.max(norm[:quarter])),
              "weights_late_peak": float(np.max(norm[-quarter:])), "ee_z_max": float(np.max(s["ee"][:, 2])),
              "top": top, "ee_error_xy_rms": m["ee_error_xy_rms"]}
    v = values
    checks = [("the validation says the path's height is out of reach", v["warnings"] == ["reference.start.z"]),
              ("no divergence, every value finite", not v["diverged"] and v["finite"]),
              ("the torques within their limits", bool(np.all(v["tau_abs_max"] <= np.array(limits) + 1e-9))),
              ("and at them for part of the run", v["saturated_share"] > 0.0
               and "torque limits clipped" in v["saturation_note"]),
              ("the weights do not grow", v["weights_late_peak"] <= 1.01 * v["weights_early_peak"]),
              ("the end effector within 5 cm of the top of its reach", v["ee_z_max"] > top - 0.05),
              ("horizontal RMS error below 0.5 m", v["ee_error_xy_rms"] < 0.5)]
    text = ("torques at their limits in {:.3g} % of the steps; the weights' late peak {} of their early one; "
            "the end effector up to {:.3f} m, the top of its reach {:.3f} m; horizontal RMS error {}").format(
        100.0 * v["saturated_share"], _ratio(v["weights_late_peak"], v["weights_early_peak"]), v["ee_z_max"], top,
        _mm(v["ee_error_xy_rms"]))
    return Measurement(text, values, checks)


# --- the two robots (thesis section 6.3; lab issue 12) ---------------------------------------------

# the bands, each from the lab's measurement on the default pair_transport run (50 s, pymunk; the measured
# values in tests/core/test_pair_transport.py's docstrings), with a margin for the engine's and numpy's versions
DF_TO_PULL = 1.2         # C18: the follower's |dF| RMS and peak within 1.2 of the leader's pull (measured: 1.00)
DF_PEAK_BOUND = 30.0     # C18: |dF| below 30 N over the run (measured peak: 15.5 N)
RESIDUAL_BOUND = 1e-3    # C19: the grasp residual below 1 mm (measured: 6e-6 m)
HEADING_BOUND = 0.1      # C21: RMS heading difference after 5 s below 0.1 rad (measured: 0.055 rad)
OMEGA_BOUND = 0.03       # C21: RMS of omega_F - omega_L after 5 s below 0.03 rad/s (measured: 0.015 rad/s)
LEADER_EE_SHARE = 0.3    # C1: the leader's end-effector error RMS within 0.3 of the sway (measured: 0.011 m on 0.05 m)
MU_KEPT = 0.5            # C22: the split keeps mu above 0.5 (measured: 0.76); both baselines fall below 0.2 (0.07)


def _pair(runs, name=PAIR):
    return runs.run(name, NO_COMPARE)


def _c1(runs):
    scenario = runs.scenario(PAIR, NO_COMPARE)
    m = _pair(runs).metrics
    amplitude = scenario.get("leader.amplitude")
    v = {"leader_ee_error_rms": m["leader_ee_error_rms"], "amplitude": amplitude,
         "heading": m["follower_heading_oscillation"], "omega": m["follower_omega_oscillation"]}
    checks = [("the leader's end-effector error RMS within {:g} of the amplitude".format(LEADER_EE_SHARE),
               v["leader_ee_error_rms"] < LEADER_EE_SHARE * amplitude),
              ("RMS of theta_F - theta_L after 5 s below {:g} rad".format(HEADING_BOUND), v["heading"] < HEADING_BOUND),
              ("RMS of omega_F - omega_L after 5 s below {:g} rad/s".format(OMEGA_BOUND), v["omega"] < OMEGA_BOUND)]
    text = ("the leader's end-effector error RMS {} on a {} sway; the follower's heading difference RMS {:.3g} rad, "
            "yaw-rate difference {:.3g} rad/s after 5 s").format(_mm(v["leader_ee_error_rms"]), _mm(amplitude),
                                                                 v["heading"], v["omega"])
    return Measurement(text, v, checks)


def _c18(runs):
    m = _pair(runs).metrics
    v = {k: m[k] for k in ("dF_rms", "dF_peak", "leader_pull_rms", "leader_pull_peak", "dM_rms", "dM_peak")}
    checks = [("the run finishes", not m["diverged"]),
              ("|dF| RMS within {:g} of the leader's pull RMS".format(DF_TO_PULL),
               v["dF_rms"] <= DF_TO_PULL * v["leader_pull_rms"]),
              ("|dF| peak within {:g} of the leader's pull peak".format(DF_TO_PULL),
               v["dF_peak"] <= DF_TO_PULL * v["leader_pull_peak"]),
              ("|dF| below {:g} N throughout".format(DF_PEAK_BOUND), v["dF_peak"] < DF_PEAK_BOUND)]
    text = "|dF| RMS {:.3g} N, peak {:.3g} N; the leader's pull RMS {:.3g} N, peak {:.3g} N; |dM| RMS {:.3g} N m".format(
        v["dF_rms"], v["dF_peak"], v["leader_pull_rms"], v["leader_pull_peak"], v["dM_rms"])
    return Measurement(text, v, checks)


def _c19(runs):
    scenario = runs.scenario(PAIR, NO_COMPARE)
    m = _pair(runs).metrics
    limit = scenario.get("simulation.drop_force")
    v = {"dropped": m["dropped"], "wrench_peak": m["wrench_peak"], "drop_force": limit,
         "grasp_residual_max": m["grasp_residual_max"]}
    checks = [("never dropped", not m["dropped"] and not m["diverged"]),
              ("the largest grasp force below simulation.drop_force", m["wrench_peak"] < limit),
              ("the grasp residual below {:g} m".format(RESIDUAL_BOUND), m["grasp_residual_max"] < RESIDUAL_BOUND)]
    text = "largest grasp force {:.3g} N against the {:g} N limit; grasp residual at most {:.2g} m".format(
        m["wrench_peak"], limit, m["grasp_residual_max"])
    return Measurement(text, v, checks)


def _c20(runs):
    m = _pair(runs).metrics
    v = {"corr_mu_arm": m["corr_mu_arm"], "corr_mu_base": m["corr_mu_base"]}
    checks = [("corr(mu, arm speed) > 0", v["corr_mu_arm"] is not None and v["corr_mu_arm"] > 0.0),
              ("corr(mu, base speed) < 0", v["corr_mu_base"] is not None and v["corr_mu_base"] < 0.0)]
    text = "corr(mu, arm speed) {:.2f}, corr(mu, base speed) {:.2f}".format(v["corr_mu_arm"], v["corr_mu_base"])
    return Measurement(text, v, checks)


def _c21(runs):
    m = _pair(runs).metrics
    v = {"heading": m["follower_heading_oscillation"], "omega": m["follower_omega_oscillation"]}
    checks = [("RMS of theta_F - theta_L after 5 s below {:g} rad".format(HEADING_BOUND), v["heading"] < HEADING_BOUND),
              ("RMS of omega_F - omega_L after 5 s below {:g} rad/s".format(OMEGA_BOUND), v["omega"] < OMEGA_BOUND)]
    text = "after 5 s: RMS heading difference {:.3g} rad, RMS omega difference {:.3g} rad/s".format(v["heading"],
                                                                                                     v["omega"])
    return Measurement(text, v, checks)


def _c22(runs):
    split, arm, base = (_pair(runs, name).metrics for name in (PAIR, PAIR_ARM_ONLY, PAIR_BASE_ONLY))
    v = {"split": {k: split[k] for k in ("mu_min", "dF_rms", "follower_heading_oscillation", "dropped")},
         "arm_only": {k: arm[k] for k in ("mu_min", "dF_rms", "follower_heading_oscillation", "dropped")},
         "base_only": {k: base[k] for k in ("mu_min", "dF_rms", "follower_heading_oscillation", "dropped")}}
    checks = [("the split keeps mu above {:g}".format(MU_KEPT), split["mu_min"] > MU_KEPT),
              ("arm only: mu falls below 0.2 (the arm stretches toward its singularity)", arm["mu_min"] < 0.2),
              ("base only: mu falls below 0.2 (the held arm is dragged toward its singularity)", base["mu_min"] < 0.2),
              ("the split's heading difference below both baselines'",
               split["follower_heading_oscillation"] < min(arm["follower_heading_oscillation"],
                                                           base["follower_heading_oscillation"]))]
    text = ("lowest mu: split {:.2f}, arm only {:.2f}, base only {:.2f}; |dF| RMS: {:.3g}, {:.3g}, {:.3g} N; heading "
            "difference RMS: {:.3g}, {:.3g}, {:.3g} rad; none dropped the beam").format(
        split["mu_min"], arm["mu_min"], base["mu_min"], split["dF_rms"], arm["dF_rms"], base["dF_rms"],
        split["follower_heading_oscillation"], arm["follower_heading_oscillation"],
        base["follower_heading_oscillation"])
    return Measurement(text, v, checks)


# --- the claims ----------------------------------------------------------------------------------

ZERO = "the thesis says the error is zero; the lab measures a small, bounded one, as any controller under disturbances leaves"

CLAIMS = (
    Claim("C1", "in the two-robot test (section 6.3, Fig. 6.6) the end effector tracks the desired motion "
                "accurately, the base with only small ripples from the arm's motion",
          "the leader's end effector within {:g} of the sinusoid's amplitude (RMS); the follower's base as C21 "
          "measures it".format(LEADER_EE_SHARE), measure=_c1,
          claims_more="the thesis says accurately; the lab measures an error of about a fifth of the sway: the "
                      "follower's drag on the beam is felt by the leader"),
    Claim("C2", "in the two-robot test (section 6.3, Fig. 6.7) the arm moves fastest where the manipulability is "
                "high, the base where it is low",
          "the same measurement as C20: corr(mu, arm speed) > 0 and corr(mu, base speed) < 0", measure=_c20,
          note="measured on the planar pair (chapter 10); the correlations are weak"),
    Claim("C3", "the base moves only in the plane; the arm alone handles the height",
          "the task Jacobian's height row is zero for the base; the split leaves z to the arm", measure=_c3),
    Claim("C4", "the robots cooperate perfectly when the difference of their forces and torques is zero, the goal "
                "at all times (sections 6.2, 8.5)",
          "the same measurement as C18: |dF| bounded against the leader's pull", measure=_c18,
          claims_more="the thesis's goal is dF = 0 at all times; a follower that learns the leader's motion only "
                      "from its wrist must feel a force to move, so dF is bounded, not zero"),
    Claim("C5", "the Simulink tests of section 6.4 (a circle, an arc, forward motion, the end effector in 3-D) all "
                "track accurately despite the dynamic uncertainties",
          "none yet", NOT_YET + ": chapter 6's Simulink tests",
          note="the thesis shows these runs without their settings; the lab runs chapter 8's instead"),
    Claim("C6", "on circles of several radii the errors converge to zero",
          "after settling (within 10 s), position error below 1 cm and heading error below 0.01 rad, for radii 0.5, 1 "
          "and 2 m, disturbances on", measure=_c6,
          claims_more="the thesis says the errors converge to zero; under disturbances they settle into a small band"),
    Claim("C7", "the circle ends at (0, 0, 6.5)",
          "the final heading is 6.5 rad, the base within 1 cm of the reference", measure=_c7,
          claims_more="the stated heading and the stated point cannot both hold on a circle from the origin: the lab "
                      "keeps the heading, so the base ends past the origin (sources: the circle, S8-1)"),
    Claim("C8", "on the spiral the errors stay bounded, the heading's the largest",
          "position errors below 3 cm; the heading error, as the length it weighs in the backstepping law's V, larger "
          "than the x and y errors; the end within 2 cm of (-0.5, -2)", measure=_c8),
    Claim("C9", "repeating the operation, it still converges",
          "over three laps with a CMAC that starts empty, each lap's RMS error below the last (after the first, which "
          "holds the start: 2 % below), and 5 % below sliding mode alone's", measure=_c9),
    Claim("C10", "the controller is robust to uncertainty and disturbances",
          "on the circle, with the CMAC (pretrained offline) at least 5 % below sliding mode alone, which is at most "
          "half the kinematic baseline's error; the exact model best", measure=_c10),
    Claim("C11", "Case I is tracked \u201cwithout errors\u201d",
          "after the first tenth of the run, RMS error below 1 cm, maximum below 2 cm, height RMS below 2 mm",
          measure=_c11, claims_more=ZERO),
    Claim("C12", "the joints move smoothly",
          "joint-rate roughness, the RMS of each rate's second difference over its RMS: below 0.05 in Case I; in Case "
          "II below 0.2 over the run and 0.05 between the corners", measure=_c12),
    Claim("C13", "in Case II the error does not grow, and the height error is zero",
          "horizontal RMS below 2 cm, height RMS below half of it", measure=_c13,
          claims_more="the thesis says the height error is zero at all times; the lab measures it small, not zero: "
                      "the base cannot move the end effector vertically, and the arm's channels carry its gravity "
                      "and the joints' disturbances"),
    Claim("C14", "on an impossible path the controller does \u201cits best effort\u201d",
          "nothing diverges, torques stay at their limits, the weights do not grow, the arm reaches the top of its "
          "reach", measure=_c14),
    Claim("C15", "the method gives zero tracking error whatever the path's shape, smoothly, adaptively and robustly, "
                 "and the error never grows (section 8.6)",
          "the bands of the claims it restates, C6, C8 and C11-C13", measure=_c15,
          claims_more="the errors are small and bounded on every path the lab runs, never zero (C6, C11, C13)"),
    Claim("C16", "dV/dt \u2264 \u2212K_min |s|\u00b2: the loop is uniformly ultimately bounded",
          "V_s falls at every step where |s| exceeds 1.2 times its bound", measure=_c16,
          claims_more="the printed inequality would make V fall wherever s is not zero; the lab shows it falls outside "
                      "a bound set by the actual uncertainty (sources: what the stability argument shows)"),
    Claim("C17", "better accuracy than earlier methods",
          "no comparison is shown; the lab's baselines are new results",
          note="the results tables above set the lab's own baselines beside the thesis's controllers"),
)
CLAIMS = CLAIMS + (
    Claim("C18", "the follower keeps the force change dF small while it follows the leader (section 6.3, Fig. 6.3)",
          "over the 50 s default run, |dF| RMS and peak within {:g} of the leader's pull, and below {:g} N".format(
              DF_TO_PULL, DF_PEAK_BOUND), measure=_c18,
          claims_more="the thesis's goal is dF = 0 at all times (section 6.2, claim C4); a follower that learns the "
                      "leader's motion only from its wrist must feel a force to move, so dF is bounded, not zero"),
    Claim("C19", "the object is carried without being dropped (section 6.3)",
          "the largest grasp force below simulation.drop_force (an assumed gripper limit), the grasp residual below "
          "{:g} m".format(RESIDUAL_BOUND), measure=_c19),
    Claim("C20", "the arm moves fastest where mu is high, the base where it is low (section 6.3, Fig. 6.7)",
          "over the default run, corr(mu, arm speed) > 0 and corr(mu, base speed) < 0", measure=_c20,
          note="the correlations are weak (about +0.14 and -0.26): mu stays between 0.76 and 0.97, and the posture "
               "term (a lab addition) moves the base too"),
    Claim("C21", "the follower's base follows the leader's with small oscillation (section 6.3, Fig. 6.8)",
          "after 5 s, RMS of the heading difference below {:g} rad and of the yaw-rate difference below {:g} "
          "rad/s".format(HEADING_BOUND, OMEGA_BOUND), measure=_c21),
    Claim("C22", "sharing the motion by mu beats giving it to the arm or the base alone (section 6.3)",
          "against the arm-only and base-only baselines: the split keeps mu above {:g} while both baselines fall "
          "below 0.2, and its heading difference is the smallest".format(MU_KEPT), measure=_c22,
          note="the split does not lower dF: the baselines' |dF| RMS is within 20 % of it (the soft follower servo, "
               "not the split, sets how hard the follower is to drag)"),
)
BY_LABEL = dict((c.label, c) for c in CLAIMS)


def claim(label):
    """The claim labelled ``label`` ("C6"); KeyError naming the labels for another."""
    if label not in BY_LABEL:
        raise KeyError("no claim {!r}; the claims are {}".format(label, ", ".join(BY_LABEL)))
    return BY_LABEL[label]


def measure(label, runs):
    """Measure claim ``label`` with ``runs`` (a :class:`Runs`): its Measurement; ValueError if it has no measure."""
    c = claim(label)
    if c.measure is None:
        raise ValueError("claim {} is not measured ({})".format(label, c.scope if not c.in_the_lab else NOT_TESTABLE))
    return c.measure(runs)


def verdict(c, measurement=None):
    """The verdict on claim ``c`` given its ``measurement`` (None for a claim that has no measure)."""
    if not c.in_the_lab:
        return NOT_YET
    if c.measure is None:
        return NOT_TESTABLE
    if not measurement.holds:
        return NOT_REPRODUCED
    if c.claims_more or measurement.short_of:
        return PARTLY
    return REPRODUCED


def row(c, measurement=None):
    """The claim's row of the table: {label, thesis, test, scope, measured, verdict, note}."""
    found = verdict(c, measurement)
    notes = [c.scope[len(NOT_YET) + 2:]] if found == NOT_YET else []  # the study it is about
    if found == NOT_REPRODUCED:
        notes.append("the band fails: " + "; ".join(measurement.failed))
    if found == PARTLY:
        if c.claims_more:
            notes.append(c.claims_more)
        if measurement.short_of:
            notes.append("it does not hold " + ", nor ".join(measurement.short_of))
    if c.note:
        notes.append(c.note)
    return {"label": c.label, "thesis": c.thesis, "test": c.test, "scope": c.scope,
            "measured": measurement.text if measurement is not None else "", "verdict": found,
            "note": "; ".join(notes)}


def table(scenarios_dir, progress=None):
    """Every claim measured (the scenarios from ``scenarios_dir``): {"claims": [row, ...]}.

    ``progress(index, total, row, seconds)`` is called after each claim.
    """
    runs = Runs(scenarios_dir)
    rows = []
    for index, c in enumerate(CLAIMS):
        started = time.perf_counter()
        measured = c.measure(runs) if c.in_the_lab and c.measure is not None else None
        rows.append(row(c, measured))
        if progress:
            progress(index + 1, len(CLAIMS), rows[-1], time.perf_counter() - started)
    return {"claims": rows}
