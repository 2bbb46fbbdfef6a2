"""The file format of a ``teleoperation`` scenario: one master arm driving a team of N planar mobile manipulators
that carry a payload against an environment, over channels with a delay: paper 2's whole system (lab issue 14).

Run by :mod:`mmlab.sim.teleoperation`, shown by :mod:`mmlab.viz.teleoperation`; the master's laws in
:mod:`mmlab.control.teleoperation`, the estimator in :mod:`mmlab.control.estimation`, the slave side's in
:mod:`mmlab.control.team_transport`.  The team's sections (``robot``, ``team``, ``payload``, ``object_control``,
``distribution``, ``bases``, ``communication``, ``simulation``) are the ``team_transport`` kind's, field for field;
the payload's desired path is not a section of its own: it is the delayed master's.
"""
from __future__ import annotations

import math

from ..params import MASTER_PRESETS
from . import team_transport as team
from .common import header
from .fields import Choice, Problem, Quantity, Section, Vector

FEEDBACK = ("prediction", "reflection")  # what the master's target model is fed: eq. 35's prediction, or F_e delayed
MAX_DELAY = 2.0  # s: the channels' buffers are sized by it (paper 2 tests up to 1 s)
SINGULAR_SIN_Q2 = 0.05  # |sin q2| of the master's start below this: stretched or folded (J singular)
ESTIMATE_NAMES = ("B1", "B2", "K1", "K2", "C1", "C2")  # paper 2's order of theta_e (sources.html#teleoperation)
MASTER_NAMES = ("a1", "a2", "a3", "a4")


def _pair(unit, doc, low, high, label, positive=False, tex=None):
    return Vector(unit, doc + " (one value per axis: x, y).", low, high, length=2, exclusive_minimum=positive,
                  label=label, tex=tex)


SCHEMA = Section(dict(header(
    "teleoperation", "One master arm drives a team carrying a payload against an environment over delayed channels: "
                     "paper 2's whole system (target impedance model, master ARC, environment estimation sent back "
                     "instead of force, force prediction)."), **{
    "robot": team.SCHEMA.fields["robot"],
    "team": team.SCHEMA.fields["team"],
    "payload": team.SCHEMA.fields["payload"],
    "object_control": team.SCHEMA.fields["object_control"],
    "distribution": team.SCHEMA.fields["distribution"],
    "bases": team.SCHEMA.fields["bases"],
    "communication": team.SCHEMA.fields["communication"],
    "master": Section({
        "preset": Choice(list(MASTER_PRESETS), "The master arm (mmlab.params.master_preset): paper 2's."),
        "start": Section({
            "q1": Quantity("rad", "The master's shoulder angle at the start, from the horizontal.", -3.2, 3.2,
                           label="master start q1", step=0.01),
            "q2": Quantity("rad", "The master's elbow angle at the start (relative to link 1).", -3.2, 3.2,
                           label="master start q2", step=0.01),
        }, "The master arm's start posture (at rest)."),
        "target": Section({
            "mass": _pair("kg", "M_d of the target impedance model (eq. 36)", 0.0, 100.0, "target mass M_d", True),
            "damping": _pair("N s/m", "C_d of the target model", 0.0, 1000.0, "target damping C_d"),
            "gravity": _pair("N", "G_d of the target model, a constant force on the target", -100.0, 100.0,
                             "target gravity G_d"),
        }, "The target impedance model M_d x_md'' + C_d x_md' + G_d = F_h - k_f F_fb (paper 2 eq. 36)."),
        "control": Section({
            "k_m1": _pair("1/s", "k_m1: s_m = e_m' + k_m1 e_m", 0.0, 5000.0, "master k_m1", True),
            "K_p": _pair("N s/m", "K_p: u_mc = ... - K_p s_m", 0.0, 1.0e4, "master K_p", True),
            "substeps": Quantity("", "Master control steps per slave step: the master's period is simulation.dt "
                                     "divided by this (a haptic master's loop runs faster than the network).", 1, 50,
                                 integer=True, label="master substeps"),
            "robust_sigma": Quantity("N m/s", "sigma_m of the robust term u_f = -(h^2 / (4 sigma_m)) s_m.", 0.0,
                                     1.0e6, exclusive_minimum=True, label="master robust sigma", step=0.1),
            "adaptation": Section({
                "initial": Vector("", "The start estimate of theta_m = [a1, a2, a3, a4] (kg m^2, kg m^2, kg m^2, "
                                      "kg m).", 0.0, 10.0, length=4, label="theta_m estimate start"),
                "min": Vector("", "theta_m's lower bounds.", 0.0, 10.0, length=4, label="theta_m lower bounds"),
                "max": Vector("", "theta_m's upper bounds.", 0.0, 10.0, length=4, label="theta_m upper bounds"),
                "gain": Vector("", "Gamma_m's diagonal (0: no adaptation).", 0.0, 1.0e4, length=4,
                               label="Gamma_m"),
            }, "The master's parameter estimate and its projection adaptation (the corrected sign)."),
        }, "The master's adaptive robust tracking of the target (paper 2 eqs. 38-42)."),
    }, "The master: a 2-link arm in a vertical plane (paper 2 section 5's values), driven by the operator."),
    "human": Section({
        "amplitude": Quantity("", "A: the operator's force F_h = A [0.5 sin(2 pi f t), sin(2 pi f t)] N.", 0.0, 20.0,
                              label="human force amplitude", step=0.05),
        "frequency": Quantity("Hz", "f of the operator's force (paper 2: sin(pi t), f = 0.5 Hz).", 0.0, 5.0,
                              label="human force frequency", step=0.05),
    }, "The operator's force on the master's hand."),
    "channel": Section({
        "delay": Quantity("s", "T: each way's delay between the master and the slaves.", 0.0, MAX_DELAY,
                          label="delay T", tex="delay $T$", step=0.05),
        "feedback": Choice(list(FEEDBACK), "prediction: the slaves send the environment's estimate and the master "
                                           "predicts the force (eq. 35); reflection: the slaves send the measured "
                                           "force, which the master feels T late."),
        "position_scale": Quantity("", "k_m: the object moves k_m times the master's hand.", 0.0, 100.0,
                                   exclusive_minimum=True, label="position scale k_m", step=0.5),
        "force_scale": Quantity("", "k_f: the operator feels k_f times the environment's force.", 0.0, 10.0,
                                label="force scale k_f", step=0.01),
        "filter_time_constant": Quantity("s", "tau_r of the slaves' reference filter H_r(s) = 1/(tau_r s + 1)^2.",
                                         0.0, 1.0, exclusive_minimum=True, label="filter tau_r", step=0.001),
    }, "The channels between the master and the slaves, and the scalings."),
    "environment": Section({
        "damping": _pair("N s/m", "B_e: F_e = B_e x' + K_e x + C_e (negative: an active environment)", -1000.0,
                         1000.0, "environment B_e", tex="environment $B_e$"),
        "stiffness": _pair("N/m", "K_e of the environment (a spring: >= 0)", 0.0, 1.0e4, "environment K_e",
                           tex="environment $K_e$"),
        "offset": _pair("N", "C_e of the environment", -1000.0, 1000.0, "environment C_e"),
    }, "The environment the payload touches, at rest where the payload starts (paper 2 eq. 4)."),
    "estimator": Section({
        "initial": Vector("", "theta_e's start estimate [B1, B2, K1, K2, C1, C2] (N s/m, N s/m, N/m, N/m, N, N).",
                          -1.0e4, 1.0e4, length=6, label="theta_e estimate start"),
        "min": Vector("", "theta_e's lower bounds, same order.", -1.0e4, 1.0e4, length=6,
                      label="theta_e lower bounds"),
        "max": Vector("", "theta_e's upper bounds, same order.", -1.0e4, 1.0e4, length=6,
                      label="theta_e upper bounds"),
        "covariance": Quantity("", "Gamma_e(0) = c I on each axis.", 0.0, 1.0e6, exclusive_minimum=True,
                               label="Gamma_e(0)", step=1.0),
        "forgetting": Quantity("1/s", "alpha, the forgetting factor of eq. 32.", 0.0, 10.0,
                               label="forgetting alpha", tex=r"forgetting $\alpha$", step=0.01),
        "normalisation": Quantity("", "nu of eqs. 32-33.", 0.0, 100.0, label="nu", step=0.01),
        "cap": Quantity("", "zeta_M: Gamma_e stops growing when its largest eigenvalue passes it.", 0.0, 1.0e7,
                        exclusive_minimum=True, label="cap zeta_M", step=10.0),
        "filter_time_constant": Quantity("s", "gamma_f of H_f(s) = 1/(gamma_f s + 1)^2.", 0.0, 1.0,
                                         exclusive_minimum=True, label="filter gamma_f", step=0.001),
    }, "The slaves' online estimate of the environment (paper 2 eqs. 29-33, per axis, the corrected sign)."),
    "simulation": team.SCHEMA.fields["simulation"],
}), "One master arm teleoperating a team that carries a payload against an environment.", optional=("description",))


def _box(problems, path, initial, lower, upper, names):
    for k, name in enumerate(names):
        if not lower[k] <= upper[k]:
            why = "the bounds of {} are reversed: min {:g} is above max {:g}".format(name, lower[k], upper[k])
            problems += [Problem(path + ".min", lower, why), Problem(path + ".max", upper, why)]
        elif not lower[k] <= initial[k] <= upper[k]:
            why = "the start estimate of {} ({:g}) is outside its bounds [{:g}, {:g}]; an estimate starts inside".format(
                name, initial[k], lower[k], upper[k])
            problems += [Problem(path + "." + key, value, why)
                         for key, value in (("initial", initial), ("min", lower), ("max", upper))]


def cross_checks(values):
    """The team's checks (its sections are the team's), the bounds of both estimates, the master's start away from
    its singular postures, and the delay within what the reference filter and the run can hold."""
    problems = team.cross_checks(values)
    est = values["estimator"]
    _box(problems, "estimator", est["initial"], est["min"], est["max"], ESTIMATE_NAMES)
    ad = values["master"]["control"]["adaptation"]
    _box(problems, "master.control.adaptation", ad["initial"], ad["min"], ad["max"], MASTER_NAMES)
    start = values["master"]["start"]
    if abs(math.sin(start["q2"])) < SINGULAR_SIN_Q2:
        problems.append(Problem("master.start.q2", start["q2"], (
            "the master starts stretched or folded (|sin q2| = {:.3f} < {:g}), where its Jacobian is singular and "
            "the Cartesian law is undefined; bend the elbow").format(abs(math.sin(start["q2"])), SINGULAR_SIN_Q2)))
    sim = values["simulation"]
    if values["channel"]["delay"] > sim["duration"]:
        problems.append(Problem("channel.delay", values["channel"]["delay"], (
            "the delay is longer than the run ({:g} s): nothing the master does would reach the slaves").format(
                sim["duration"])))
    return problems
