"""The file format of a ``contact_estimation`` scenario: one contact identified online (paper 2's environment
estimator on its own; lab issue 14).

A payload in contact with an environment is moved along a prescribed motion, axis by axis, and the environment's
force on it is measured; the estimator of paper 2 (eqs. 29-34, the corrected sign: :mod:`mmlab.control.estimation`)
identifies the environment from the record as it comes.  Per axis j (1 and 2, the world's x and y)::

    x_j(t) = offset_j + amplitude_j sin(2 pi frequency_j t) + amplitude2_j sin(2 pi frequency2_j t)   (t < stop_time)
    F_e,j  = B_j x_j' + K_j x_j + C_j + noise                                                         [N]

with x_j the displacement from the environment's rest point [m]; after ``excitation.stop_time`` every axis holds
the position it reached (velocity 0).  The estimator's vectors are in paper 2's order,
theta_e = [B1, B2, K1, K2, C1, C2] (N s/m, N s/m, N/m, N/m, N, N).

Run by :mod:`mmlab.sim.contact_estimation`, shown by :mod:`mmlab.viz.contact_estimation`.
"""
from __future__ import annotations

from .common import MAX_STEPS, header
from .fields import Problem, Quantity, Section, Vector

PARAMETERS = ("B1", "B2", "K1", "K2", "C1", "C2")  # paper 2's order of theta_e
AXES = ("axis_1", "axis_2")
ESTIMATE_UNIT = "N s/m, N s/m, N/m, N/m, N, N (B1, B2, K1, K2, C1, C2)"
LIMIT = 1.0e4  # the largest |value| of any environment parameter or bound the lab accepts


def _axis(index):
    """One axis's prescribed motion: two sines and an offset."""
    label = "axis {}".format(index)
    return Section({
        "amplitude": Quantity("m", "Amplitude of the first sine of x_{} (from the rest point).".format(index), 0.0,
                              1.0, label="{} amplitude".format(label), step=0.001),
        "frequency": Quantity("Hz", "Frequency of the first sine of x_{}.".format(index), 0.0, 10.0,
                              label="{} frequency".format(label), step=0.01),
        "amplitude2": Quantity("m", "Amplitude of the second sine of x_{} (0: one frequency only, a poorer "
                                    "excitation).".format(index), 0.0, 1.0, label="{} second amplitude".format(label),
                               step=0.001),
        "frequency2": Quantity("Hz", "Frequency of the second sine of x_{}.".format(index), 0.0, 10.0,
                               label="{} second frequency".format(label), step=0.01),
        "offset": Quantity("m", "Constant part of x_{}: where it oscillates, measured from the rest point.".format(
            index), -1.0, 1.0, label="{} offset".format(label), step=0.001),
    }, "The prescribed motion of {} ({}): x = offset + amplitude sin(2 pi frequency t) + amplitude2 sin(2 pi "
       "frequency2 t).".format(label, "x" if index == 1 else "y"))


SCHEMA = Section(dict(header(
    "contact_estimation", "One contact identified online: paper 2's environment estimator (bounded recursive least "
                          "squares with forgetting) on a prescribed motion."), **{
    "environment": Section({
        "damping": Vector("N s/m", "B_e = [B1, B2], the environment's damping on each axis (B < 0: an active "
                                   "environment, which feeds energy in).", -LIMIT, LIMIT, length=2,
                          label="damping B_e", tex="damping $B_e$"),
        "stiffness": Vector("N/m", "K_e = [K1, K2], the environment's stiffness on each axis.", -LIMIT, LIMIT,
                            length=2, label="stiffness K_e", tex="stiffness $K_e$"),
        "offset": Vector("N", "C_e = [C1, C2], the environment's constant force on each axis.", -LIMIT, LIMIT,
                         length=2, label="constant force C_e"),
    }, "The true environment (paper 2 eq. 3): F_e,j = B_j x_j' + K_j x_j + C_j, the force the payload exerts on it."),
    "excitation": Section(dict({name: _axis(k + 1) for k, name in enumerate(AXES)}, **{
        "stop_time": Quantity("s", "When the motion stops: from then on every axis holds the position it reached, "
                                   "at rest (so nothing more is learnt, and forgetting winds the covariance up).",
                              0.0, 600.0, label="motion stops at", step=0.1),
    }), "The prescribed motion of the contact, axis by axis."),
    "sensor": Section({
        "noise": Quantity("N", "Standard deviation of the force sensor's noise, independent on each axis and at each "
                               "sample (0: a perfect sensor).", 0.0, 100.0, label="force noise", step=0.01),
        "seed": Quantity("", "Seed of the noise (Python's random.Random: the same noise in every runtime).", 0,
                         2 ** 31 - 1, integer=True, label="noise seed"),
    }, "The force measurement: the true F_e plus Gaussian noise."),
    "estimator": Section({
        "initial": Vector(ESTIMATE_UNIT, "theta_e_hat(0) in paper 2's order [B1, B2, K1, K2, C1, C2].", -LIMIT,
                          LIMIT, length=6, label="estimate start"),
        "min": Vector(ESTIMATE_UNIT, "The lower bounds of the estimate (the projection keeps it above), paper "
                                     "order.", -LIMIT, LIMIT, length=6, label="estimate lower bounds"),
        "max": Vector(ESTIMATE_UNIT, "The upper bounds of the estimate (the projection keeps it below), paper "
                                     "order.", -LIMIT, LIMIT, length=6, label="estimate upper bounds"),
        "covariance0": Quantity("", "c of Gamma(0) = c I on each axis (the covariance's start; its units are those "
                                    "of theta per newton, squared, entry by entry).", 0.0, 1.0e6,
                                exclusive_minimum=True, label="covariance start c", tex="covariance start $c$", step=1.0),
        "forgetting": Quantity("1/s", "alpha, the forgetting factor: Gamma' = alpha Gamma - Gamma phi phi^T Gamma / n "
                                      "(0: no forgetting).", 0.0, 10.0, label="forgetting alpha", tex=r"forgetting $\alpha$",
                                step=0.01),
        "nu": Quantity("", "nu of the normalisation n = 1 + nu phi^T Gamma phi (0: none).", 0.0, 100.0,
                       label="normalisation nu", step=0.01),
        "cap": Quantity("", "zeta_M: Gamma stops changing while its largest eigenvalue is above this (the guard "
                            "against wind-up).", 0.0, 1.0e9, exclusive_minimum=True, label="covariance cap zeta_M",
                        step=1.0),
        "filter_time_constant": Quantity("s", "gamma_f of the filter H_f(s) = 1/(gamma_f s + 1)^2 on the regressor "
                                              "and the force.", 0.0, 1.0, exclusive_minimum=True,
                                         label="filter gamma_f", step=0.001),
    }, "The estimator (paper 2 eqs. 29-34, the corrected sign; each axis estimates its own [B_j, K_j, C_j])."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration", step=0.5),
        "dt": Quantity("s", "The sample period: one force sample and one estimator step per period.", 0.0005, 0.05,
                       label="sample period", step=0.0005),
    }, "How the run is sampled."),
}), "One contact identified online.", optional=("description",))


def cross_checks(values):
    """Fields that go together: the estimator's box (each lower bound at most its upper bound, the start inside)
    and the number of samples.  Each problem names every field that decides it."""
    problems = []
    sim = values["simulation"]
    steps = sim["duration"] / sim["dt"]
    if steps > MAX_STEPS:
        why = ("with duration {:g} s and dt {:g} s this is {:.0f} samples; at most {} are allowed (raise dt to at "
               "least {:g} s or shorten the run)").format(sim["duration"], sim["dt"], steps, MAX_STEPS,
                                                          sim["duration"] / MAX_STEPS)
        problems += [Problem("simulation.dt", sim["dt"], why), Problem("simulation.duration", sim["duration"], why)]
    est = values["estimator"]
    reversed_bounds = [k for k in range(6) if not est["min"][k] <= est["max"][k]]
    if reversed_bounds:
        why = "the bounds are reversed for {}: min is above max ({})".format(
            ", ".join(PARAMETERS[k] for k in reversed_bounds),
            ", ".join("{:g} > {:g}".format(est["min"][k], est["max"][k]) for k in reversed_bounds))
        problems += [Problem("estimator.min", est["min"], why), Problem("estimator.max", est["max"], why)]
    else:
        outside = [k for k in range(6) if not est["min"][k] <= est["initial"][k] <= est["max"][k]]
        if outside:
            # the start and both bounds decide it together: each is named, so whichever a student changed is marked
            why = "the estimate's start is outside its bounds for {}; an estimate starts inside them".format(
                ", ".join("{} ({:g} not in [{:g}, {:g}])".format(PARAMETERS[k], est["initial"][k], est["min"][k],
                                                                est["max"][k]) for k in outside))
            problems += [Problem("estimator." + key, est[key], why) for key in ("initial", "min", "max")]
    return problems


def true_parameters(values):
    """theta_e of the scenario's environment in paper 2's order [B1, B2, K1, K2, C1, C2]."""
    env = values["environment"]
    return list(env["damping"]) + list(env["stiffness"]) + list(env["offset"])
