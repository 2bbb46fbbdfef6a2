"""The same robot as an MJCF model, for cross-checking the dynamics against MuJoCo.

The lab's model is checked against an independent multibody engine, as the
co-simulation paper (sources.html#independent-engine) checks its analytic
Euler-Lagrange model against one.  The MJCF holds the same joints and the
same mass model (sources.html#mass-model): slide x, slide y and a yaw hinge on the base
body (the axle midpoint), then the waist, shoulder and elbow hinges; point
masses with isotropic inertias at the arm base, the waist top, the elbow and
the end effector; a site ``ee`` at the end effector.  MuJoCo knows nothing of
the nonholonomic constraint: compare the unconstrained terms (M, C qdot + G)
and project them with S.  Generating the text needs no MuJoCo; loading it
does (``mujoco.MjModel.from_xml_string``).
"""
from __future__ import annotations

JOINTS = ("x", "y", "theta", "q1", "q2", "q3")


def _inertial(pos, mass, inertia):
    return ('<inertial pos="{:.17g} {:.17g} {:.17g}" mass="{:.17g}" diaginertia="{i:.17g} {i:.17g} {i:.17g}"/>'
            .format(pos[0], pos[1], pos[2], mass, i=inertia))


def mobile_manipulator_mjcf(params, timestep=0.001):
    """MJCF text of the mobile manipulator for ``params`` (every mass and inertia must be > 0 for MuJoCo)."""
    p = params
    if not p.has_arm or min(p.m1, p.m2, p.m3, p.I1, p.I2, p.I3) <= 0.0:
        raise ValueError("MuJoCo needs every link mass and inertia > 0; {} has a massless part".format(p.name))
    return """<mujoco model="mobile_manipulator">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 {g_down:.17g}" timestep="{timestep:.17g}" integrator="RK4"/>
  <worldbody>
    <body name="base" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="theta" type="hinge" axis="0 0 1"/>
      {base}
      <body name="link1" pos="{d:.17g} 0 {h:.17g}">
        <joint name="q1" type="hinge" axis="0 0 1"/>
        {link1}
        <body name="link2" pos="0 0 {l1:.17g}">
          <joint name="q2" type="hinge" axis="0 -1 0"/>
          {link2}
          <body name="link3" pos="{l2:.17g} 0 0">
            <joint name="q3" type="hinge" axis="0 -1 0"/>
            {link3}
            <site name="ee" pos="{l3:.17g} 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
""".format(g_down=-p.g, timestep=timestep, d=p.arm_offset, h=p.platform_height, l1=p.l1, l2=p.l2, l3=p.l3,
           base=_inertial((p.arm_offset, 0.0, 0.0), p.m_base, p.I_base),
           link1=_inertial((0.0, 0.0, p.l1), p.m1, p.I1),
           link2=_inertial((p.l2, 0.0, 0.0), p.m2, p.I2),
           link3=_inertial((p.l3, 0.0, 0.0), p.m3, p.I3))
