"""What a ``teleoperation`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`).

Two animated views on one playback: the team and its payload from above with the environment drawn at its rest
point (:func:`mmlab.viz.topdown.topdown_view`), and the master arm side-on with its target, the operator's force and
the force the operator feels (:func:`mmlab.viz.master.master_arm_view`).  Plots: the environment's force at the
slaves against the force predicted at the master (the prediction runs T ahead), the estimates against the true
values, the master's and the payload's tracking errors, the master's hand against its target.  No physics here.
"""
from __future__ import annotations

import numpy as np

from ..model.planar_manipulator import object_point
from . import team_transport as team_view
from .master import master_arm_view
from .meshcat import scene_to_meshcat
from .scene import planar_pair_scene
from .topdown import BEAM_COLOR, robot_color, topdown_view
from .views import SERIES_DECIMALS, curve, line_view, run_notes, significant, value_item

ENGINE_LABELS = team_view.ENGINE_LABELS
REFERENCE_COLOR = team_view.REFERENCE_COLOR
ESTIMATES = (("B1", "N s/m"), ("B2", "N s/m"), ("K1", "N/m"), ("K2", "N/m"), ("C1", "N"), ("C2", "N"))
METRIC_LABELS = {
    "master_error_max": ("largest master tracking error |e_m|", "m"),
    "object_error_max": ("largest payload position error", "m"),
    "object_still_before_delay": ("how far the payload moved before the first command arrived (t < T)", "m"),
    "prediction_lead_1": ("how far the predicted force leads the measured one, axis 1 (cross-correlation)", "s"),
    "prediction_lead_2": ("how far the predicted force leads the measured one, axis 2", "s"),
    "felt_force_error": ("RMS error of the force the operator feels", "N"),
    "target_excursion": ("largest excursion of the master's target", "m"),
    "estimate_outside_bounds": ("largest excursion of an estimate outside its bounds", ""),
    "environment_force_peak": ("largest environment force", "N"),
}
for _name, _unit in ESTIMATES:
    METRIC_LABELS["{}_hat_end".format(_name)] = ("{} estimate at the end".format(_name), _unit)
    METRIC_LABELS["{}_settled_at".format(_name)] = ("{} estimate within 5 % of the truth from".format(_name), "s")


def _norms(vectors):
    return significant(np.linalg.norm(np.asarray(vectors, dtype=float), axis=-1))


def payload(scenario, trace, export_scene=scene_to_meshcat):
    s, m, d = trace.series, trace.metrics, trace.details
    params = trace.params
    name = ENGINE_LABELS[d["engine"]]
    n = len(d["grasp_points"])
    predicting = d["channel"]["feedback"] == "prediction"
    delay = d["channel"]["delay"]
    series, units = trace.flat_columns(SERIES_DECIMALS)
    count = len(s["t"])
    for k, (key, unit) in enumerate(ESTIMATES):
        series["{}_true".format(key)] = [float(d["truth"][k])] * count
        units["{}_true".format(key)] = unit
    series["master_error_norm"] = _norms(s["master_error"])
    series["object_error_norm"] = significant(np.hypot(s["error"][:, 0], s["error"][:, 1]))
    units.update({"master_error_norm": "m", "object_error_norm": "m"})
    for k in range(n):
        series["force_norm_{}".format(k)] = np.round(np.linalg.norm(s["force_{}".format(k)], axis=-1),
                                                     SERIES_DECIMALS).tolist()
        units["force_norm_{}".format(k)] = "N"

    robots, arrows, trails = [], [], []
    for k in range(n):
        color = robot_color(k)
        robots.append({"name": "robot {}".format(k), "color": color, "q": s["q_{}".format(k)], "params": params})
        grasp = object_point(s["payload"], d["grasp_points"][k])
        arrows.append({"name": "robot {}".format(k), "color": color, "unit": "N", "at": grasp,
                       "vector": s["force_{}".format(k)], "moment": None, "scale": None, "group": "robots' forces"})
    trails.append({"name": "payload reference (the master's hand, T late)", "color": REFERENCE_COLOR, "dash": [6, 4],
                   "points": s["reference"][:, :2]})
    trails.append({"name": "payload centre", "color": BEAM_COLOR, "dash": [2, 3], "points": s["payload"][:, :2]})
    env = d["environment"]
    environment = {"origin": env["origin"], "stiffness": env["stiffness"], "damping": env["damping"],
                   "offset": env["offset"], "force": s["environment_force"], "label": "environment"}
    pay = d["payload"]
    views = {}
    views["topdown"] = topdown_view(
        "The slaves: {} robots press the payload on the environment ({})".format(n, name),
        ("The payload follows the master's hand scaled {:g} times, {:g} s late; the springs and dampers are the "
         "environment, at rest where the payload started; drawn by {}.").format(
            d["channel"]["position_scale"], delay, name),
        s["t"], robots, {"pose": s["payload"], "length": pay["side"], "width": pay["side"], "name": "plate"},
        arrows=arrows, trails=trails, environment=environment)
    felt = "the predicted force" if predicting else "the measured force, {:g} s late".format(delay)
    views["master"] = master_arm_view(
        "The master: the operator's hand, its target and the force felt ({})".format(
            "prediction" if predicting else "reflection"),
        "The ring is the target impedance model's x_md; the operator feels k_f = {:g} times {}.".format(
            d["channel"]["force_scale"], felt),
        s["t"], s["master_q"], d["master"]["lengths"], s["target"], s["human_force"], s["feedback_force"],
        sum(d["master"]["lengths"]))
    scene = planar_pair_scene(params, s["t"], [s["q_{}".format(k)] for k in range(n)], s["payload"], pay["side"],
                              pay["side"], names=["robot{}".format(k) for k in range(n)])
    views["3d"] = {"type": "meshcat", "caption": "The team and its payload ({}).".format(name)}
    for axis in (1, 2):
        curves = [curve("Fe_{}".format(axis), "F_e at the slaves (measured)", "N")]
        if predicting:
            curves.append(curve("Fe_hat_{}".format(axis), "F_e predicted at the master", "N"))
        curves.append(curve("Ffelt_{}".format(axis), "felt by the operator (k_f times)", "N", "right"))
        views["force_{}".format(axis)] = line_view(
            "Environment force, axis {}".format(axis), curves,
            caption="The environment's force F_e at the slaves, {}, and the force the operator feels (right "
                    "axis); the channel's delay is {:g} s.".format(
                        "the force the master predicts (running T ahead)" if predicting
                        else "as the master receives it", delay))
    views["estimates_B"] = line_view("Damping estimates", [
        curve("B1_hat", "B_1 estimate", "N s/m"), curve("B1_true", "B_1 true", "N s/m", reference_for="B1_hat"),
        curve("B2_hat", "B_2 estimate", "N s/m"), curve("B2_true", "B_2 true", "N s/m", reference_for="B2_hat")],
        caption="The estimates of the environment's damping B_1, B_2 against their true values (dashed, same "
                "colour).")
    views["estimates_K"] = line_view("Stiffness estimates", [
        curve("K1_hat", "K_1 estimate", "N/m"), curve("K1_true", "K_1 true", "N/m", reference_for="K1_hat"),
        curve("K2_hat", "K_2 estimate", "N/m"), curve("K2_true", "K_2 true", "N/m", reference_for="K2_hat")],
        caption="The estimates of the environment's stiffness K_1, K_2 against their true values (dashed, same "
                "colour).")
    views["errors"] = line_view("Tracking errors", [
        curve("master_error_norm", "|e_m| master", "m"), curve("object_error_norm", "|e| payload", "m")], log=True,
        caption="The master's hand error |e_m| and the payload's error |e|, on a log scale.")
    views["master_path"] = line_view("Master's hand and target", [
        curve("xm_1", "x_m axis 1", "m"), curve("xmd_1", "x_md axis 1", "m", reference_for="xm_1"),
        curve("xm_2", "x_m axis 2", "m", "right"), curve("xmd_2", "x_md axis 2", "m", "right", reference_for="xm_2")],
        caption="The master's hand x_m against its target x_md (dashed, same colour); axis 2 on the right axis.")
    views["object_path"] = line_view("Payload and reference", [
        curve("x_o", "x_o", "m"), curve("x_od", "x_od", "m", reference_for="x_o"), curve("y_o", "y_o", "m", "right"),
        curve("y_od", "y_od", "m", "right", reference_for="y_o")],
        caption="The payload's position against its reference, the master's hand T late (dashed, same colour); "
                "y on the right axis.")
    views["covariance"] = line_view("Estimator gain", [
        curve("lambda_max_1", "axis 1", ""), curve("lambda_max_2", "axis 2", "")], log=True,
        caption="The largest eigenvalue of the estimator's gain Γ_e on each axis, on a log scale.")
    views["forces"] = line_view("Commanded forces |u_k|", [
        curve("force_norm_{}".format(k), "|u_{}|".format(k), "N") for k in range(n)],
        caption="The size of each robot's commanded force; drawn by the {}.".format(name))

    def item(key, label, unit=""):
        return value_item(key, "{} ({})".format(label, name), m.get(key), unit)

    items = [item(key, label, unit) for key, (label, unit) in METRIC_LABELS.items()
             if predicting or not key.startswith("prediction_lead")]
    compare = d.get("compare")
    if compare is not None:
        both = "{} against {}".format(name, ENGINE_LABELS[compare["engine"]])
        items += [value_item("compare_payload_max", "largest payload position difference ({})".format(both),
                             m.get("compare_payload_max"), "m"),
                  value_item("compare_environment_force_max", "largest environment force difference ({})".format(
                      both), m.get("compare_environment_force_max"), "N")]
    views["metrics"] = {"type": "values", "title": "Result ({})".format(name), "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": export_scene(scene), "views": views,
            "default_views": ["topdown", "master", "force_2", "metrics"]}
