"""What a ``contact_estimation`` run shows on a page (the payload contract: :mod:`mmlab.viz.views`).

Plots: each estimate against its true value (the true value a dashed constant), each axis's lambda_max(Gamma) on a
log axis with the cap, the prescribed motion x_j(t), the prediction error eps_j, the measured and filtered force;
a table of the run's measures.  No 3D view; the payload carries the plotted series only (the trace has the
filtered regressor too).  A long run's series are thinned to at most :data:`MAX_POINTS` samples
for the page (every k-th sample, the last one kept); the metrics are the whole record's.
"""
from __future__ import annotations

import numpy as np

from .views import SERIES_DECIMALS, curve, line_view, value_item

MAX_POINTS = 3001  # samples per plotted series (a 15 s run at 5 ms is 3001)
TRUE_DASH = [6, 4]
UNITS = {"B": "N s/m", "K": "N/m", "C": "N"}
NAMES = {"B": "damping", "K": "stiffness", "C": "constant force"}
METRIC_LABELS = {
    "estimate_box_excursion_max": ("largest excursion of an estimate outside its bounds", ""),
    "covariance_lambda_max_final": ("lambda_max(Gamma) at the end (axes 1, 2)", ""),
    "covariance_cap_time": ("when lambda_max(Gamma) passes the cap (axes 1, 2)", "s"),
    "estimate_error_final": ("final error |theta_hat - theta| (B1, B2, K1, K2, C1, C2)", "N s/m, N/m, N"),
    "estimate_settle_time": ("when each estimate stays within 5 % (B1, B2, K1, K2, C1, C2)", "s"),
    "prediction_error_rms": ("RMS prediction error eps (axes 1, 2)", "N"),
}


def thinned(count):
    """The sample indices a page plots: every k-th of ``count``, the last one kept, at most MAX_POINTS.

        >>> thinned(5).tolist()
        [0, 1, 2, 3, 4]
        >>> len(thinned(6001)), int(thinned(6001)[-1])
        (3001, 6000)
    """
    stride = max(1, -(-(count - 1) // (MAX_POINTS - 1)))
    index = np.arange(0, count, stride)
    if index[-1] != count - 1:
        index = np.append(index, count - 1)
    return index


def _estimate_view(letter):
    unit = UNITS[letter]
    series = []
    for j in ("1", "2"):
        estimate = "{}{}_hat".format(letter, j)
        series += [curve(estimate, "{}_{} estimate".format(letter, j), unit),
                   curve("{}{}_true".format(letter, j), "{}_{} true".format(letter, j), unit, reference_for=estimate)]
    return line_view("{} estimates".format(NAMES[letter].capitalize()), series, marker=None,
                     caption="The {} estimates {}_1, {}_2 on the two axes against their true values (dashed, same "
                             "colour).".format(NAMES[letter], letter, letter))


def _number(value):
    return None if value is None else float(value)


def payload(scenario, trace, export_scene=None):
    """The contact's estimates against the truth, the covariance and its cap, the motion, the prediction error."""
    s, m, d = trace.series, trace.metrics, trace.details
    index = thinned(len(s["t"]))
    flat, units = trace.flat_columns()
    series = {key: np.round(np.asarray(values)[index], SERIES_DECIMALS).tolist() for key, values in flat.items()}
    count = len(index)
    for k, name in enumerate(m["parameters"]):
        series[name + "_true"] = [float(d["true"][k])] * count
        units[name + "_true"] = units[name + "_hat"]
    series["cap"] = [float(d["cap"])] * count
    units["cap"] = ""
    for j in ("1", "2"):  # lambda_max spans decades: significant digits, not decimals
        series["lambda_max_" + j] = [float("{:.6g}".format(v)) for v in np.asarray(flat["lambda_max_" + j])[index]]
    stop = d["stop_time"]
    stopped = "; the motion stops at {:g} s".format(stop) if stop < m["duration"] else ""
    views = {
        "damping": _estimate_view("B"),
        "stiffness": _estimate_view("K"),
        "constant": _estimate_view("C"),
        "covariance": line_view("Covariance size", [curve("lambda_max_1", "λ_max(Γ_1)", ""),
                                                    curve("lambda_max_2", "λ_max(Γ_2)", ""),
                                                    curve("cap", "cap ζ_M", "", dash=TRUE_DASH)],
                                marker=None, log=True,
                                caption="How large the covariance is: λ_max(Γ) on each axis against the cap ζ_M "
                                        "(dashed), on a log scale{}.".format(stopped)),
        "excitation": line_view("Prescribed motion", [
            curve("x_1", "x_1", "m"), curve("x_2", "x_2", "m")], marker=None,
            caption="The prescribed motion x_j(t), the displacement from the rest point{}.".format(stopped)),
        "velocity": line_view("Prescribed velocity", [
            curve("v_1", "ẋ_1", "m/s"), curve("v_2", "ẋ_2", "m/s")], marker=None,
            caption="The prescribed velocity ẋ_j(t){}.".format(stopped)),
        "prediction_error": line_view("Prediction error", [
            curve("eps_1", "ε_1", "N"), curve("eps_2", "ε_2", "N")], marker=None,
            caption="The prediction error ε_j = φ_fᵀ θ̂_j − F_f,j on each axis."),
        "force": line_view("Measured and filtered force", [
            curve("F_1", "F_1 measured", "N"), curve("F_f_1", "F_f,1 filtered", "N"),
            curve("F_2", "F_2 measured", "N"), curve("F_f_2", "F_f,2 filtered", "N")], marker=None,
            caption="The measured force F_j and the filtered force F_f,j the estimator uses."),
    }
    items = []
    for k, name in enumerate(m["parameters"]):
        unit = UNITS[name[0]]
        items += [value_item(name + "_final", "{} estimate at the end (true {:g})".format(name, d["true"][k]),
                             m["estimate_final"][k], unit),
                  value_item(name + "_error", "{} final error".format(name), m["estimate_error_final"][k], unit),
                  value_item(name + "_settle", "{} within 5 % of the true value from".format(name),
                             _number(m["estimate_settle_time"][k]), "s")]
    items.append(value_item("box_excursion", "largest excursion outside the bounds",
                            m["estimate_box_excursion_max"]))
    for j in range(2):
        items += [value_item("lambda_max_final_{}".format(j + 1), "lambda_max(Gamma_{}) at the end".format(j + 1),
                             m["covariance_lambda_max_final"][j]),
                  value_item("cap_time_{}".format(j + 1), "lambda_max(Gamma_{}) passes the cap at"
                             .format(j + 1), _number(m["covariance_cap_time"][j]), "s"),
                  value_item("eps_rms_{}".format(j + 1), "RMS prediction error eps_{}".format(j + 1),
                             m["prediction_error_rms"][j], "N")]
    views["metrics"] = {"type": "values", "title": "Result", "items": items}
    shown = {"t"} | {c["key"] for view in views.values() if view["type"] == "line" for c in view["series"]}
    series = {key: values for key, values in series.items() if key in shown}  # what the plots draw, no more
    units = {key: unit for key, unit in units.items() if key in shown}
    return {"series": series, "units": units, "metrics": m, "status": trace.status, "meshcat": None,
            "views": views,
            "default_views": ["damping", "stiffness", "covariance", "excitation", "prediction_error", "metrics"]}
