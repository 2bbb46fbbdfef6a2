"""A small cache of offline-trained CMACs, so a page re-running a scenario does not retrain.

Offline training depends only on what the controller's designer knows: the nominal robot, the
reference, the controller and the simulation settings, not on the real robot (``plant``) or the
disturbances.  The page's worker keeps one Python process, so changing a disturbance or the mismatch
re-runs only the closed loop.  A hit returns a clone: the run adapts its own copy of the weights.
"""
from __future__ import annotations

import json
from collections import OrderedDict

_CACHE = OrderedDict()
SIZE = 4  # trained CMACs kept (the MM's weights are 2 MB each)


def _key(kind, values):
    relevant = {name: value for name, value in values.items() if name not in ("plant", "disturbance", "title",
                                                                              "description")}
    controller = dict(relevant["controller"])
    cmac = dict(controller["cmac"])
    cmac.pop("online", None)
    controller["cmac"] = cmac
    controller.pop("feedforward", None)
    relevant["controller"] = controller
    return kind + json.dumps(relevant, sort_keys=True, default=str)


def pretrained(kind, values, train):
    """The CMAC ``train()`` returns, as (cmac, history), trained once per distinct designer's setup."""
    key = _key(kind, values)
    if key in _CACHE:
        _CACHE.move_to_end(key)
    else:
        _CACHE[key] = train()
        while len(_CACHE) > SIZE:
            _CACHE.popitem(last=False)
    cmac, history = _CACHE[key]
    return cmac.clone(), list(history)


def clear():
    """Forget every trained CMAC (tests use it to time a cold start)."""
    _CACHE.clear()
