"""Scenario files: the schema, validation with field-level problems, and provenance of every number."""
from .load import Scenario, ScenarioError, from_dict, load_file  # noqa: F401
