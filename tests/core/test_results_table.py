"""The results chapter's tables: every cell is the run's own metric, and bad specs are refused."""
import pytest

from mmlab.scenarios import load_file
from mmlab.sim import run
from mmlab.cli import measure_results as results_table

from conftest import SCENARIOS


def test_cells_are_the_runs_metrics():
    spec = {"metrics": ["tracking_error_rms", "settle_time"],
            "runs": [{"label": "kinematic", "scenario": "base_kinematic_pd_circle.yaml"},
                     {"label": "short", "scenario": "base_smc_cmac_circle.yaml",
                      "set": {"simulation.duration": 3.0, "controller.feedforward": "none"}}]}
    table = results_table(spec, str(SCENARIOS))
    assert [c[0] for c in table["columns"]] == ["tracking_error_rms", "settle_time"]
    expected = run(load_file(SCENARIOS / "base_smc_cmac_circle.yaml",
                             {"simulation.duration": 3.0, "controller.feedforward": "none"})).metrics
    assert table["rows"][1]["cells"][0] == "{:.3g}".format(expected["tracking_error_rms"])
    assert table["rows"][0]["cells"][1] == "never"  # the kinematic baseline never settles into the band
    assert table["rows"][1]["set"] == {"simulation.duration": 3.0, "controller.feedforward": "none"}


def test_unknown_metrics_are_refused():
    with pytest.raises(ValueError, match="metrics: unknown energy"):
        results_table({"metrics": ["energy"], "runs": []}, str(SCENARIOS))
