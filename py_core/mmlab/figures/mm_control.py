"""Figures of chapter 7, the mobile manipulator's controller: the whole loop, from the end effector's
reference through the redundancy resolution and the five-channel torque law to the robot and back.

Every number these figures show comes from the lab's scenario files (Case I, ``mm_case1_smooth.yaml``).
"""
from __future__ import annotations

from ..viz.svg import ACCENT, INK, MUTED, PURPLE, WARM, Drawing, block, rich_text
from .registry import figure, scenario


def _frame(d, corner, size, colour):
    """A dashed frame round a loop's blocks: ``corner`` its top left, ``size`` (width, height), drawing units."""
    d.items.append('<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="8" fill="none" stroke="{}" '
                   'stroke-width="1" stroke-dasharray="6 4" />'.format(
                       *d.point(corner), size[0] * d.scale, size[1] * d.scale, colour))


@figure("mm-control-loop")
def mm_control_loop():
    """The mobile manipulator's controller (thesis section 7.3 with the lab's redundancy resolution): the
    end-effector reference, closed-loop inverse kinematics into the five reference rates, their integrals,
    the five-channel sliding-mode law with the CMAC's feed-forward, the robot, and the measured state fed back
    (the pose through the forward kinematics to the redundancy resolution, the channels to the torque law)."""
    case = scenario("mm_case1_smooth.yaml")
    k_p, mu_d, k_m = (case.get("controller." + k) for k in ("ee_gain", "damping", "null_gain"))
    slope = case.get("controller.slope.distance")
    d_max, delta = case.get("controller.d_max"), case.get("controller.boundary_layer")
    layers = case.get("controller.cmac.layers")
    d = Drawing((0.0, 0.0, 980.0, 500.0), width=988,
                title="The mobile manipulator's control loops: redundancy resolution cascaded into a five-channel "
                      "sliding-mode torque loop",
                description="A block diagram. The end effector's reference gives the desired position p_d and "
                            "velocity p_d-dot to the redundancy resolution, which also receives the measured "
                            "end-effector position p_e and the task Jacobian J-bar from the forward kinematics. It "
                            "forms the commanded velocity p_c-dot = p_d-dot + K_p (p_d - p_e), each axis of the "
                            "correction held to a speed limit, and the five reference rates nu_ref with the damped "
                            "inverse J-bar-star, plus an optional null-space motion (or the thesis's manipulability "
                            "split instead). The five-channel torque law integrates nu_ref into the channel "
                            "references zeta_ref, compares them with the measured channels zeta and rates nu "
                            "through the surface s, adds the CMAC's feed-forward f-hat and outputs the five "
                            "actuator torques tau. The disturbance torques tau_d add to tau. The robot's reduced "
                            "dynamics turn the torques into the rates nu and the pose q. The CMAC reads nu_ref, "
                            "the shoulder and elbow angles and the arm's reference accelerations, and learns from "
                            "s. The outer loop closes on the end-effector position, the inner loop on the five "
                            "channels. A footnote gives Case I's values: K_p = {:g} per second, mu_d = {:g} m, "
                            "k_m = {:g}, Lambda = {:g} I per second, d_max = {:g}, delta = {:g}.".format(
                                k_p, mu_d, k_m, slope, d_max, delta))
    ref, clik, law, net = (85.0, 300.0), (330.0, 300.0), (690.0, 300.0), (690.0, 425.0)
    total, robot, kin = (905.0, 300.0), (860.0, 150.0), (470.0, 60.0)
    # the two loops' frames
    _frame(d, (192.0, 356.0), (276.0, 112.0), ACCENT)
    rich_text(d, (330.0, 356.0), "kinematic loop: CLIK (this chapter)", ACCENT, 12, offset=(0.0, 6.0))
    _frame(d, (530.0, 484.0), (320.0, 240.0), PURPLE)
    rich_text(d, (530.0, 484.0), "torque loop (chapter 6's law, five channels)", PURPLE, 12, anchor="start",
              offset=(6.0, -14.0))
    # blocks
    block(d, ref, (150.0, 78.0), ["End-effector path", "p_{d}(t) = [x_{d}, y_{d}, z_{d}]", "ṗ_{d}(t)"])
    block(d, clik, (260.0, 96.0), ["Redundancy resolution", "ṗ_{c} = ṗ_{d} + sat(K_{p}(p_{d} − p_{e}))",
                                   "ν_{ref} = J̄^{⋆}ṗ_{c} + (I − J̄^{⋆}J̄)ν_{0}",
                                   "or the split by μ = w/w_{max}"], ACCENT)
    block(d, law, (290.0, 96.0), ["Five-channel torque law", "ζ_{ref} = ∫ν_{ref}dt",
                                  "s = Λ(ζ_{ref} − ζ) + (ν_{ref} − ν)",
                                  "τ = Ē^{−1}[f̂ + K_{s}s + d_{max}s/(‖s‖ + δ)]"], PURPLE)
    block(d, net, (250.0, 58.0), ["CMAC, 10 inputs to 5 outputs", "f̂ = Σ_{j} ξ_{j} 𝒲[a_{j}]"], PURPLE)
    block(d, robot, (230.0, 78.0), ["Robot: reduced dynamics", "M̄ν̇ + C̄ν + Ḡ + F̄ = Ē(τ + τ_{d})",
                                    "q̇ = S(q)ν"])
    block(d, kin, (230.0, 58.0), ["Forward kinematics", "p_{e}(q),  J̄(q) = J_{v}S"])
    # the summing point of the torques and the disturbance
    d.circle(total, 11.0, INK, 1.5, fill="#ffffff")
    rich_text(d, total, "+", INK, 15, offset=(0.0, -5.0))
    # forward path
    tap = 0.5 * (clik[0] + 130.0 + law[0] - 145.0)  # where the CMAC's input leaves the reference rates
    d.arrow((ref[0] + 75.0, ref[1]), (clik[0] - 130.0, clik[1]), INK)
    d.arrow((clik[0] + 130.0, clik[1]), (law[0] - 145.0, law[1]), INK)
    rich_text(d, (tap, clik[1]), "ν_{ref}", INK, 13, anchor="end", offset=(-4.0, 8.0))
    d.arrow((law[0] + 145.0, law[1]), (total[0] - 11.0, total[1]), INK)
    rich_text(d, (0.5 * (law[0] + 165.0 + total[0] - 11.0), law[1]), "τ", INK, 14, offset=(0.0, 8.0), italic=True)
    d.arrow((total[0], 410.0), (total[0], total[1] + 11.0), WARM)
    rich_text(d, (total[0], 410.0), "τ_{d} (disturbance)", WARM, 13, offset=(0.0, 8.0))
    d.line((total[0], total[1] - 11.0), (total[0], 230.0), INK)
    d.line((total[0], 230.0), (robot[0], 230.0), INK)
    d.arrow((robot[0], 230.0), (robot[0], robot[1] + 39.0), INK)
    # the measured channels and rates: out of the robot, back to the torque law (inner loop)
    d.line((robot[0] - 115.0, robot[1]), (law[0], robot[1]), INK)
    rich_text(d, (robot[0] - 115.0, robot[1]), "ν, ζ", INK, 13, anchor="end", offset=(-8.0, 8.0))
    d.arrow((law[0], robot[1]), (law[0], law[1] + 48.0 - 96.0), INK)
    rich_text(d, (law[0], 205.0), "inner loop: ν, ζ", MUTED, 11, anchor="start", offset=(8.0, 0.0))
    # the pose: out of the robot, through the forward kinematics, back to the redundancy resolution
    d.line((robot[0], robot[1] + 39.0 - 78.0), (robot[0], kin[1]), INK)
    rich_text(d, (robot[0], 95.0), "q", INK, 13, anchor="start", offset=(8.0, 0.0), italic=True)
    d.arrow((robot[0], kin[1]), (kin[0] + 115.0, kin[1]), INK)
    d.line((kin[0] - 115.0, kin[1]), (clik[0], kin[1]), INK)
    d.arrow((clik[0], kin[1]), (clik[0], clik[1] - 48.0), INK)
    rich_text(d, (clik[0], kin[1]), "p_{e}, J̄", INK, 13, anchor="end", offset=(-8.0, -4.0))
    rich_text(d, (clik[0], 160.0), "outer loop: p_{e}", MUTED, 11, anchor="start", offset=(8.0, 0.0))
    # the CMAC: reads the reference rates and the arm's pose, feeds forward f-hat, learns from s
    d.dot((tap, law[1]), INK, 3.0)
    d.line((tap, law[1]), (tap, net[1]), INK, 1.2)
    d.arrow((tap, net[1]), (net[0] - 125.0, net[1]), INK, 1.2)
    rich_text(d, (tap, 398.0), "χ: ν_{ref}, q_{2}, q_{3}, the arm's ν̇_{ref}", INK, 12, anchor="end", offset=(-6.0, 0.0))
    d.arrow((net[0] - 40.0, net[1] + 29.0 - 58.0), (net[0] - 40.0, law[1] - 48.0 + 96.0), INK)
    rich_text(d, (net[0] - 40.0, 362.0), "f̂", INK, 13, anchor="end", offset=(-6.0, 0.0))
    d.line((net[0] + 40.0, law[1] - 48.0 + 96.0), (net[0] + 40.0, net[1] + 29.0 - 58.0), PURPLE, 1.5, dash="5 4",
           arrow=True)
    rich_text(d, (net[0] + 40.0, 362.0), "learns from s", PURPLE, 12, anchor="start", offset=(6.0, 0.0))
    # Case I's values, read from its scenario file
    rich_text(d, (10.0, 10.0), "Case I: K_{{p}} = {:g} s^{{−1}}, μ_{{d}} = {:g} m, ν_{{0}} = k_{{m}}∇w with k_{{m}} = {:g};  "
              "Λ = {:g}I s^{{−1}}, d_{{max}} = {:g}, δ = {:g};  CMAC of {} layers".format(
                  k_p, mu_d, k_m, slope, d_max, delta, layers), MUTED, 11, anchor="start")
    return d.svg()
