"""mmlab: the Python core of the Mobile Manipulator Lab.

Its packages are layers, each importing only from those below it (checked by import-linter):

* :mod:`mmlab.params` - the robot's physical parameters, as presets with provenance;
* :mod:`mmlab.model` - the tracked base, the arm, the whole robot's kinematics and reduced
  Lagrange dynamics, the actuators, redundancy (public entry points: :mod:`mmlab.kinematics`,
  :mod:`mmlab.dynamics`);
* :mod:`mmlab.control` - control laws: Kanayama backstepping, sliding mode, the CMAC,
  resolved-rate redundancy resolution, joint PD, open-loop torques;
* :mod:`mmlab.scenarios` - the scenario file format only: schema, validation, provenance;
* :mod:`mmlab.sim` - runs: each scenario kind assembled into a plant and a controller and run;
* :mod:`mmlab.viz` - what a finished run shows: scenes, meshcat commands, page payloads;
* :mod:`mmlab.cli`, :mod:`mmlab.worker` (the page's entry), :mod:`mmlab.grading` and :mod:`mmlab.claims`
  (the thesis's claims measured, with a verdict each) on top.

A scenario kind ``K`` has a module named after it in ``scenarios``, ``sim`` and ``viz``.  It runs
unchanged in CPython and in Pyodide (Python >= 3.8, NumPy >= 1.17).
"""
__version__ = "0.1.0"
