"""The result of a run: time series, metrics and status, built whole by the kind's runner."""
from __future__ import annotations

import numpy as np


OK = {"diverged": False, "diverged_at": None, "reason": None}


class Trace(object):
    """Time series (arrays with time along axis 0), a metrics dict and a status.

    series: name -> array (N,) or (N, k); ``t`` is time [s] (a configuration's sweeps use their own
    variable instead).
    columns: for each (N, k) series, k (short name, unit) pairs naming its columns.
    status: ``diverged`` (bool), ``diverged_at`` (s or None), ``reason`` (text or None).
    A diverged run is cut after the last good sample, so every series is finite.
    params: the robot the run's controller assumed (:class:`mmlab.params.Params`), or None;
    cmac: the run's CMAC as it ended (:class:`mmlab.control.cmac.Cmac`), or None;
    warnings: the modelling assumptions the scenario breaks (Problems, from the kind's preflight);
    details: arrays that are not series (a configuration's Jacobian, its singular values ...).
    """

    def __init__(self, kind, series, metrics, status, columns, params=None, cmac=None, warnings=(), details=None):
        self.kind = kind
        self.series = series
        self.metrics = metrics
        self.status = status
        self.columns = columns
        self.params = params
        self.cmac = cmac
        self.warnings = list(warnings)
        self.details = dict(details or {})

    def flat_columns(self, decimals=None):
        """Every column as its own list, keyed by short name: ``{"t": [...], "x": [...], ...}``.

        Also returns the unit of each key.  ``decimals`` rounds the values
        (for smaller pages; the metrics are never rounded).
        """
        flat, units = {}, {"t": "s"}
        for name, array in self.series.items():
            array = np.asarray(array, dtype=float)
            if decimals is not None:
                array = np.round(array, decimals)
            if array.ndim == 1:
                flat[name] = array.tolist()
                continue
            for index, (key, unit) in enumerate(self.columns[name]):
                flat[key] = array[:, index].tolist()
                units[key] = unit
        return flat, units
