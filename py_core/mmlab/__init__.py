"""mmlab: the Python core of the Mobile Manipulator Lab.

Subpackages follow what a student learns:

* :mod:`mmlab.model` - kinematics of the tracked base (later: the arm, dynamics);
* :mod:`mmlab.control` - control laws (Kanayama backstepping);
* :mod:`mmlab.sim` - integrators, reference trajectories, closed-loop runs;
* :mod:`mmlab.scenarios` - scenario files: schema, validation, provenance;
* :mod:`mmlab.viz` - backend-neutral scenes, meshcat export, page payloads.

It runs unchanged in CPython and in Pyodide (Python >= 3.8, NumPy >= 1.17).
"""
__version__ = "0.1.0"
