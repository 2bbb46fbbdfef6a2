"""Physical parameters of the mobile manipulator, as immutable presets with provenance.

``preset("thesis")`` holds thesis Table 8.1 and the values the thesis never
gives (inertias, platform height, gravity, friction), each tagged ``assumed``
with its reason.  ``preset("thesis-ugv")`` is the same base with the arm's
masses and inertias set to zero: the base-only model is this model with a
massless arm, not a second code path (sources.html#base-only-model).

Units: m, kg, kg m^2, m/s^2; friction in N m s/rad (viscous) and N m (Coulomb)
at the actuators (track sprockets and arm joints).

    >>> p = preset("thesis")
    >>> p.wheel_radius, p.track_width, p.m_base
    (0.06, 0.3, 50.0)
    >>> p.provenance["wheel_radius"]["source"]
    'thesis'
    >>> preset("thesis-ugv").has_arm
    False

Mass model (sources.html#mass-model): the base
mass ``m_base`` (yaw inertia ``I_base``) sits at the arm base, ``arm_offset``
ahead of the axle midpoint; link 1's mass on the waist axis at height ``l1``;
link 2's at the elbow; link 3's at the end effector; every link also has an
isotropic rotational inertia ``I1``, ``I2``, ``I3``.
"""
from __future__ import annotations

import math
from collections import OrderedDict, namedtuple
from types import MappingProxyType

FIELDS = (
    # name, unit, lower bound, whether the bound is exclusive, what it is
    ("wheel_radius", "m", 0.0, True, "radius of the track sprockets"),
    ("track_width", "m", 0.0, True, "distance between the track centre lines (full width)"),
    ("arm_offset", "m", 0.0, False, "distance from the axle midpoint forward to the arm base"),
    ("platform_height", "m", 0.0, False, "height of the arm base (waist joint) above the ground"),
    ("l1", "m", 0.0, False, "length of link 1 (waist height above the arm base)"),
    ("l2", "m", 0.0, True, "length of link 2 (shoulder to elbow)"),
    ("l3", "m", 0.0, True, "length of link 3 (elbow to end effector)"),
    ("m_base", "kg", 0.0, True, "mass of the tracked base"),
    ("m1", "kg", 0.0, False, "mass of link 1"),
    ("m2", "kg", 0.0, False, "mass of link 2"),
    ("m3", "kg", 0.0, False, "mass of link 3"),
    ("I_base", "kg m^2", 0.0, True, "yaw inertia of the base about its mass centre"),
    ("I1", "kg m^2", 0.0, False, "isotropic rotational inertia of link 1"),
    ("I2", "kg m^2", 0.0, False, "isotropic rotational inertia of link 2"),
    ("I3", "kg m^2", 0.0, False, "isotropic rotational inertia of link 3"),
    ("g", "m/s^2", 0.0, False, "gravitational acceleration"),
    ("track_viscous", "N m s/rad", 0.0, False, "viscous friction at each track sprocket"),
    ("track_coulomb", "N m", 0.0, False, "Coulomb friction at each track sprocket"),
    ("joint_viscous", "N m s/rad", 0.0, False, "viscous friction at each arm joint"),
    ("joint_coulomb", "N m", 0.0, False, "Coulomb friction at each arm joint"),
    ("coulomb_smoothing", "rad/s", 0.0, True, "rate over which Coulomb friction rises: tanh(rate / smoothing)"),
)
FIELD_NAMES = tuple(f[0] for f in FIELDS)
UNITS = {f[0]: f[1] for f in FIELDS}
DESCRIPTIONS = {f[0]: f[4] for f in FIELDS}

_T81 = "Table 8.1"
_THESIS = OrderedDict([
    ("wheel_radius", (0.06, "thesis", _T81)),
    ("track_width", (0.3, "thesis", _T81 + "; read as the full width (sources.html#track-width)")),
    ("arm_offset", (0.2, "thesis", _T81 + " (centre of the wheels to the manipulator base)")),
    ("platform_height", (0.6, "assumed", "not given; the Case I start at z = 1 m needs at least 0.54 m "
                                         "(sources.html#platform-height)")),
    ("l1", (0.06, "thesis", _T81)),
    ("l2", (0.2, "thesis", _T81)),
    ("l3", (0.2, "thesis", _T81)),
    ("m_base", (50.0, "thesis", _T81)),
    ("m1", (2.0, "thesis", _T81)),
    ("m2", (3.0, "thesis", _T81)),
    ("m3", (2.0, "thesis", _T81)),
    ("I_base", (50.0 * (0.5 ** 2 + 0.3 ** 2) / 12.0, "assumed",
                "not given; a uniform 0.5 m x 0.3 m plate of 50 kg about its centre (sources.html#inertias)")),
    ("I1", (0.5 * 2.0 * 0.03 ** 2, "assumed", "not given; a 2 kg cylinder of radius 0.03 m about its axis")),
    ("I2", (3.0 * 0.2 ** 2 / 12.0, "assumed", "not given; a slender 3 kg rod of 0.2 m about its centre (sources.html#inertias)")),
    ("I3", (2.0 * 0.2 ** 2 / 12.0, "assumed", "not given; a slender 2 kg rod of 0.2 m about its centre (sources.html#inertias)")),
    ("g", (9.81, "assumed", "not stated in the thesis; standard gravity")),
    ("track_viscous", (0.0, "assumed", "the thesis gives no friction model or values")),
    ("track_coulomb", (0.0, "assumed", "the thesis gives no friction model or values")),
    ("joint_viscous", (0.0, "assumed", "the thesis gives no friction model or values")),
    ("joint_coulomb", (0.0, "assumed", "the thesis gives no friction model or values")),
    ("coulomb_smoothing", (0.01, "assumed", "a lab choice: Coulomb friction reaches 76 % at 0.01 rad/s")),
])

_UGV_ZERO = "the base-only preset: the arm is massless (sources.html#base-only-model)"


_ParamsTuple = namedtuple("_ParamsTuple", FIELD_NAMES + ("provenance", "name"))


class Params(_ParamsTuple):
    """An immutable parameter set: one attribute per name in :data:`FIELDS`, plus ``provenance`` and ``name``.

    ``provenance[field]`` is ``{"source": "thesis"|"paper"|"assumed", "ref" or "why": text}``.
    Build variants with :meth:`replace`; every value is checked to be physically possible.
    """

    __slots__ = ()

    def __new__(cls, values, provenance, name="custom"):
        check_values(values)
        missing = [k for k in FIELD_NAMES if k not in provenance]
        if missing:
            raise ValueError("provenance missing for: {}".format(", ".join(missing)))
        numbers = [float(values[k]) for k in FIELD_NAMES]
        tags = MappingProxyType({k: MappingProxyType(dict(provenance[k])) for k in FIELD_NAMES})
        return _ParamsTuple.__new__(cls, *numbers, provenance=tags, name=name)

    def __repr__(self):
        return "Params({!r}: {})".format(self.name, ", ".join("{}={:g}".format(k, getattr(self, k)) for k in FIELD_NAMES))

    def __eq__(self, other):
        return isinstance(other, Params) and self.as_dict() == other.as_dict()

    def __ne__(self, other):
        return not self == other

    def __hash__(self):
        return hash(tuple(self[:len(FIELD_NAMES)]))

    def as_dict(self):
        """The values as a plain dict (name -> float)."""
        return OrderedDict((k, getattr(self, k)) for k in FIELD_NAMES)

    def replace(self, provenance=None, **changes):
        """A copy with ``changes`` applied; their provenance is ``provenance[name]`` or 'assumed: set by replace'."""
        unknown = sorted(set(changes) - set(FIELD_NAMES))
        if unknown:
            raise ValueError("unknown parameter(s) {}; fields: {}".format(", ".join(unknown), ", ".join(FIELD_NAMES)))
        values = self.as_dict()
        values.update(changes)
        tags = {k: dict(v) for k, v in self.provenance.items()}
        for key in changes:
            tags[key] = dict((provenance or {}).get(key) or {"source": "assumed", "why": "set by Params.replace"})
        return Params(values, tags, name=self.name + "+changes")

    @property
    def has_arm(self):
        """Whether the arm has any mass or inertia (False for the base-only preset)."""
        return (self.m1 + self.m2 + self.m3 + self.I1 + self.I2 + self.I3) > 0.0


def check_values(values):
    """Raise ValueError naming the first parameter that is missing, unknown, not finite or physically impossible."""
    missing = [k for k in FIELD_NAMES if k not in values]
    if missing:
        raise ValueError("missing parameter(s): {}".format(", ".join(missing)))
    unknown = sorted(set(values) - set(FIELD_NAMES))
    if unknown:
        raise ValueError("unknown parameter(s) {}; fields: {}".format(", ".join(unknown), ", ".join(FIELD_NAMES)))
    for name, unit, low, exclusive, _ in FIELDS:
        value = values[name]
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError("{}: must be a number in {}, got {!r}".format(name, unit, value))
        if not math.isfinite(number) or (number <= low if exclusive else number < low):
            raise ValueError("{}: {!r} is not physically possible; it must be {} {:g} {}".format(
                name, value, ">" if exclusive else ">=", low, unit))


def _build_presets():
    thesis_values = OrderedDict((k, v[0]) for k, v in _THESIS.items())
    thesis_tags = {k: ({"source": v[1], "ref": v[2]} if v[1] == "thesis" else {"source": v[1], "why": v[2]})
                   for k, v in _THESIS.items()}
    ugv_values = OrderedDict(thesis_values)
    ugv_tags = dict(thesis_tags)
    for key in ("m1", "m2", "m3", "I1", "I2", "I3"):
        ugv_values[key] = 0.0
        ugv_tags[key] = {"source": "assumed", "why": _UGV_ZERO}
    return OrderedDict([
        ("thesis", Params(thesis_values, thesis_tags, "thesis")),
        ("thesis-ugv", Params(ugv_values, ugv_tags, "thesis-ugv")),
    ])


PRESETS = _build_presets()


def preset(name):
    """The named parameter set; ValueError listing the known names for an unknown one."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError("unknown preset {!r}; known presets: {}".format(name, ", ".join(PRESETS)))


# --- The planar mobile manipulator and its beam (the two-robot wing) -------------------------------------------
#
# The planar robot is the tracked base of ``preset("thesis")`` carrying a 2-link arm whose two joints turn about
# VERTICAL axes, so robot and object move in the horizontal plane: the thesis's spatial arm re-posed in the plane
# (the thesis's arm pitches its links 2 and 3; here they yaw).  The thesis's waist link 1 (m1, I1) stays as a mass on
# joint 1's axis turning with link a (``m_waist``, ``I_waist``), so one parameter set holds the whole robot both
# engines build (:func:`mmlab.sim.pymunk_world.default_config`).  Its
# kinematics and grasp constraints are :mod:`mmlab.model.planar_manipulator`.  It is kept apart from
# :data:`PRESETS`, whose parameter sets are the spatial robot's (every scenario kind that reads ``robot.preset``).

PLANAR_FIELDS = (
    # name, unit, lower bound, whether the bound is exclusive, what it is
    ("wheel_radius", "m", 0.0, True, "radius of the track sprockets"),
    ("track_width", "m", 0.0, True, "distance between the track centre lines (full width)"),
    ("arm_offset", "m", 0.0, False, "distance from the axle midpoint forward to the arm base (joint 1's axis)"),
    ("m_base", "kg", 0.0, True, "mass of the tracked base"),
    ("I_base", "kg m^2", 0.0, True, "yaw inertia of the base about its mass centre"),
    ("m_waist", "kg", 0.0, False, "mass of the waist (the thesis's link 1) on joint 1's axis, turning with link a"),
    ("I_waist", "kg m^2", 0.0, False, "yaw inertia of the waist about joint 1's axis"),
    ("l_a", "m", 0.0, True, "length of link a (joint 1 to joint 2)"),
    ("l_b", "m", 0.0, True, "length of link b (joint 2 to the end effector)"),
    ("m_a", "kg", 0.0, False, "mass of link a"),
    ("m_b", "kg", 0.0, False, "mass of link b"),
    ("com_a", "m", 0.0, False, "distance from joint 1 along link a to its mass centre"),
    ("com_b", "m", 0.0, False, "distance from joint 2 along link b to its mass centre"),
    ("I_a", "kg m^2", 0.0, False, "yaw inertia of link a about its mass centre"),
    ("I_b", "kg m^2", 0.0, False, "yaw inertia of link b about its mass centre"),
)
PLANAR_FIELD_NAMES = tuple(f[0] for f in PLANAR_FIELDS)

_REPOSED = " (the thesis's link {} re-posed in the plane: its joint yaws instead of pitching)"
_UNIFORM_LINK = ("the thesis's arm re-posed in the plane (the thesis gives no mass centres); a planar rigid-body "
                 "model needs each link's mass centre, and a uniform link has it at its middle (the spatial preset's "
                 "point masses at the link ends, sources.html#mass-model, are that model's own lab choice)")


def _from_thesis(name, note=""):
    """A planar value copied from ``preset("thesis")`` with that preset's provenance, and a note of the re-posing."""
    spatial = PRESETS["thesis"]
    tag = dict(spatial.provenance[name])
    if note:
        tag["ref" if tag["source"] == "thesis" else "why"] += note
    return getattr(spatial, name), tag


def _planar_thesis():
    values, tags = OrderedDict(), {}
    for field in ("wheel_radius", "track_width", "arm_offset", "m_base", "I_base"):
        values[field], tags[field] = _from_thesis(field)
    for planar, spatial in (("m_waist", "m1"), ("I_waist", "I1")):
        values[planar], tags[planar] = _from_thesis(spatial, "; the thesis's waist link 1, kept as a mass on joint 1's "
                                                             "axis turning with link a (the lab's mass model)")
    for planar, spatial, link in (("l_a", "l2", 2), ("l_b", "l3", 3), ("m_a", "m2", 2), ("m_b", "m3", 3)):
        values[planar], tags[planar] = _from_thesis(spatial, _REPOSED.format(link))
    for planar, spatial, link in (("I_a", "I2", 2), ("I_b", "I3", 3)):
        values[planar], tags[planar] = _from_thesis(spatial, "; the same slender rod yawing about its centre"
                                                    + _REPOSED.format(link))
    values["com_a"] = 0.5 * values["l_a"]
    values["com_b"] = 0.5 * values["l_b"]
    tags["com_a"] = {"source": "assumed", "why": _UNIFORM_LINK}
    tags["com_b"] = {"source": "assumed", "why": _UNIFORM_LINK}
    return OrderedDict((k, values[k]) for k in PLANAR_FIELD_NAMES), tags


def _check_fields(fields, values, provenance):
    """Raise ValueError naming the first value of ``fields`` that is missing, not finite or impossible, or a
    value without provenance."""
    for name, unit, low, exclusive, _ in fields:
        if name not in values:
            raise ValueError("missing parameter: {}".format(name))
        if name not in provenance:
            raise ValueError("provenance missing for: {}".format(name))
        number = float(values[name])
        if not math.isfinite(number) or (number <= low if exclusive else number < low):
            raise ValueError("{}: {!r} is not physically possible; it must be {} {:g} {}".format(
                name, values[name], ">" if exclusive else ">=", low, unit))


_PlanarTuple = namedtuple("_PlanarTuple", PLANAR_FIELD_NAMES + ("provenance", "name"))


class PlanarParams(_PlanarTuple):
    """The planar mobile manipulator's parameters: one attribute per name in :data:`PLANAR_FIELDS` (SI units),
    plus ``provenance`` (field -> {"source", "ref" or "why"}) and ``name``.

        >>> p = planar_preset("planar-thesis")
        >>> p.l_a, p.l_b, p.arm_offset, p.m_a, p.m_b
        (0.2, 0.2, 0.2, 3.0, 2.0)
        >>> p.provenance["l_a"]["ref"]
        "Table 8.1 (the thesis's link 2 re-posed in the plane: its joint yaws instead of pitching)"
    """

    __slots__ = ()

    def __new__(cls, values, provenance, name="custom"):
        _check_fields(PLANAR_FIELDS, values, provenance)
        tags = MappingProxyType({k: MappingProxyType(dict(provenance[k])) for k in PLANAR_FIELD_NAMES})
        return _PlanarTuple.__new__(cls, *[float(values[k]) for k in PLANAR_FIELD_NAMES], provenance=tags, name=name)

    def as_dict(self):
        """The values as a plain dict (name -> float)."""
        return OrderedDict((k, getattr(self, k)) for k in PLANAR_FIELD_NAMES)


_PAPER2_TABLE = "paper 2 (Ahmad, Pan and Shen 2020) Table 1, the slave mobile manipulators (all three identical)"


def _planar_paper2():
    """Paper 2's slave robot (its Table 1) in the lab's planar model; what the table does not give is assumed."""
    stated = {"wheel_radius": (0.5, "radius of wheel R"), "m_base": (32.0, "mass of platform"),
              "I_base": (1.0, "inertia of platform (taken about its mass centre, which the lab puts at the arm base)"),
              "l_a": (1.5, "length of link 1"), "l_b": (1.5, "length of link 2"), "m_a": (3.0, "mass of link 1"),
              "m_b": (3.0, "mass of link 2"), "I_a": (1.0, "inertia of link 1 (taken about its mass centre)"),
              "I_b": (1.0, "inertia of link 2 (taken about its mass centre)")}
    assumed = {
        "track_width": (1.0, "paper 2 does not give the wheel separation 2D; 1 m, twice the wheel radius, a base "
                             "as wide as its wheels are tall"),
        "arm_offset": (0.5, "paper 2 mounts the arm at the axle midpoint (its eq. 8), where the base cannot move "
                            "the arm sideways; the lab's model needs the arm base ahead of the axle (d > 0), 0.5 m"),
        "m_waist": (0.0, "paper 2's arm has two links and no waist"),
        "I_waist": (0.0, "paper 2's arm has two links and no waist"),
        "com_a": (0.75, "paper 2 gives no link mass centres; a uniform link's, at its middle"),
        "com_b": (0.75, "paper 2 gives no link mass centres; a uniform link's, at its middle"),
    }
    values, tags = OrderedDict(), {}
    for name in PLANAR_FIELD_NAMES:
        if name in stated:
            values[name], what = stated[name]
            tags[name] = {"source": "paper", "ref": "{}: {}".format(_PAPER2_TABLE, what)}
        else:
            values[name], why = assumed[name]
            tags[name] = {"source": "assumed", "why": why}
    return values, tags


PLANAR_PRESETS = OrderedDict([("planar-thesis", PlanarParams(*_planar_thesis(), name="planar-thesis")),
                              ("planar-paper2", PlanarParams(*_planar_paper2(), name="planar-paper2"))])


def planar_preset(name="planar-thesis"):
    """The named planar robot's parameters; ValueError listing the known names for an unknown one."""
    try:
        return PLANAR_PRESETS[name]
    except KeyError:
        raise ValueError("unknown planar preset {!r}; known planar presets: {}".format(name, ", ".join(PLANAR_PRESETS)))


BEAM_FIELDS = (
    ("length", "m", 0.0, True, "length of the beam along its axis"),
    ("width", "m", 0.0, True, "width of the beam across its axis (drawing and contact only)"),
    ("mass", "kg", 0.0, True, "mass of the beam"),
    ("inertia", "kg m^2", 0.0, True, "yaw inertia of the beam about its centre"),
    ("grasp_margin", "m", 0.0, False, "distance from each end of the beam in to its grasp point"),
)
BEAM_FIELD_NAMES = tuple(f[0] for f in BEAM_FIELDS)

_BEAM_DEFAULTS = OrderedDict([
    ("length", (1.0, "the thesis gives its object only as a drawing (chapter 6); 1 m is a length the two planar "
                     "robots can hold side by side, each arm reaching 0.4 m")),
    ("width", (0.05, "the thesis gives no dimensions; a 5 cm bar, narrow beside its length")),
    ("mass", (2.0, "the thesis gives no payload; 2 kg, the mass of the arm's own last link (Table 8.1, m3), "
                   "a load the arms can carry (in the plane gravity is borne vertically and does not enter)")),
    ("grasp_margin", (0.1, "the thesis gives no grasp points; each end effector holds the beam 0.1 m in from its end")),
])
_BEAM_INERTIA_WHY = "a uniform slender bar about its centre, m L^2 / 12 (the width's share, m w^2 / 12, neglected)"


_BeamTuple = namedtuple("_BeamTuple", BEAM_FIELD_NAMES + ("provenance",))


class BeamParams(_BeamTuple):
    """The carried object: a rigid beam, one attribute per name in :data:`BEAM_FIELDS` (SI units), plus ``provenance``.

        >>> b = beam_params()
        >>> b.length, b.mass, round(b.inertia, 6), b.provenance["inertia"]["source"]
        (1.0, 2.0, 0.166667, 'assumed')
        >>> beam_params(length=2.0, mass=3.0).inertia
        1.0
    """

    __slots__ = ()

    def __new__(cls, values, provenance):
        _check_fields(BEAM_FIELDS, values, provenance)
        if not 2.0 * float(values["grasp_margin"]) < float(values["length"]):
            raise ValueError("grasp_margin: {!r} m from each end leaves no beam between the grasps of a {!r} m "
                             "beam; it must be < length / 2".format(values["grasp_margin"], values["length"]))
        tags = MappingProxyType({k: MappingProxyType(dict(provenance[k])) for k in BEAM_FIELD_NAMES})
        return _BeamTuple.__new__(cls, *[float(values[k]) for k in BEAM_FIELD_NAMES], provenance=tags)


def beam_params(length=None, width=None, mass=None, grasp_margin=None, provenance=None):
    """A uniform beam: the defaults (all ``assumed``, each with its reason) with any value given here replacing
    its default (provenance ``provenance[name]``, or 'assumed: set by the caller').  The inertia always follows
    from the mass and length, ``m L^2 / 12`` [kg m^2]."""
    given = {"length": length, "width": width, "mass": mass, "grasp_margin": grasp_margin}
    values, tags = OrderedDict(), {}
    for name, (value, why) in _BEAM_DEFAULTS.items():
        if given[name] is None:
            values[name], tags[name] = value, {"source": "assumed", "why": why}
        else:
            values[name] = given[name]
            tags[name] = dict((provenance or {}).get(name) or {"source": "assumed", "why": "set by the caller"})
    values["inertia"] = float(values["mass"]) * float(values["length"]) ** 2 / 12.0
    tags["inertia"] = {"source": "assumed", "why": _BEAM_INERTIA_WHY}
    return BeamParams(values, tags)


# --- The master arm (the teleoperation wing, lab issue 14) -----------------------------------------------------
#
# The operator's arm: a fixed-base 2-link planar arm moving in a VERTICAL plane, gravity along -y of its base frame
# (the lab's decision, matching paper 2's four-parameter Gamma_m and its gravity-carrying regressor;
# sources.html#teleoperation).  Its model is :mod:`mmlab.model.master_arm`.  Kept apart from the robots' presets.

MASTER_FIELDS = (
    # name, unit, lower bound, whether the bound is exclusive, what it is
    ("m1", "kg", 0.0, False, "mass of link 1"),
    ("m2", "kg", 0.0, False, "mass of link 2"),
    ("I1", "kg m^2", 0.0, False, "rotational inertia of link 1 about its mass centre"),
    ("I2", "kg m^2", 0.0, False, "rotational inertia of link 2 about its mass centre"),
    ("lc1", "m", 0.0, False, "distance from joint 1 along link 1 to its mass centre"),
    ("lc2", "m", 0.0, False, "distance from joint 2 along link 2 to its mass centre"),
    ("L1", "m", 0.0, True, "length of link 1 (joint 1 to joint 2)"),
    ("L2", "m", 0.0, True, "length of link 2 (joint 2 to the handle, the end effector)"),
    ("g", "m/s^2", 0.0, False, "gravitational acceleration, along -y of the master's base frame"),
)
MASTER_FIELD_NAMES = tuple(f[0] for f in MASTER_FIELDS)

_PAPER2_MASTER = "paper 2 (Ahmad, Pan and Shen 2020) section 5, the master manipulator"

_MasterTuple = namedtuple("_MasterTuple", MASTER_FIELD_NAMES + ("provenance", "name"))


class MasterArmParams(_MasterTuple):
    """The master arm's parameters: one attribute per name in :data:`MASTER_FIELDS` (SI units), plus
    ``provenance`` (field -> {"source", "ref" or "why"}) and ``name``.  Build variants with :meth:`replace`.

        >>> p = master_preset("master-paper2")
        >>> p.m1, p.I1, p.lc1, p.L1, p.g
        (1.0, 0.2, 0.05, 0.1, 9.8)
        >>> p.provenance["lc2"]["source"]
        'paper'
        >>> p.replace(m2=1.5).m2, p.replace(m2=1.5).provenance["m2"]["source"]
        (1.5, 'assumed')
    """

    __slots__ = ()

    def __new__(cls, values, provenance, name="custom"):
        unknown = sorted(set(values) - set(MASTER_FIELD_NAMES))
        if unknown:
            raise ValueError("unknown master arm parameter(s) {}; fields: {}".format(
                ", ".join(unknown), ", ".join(MASTER_FIELD_NAMES)))
        _check_fields(MASTER_FIELDS, values, provenance)
        tags = MappingProxyType({k: MappingProxyType(dict(provenance[k])) for k in MASTER_FIELD_NAMES})
        return _MasterTuple.__new__(cls, *[float(values[k]) for k in MASTER_FIELD_NAMES], provenance=tags, name=name)

    def as_dict(self):
        """The values as a plain dict (name -> float)."""
        return OrderedDict((k, getattr(self, k)) for k in MASTER_FIELD_NAMES)

    def replace(self, provenance=None, **changes):
        """A copy with ``changes`` applied; their provenance is ``provenance[name]`` or 'assumed: set by replace'."""
        values = self.as_dict()
        values.update(changes)
        tags = {k: dict(v) for k, v in self.provenance.items()}
        for key in changes:
            tags[key] = dict((provenance or {}).get(key)
                             or {"source": "assumed", "why": "set by MasterArmParams.replace"})
        return MasterArmParams(values, tags, name=self.name + "+changes")


def _master_paper2():
    """Paper 2's master arm (its section 5); every value stated there."""
    stated = OrderedDict([
        ("m1", (1.0, "m1 = 1 kg")), ("m2", (1.0, "m2 = 1 kg")),
        ("I1", (0.2, "I1 = 0.2 kg m^2 (taken about link 1's mass centre)")),
        ("I2", (0.2, "I2 = 0.2 kg m^2 (taken about link 2's mass centre)")),
        ("lc1", (0.05, "lci = 0.05 m, read as lc1 = lc2 (sources.html#teleoperation)")),
        ("lc2", (0.05, "lci = 0.05 m, read as lc1 = lc2 (sources.html#teleoperation)")),
        ("L1", (0.1, "L1 = 0.1 m")), ("L2", (0.1, "L2 = 0.1 m")),
        ("g", (9.8, "g = 9.8 m/s^2; the arm moves in a vertical plane, gravity along -y (the lab's reading of "
                    "its gravity-carrying regressor, sources.html#teleoperation)")),
    ])
    values = OrderedDict((k, v[0]) for k, v in stated.items())
    tags = {k: {"source": "paper", "ref": "{}: {}".format(_PAPER2_MASTER, v[1])} for k, v in stated.items()}
    return values, tags


MASTER_PRESETS = OrderedDict([("master-paper2", MasterArmParams(*_master_paper2(), name="master-paper2"))])


def master_preset(name="master-paper2"):
    """The named master arm's parameters; ValueError listing the known names for an unknown one."""
    try:
        return MASTER_PRESETS[name]
    except KeyError:
        raise ValueError("unknown master preset {!r}; known master presets: {}".format(name, ", ".join(MASTER_PRESETS)))


# The co-simulation paper's robot (paper 1): a differential-drive base with two driven wheels and a 2-DOF arm whose
# joint 1 turns about a vertical axis at the coupling point, ``arm_offset`` ahead of the axle midpoint, and whose
# joint 2 turns about a horizontal axis at the top of link 1 (q2 = 0: link 2 points straight up).  Its values are
# paper 1's Table 2; two of its interpretations are the lab's (the duplicated label I_r0 read as a wheel's diametral
# and spin inertias, the friction values read as viscous coefficients).  ``wheeled-paper1-printed`` keeps the table's
# inertias as printed; ``wheeled-paper1-consistent`` replaces the three that no body of the stated mass and size can
# have (their radii of gyration, sqrt(I / m): 1.36 m for link 1, 1.62 m for link 2, 0.61 m for the chassis, against
# links of 0.145 m and 0.206 m and a track of 0.266 m) by those of uniform bodies of the stated masses and lengths.

WHEELED_FIELDS = (
    # name, unit, lower bound, whether the bound is exclusive, what it is
    ("wheel_radius", "m", 0.0, True, "radius of the two driven wheels"),
    ("track_width", "m", 0.0, True, "distance between the two wheels (twice paper 1's a)"),
    ("arm_offset", "m", 0.0, False, "distance from the axle midpoint forward to the arm's coupling point (l_c)"),
    ("m_chassis", "kg", 0.0, True, "mass of the chassis (its mass centre at the axle midpoint)"),
    ("I_chassis", "kg m^2", 0.0, True, "yaw inertia of the chassis about the axle midpoint"),
    ("m_wheel", "kg", 0.0, True, "mass of each wheel"),
    ("I_wheel_spin", "kg m^2", 0.0, True, "each wheel's inertia about its axle"),
    ("I_wheel_diameter", "kg m^2", 0.0, True, "each wheel's inertia about a diameter (it turns with the base's yaw)"),
    ("l1", "m", 0.0, True, "height of joint 2 above the coupling point (link 1)"),
    ("l2", "m", 0.0, True, "length of link 2, from joint 2 to the end effector"),
    ("com1", "m", 0.0, False, "height of link 1's mass centre above the coupling point"),
    ("com2", "m", 0.0, False, "distance from joint 2 along link 2 to its mass centre"),
    ("m1", "kg", 0.0, True, "mass of link 1"),
    ("m2", "kg", 0.0, True, "mass of link 2"),
    ("I1", "kg m^2", 0.0, True, "link 1's inertia about joint 1's (vertical) axis"),
    ("I2", "kg m^2", 0.0, True, "link 2's inertia about joint 2's axis"),
    ("friction_right", "N m s/rad", 0.0, False, "viscous friction at the right wheel"),
    ("friction_left", "N m s/rad", 0.0, False, "viscous friction at the left wheel"),
    ("friction_joint1", "N m s/rad", 0.0, False, "viscous friction at arm joint 1"),
    ("friction_joint2", "N m s/rad", 0.0, False, "viscous friction at arm joint 2"),
    ("g", "m/s^2", 0.0, False, "gravitational acceleration"),
)
WHEELED_FIELD_NAMES = tuple(f[0] for f in WHEELED_FIELDS)

_PAPER1_TABLE = "paper 1 Table 2"
_PAPER1_FRICTION = "; printed without a unit, read as a viscous coefficient in N m s/rad"


def _wheeled_paper1_printed():
    """Paper 1's Table 2 as printed (decimal commas as points), with the lab's reading of each entry."""
    stated = [
        ("wheel_radius", 0.061, "r = 0.061 m"),
        ("track_width", 0.266, "a = 0.133 m, the distance from each wheel to the axle centre: the track is 2a"),
        ("arm_offset", 10.94e-3, "l_c = 10.94e-3 m, from the axle centre to the coupling point O_c"),
        ("m_chassis", 3.8, "m_r = 3.8 kg"),
        ("I_chassis", 1.411, "I_r1 = 1.411 kg m^2, read as the chassis's yaw inertia"),
        ("m_wheel", 0.76, "m_ro = 0.76 kg, read as each wheel's mass"),
        ("I_wheel_spin", 1407.76e-6, "the second I_r0 = 1407.76e-6 kg m^2, read as the spin inertia (1/2 m_ro r^2 "
                                     "= 1.414e-3 kg m^2 agrees)"),
        ("I_wheel_diameter", 972.6e-6, "the first I_r0 = 972.6e-6 kg m^2 (the label is printed twice), read as the "
                                       "inertia about a diameter"),
        ("l1", 0.145, "l_1 = 0.145 m"), ("l2", 0.206, "l_2 = 0.206 m"),
        ("com1", 0.0725, "l_c1 = l_1 / 2"), ("com2", 0.103, "l_c2 = l_2 / 2"),
        ("m1", 27.04e-3, "m_1 = 27.04e-3 kg"), ("m2", 38.23e-3, "m_2 = 38.23e-3 kg"),
        ("I1", 0.05, "I_z1 = 0.05 kg m^2, read as link 1's inertia about joint 1's axis"),
        ("I2", 0.1, "I_z2 = 0.1 kg m^2, read as link 2's inertia about joint 2's axis"),
        ("friction_right", 0.25, "f_d = 0.25 (d: droite, right)" + _PAPER1_FRICTION),
        ("friction_left", 0.1, "f_g = 0.1 (g: gauche, left)" + _PAPER1_FRICTION),
        ("friction_joint1", 0.1, "f_1 = 0.1" + _PAPER1_FRICTION),
        ("friction_joint2", 0.1, "f_2 = 0.1" + _PAPER1_FRICTION),
    ]
    values, tags = OrderedDict(), {}
    for name, value, what in stated:
        values[name], tags[name] = value, {"source": "paper", "ref": "{}: {}".format(_PAPER1_TABLE, what)}
    values["g"], tags["g"] = 9.81, {"source": "assumed", "why": "paper 1 does not state g; standard gravity"}
    return OrderedDict((k, values[k]) for k in WHEELED_FIELD_NAMES), tags


# The chassis's length, which paper 1 does not give, for the consistent chassis inertia (a box as long as the track
# is wide, a little longer): assumed.
CONSISTENT_CHASSIS_LENGTH = 0.3
CONSISTENT_LINK1_RADIUS = 0.01


def _wheeled_paper1_consistent():
    """Table 2 with the three implausible inertias replaced by those of uniform bodies of the stated sizes."""
    values, tags = _wheeled_paper1_printed()
    length, width = CONSISTENT_CHASSIS_LENGTH, values["track_width"]
    values["I_chassis"] = values["m_chassis"] * (length ** 2 + width ** 2) / 12.0
    tags["I_chassis"] = {"source": "assumed", "why": "Table 2's 1.411 kg m^2 needs a radius of gyration of 0.61 m; a "
                                                      "uniform box of the chassis mass, {:g} m long (paper 1 gives no "
                                                      "length) and as wide as the track, m (L^2 + W^2) / 12".format(
                                                          length)}
    values["I1"] = 0.5 * values["m1"] * CONSISTENT_LINK1_RADIUS ** 2
    tags["I1"] = {"source": "assumed", "why": "Table 2's 0.05 kg m^2 needs a radius of gyration of 1.36 m on a 0.145 m "
                                               "link; a uniform rod of radius {:g} m (paper 1 gives none) about its "
                                               "own axis, m r^2 / 2".format(CONSISTENT_LINK1_RADIUS)}
    values["I2"] = values["m2"] * values["l2"] ** 2 / 3.0
    tags["I2"] = {"source": "assumed", "why": "Table 2's 0.1 kg m^2 needs a radius of gyration of 1.62 m on a 0.206 m "
                                               "link; a uniform slender rod of the stated mass and length about its "
                                               "end, m l^2 / 3"}
    return values, tags


_WheeledTuple = namedtuple("_WheeledTuple", WHEELED_FIELD_NAMES + ("provenance", "name"))


class WheeledParams(_WheeledTuple):
    """Paper 1's wheeled mobile manipulator: one attribute per name in :data:`WHEELED_FIELDS` (SI units), plus
    ``provenance`` (field -> {"source", "ref" or "why"}) and ``name``.

        >>> p = wheeled_preset("wheeled-paper1-printed")
        >>> p.wheel_radius, p.track_width, p.arm_offset, p.I2
        (0.061, 0.266, 0.01094, 0.1)
        >>> round(wheeled_preset("wheeled-paper1-consistent").I2, 7), p.provenance["I2"]["source"]
        (0.0005408, 'paper')
    """

    __slots__ = ()

    def __new__(cls, values, provenance, name="custom"):
        _check_fields(WHEELED_FIELDS, values, provenance)
        for com, length in (("com1", "l1"), ("com2", "l2")):
            if float(values[com]) > float(values[length]):
                raise ValueError("{}: {!r} m puts the mass centre beyond the link ({} = {!r} m); it must be <= {}"
                                 .format(com, values[com], length, values[length], length))
        tags = MappingProxyType({k: MappingProxyType(dict(provenance[k])) for k in WHEELED_FIELD_NAMES})
        return _WheeledTuple.__new__(cls, *[float(values[k]) for k in WHEELED_FIELD_NAMES], provenance=tags,
                                     name=name)

    def as_dict(self):
        """The values as a plain dict (name -> float)."""
        return OrderedDict((k, getattr(self, k)) for k in WHEELED_FIELD_NAMES)

    def gyration_radii(self):
        """sqrt(I / m) [m] of link 1, link 2 (about its joint) and the chassis: how far out the mass would have to
        sit to give the stated inertia (compare with the links' lengths and the track)."""
        return {"link1": math.sqrt(self.I1 / self.m1), "link2": math.sqrt(self.I2 / self.m2),
                "chassis": math.sqrt(self.I_chassis / self.m_chassis)}


WHEELED_PRESETS = OrderedDict([
    ("wheeled-paper1-printed", WheeledParams(*_wheeled_paper1_printed(), name="wheeled-paper1-printed")),
    ("wheeled-paper1-consistent", WheeledParams(*_wheeled_paper1_consistent(), name="wheeled-paper1-consistent")),
])


def wheeled_preset(name="wheeled-paper1-consistent"):
    """The named wheeled robot's parameters; ValueError listing the known names for an unknown one."""
    try:
        return WHEELED_PRESETS[name]
    except KeyError:
        raise ValueError("unknown wheeled preset {!r}; known wheeled presets: {}".format(
            name, ", ".join(WHEELED_PRESETS)))
