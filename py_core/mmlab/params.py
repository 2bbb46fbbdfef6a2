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
