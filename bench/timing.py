"""Shared by the Python benchmark scripts: wall-time samples of a call."""
import time


def samples(function, repeat):
    """Wall times [s] of ``repeat`` calls of ``function()``."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return times
