"""The results chapter's tables: every cell is the run's own metric, and bad specs are refused."""
import pytest

from mmlab.scenarios import load_file
from mmlab.sim import run
from mmlab.cli import measure_results as results_table
from mmlab.viz import results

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
    first = run(load_file(SCENARIOS / "base_kinematic_pd_circle.yaml")).metrics
    style = results.column_style([first["tracking_error_rms"], expected["tracking_error_rms"]])
    assert table["rows"][1]["cells"][0] == results._cell(expected["tracking_error_rms"], style)
    assert table["rows"][0]["cells"][1] == "never"  # the kinematic baseline never settles into the band
    assert table["rows"][1]["set"] == {"simulation.duration": 3.0, "controller.feedforward": "none"}


def test_unknown_metrics_are_refused():
    with pytest.raises(ValueError, match="metrics: unknown energy"):
        results_table({"metrics": ["energy"], "runs": []}, str(SCENARIOS))


def test_one_number_format_per_column():
    """Issue 15: a column printed 0.00015 beside 4.18e-05; now a column whose numbers span more than
    [1e-3, 1e3) is scientific throughout, and one within it fixed throughout."""
    mixed = [1.5e-4, 4.18e-05, 0.0, None]
    assert results.column_style(mixed) == "scientific"
    assert [results._cell(v, "scientific") for v in mixed] == ["1.50e-04", "4.18e-05", "0", "never"]
    assert results.column_style([0.012, 3.4, 999.0]) == "fixed"
    assert results.column_style([0.012, 3.4, 1500.0]) == "scientific"
