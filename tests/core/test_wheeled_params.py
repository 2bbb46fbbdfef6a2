"""Paper 1's wheeled mobile manipulator (mmlab.params.wheeled_preset): its Table 2 as printed, the lab's readings of
it, and the physically consistent set beside it (lab issue 16, part 1).

What is checked here is what a reader of paper 1 can check by hand: each printed value and its provenance, the
reading of the duplicated wheel-inertia label (the spin inertia is half m r^2 of the stated wheel), the three
inertias no body of the stated size can have (their radii of gyration), and that the consistent set fixes exactly
those three with uniform bodies' formulas.
"""
import math

import pytest

from mmlab.params import (CONSISTENT_CHASSIS_LENGTH, WHEELED_FIELD_NAMES, WHEELED_FIELDS, WheeledParams,
                          wheeled_preset)

PRINTED = wheeled_preset("wheeled-paper1-printed")
CONSISTENT = wheeled_preset("wheeled-paper1-consistent")

# paper 1 Table 2 (decimal commas as points); track_width is 2a
TABLE_2 = {"wheel_radius": 0.061, "track_width": 2 * 0.133, "arm_offset": 10.94e-3, "m_chassis": 3.8,
           "I_chassis": 1.411, "m_wheel": 0.76, "I_wheel_spin": 1407.76e-6, "I_wheel_diameter": 972.6e-6,
           "l1": 0.145, "l2": 0.206, "com1": 0.145 / 2, "com2": 0.206 / 2, "m1": 27.04e-3, "m2": 38.23e-3,
           "I1": 0.05, "I2": 0.1, "friction_right": 0.25, "friction_left": 0.1, "friction_joint1": 0.1,
           "friction_joint2": 0.1}
REPLACED = {"I_chassis", "I1", "I2"}


def test_the_printed_set_is_table_2_and_says_so():
    for name, value in TABLE_2.items():
        assert getattr(PRINTED, name) == pytest.approx(value, rel=1e-12), name
        assert PRINTED.provenance[name]["source"] == "paper", name
        assert PRINTED.provenance[name]["ref"].startswith("paper 1 Table 2"), name
    assert PRINTED.provenance["g"]["source"] == "assumed" and PRINTED.g == 9.81
    assert set(WHEELED_FIELD_NAMES) == set(TABLE_2) | {"g"}


def test_the_wheel_inertia_reading_the_spin_inertia_is_half_m_r_squared():
    """The label I_r0 is printed twice; the value read as the spin inertia is that of a uniform disc of the stated
    mass and radius (within 0.5 %), the other is below it, as a disc's diametral inertia (m r^2 / 4) is."""
    disc = 0.5 * PRINTED.m_wheel * PRINTED.wheel_radius ** 2
    assert PRINTED.I_wheel_spin == pytest.approx(disc, rel=5e-3)
    assert PRINTED.I_wheel_diameter < PRINTED.I_wheel_spin


def test_three_printed_inertias_need_bodies_far_larger_than_the_robot():
    radii = PRINTED.gyration_radii()
    assert radii["link1"] == pytest.approx(1.36, abs=0.005) and radii["link1"] > 9 * PRINTED.l1
    assert radii["link2"] == pytest.approx(1.62, abs=0.005) and radii["link2"] > 7 * PRINTED.l2
    assert radii["chassis"] == pytest.approx(0.61, abs=0.005) and radii["chassis"] > 2 * PRINTED.track_width


def test_the_consistent_set_replaces_exactly_those_three_with_uniform_bodies():
    for name in WHEELED_FIELD_NAMES:
        if name in REPLACED:
            assert CONSISTENT.provenance[name]["source"] == "assumed" and CONSISTENT.provenance[name]["why"]
        else:
            assert getattr(CONSISTENT, name) == getattr(PRINTED, name), name
            assert dict(CONSISTENT.provenance[name]) == dict(PRINTED.provenance[name]), name
    assert CONSISTENT.I2 == pytest.approx(CONSISTENT.m2 * CONSISTENT.l2 ** 2 / 3, rel=1e-12)  # rod about its end
    assert CONSISTENT.I_chassis == pytest.approx(
        CONSISTENT.m_chassis * (CONSISTENT_CHASSIS_LENGTH ** 2 + CONSISTENT.track_width ** 2) / 12, rel=1e-12)
    radii = CONSISTENT.gyration_radii()
    assert radii["link2"] < CONSISTENT.l2 and radii["chassis"] < CONSISTENT.track_width and radii["link1"] < 0.05


@pytest.mark.parametrize("name, bad, message", [
    ("m2", 0.0, "m2: 0.0 is not physically possible; it must be > 0 kg"),
    ("I1", float("nan"), "I1: nan is not physically possible"),
    ("com2", 0.3, "com2: 0.3 m puts the mass centre beyond the link (l2 = 0.206 m)"),
    ("friction_left", -0.1, "friction_left: -0.1 is not physically possible; it must be >= 0 N m s/rad"),
])
def test_an_impossible_value_is_refused_by_name(name, bad, message):
    values = PRINTED.as_dict()
    values[name] = bad
    with pytest.raises(ValueError) as error:
        WheeledParams(values, PRINTED.provenance)
    assert message in str(error.value)


def test_a_value_without_provenance_is_refused():
    tags = dict(PRINTED.provenance)
    del tags["l1"]
    with pytest.raises(ValueError, match="provenance missing for: l1"):
        WheeledParams(PRINTED.as_dict(), tags)


def test_every_field_has_a_unit_and_a_description():
    for name, unit, low, exclusive, what in WHEELED_FIELDS:
        assert unit and what and math.isfinite(low), name


def test_an_unknown_preset_lists_the_known_ones():
    with pytest.raises(ValueError, match="known wheeled presets: wheeled-paper1-printed, wheeled-paper1-consistent"):
        wheeled_preset("paper1")
