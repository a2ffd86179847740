"""Quantity families: which series share a plot (framework/recording/families.py)."""

from __future__ import annotations

from framework.recording.families import families_of, family, title, unit_from_name
from framework.values import Fields, ValueSpec


def test_family_by_dtype_unit_and_name():
    assert family("fallen", ValueSpec(dtype="int")) == "state"
    assert family("valid", ValueSpec(dtype="bool")) == "flag"
    assert family("pos_rad", None) == "angle"
    assert family("vel_rad_s", None) == "angular_velocity"  # longest suffix wins over _s
    assert family("accel_mps2", ValueSpec(shape=(3,), unit="m/s2")) == "acceleration"
    assert family("duty", None) == "value"
    assert family("clock", ValueSpec(unit="s")) == "time"
    assert unit_from_name("age_s") == "s" and unit_from_name("phase") == ""


def test_a_counter_is_not_plotted_with_distances():
    pose = Fields(x_m="m", y_m="m", heading_rad="rad", fixes="count")
    assert families_of("pose", pose.spec(), 4) == ("distance", "distance", "angle", "count")
    # a (2, 4) value repeats its field families per row
    assert families_of("poses", pose.spec(shape=(2, 4)), 8)[4:] == families_of(
        "pose", pose.spec(), 4)


def test_titles_carry_the_unit():
    assert title("angle") == "angle [rad]"
    assert title("angular_velocity") == "angular velocity [rad/s]"
    assert title("flag") == "flags"
    assert title("value") == "value"


def test_a_phase_is_not_plotted_with_the_attitude():
    # the trunk's clock sweeps -pi..pi each step; the attitude beside it would be a flat line
    assert family("phi_trunk", ValueSpec(unit="rad")) == "phase"
    assert family("attitude_rad", ValueSpec(shape=(2,), unit="rad")) == "angle"
    assert family("trunk_pitch", ValueSpec(unit="rad")) == "angle"  # a trunk angle, commanded
    assert title("phase") == "phase [rad]"
