"""Delay lines: a signal sent over a channel that takes T seconds (lab issue 13; used again by teleoperation).

A :class:`DelayLine` is fed one sample per control step and read ``T`` seconds in the past.  The delay may be
constant (paper 2's simulation: the inter-robot channel's T_d = 0.2 s, the master-slave channel's T = 0.5 s) or
change from one read to the next (paper 2's theory allows T(t)); it must stay within ``max_delay``, which sizes
the buffer.  Between two samples the value is interpolated linearly; a delay of zero reads the newest sample.

**Before the first packet arrives** (t - T earlier than the first sample) the line returns its ``initial``
value: what the receiver assumes it last heard (the lab's decision; the source says nothing, see
sources.html#team-transport).  A delay line never extrapolates and never reads the future: a read at a delay
shorter than zero is refused.

Values are tuples of floats (one per channel) so the simulation's float loops stay free of NumPy; a scalar
signal is a 1-tuple.  Example: a ramp sent with a 0.2 s delay, sampled every 0.1 s::

    >>> line = DelayLine(0.1, 0.5, initial=(0.0,))
    >>> for k in range(6):
    ...     line.push(0.1 * k, (float(k),))
    >>> line.read(0.2)             # sent at t = 0.3 s
    (3.0,)
    >>> line.read(0.25)            # halfway between the samples of 0.2 s and 0.3 s
    (2.5,)
    >>> DelayLine(0.1, 0.5, initial=(7.0,)).read(0.2)     # nothing has arrived yet
    (7.0,)
"""
from __future__ import annotations

import math


class DelayLine(object):
    """One channel of ``width`` floats delayed by up to ``max_delay`` [s], fed every ``dt`` [s].

    ``push(t, value)`` stores the sample taken at ``t`` (samples must come every dt, in order);
    ``read(delay)`` the value sent ``delay`` seconds before the newest sample (``initial`` if that is before
    the first one).  Memory: ``ceil(max_delay / dt) + 2`` samples.
    """

    __slots__ = ("dt", "max_delay", "initial", "width", "_size", "_values", "_count", "_last_t")

    def __init__(self, dt, max_delay, initial):
        dt, max_delay = float(dt), float(max_delay)
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError("dt: the sample period must be a finite number > 0 s, got {!r}".format(dt))
        if not (math.isfinite(max_delay) and max_delay >= 0.0):
            raise ValueError("max_delay: must be a finite number >= 0 s, got {!r}".format(max_delay))
        initial = tuple(float(v) for v in initial)
        if not initial or not all(math.isfinite(v) for v in initial):
            raise ValueError("initial: one or more finite numbers are needed, got {!r}".format(initial))
        self.dt, self.max_delay, self.initial, self.width = dt, max_delay, initial, len(initial)
        self._size = int(math.ceil(max_delay / dt - 1e-9)) + 2
        self._values = [initial] * self._size
        self._count = 0
        self._last_t = None

    def push(self, t, value):
        """Store the sample taken at time ``t`` [s] (the next one after the last, dt later)."""
        if self._last_t is not None and abs(t - self._last_t - self.dt) > 1e-9 * max(1.0, abs(t)):
            raise ValueError("push: samples must come every dt = {:g} s; got t = {!r} after {!r}".format(
                self.dt, t, self._last_t))
        if len(value) != self.width:
            raise ValueError("push: {} values expected, got {}".format(self.width, len(value)))
        self._values[self._count % self._size] = tuple(value)
        self._count += 1
        self._last_t = t

    def read(self, delay):
        """The signal ``delay`` [s] before the newest sample (0 <= delay <= max_delay), linearly interpolated;
        ``initial`` for a time before the first sample."""
        if not (0.0 <= delay <= self.max_delay + 1e-12):
            raise ValueError("read: the delay {!r} s is outside [0, max_delay = {:g}] s".format(delay, self.max_delay))
        if self._count == 0:
            return self.initial
        back = delay / self.dt
        whole = int(math.floor(back + 1e-9))
        fraction = back - whole
        if fraction < 1e-9:
            fraction = 0.0
        newest = self._count - 1
        late = newest - whole            # the sample at or just after the wanted time
        if late < 0:
            return self.initial
        after = self._values[late % self._size]
        if fraction == 0.0:
            return after
        if late == 0:                    # between "before anything was sent" and the first sample: not yet here
            return self.initial
        before = self._values[(late - 1) % self._size]
        return tuple(a + fraction * (b - a) for a, b in zip(after, before))
