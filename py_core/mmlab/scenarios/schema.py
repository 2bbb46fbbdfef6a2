"""The scenario schema: which fields each kind of scenario has, their units and ranges.

The ranges are what the lab accepts, not what the thesis used: they bound
the values to where the models hold and the runs stay meaningful, and they
are the ranges of the page controls.  A kind's cross-field checks add the
constraints one field alone cannot express (problems) and the modelling
assumptions a value may break (warnings).
"""
from __future__ import annotations

import math

from .fields import Choice, Problem, Quantity, Section, Text

THESIS_SPEED_LIMIT = 5.0 / 3.6  # m/s; thesis section 4.1 assumption 1: vehicle speed below 5 km/h
MAX_STEPS = 200000  # fixed steps per run; keeps a run (and its trace) to a few seconds and megabytes

TRACKED_BASE = Section({
    "wheel_radius": Quantity("m", "Radius of the track sprockets, modelled as wheels.", 0.0, 0.5,
                             exclusive_minimum=True, label="wheel radius"),
    "track_width": Quantity("m", "Distance between the centre lines of the two tracks (full width).", 0.0, 3.0,
                            exclusive_minimum=True, label="track width"),
    "appearance": Section({
        "body_length": Quantity("m", "Length of the drawn body box.", 0.0, 3.0, exclusive_minimum=True),
        "body_height": Quantity("m", "Height of the drawn body box.", 0.0, 1.0, exclusive_minimum=True),
        "track_belt_width": Quantity("m", "Width of each drawn track belt.", 0.0, 0.5, exclusive_minimum=True),
        "track_length": Quantity("m", "Length of each drawn track.", 0.0, 3.0, exclusive_minimum=True),
    }, "Dimensions used only to draw the base in the 3D view."),
}, "The tracked base (thesis Table 8.1).")

BASE_KINEMATIC = Section({
    "kind": Choice(["base_kinematic"], "A tracked base driven by commanded body velocities (no dynamics)."),
    "title": Text("Title shown on pages and in reports."),
    "description": Text("What the scenario shows, in a sentence or two."),
    "robot": TRACKED_BASE,
    "reference": Section({
        "type": Choice(["circle"], "Shape of the reference path."),
        "radius": Quantity("m", "Radius of the reference circle.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Angular rate of the reference around the circle (counter-clockwise).",
                                 0.01, 2.0, label="reference angular rate", step=0.01),
    }, "The reference path (thesis eqs. 7.1-7.5)."),
    "initial_offset": Section({
        "along": Quantity("m", "Start offset ahead of the reference start pose.", -2.0, 2.0,
                          label="start offset ahead", step=0.01),
        "lateral": Quantity("m", "Start offset to the left of the reference start pose.", -2.0, 2.0,
                            label="start offset left", step=0.01),
        "heading": Quantity("rad", "Start heading minus the reference start heading.", -math.pi, math.pi,
                            label="start heading offset", step=0.01),
    }, "Where the base starts, relative to the reference start pose."),
    "controller": Section({
        "type": Choice(["kanayama"], "The kinematic backstepping law of thesis eq. 7.7."),
        "gains": Section({
            "K1": Quantity("1/s", "Gain on the along-track error e1.", 0.0, 20.0, exclusive_minimum=True,
                           label="K1", step=0.1),
            "K2": Quantity("1/m^2", "Gain on the lateral error e2 (scaled by v_r).", 0.0, 100.0,
                           exclusive_minimum=True, label="K2", step=0.1),
            "K3": Quantity("1/m", "Gain on the heading error e3 (scaled by v_r).", 0.0, 40.0,
                           exclusive_minimum=True, label="K3", step=0.1),
        }, "Backstepping gains, all > 0 (thesis eq. 7.7)."),
    }, "The controller."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and integration step: the command is held over each step "
                            "(zero-order hold) while RK4 integrates the pose.", 0.0001, 0.5,
                       label="control period", step=0.001),
        "error_bound": Quantity("m", "A run whose position error exceeds this bound is stopped as diverged.",
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated."),
}, "A base-only kinematic tracking scenario.", optional=("description",))

SCHEMAS = {"base_kinematic": BASE_KINEMATIC}


def cross_checks_base_kinematic(values):
    """Constraints between fields of a base_kinematic scenario: (problems, warnings)."""
    problems, warnings = [], []
    sim = values["simulation"]
    steps = sim["duration"] / sim["dt"]
    if steps > MAX_STEPS:
        problems.append(Problem("simulation.dt", sim["dt"], (
            "with duration {:g} s this is {:.0f} steps; at most {} are allowed "
            "(raise dt to at least {:g} s or shorten the run)").format(
                sim["duration"], steps, MAX_STEPS, sim["duration"] / MAX_STEPS)))
    ref = values["reference"]
    speed = ref["radius"] * ref["angular_rate"]
    if speed > THESIS_SPEED_LIMIT:
        warnings.append(Problem("reference.radius", ref["radius"], (
            "the reference speed radius x angular_rate = {:.3f} m/s exceeds the thesis's model "
            "assumption of at most 5 km/h ({:.3f} m/s, section 4.1)").format(speed, THESIS_SPEED_LIMIT)))
    return problems, warnings


CROSS_CHECKS = {"base_kinematic": cross_checks_base_kinematic}


def export_json_schema():
    """The JSON Schema (draft 2020-12) of every scenario kind, for the page and for editors."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "mmlab-scenario.schema.json",
        "title": "Mobile Manipulator Lab scenario",
        "description": "Every number is {value, source, ref|why}: source is thesis, paper or assumed.",
        "oneOf": [schema.json_schema() for schema in SCHEMAS.values()],
    }
