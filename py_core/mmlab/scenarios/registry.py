"""Every scenario kind's file format, by name: its schema and its checks between fields.

A kind ``K`` has its format in ``mmlab.scenarios.K``, its run in ``mmlab.sim.K`` and its page
payload in ``mmlab.viz.K``; this module only lists them.
"""
from __future__ import annotations

from . import (arm_configuration, base_dynamic, base_kinematic, mm_configuration, mm_dynamic, mm_tracking, pair_transport,
               team_transport, teleoperation)
from . import contact_estimation

KINDS = {"base_kinematic": base_kinematic, "base_dynamic": base_dynamic, "mm_dynamic": mm_dynamic,
         "mm_tracking": mm_tracking, "arm_configuration": arm_configuration, "mm_configuration": mm_configuration,
         "pair_transport": pair_transport, "team_transport": team_transport,
         "teleoperation": teleoperation}
KINDS["contact_estimation"] = contact_estimation
SCHEMAS = {kind: module.SCHEMA for kind, module in KINDS.items()}
CROSS_CHECKS = {kind: module.cross_checks for kind, module in KINDS.items()}


def export_json_schema():
    """The JSON Schema (draft 2020-12) of every scenario kind, for the page and for editors."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "mmlab-scenario.schema.json",
        "title": "Mobile Manipulator Lab scenario",
        "description": "Every number is {value, source, ref|why}: source is thesis, paper or assumed.",
        "oneOf": [schema.json_schema() for schema in SCHEMAS.values()],
    }
