"""Metrics that several kinds of run share: how well a base tracks its reference."""
from __future__ import annotations

import numpy as np

SETTLE_POSITION = 0.01  # m; the band of thesis claim C6 (the results chapter)
SETTLE_HEADING = 0.01  # rad


def base_metrics(t, error, status):
    """Tracking metrics of a base run.

    tracking_error = sqrt(e1^2 + e2^2) [m] (frame-independent: the same as the
    world-frame position error), heading error |e3| [rad].  ``settle_time`` is
    the first time after which the position error stays below 1 cm and the
    heading error below 0.01 rad (the band of thesis claim C6), or None.
    """
    position = np.hypot(error[:, 0], error[:, 1]) if len(t) else np.zeros(0)
    heading = np.abs(error[:, 2]) if len(t) else np.zeros(0)
    inside = (position < SETTLE_POSITION) & (heading < SETTLE_HEADING)
    settle_time = None
    if len(t) and inside[-1] and not status["diverged"]:
        outside = np.nonzero(~inside)[0]
        settle_time = float(t[outside[-1] + 1]) if len(outside) else float(t[0])
    return {
        "tracking_error_rms": float(np.sqrt(np.mean(position ** 2))) if len(t) else None,
        "tracking_error_max": float(np.max(position)) if len(t) else None,
        "tracking_error_final": float(position[-1]) if len(t) else None,
        "heading_error_final": float(heading[-1]) if len(t) else None,
        "settle_time": settle_time,
        "diverged": bool(status["diverged"]),
        "diverged_at": status["diverged_at"],
        "duration_simulated": float(t[-1]) if len(t) else 0.0,
    }
