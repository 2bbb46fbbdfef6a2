"""What a ``pair_transport`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`; the top-down view's
spec: :func:`mmlab.viz.topdown.topdown_view`; the series and metrics: pair_contract.md of lab issue 12).

Every number of the metrics view names the engine that computed it; with ``simulation.compare_engine`` the
top-down view outlines the other engine's beam (a ghost) and a plot sets both engines' dF side by side.
"""
from __future__ import annotations

import numpy as np

from .meshcat import scene_to_meshcat
from .scene import path_line, planar_pair_scene
from .topdown import BEAM_COLOR, FOLLOWER_COLOR, LEADER_COLOR, topdown_view
from .views import SERIES_DECIMALS, curve, line_view, run_notes, value_item

ENGINE_LABELS = {"pymunk": "pymunk", "lab": "lab model"}
METRIC_LABELS = {
    "dF_rms": ("RMS of the follower's |dF|", "N"),
    "dF_peak": ("largest follower |dF|", "N"),
    "dM_rms": ("RMS of the follower's |dM|", "N m"),
    "leader_pull_rms": ("RMS of the leader's pull", "N"),
    "wrench_peak": ("largest grasp force", "N"),
    "corr_mu_arm": ("corr(mu, arm speed)", ""),
    "corr_mu_base": ("corr(mu, base speed)", ""),
    "follower_heading_oscillation": ("RMS heading difference after 5 s", "rad"),
    "mu_min": ("lowest mu", ""),
    "leader_ee_error_rms": ("RMS leader end-effector error", "m"),
    "dropped_at": ("object dropped at", "s"),
}


def _padded(array, n):
    """``array`` (M, ...) cut or padded (its last row repeated) to n rows."""
    array = np.asarray(array, dtype=float)
    if len(array) >= n:
        return array[:n]
    return np.concatenate((array, np.repeat(array[-1:], n - len(array), axis=0)))


def payload(scenario, trace, export_scene=scene_to_meshcat):
    """The two robots and the beam: the top-down view, the 3D scene, dF, mu and the speeds, wrenches, torques."""
    s, m, d = trace.series, trace.metrics, trace.details
    params = trace.params
    engine = d["engine"]
    name = ENGINE_LABELS[engine]
    series, units = trace.flat_columns(SERIES_DECIMALS)
    for key, unit in (("mu", ""), ("w", "m^2"), ("arm_speed", "m/s"), ("base_speed", "m/s"),
                      ("grasp_residual", "m")):
        series[key] = np.round(s[key], 7).tolist()
        units[key] = unit
    series["dF_norm"] = np.round(np.hypot(s["dF"][:, 0], s["dF"][:, 1]), SERIES_DECIMALS).tolist()
    series["pull_norm"] = np.round(np.hypot(s["wrench_leader"][:, 0], s["wrench_leader"][:, 1]),
                                   SERIES_DECIMALS).tolist()
    units.update({"dF_norm": "N", "pull_norm": "N"})
    n = len(s["t"])
    beam = d["beam"]
    ee_l, ee_f = s["ee_leader"][:, :2], s["ee_follower"][:, :2]
    arrows = [
        {"name": "beam on the leader's wrist", "color": LEADER_COLOR, "unit": "N", "at": ee_l,
         "vector": s["wrench_world_leader"][:, :2], "moment": s["wrench_world_leader"][:, 2], "scale": None},
        {"name": "beam on the follower's wrist", "color": FOLLOWER_COLOR, "unit": "N", "at": ee_f,
         "vector": s["wrench_world_follower"][:, :2], "moment": s["wrench_world_follower"][:, 2], "scale": None}]
    trails = [{"name": "leader's end-effector reference", "color": "#d1495b", "dash": [6, 4],
               "points": s["ee_ref_leader"]},
              {"name": "leader's base", "color": LEADER_COLOR, "dash": None, "points": s["q_leader"][:, :2]},
              {"name": "follower's base", "color": FOLLOWER_COLOR, "dash": None, "points": s["q_follower"][:, :2]},
              {"name": "beam centre", "color": BEAM_COLOR, "dash": [2, 3], "points": s["beam"][:, :2]}]
    ghosts = []
    compare = d.get("compare")
    views = {}
    if compare is not None:
        other = ENGINE_LABELS[compare["engine"]]
        ghosts.append({"name": "{}'s beam".format(other), "color": "#555555", "pose": _padded(compare["beam"], n)})
        k = min(n, len(compare["t"]))
        series["dF_norm_compare"] = np.round(np.hypot(compare["dF"][:k, 0], compare["dF"][:k, 1]),
                                             SERIES_DECIMALS).tolist()
        series["t_compare"] = np.round(compare["t"][:k], SERIES_DECIMALS).tolist()
        series["dF_norm_own"] = series["dF_norm"][:k]
        units.update({"dF_norm_compare": "N", "dF_norm_own": "N", "t_compare": "s"})
        views["compare"] = line_view("The follower's |dF| in both engines", [
            curve("dF_norm_own", "|dF|, {} (this run)".format(name), "N"),
            curve("dF_norm_compare", "|dF|, {} (the comparison)".format(other), "N")], x="t_compare",
            caption="The follower's force change |dF| in this run ({}) and in the comparison run ({}).".format(
                name, other))
    else:  # a page may list the view for its baked run: a re-run without a comparison says why there is none
        views["compare"] = {"type": "values", "title": "The follower's |dF| in both engines", "items": [value_item(
            "no_compare", "no second engine in this run (simulation.compare_engine: {}; drawn by the {})".format(
                scenario.get("simulation.compare_engine") if "compare_engine" in scenario.values["simulation"]
                else "none", name), None)]}
    snapshots = [v for v in d.get("snapshots", ()) if v <= s["t"][-1] + 1e-9]
    views["topdown"] = topdown_view(
        "Two robots carry the beam, seen from above ({})".format(name),
        "The leader (blue) and the follower (orange), the beam, the wrist wrenches to scale; drawn by {}{}.".format(
            name, "; the outline is the {}'s beam".format(ENGINE_LABELS[compare["engine"]]) if compare else ""),
        s["t"], [{"name": "leader", "color": LEADER_COLOR, "q": s["q_leader"], "params": params},
                 {"name": "follower", "color": FOLLOWER_COLOR, "q": s["q_follower"], "params": params}],
        {"pose": s["beam"], "length": beam["length"], "width": beam["width"]},
        arrows=arrows, trails=trails, ghosts=ghosts, snapshots=snapshots)
    paths = [path_line("leader_path", s["q_leader"][:, :2], 0x1f6fb4),
             path_line("follower_path", s["q_follower"][:, :2], 0xc8641a)]
    scene = planar_pair_scene(params, s["t"], [s["q_leader"], s["q_follower"]], s["beam"], beam["length"],
                              beam["width"], extras=paths)
    views["3d"] = {"type": "meshcat", "caption": "The two robots and the beam ({}).".format(name)}
    by = "drawn by the {}".format(name)
    views.update({
        "dF": line_view("The follower's dF", [
            curve("dFx", "dF_x", "N"), curve("dFy", "dF_y", "N"), curve("dMz", "dM_z", "N m", "right")],
            caption="dF = F − F0, the follower's wrist reading minus its value at the grasp, in the wrist frame "
                    "(the moment dM_z on the right axis); {}.".format(by)),
        "forces": line_view("Grasp forces", [
            curve("pull_norm", "|F| leader", "N"), curve("dF_norm", "|dF| follower", "N")],
            caption="The leader's pull |F| and the follower's |dF|; {}.".format(by)),
        "mu": line_view("The follower's share μ", [
            curve("mu", "μ", ""), curve("arm_speed", "arm speed", "m/s", "right"),
            curve("base_speed", "base speed", "m/s", "right")],
            caption="The follower's manipulability share μ = w / w_max, its arm's and its base's speeds (right "
                    "axis); {}.".format(by)),
        "wrenches": line_view("Wrist readings", [
            curve("Fx_L", "Fx leader", "N"), curve("Fy_L", "Fy leader", "N"), curve("Fx_F", "Fx follower", "N"),
            curve("Fy_F", "Fy follower", "N")],
            caption="The forces each wrist measures, in its wrist frame; {}.".format(by)),
        "headings": line_view("Headings", [
            curve("theta_L", "θ leader", "rad"), curve("theta_F", "θ follower", "rad")],
            caption="The headings θ of the leader's and the follower's bases; {}.".format(by)),
        "base": line_view("The follower's base", [
            curve("v_F", "v", "m/s"), curve("v_ref_F", "v_ref", "m/s", reference_for="v_F"),
            curve("omega_F", "ω", "rad/s", "right"),
            curve("omega_ref_F", "ω_ref", "rad/s", "right", reference_for="omega_F")],
            caption="The follower's base velocities v and ω (right axis) against their references (dashed, same "
                    "colour); {}.".format(by)),
        "torques": line_view("Actuator torques", [
            curve(k, k.replace("tau", "τ"), "N m") for k in ("tauR_L", "tauL_L", "tau1_L", "tau2_L", "tauR_F",
                                                            "tauL_F", "tau1_F", "tau2_F")],
            caption="Every actuator's torque, the leader's (_L) and the follower's (_F); {}.".format(by)),
    })

    def item(key, label, unit=""):
        return value_item(key, "{} ({})".format(label, name), m.get(key), unit)

    items = [item("dF_rms", "RMS of the follower's |dF|", "N"), item("dF_peak", "largest follower |dF|", "N"),
             item("dM_rms", "RMS of the follower's |dM|", "N m"),
             item("leader_pull_rms", "RMS of the leader's pull", "N"),
             item("leader_pull_peak", "largest leader pull", "N"), item("wrench_peak", "largest grasp force", "N"),
             item("corr_mu_arm", "corr(mu, arm speed)"), item("corr_mu_base", "corr(mu, base speed)"),
             item("follower_heading_oscillation", "RMS heading difference after 5 s", "rad"),
             item("mu_min", "lowest mu"), item("leader_ee_error_rms", "RMS leader end-effector error", "m"),
             item("slip_max", "largest lateral slip", "m/s"), item("grasp_residual_max", "largest grasp residual", "m")]
    if m.get("dropped"):
        items.insert(0, item("dropped_at", "object dropped at", "s"))
    if compare is not None:
        both = "{} against {}".format(name, ENGINE_LABELS[compare["engine"]])
        items += [value_item("compare_beam_max", "largest beam position difference ({})".format(both),
                             m.get("compare_beam_max"), "m"),
                  value_item("compare_wrench_max", "largest grasp force difference ({})".format(both),
                             m.get("compare_wrench_max"), "N")]
    views["metrics"] = {"type": "values", "title": "Result ({})".format(name), "items": items}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "notes": run_notes(m),
            "meshcat": export_scene(scene), "views": views, "default_views": ["topdown", "metrics", "dF", "mu"]}
