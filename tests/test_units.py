"""Unit strings at the edges (pt_active_mount.units): a number and a unit, nothing evaluated."""

import time

import numpy as np
import pytest
from conftest import scaled_examples
from hypothesis import given, settings
from hypothesis import strategies as st

import pt_active_mount as pam
from pt_active_mount.units import to_si, unit_factor


@pytest.mark.parametrize("text, unit, expected", [
    ("280 N/mm", "N/m", 280e3), ("1.5mm", "m", 1.5e-3), ("-2.5e-1 m", "m", -0.25),
    ("4123 mm^2", "m^2", 4123e-6), ("2 kg m**2", "kg*m^2", 2.0), ("2 kg*m^2", "kg*m^2", 2.0),
    ("300 N*s/m", "N*s/m", 300.0), ("0.3 N s/mm", "N*s/m", 300.0), ("180 deg", "deg", 180.0),
    ("0.5 turn", "deg", 180.0), ("600 rpm", "Hz", 10.0), ("120 1/min", "Hz", 2.0),
    ("360 deg/s", "Hz", 1.0), ("10 Hz", "Hz", 10.0), ("2 kHz", "Hz", 2000.0),
    ("  7 kg  ", "kg", 7.0), (".5 t", "kg", 500.0),
])
def test_quantities_convert_to_si(text, unit, expected):
    np.testing.assert_allclose(to_si("key", text, unit), expected, rtol=1e-14)


@pytest.mark.parametrize("text", [
    "1/0 N", "2*3 N/mm", "1 m**99999999", "1 m^10", "1 m^2.5", "3 (N + N)", "1 N; import os",
    "1e5 N/mm - 3", "__import__('os') N", "1 N" + " m" * 40, "1 m**(1/2)", "9**9**9 m",
])
def test_arithmetic_is_refused_not_evaluated(text):
    started = time.perf_counter()
    with pytest.raises(pam.SystemFileError, match=r"^key = .*(arithmetic is not evaluated|"
                                                   r"must be a number followed by a unit)"):
        to_si("key", text, "N/m")
    assert time.perf_counter() - started < 5.0  # a refusal, not a computation (no hang)


@pytest.mark.parametrize("text, unit, message", [
    ("5 foo", "m", "key = '5 foo': unknown unit"),
    ("5", "m", "key = '5': has no unit; give a plain number in m"),
    ("1 N/mm", "m", "key = '1 N/mm': has dimension [mass] / [time] ** 2, expected that of m"),
    ("1e400 N", "N", "key = '1e400 N': must be finite"),
    ("abc", "m", "key = 'abc': must be a number followed by a unit of m"),
    ("", "m", "key = '': must be a number followed by a unit of m"),
])
def test_bad_quantities_name_the_key_the_value_and_the_rule(text, unit, message):
    with pytest.raises(pam.SystemFileError) as caught:
        to_si("key", text, unit)
    assert str(caught.value).startswith(message)


@pytest.mark.parametrize("value", [True, None, [1.0], {"k": 1}])
def test_values_of_other_types_are_refused(value):
    with pytest.raises(pam.SystemFileError, match=r"^key = .*: must be a number or a string"):
        to_si("key", value, "m")


def test_unit_factor_is_the_factor_of_to_si():
    for unit, target in [("N/mm", "N/m"), ("rpm", "Hz"), ("deg/s", "Hz"), ("mm^2", "m^2")]:
        assert unit_factor("k", unit, target) == to_si("k", f"1 {unit}", target)


@settings(max_examples=scaled_examples(60), deadline=None)
@given(st.floats(min_value=-1e12, max_value=1e12, allow_nan=False, allow_infinity=False),
       st.sampled_from([("N/mm", 1e3), ("kN/m", 1e3), ("N/m", 1.0), ("N/cm", 1e2)]))
def test_any_number_reads_exactly(number, unit):
    name, factor = unit
    assert to_si("k", f"{number!r} {name}", "N/m") == number * factor
