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
    """An isotropic inertial element."""
    return _inertial_diagonal(pos, mass, (inertia, inertia, inertia))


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


# Link 2 of paper 1's robot is a slender rod: no inertia about its own axis in the lab's model; MuJoCo needs a
# positive one, and this one changes no term by more than 1e-13 N m.
ROD_AXIAL_INERTIA = 1e-14
WHEELED_JOINTS = ("x", "y", "theta", "phi_R", "phi_L", "q1", "q2")


def _inertial_diagonal(pos, mass, diagonal):
    return ('<inertial pos="{:.17g} {:.17g} {:.17g}" mass="{:.17g}" diaginertia="{:.17g} {:.17g} {:.17g}"/>'
            .format(pos[0], pos[1], pos[2], mass, *diagonal))


def wheeled_arm_mjcf(params, timestep=0.001):
    """MJCF text of paper 1's wheeled mobile manipulator (:mod:`mmlab.model.wheeled_dynamics`'s bodies), unconstrained.

    Joints, in MuJoCo's order: slides x and y and the yaw hinge theta at the axle midpoint, the right and left
    wheels' hinges about the axle (a forward roll positive), joint 1 (vertical, at the coupling point) and joint 2
    (about the link's -y: q2 > 0 tilts link 2 from straight up towards the back).  Bodies that only yaw get an
    isotropic inertia (only its yaw part enters); link 2 is a rod along its z.  MuJoCo knows nothing of rolling
    without slipping: project its terms with S (:func:`mmlab.model.wheeled_dynamics.constraint_basis`).
    """
    p = params
    across = p.I2 - p.m2 * p.com2 ** 2
    half = 0.5 * p.track_width
    wheel = _inertial_diagonal((0.0, 0.0, 0.0), p.m_wheel, (p.I_wheel_diameter, p.I_wheel_spin, p.I_wheel_diameter))
    return """<mujoco model="wheeled_mobile_manipulator">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 {g_down:.17g}" timestep="{timestep:.17g}" integrator="RK4"/>
  <worldbody>
    <body name="chassis" pos="0 0 {r:.17g}">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="theta" type="hinge" axis="0 0 1"/>
      {chassis}
      <body name="wheel_R" pos="0 {right:.17g} 0">
        <joint name="phi_R" type="hinge" axis="0 1 0"/>
        {wheel}
      </body>
      <body name="wheel_L" pos="0 {left:.17g} 0">
        <joint name="phi_L" type="hinge" axis="0 1 0"/>
        {wheel}
      </body>
      <body name="link1" pos="{lc:.17g} 0 0">
        <joint name="q1" type="hinge" axis="0 0 1"/>
        {link1}
        <body name="link2" pos="0 0 {l1:.17g}">
          <joint name="q2" type="hinge" axis="0 -1 0"/>
          {link2}
          <site name="ee" pos="0 0 {l2:.17g}"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
""".format(g_down=-p.g, timestep=timestep, r=p.wheel_radius, right=-half, left=half, lc=p.arm_offset, l1=p.l1,
           l2=p.l2, wheel=wheel,
           chassis=_inertial_diagonal((0.0, 0.0, 0.0), p.m_chassis, (p.I_chassis,) * 3),
           link1=_inertial_diagonal((0.0, 0.0, p.com1), p.m1, (p.I1,) * 3),
           link2=_inertial_diagonal((0.0, 0.0, p.com2), p.m2, (across, across, ROD_AXIAL_INERTIA)))
