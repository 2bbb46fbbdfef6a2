"""The numbers chapters 7 (the mobile manipulator's controller) and 8 (the results) state, and what their
"Things to try" say a change does: each computed here with the lab's code and read out of the page text
where the page prints it, so that neither the prose nor the lab can change alone.
"""
import math
import re

import numpy as np
import pytest

from mmlab import kinematics
from mmlab.control.resolved_rate import dls_rates, null_space_motion
from mmlab.figures import render
from mmlab.params import preset
from mmlab.scenarios import load_file
from mmlab.sim import run
from mmlab.sim.ee_reference import ee_reference

from conftest import ROOT, SCENARIOS

CASE_I, CASE_II = "mm_case1_smooth.yaml", "mm_case2_corners.yaml"
CIRCLE, SPIRAL = "base_smc_cmac_circle.yaml", "base_smc_cmac_spiral.yaml"
CH7 = (ROOT / "pages" / "07-mm-control.md").read_text(encoding="utf-8")
CH8 = (ROOT / "pages" / "08-results.md").read_text(encoding="utf-8")
_RUNS = {}


def scenario(name, overrides=None):
    return load_file(SCENARIOS / name, dict(overrides or {}))


def trace(name, overrides=None):
    """The run of ``name`` with ``overrides``, run once for this module."""
    key = (name, tuple(sorted((overrides or {}).items())))
    if key not in _RUNS:
        _RUNS[key] = run(scenario(name, overrides))
    return _RUNS[key]


def metric(name, key, overrides=None):
    return trace(name, overrides).metrics[key]


def find(pattern, text):
    """re.search with every space of ``pattern`` standing for any run of white space (the page's line breaks)."""
    found = re.search(pattern.replace(" ", r"\s+"), text)
    assert found, "the page no longer says: " + pattern
    return found


def shown(value, text):
    """Whether ``text`` (a number as the page prints it) is ``value`` rounded to the digits printed."""
    digits = len(text.split(".")[1]) if "." in text else 0
    return abs(value - float(text)) <= 0.5 * 10 ** -digits + 1e-12


def step(text, heading):
    """The text of the step under ``## heading`` (to the next ## heading)."""
    start = text.index("## " + heading + "\n")
    end = text.find("\n## ", start + 3)
    return text[start:] if end < 0 else text[start:end]


# --- 1: the height error is smaller than the horizontal one, not zero ------------------------------

def height_ratio(name):
    m = trace(name).metrics
    return m["ee_error_xy_rms"], m["ee_error_z_rms"], m["ee_error_xy_rms"] / m["ee_error_z_rms"]


def test_case_i_height_error_as_chapter_7_states_it():
    xy, z, ratio = height_ratio(CASE_I)
    found = find(r"its RMS is ([\d.]+) mm against ([\d.]+) mm horizontally, ([\d.]+) times smaller",
                 step(CH7, "Try it: Case I"))
    assert shown(1000 * z, found.group(1)) and shown(1000 * xy, found.group(2)) and shown(ratio, found.group(3))
    assert z > 0.0  # not the thesis's zero


def test_case_ii_height_error_as_chapter_7_states_it():
    xy, z, ratio = height_ratio(CASE_II)
    found = find(r"its RMS is ([\d.]+) mm against ([\d.]+) mm horizontally, ([\d.]+) times smaller",
                 step(CH7, "Case II: sharp corners, and a path out of reach"))
    assert shown(1000 * z, found.group(1)) and shown(1000 * xy, found.group(2)) and shown(ratio, found.group(3))


def test_the_ratios_in_the_summaries_and_chapter_8():
    one, two = height_ratio(CASE_I)[2], height_ratio(CASE_II)[2]
    for text in (step(CH7, "Summary"), step(CH8, "Summary")):
        a, b = find(r"\(([\d.]+) times in Case I, ([\d.]+) times in Case II\)", text).groups()
        assert shown(one, a) and shown(two, b)
    a, b = find(r"in Case I its RMS is ([\d.]+) times smaller than the horizontal error, in Case II ([\d.]+) times",
                step(CH8, "The measured errors: the mobile manipulator")).groups()
    assert shown(one, a) and shown(two, b)


def test_the_base_cannot_help_in_z():
    """The height row of the task Jacobian is zero under v and omega, along Case I's run and anywhere."""
    params = preset("thesis")
    jac = kinematics.task_jacobian(trace(CASE_I).series["q"], params)
    assert np.max(np.abs(jac[:, 2, :2])) == 0.0
    assert np.min(np.max(np.abs(jac[:, 2, 2:]), axis=-1)) > 0.0  # the arm's entries are not
    find(r"The height row of \$\\bar J\$ has zeros under \$v\$ and \$\\omega\$", CH7)
    find(r"height row of \$\\bar J\$ is zero under \$v\$ and \$\\omega\$", CH8)


def test_the_height_error_comes_from_the_arm_s_channels():
    """Chapter 7's explanation, tried: the exact model shrinks it (not to zero), a stronger elbow disturbance
    or no feed-forward multiplies it, far more than the horizontal error."""
    base_z, base_xy = metric(CASE_I, "ee_error_z_rms"), metric(CASE_I, "ee_error_xy_rms")
    exact = {"controller.feedforward": "exact_model"}
    assert 0.0 < metric(CASE_I, "ee_error_z_rms", exact) < base_z
    assert metric(CASE_I, "ee_error_xy_rms", exact) < base_xy
    for change in ({"controller.feedforward": "none"}, {"disturbance.amplitude.tau3": 1.0}):
        z, xy = metric(CASE_I, "ee_error_z_rms", change), metric(CASE_I, "ee_error_xy_rms", change)
        assert z > 3.0 * base_z and xy < 1.5 * base_xy and z / base_z > 2.0 * xy / base_xy, change


def test_the_base_channels_are_slower_than_the_arm_s():
    """Five to seven times: K_s over the nominal mass or inertia on each channel (Case I's file)."""
    gains = scenario(CASE_I).values["controller"]["feedback_gain"]
    base = (gains["distance"] / 57.0, gains["heading"] / 3.9)  # the nominal mass and yaw inertia, as the file says
    arm = (gains["q1"] / 0.06, gains["q2"] / 0.41, gains["q3"] / 0.087)
    assert all(abs(b - 5.0) < 0.2 for b in base)
    assert 4.5 <= min(arm) / 5.0 and max(arm) / 5.0 <= 7.5
    find("about five to seven times slower", CH7)


# --- 2: the boundary layer, never left --------------------------------------------------------------

def largest_surface(name):
    return float(np.max(np.linalg.norm(trace(name).series["s"], axis=-1)))


def test_the_surface_stays_inside_the_boundary_layer():
    sizes = [largest_surface(name) for name in (CASE_I, CASE_II)]
    layers = [scenario(name).get("controller.boundary_layer") for name in (CASE_I, CASE_II)]
    assert layers[0] == layers[1]
    delta = layers[0]
    d_max = scenario(CASE_I).get("controller.d_max")
    for text in (step(CH7, "The five-channel sliding-mode law"), step(CH8, "The measured errors: the mobile manipulator")):
        assert shown(delta, find(r"\\delta = ([\d.]+)\$", text).group(1))
        found = find(r"largest \$\\lVert s\\rVert\$ (?:over the run )?is ([\d.]+) in Case I and ([\d.]+) in "
                     r"Case II, ([\d.]+) and ([\d.]+) of \$\\delta\$", text)
        a, b, ra, rb = found.groups()
        assert shown(sizes[0], a) and shown(sizes[1], b)
        assert shown(sizes[0] / delta, ra) and shown(sizes[1] / delta, rb)
        assert shown(d_max / delta, find(r"d_\{\\max\}/\\delta = ([\d.]+)", text).group(1))
        # the gain d_max / (||s|| + delta) over both runs: from its smallest, at Case II's largest ||s||, to d_max/delta
        lowest = find(r"\(\\lVert s\\rVert \+ \\delta\)\$\s+between ([\d.]+) and", text).group(1)
        assert shown(d_max / (max(sizes) + delta), lowest), (d_max / (max(sizes) + delta), lowest)
    assert max(sizes) < 0.5 * delta  # well inside: the robust term's gain stays within 1/1.5 of d_max/delta
    assert "with $d_{\\max} = " + "{:g}$".format(d_max) in CH7


# --- 3: the spiral's final heading -------------------------------------------------------------------

def test_the_spiral_ends_at_the_heading_chapter_8_states():
    final = float(trace(SPIRAL).series["reference_pose"][-1, 2])
    text = step(CH8, "S8-2: the base on a spiral (Figs. 8.5-8.7)")
    assert shown(final, find(r"reference heading ends at ([\d.]+) rad, not 6", text).group(1))
    assert shown(final, find(r"the lab's spiral ends at ([\d.]+) rad", step(CH8, "Summary")).group(1))
    assert abs(final - 6.0) > 0.1  # not the printed 6 rad


# --- 5: the closed-loop inverse kinematics ---------------------------------------------------------

def test_the_damping_residual_along_case_i():
    """||(I - A) pdot_d|| / (K_p lambda_min(A)), A = Jbar Jbar* (nu_0 = 0), at most what chapter 7 says."""
    case = scenario(CASE_I)
    assert case.get("controller.null_gain") == 0.0
    damping, gain = case.get("controller.damping"), case.get("controller.ee_gain")
    t = trace(CASE_I).series["t"]
    _, velocity = ee_reference(case.values["reference"], t)
    jac = kinematics.task_jacobian(trace(CASE_I).series["q"], preset("thesis"))
    worst, sigma_min = 0.0, math.inf
    for j, v in zip(jac, velocity):
        gram = j @ j.T
        a = gram @ np.linalg.inv(gram + damping ** 2 * np.eye(3))
        # A is Jbar times the lab's damped inverse (dls_rates), column by column
        assert np.allclose(a, j @ np.array([dls_rates(tuple(map(tuple, j)), e, damping) for e in np.eye(3)]).T)
        worst = max(worst, np.linalg.norm((np.eye(3) - a) @ v) / (gain * np.min(np.linalg.eigvalsh(a))))
        sigma_min = min(sigma_min, math.sqrt(np.min(np.linalg.eigvalsh(gram))))
    for text in (step(CH7, "Why the end effector converges: closed-loop inverse kinematics"), step(CH7, "Summary")):
        assert shown(1000 * worst, find(r"at most ([\d.]+) mm", text).group(1))
    # the DLS damping item: 0.3 is larger than the smallest singular value along the run
    assert shown(sigma_min, find(r"along the run \(about ([\d.]+)\)", CH7).group(1))
    assert sigma_min < 0.3


def test_the_null_space_term_leaves_the_end_effector_only_without_damping():
    params = preset("thesis")
    rng = np.random.RandomState(7)
    for _ in range(5):
        q = np.concatenate((rng.uniform(-1, 1, 3), [rng.uniform(-1, 1)], [rng.uniform(0.3, 1.2)], [-rng.uniform(0.4, 2.0)]))
        j = kinematics.task_jacobian(q, params)
        z = (0.0, 0.0, 0.0) + tuple(rng.uniform(-1, 1, 2))
        rows = tuple(map(tuple, j))
        assert np.max(np.abs(j @ np.array(null_space_motion(rows, z, 0.0)))) < 1e-10  # Jbar Pi = 0
        damped = j @ np.array(null_space_motion(rows, z, 0.01))
        gram = j @ j.T
        assert np.allclose(damped, 0.01 ** 2 * np.linalg.solve(gram + 0.01 ** 2 * np.eye(3), j @ np.array(z)))
        assert np.max(np.abs(damped)) > 0.0  # (I - A) Jbar nu_0: of order mu_d^2, not zero


def test_the_correction_limit_never_acts_on_the_feasible_corners():
    case = scenario(CASE_II)
    largest = float(np.max(np.abs(trace(CASE_II).series["ee_error"])))
    assert case.get("controller.ee_gain") * largest < 0.05
    assert case.get("controller.max_ee_speed") == scenario(CASE_I).get("controller.max_ee_speed") == 0.2
    find("0.2 m/s in both Case files", CH7)
    low = {"controller.max_ee_speed": 0.05}
    assert metric(CASE_II, "ee_error_rms", low) == metric(CASE_II, "ee_error_rms")


# --- 4: the two-robot study, and where the split comes from ---------------------------------------

def test_chapter_6_s_two_robot_study_is_pointed_to_where_the_lab_runs_it():
    assert "## The manipulability split (thesis chapter 6)\n" in CH7  # the split is the thesis's section 6.2
    assert "section 6.2" in step(CH7, "The manipulability split (thesis chapter 6)")
    find(r"\*\*That two-robot study has its own chapters\*\*", CH7)
    assert "leader-follower.html" in step(CH7, "Limits of the model")
    claims_step = step(CH8, "Every claim, and the lab's verdict")
    find("Claims C1, C2 and C4 are about the thesis's chapter 6", claims_step)
    assert "leader-follower.html" in claims_step
    from mmlab import claims
    for label in ("C1", "C2", "C4"):  # measured on the planar pair (chapter 10)
        assert claims.BY_LABEL[label].in_the_lab and claims.BY_LABEL[label].measure is not None, label
    assert claims.BY_LABEL["C5"].scope.startswith(claims.NOT_YET)


# --- 7: the figure ------------------------------------------------------------------------------------

def test_the_loop_figure_is_on_chapter_7_with_case_i_s_values():
    assert re.search(r"^figure: mm-control-loop$", CH7, re.M)
    svg = render("mm-control-loop")
    case = scenario(CASE_I)
    footnote = re.search(r"<text[^>]*>(?:<tspan[^>]*>)?Case I: .*?</text>", svg).group(0)
    words = re.sub(r"<[^>]+>", "", footnote)
    for key, shown_as in (("ee_gain", "Kp = {:g} s"), ("damping", "μd= {:g} m"), ("null_gain", "km= {:g};"),
                          ("boundary_layer", "δ = {:g};"), ("d_max", "dmax= {:g},")):
        assert shown_as.format(case.get("controller." + key)).replace(" ", "") in words.replace(" ", ""), (key, words)


# --- 8: the dip ---------------------------------------------------------------------------------------

def test_case_i_dips_10_cm():
    case = scenario(CASE_I)
    t = np.linspace(0.0, case.get("reference.period"), 301)
    position, _ = ee_reference(case.values["reference"], t)
    depth = case.get("reference.start.z") - float(np.min(position[:, 2]))
    assert abs(depth - 0.10) < 1e-9
    find("10 cm of dip", CH7)
    statement = (ROOT / "exercises" / "manipulability_split" / "statement.md").read_text(encoding="utf-8")
    assert "dipping 10 cm" in statement and not re.search(r"\b5 cm", statement)


# --- 9: what the Things to try say --------------------------------------------------------------------

def test_chapter_7_case_i_things_to_try():
    rms = metric(CASE_I, "ee_error_rms")
    split = {"controller.redundancy": "manipulability_split"}
    assert metric(CASE_I, "ee_error_rms", split) > 3.0 * rms
    assert metric(CASE_I, "mu_mean", split) < 0.5 * metric(CASE_I, "mu_mean")
    assert metric(CASE_I, "manipulability_min", split) < 0.1 * metric(CASE_I, "manipulability_min")
    damped = {"controller.damping": 0.3}
    assert metric(CASE_I, "ee_error_rms", damped) > 1.3 * rms
    assert (metric(CASE_I, "ee_error_z_rms", damped) / metric(CASE_I, "ee_error_z_rms")
            > metric(CASE_I, "ee_error_xy_rms", damped) / metric(CASE_I, "ee_error_xy_rms"))
    no_correction = {"controller.ee_gain": 0.0}
    assert 1.3 * rms < metric(CASE_I, "ee_error_rms", no_correction) < 1.8 * rms  # "by about half"
    null = {"controller.null_gain": 1000.0}
    w, w_null = (float(np.mean(trace(CASE_I, o).series["manipulability"])) for o in ({}, null))
    assert w < w_null < 1.1 * w and metric(CASE_I, "ee_error_rms", null) > 1.1 * rms
    thin = {"controller.boundary_layer": 0.05}
    assert "chattering_note" in trace(CASE_I, thin).metrics and "chattering_note" not in trace(CASE_I).metrics
    assert abs(metric(CASE_I, "ee_error_rms", thin) / rms - 1.0) < 0.1
    d_max = scenario(CASE_I).get("controller.d_max")
    find(re.escape("slope $d_{\\max}/\\delta$ becomes ").replace("\\ ", " ") + "{:g}".format(d_max / 0.05), CH7)


def test_chapter_7_case_ii_things_to_try():
    rms = metric(CASE_II, "ee_error_rms")
    high = trace(CASE_II, {"reference.start.z": 3.0})
    assert [w.path for w in high.warnings] == ["reference.start.z"]
    assert high.metrics["saturated_share"] > 0.5 and not high.metrics["diverged"]
    assert metric(CASE_II, "ee_error_rms", {"reference.leg_time": 5.0}) > 1.5 * rms
    assert metric(CASE_II, "ee_error_rms", {"reference.leg_time": 20.0}) < rms
    assert metric(CASE_II, "ee_error_rms", {"controller.ee_gain": 8.0}) > 1.3 * rms  # the cascade, not the CLIK


def test_chapter_8_things_to_try():
    # S8-1
    rms, largest = metric(CIRCLE, "tracking_error_rms"), metric(CIRCLE, "tracking_error_max")
    wide = {"reference.radius": 2.0}
    assert abs(metric(CIRCLE, "tracking_error_rms", wide) / rms - 1.0) < 0.15
    assert 1.7 < metric(CIRCLE, "tracking_error_max", wide) / largest < 2.3  # "doubles"
    series = trace(CIRCLE, wide).series
    at = int(np.argmax(np.hypot(*series["error"][:, :2].T)))
    assert series["t"][at] < 3.0  # at the start
    alone = {"controller.feedforward": "none"}
    assert metric(CIRCLE, "tracking_error_rms", alone) > rms
    assert metric(CIRCLE, "heading_error_max", alone) > metric(CIRCLE, "heading_error_max")
    strong = {"disturbance.amplitude.tau_R": 2.0, "disturbance.amplitude.tau_L": 2.0}
    assert metric(CIRCLE, "tracking_error_rms", strong) > 2.5 * rms
    assert metric(CIRCLE, "settle_time", strong) is None
    in_phase = {"disturbance.phase.tau_L": 0.0}
    assert metric(CIRCLE, "heading_error_max", in_phase) < metric(CIRCLE, "heading_error_max")
    assert metric(CIRCLE, "tracking_error_rms", in_phase) > rms
    # S8-2
    rms = metric(SPIRAL, "tracking_error_rms")
    assert rms * 0.95 < metric(SPIRAL, "tracking_error_rms", alone) <= rms
    assert metric(SPIRAL, "tracking_error_max", alone) > metric(SPIRAL, "tracking_error_max")
    assert metric(SPIRAL, "heading_error_max", alone) > metric(SPIRAL, "heading_error_max")
    assert rms < metric(SPIRAL, "tracking_error_rms", {"plant.mass_scale": 1.5}) < 1.1 * rms
    # S8-4
    z, xy = metric(CASE_II, "ee_error_z_rms"), metric(CASE_II, "ee_error_xy_rms")
    assert metric(CASE_II, "ee_error_z_rms", alone) / z > metric(CASE_II, "ee_error_xy_rms", alone) / xy > 1.0
    high = trace(CASE_II, {"reference.start.z": 3.0}).metrics
    assert shown(high["ee_error_z_rms"], "1.9")
    find("about 1.9 m below the path", CH8)


@pytest.mark.parametrize("text", [CH7, CH8], ids=["chapter 7", "chapter 8"])
def test_every_widget_with_controls_is_followed_by_things_to_try(text):
    """Each scenario widget's "Things to try" names only controls of that widget (by their labels)."""
    from mmlab.worker import control_specs

    blocks = re.findall(r"```widget\n(.*?)```\n(.*?)(?=\n## |\n```widget|\Z)", text, re.S)
    scenario_blocks = [(b, after) for b, after in blocks if "type: scenario" in b]
    assert scenario_blocks
    for body, after in scenario_blocks:
        name = re.search(r"scenario: (\S+)", body).group(1)
        controls = re.search(r"controls: \[(.*)\]", body).group(1).split(", ")
        labels = [spec["label"] for spec in control_specs(scenario(name), controls)]
        assert "Things to try" in after, name
        named = re.findall(r"^- \*\*([^*]+)\*\*", after, re.M)
        assert named, name
        for item in named:
            assert item in labels, (name, item, labels)
        for item in re.findall(r"^- \*\*.*?(?=^- |\Z)", after, re.M | re.S):
            assert "predict" in item.lower() and "*Observe:*" in item and "*Why:*" in item, item[:60]


@pytest.mark.parametrize("text", [CH7, CH8], ids=["chapter 7", "chapter 8"])
def test_limits_and_summary_close_each_chapter(text):
    headings = re.findall(r"^## (.+)$", text, re.M)
    if headings[-1] == "Every claim, and the lab's verdict":  # chapter 8 ends with the tested claims table
        headings = headings[:-1]
    assert headings[-2:] == ["Limits of the model", "Summary"]
    bullets = re.findall(r"^- ", step(text, "Summary"), re.M)
    assert 4 <= len(bullets) <= 7
