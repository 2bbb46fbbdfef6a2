"""Control laws: so far Kanayama kinematic backstepping (:mod:`mmlab.control.backstepping`)."""
