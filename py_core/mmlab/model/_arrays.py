"""Array helpers shared by the model functions: argument checks and stacking.

Errors name the argument and the expected shape, so a student passing a
(3,)-vector where a (..., 2) array is wanted reads which one and why.  The
helpers are cheap on small arrays because closed-loop runs call them at
every step.
"""
from __future__ import annotations

import numpy as np


def as_float_array(value, name, trailing_shape):
    """``value`` as a float array whose last dimensions are ``trailing_shape``.

    Raises ValueError naming ``name`` when the trailing dimensions differ or
    an entry is not finite.
    """
    try:
        array = value if type(value) is np.ndarray and value.dtype == np.float64 else np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("{}: expected numbers of shape (..., {}), got {!r}".format(
            name, ", ".join(str(n) for n in trailing_shape), value))
    k = len(trailing_shape)
    if array.ndim < k or tuple(array.shape[array.ndim - k:]) != tuple(trailing_shape):
        raise ValueError("{}: expected shape (..., {}), got shape {}".format(
            name, ", ".join(str(n) for n in trailing_shape), array.shape))
    if not np.isfinite(array).all():
        raise ValueError("{}: every entry must be finite, got {}".format(name, array))
    return array


def check_positive(value, name):
    """``value`` as a float; raises ValueError unless it is finite and > 0."""
    number = float(value)
    if not (np.isfinite(number) and number > 0.0):
        raise ValueError("{}: must be a finite number > 0, got {!r}".format(name, value))
    return number


def stack_last(*components):
    """Stack broadcastable arrays along a new last axis: (...,) x k -> (..., k)."""
    for component in components:
        if getattr(component, "ndim", 0):
            break
    else:  # all scalars: the common case inside a closed-loop run, and the fastest to build
        return np.array(components, dtype=float)
    shape = np.broadcast(*components).shape if len(components) > 1 else np.shape(components[0])
    out = np.empty(shape + (len(components),))
    for index, component in enumerate(components):
        out[..., index] = component
    return out
