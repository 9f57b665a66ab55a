"""Unit strings at the edges (pt_active_mount.units): a number and a unit, nothing evaluated."""

import re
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


@pytest.mark.parametrize("unit, target", [("%", "N/m"), ("%", "m"), ("N/%", "N/m")])
def test_percent_is_no_unit_of_a_quantity(unit, target):
    with pytest.raises(pam.SystemFileError, match="has no unit|has dimension"):
        to_si("k", f"2 {unit}", target)   # "has no unit" or "has dimension"


def test_unit_factor_is_the_factor_of_to_si():
    for unit, target in [("N/mm", "N/m"), ("rpm", "Hz"), ("deg/s", "Hz"), ("mm^2", "m^2")]:
        assert unit_factor("k", unit, target) == to_si("k", f"1 {unit}", target)


@settings(max_examples=scaled_examples(60), deadline=None)
@given(st.floats(min_value=-1e12, max_value=1e12, allow_nan=False, allow_infinity=False),
       st.sampled_from([("N/mm", 1e3), ("kN/m", 1e3), ("N/m", 1.0), ("N/cm", 1e2)]))
def test_any_number_reads_exactly(number, unit):
    name, factor = unit
    assert to_si("k", f"{number!r} {name}", "N/m") == number * factor


@pytest.mark.parametrize("text, unit, value", [
    ("100 Nm", "N*m", 100.0), ("100 N.m", "N*m", 100.0), ("100 N m", "N*m", 100.0),
    ("0.2 kNm", "N*m", 200.0), ("0.2 kN.m", "N*m", 200.0), ("100 N·m", "N*m", 100.0),
    ("3000 U/min", "Hz", 50.0), ("600 1/min", "Hz", 10.0), ("600 rpm", "Hz", 10.0),
    ("5 nm", "m", 5e-9),               # a nanometre stays a nanometre
    ("280 N/mm", "N/m", 280e3), ("12 Nm/deg", "N*m/rad", 12 * 180 / np.pi),
    ("100000 mNm", "N*m", 100.0), ("100000 mN m", "N*m", 100.0), ("2 MNm", "N*m", 2e6),
    ("500 Nmm", "N*m", 0.5), ("500 N.mm", "N*m", 0.5),
    ("9.81 m/s\u00b2", "m/s^2", 9.81), ("1000 mm\u00b3", "m^3", 1e-6), ("50 s\u207b\u00b9", "Hz", 50.0),
    ("10 Hz", "rad/s", 20 * np.pi), ("62.83185307179586 rad/s", "Hz", 10.0),
    ("600 rpm", "rad/s", 20 * np.pi), ("1 kHz", "rad/s", 2000 * np.pi),
])
def test_units_as_nvh_engineers_write_them(text, unit, value):
    np.testing.assert_allclose(to_si("q", text, unit), value, rtol=1e-12)


@pytest.mark.parametrize("build, same", [
    (lambda: pam.Rubber("280 N/mm", "30 N*s/m"), lambda: pam.Rubber(280e3, 30.0)),
    (lambda: pam.Rubber("0.28 kN/mm", 30), lambda: pam.Rubber(280e3, 30.0)),
    (lambda: pam.RigidBody("180 kg", [["9 kg*m^2", 0, 0], [0, "6e6 kg*mm^2", 0], [0, 0, 8]]),
     lambda: pam.RigidBody(180.0, np.diag([9.0, 6.0, 8.0]))),
    (lambda: pam.Mount("m1", ("318 mm", "-0.198 m", -0.094), z=pam.Rubber("280 N/mm", 30),
                       angles_deg=("0.5 rad", 0, "15 deg")),
     lambda: pam.Mount("m1", (0.318, -0.198, -0.094), z=pam.Rubber(280e3, 30.0),
                       angles_deg=(np.degrees(0.5), 0.0, 15.0))),
    (lambda: pam.PlacedBody(pam.RigidBody(30, np.eye(3)), ("20 mm", 0, "-0.3 m")),
     lambda: pam.PlacedBody(pam.RigidBody(30, np.eye(3)), (0.02, 0.0, -0.3))),
    (lambda: pam.Engine(rpm=("800 U/min", "100 Hz"), torque="60 Nm", mean_torque="0.18 kNm"),
     lambda: pam.Engine(rpm=(800.0, 6000.0), torque=60.0, mean_torque=180.0)),
])
def test_constructors_read_unit_strings_as_files_do(build, same):
    import dataclasses

    def close(a, b):
        if dataclasses.is_dataclass(a):
            return type(a) is type(b) and all(close(getattr(a, f.name), getattr(b, f.name))
                                              for f in dataclasses.fields(a))
        if a is None or isinstance(a, type) or np.asarray(a).dtype.kind in "UO" and all(
                isinstance(v, str) for v in np.ravel(np.asarray(a, dtype=object))):
            return a == b
        return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=1e-12)
    assert close(build(), same())


@pytest.mark.parametrize("build, message", [
    (lambda: pam.Rubber("280 N", 30.0),
     "k = '280 N': has dimension [mass] * [length] / [time] ** 2, expected that of N/m "
     "(write it as e.g. '2.5 N/m')"),
    (lambda: pam.Rubber("280", 30.0), "k = '280': has no unit"),
    (lambda: pam.RigidBody("100 N", np.eye(3)), "mass = '100 N': has dimension"),
    (lambda: pam.Mount("m", ("1 kg", 0, 0), z=pam.Rubber(1e5, 1.0)),
     "mount m: location[0] = '1 kg': has dimension [mass], expected that of m"),
    (lambda: pam.Engine(torque="60 N"), "engine torque = '60 N': has dimension"),
])
def test_a_unit_string_of_the_wrong_kind_is_refused_with_how_to_write_it(build, message):
    with pytest.raises(pam.ModelError, match=re.escape(message)):
        build()


@pytest.mark.parametrize("call", [
    lambda s, t, x: pam.harmonic_response(s, [10.0, 30.0], t, {"m1": (x, 180.0)}).magnitude("rx"),
    lambda s, t, x: pam.design_actuator(s, [10.0, 30.0], t, targets=["rx"],
                                        stroke_limit=x).amplitude,
    lambda s, t, x: pam.phase_map(s, [10.0, 30.0], "m1", x, torque=t).magnitude,
    lambda s, t, x: pam.static_analysis(s, torque=t).displacement,
], ids=["harmonic_response", "design_actuator", "phase_map", "static_analysis"])
def test_analysis_functions_read_the_quantities_a_user_types(call):
    """ "100 Nm" and "0.5 mm" mean 100 N m and 0.5e-3 m, as in files and on the CLI."""
    system = pam.example("park-singh-active")
    np.testing.assert_allclose(call(system, "0.1 kN.m", "0.5 mm"), call(system, 100.0, 5e-4),
                               rtol=1e-14, atol=0)


def test_rubber_mount_reads_unit_strings():
    given = pam.rubber_mount("m1", ("318 mm", "-198 mm", "-94 mm"), "280 N/mm", "30 N s/m")
    assert given == pam.rubber_mount("m1", (0.318, -0.198, -0.094), 280e3, 30.0)


@pytest.mark.parametrize("unit, target, expected", [
    ("Hz", "rad/s", 2 * np.pi), ("rad/s", "Hz", 1 / (2 * np.pi)), ("kHz", "rad/s", 2e3 * np.pi),
    ("Hz", "rpm", 60.0), ("rpm", "Hz", 1 / 60.0), ("rpm", "rad/s", 2 * np.pi / 60.0),
    ("rad/s", "rpm", 60.0 / (2 * np.pi)), ("1/s", "rad/s", 2 * np.pi), ("deg/s", "Hz", 1 / 360.0),
    ("Hz", "deg/s", 360.0),
])
def test_frequencies_and_angular_rates_convert_both_ways(unit, target, expected):
    """A frequency counts cycles: 1 Hz is 2 pi rad/s both ways (pint alone gives 1 rad/s)."""
    from pt_active_mount.units import unit_factor
    assert unit_factor("f", unit, target) == pytest.approx(expected, rel=1e-14)
    assert unit_factor("f", unit, target) * unit_factor("f", target, unit) == \
        pytest.approx(1.0, rel=1e-14)
