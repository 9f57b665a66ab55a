"""Measurement files (pt_active_mount.io.measurements): vectorised reading, exact conversions."""

import time

import numpy as np
import pytest

import pt_active_mount as pam


def _table(n, unit="N/mm"):
    f = np.linspace(1.0, 1000.0, n)
    k = 280.0 + 1e-3 * f
    text = f"frequency [Hz], k [{unit}], c [N*s/m]\n" + "\n".join(
        f"{x!r}, {y!r}, 300" for x, y in zip(f.tolist(), k.tolist()))
    return text, f, k


def test_a_large_file_reads_vectorised_to_the_same_numbers():
    text, f, k = _table(100_000)
    pam.parse_measurement("frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n2, 3, 4\n")  # pint loaded
    started = time.perf_counter()
    table = pam.parse_measurement(text)
    elapsed = time.perf_counter() - started
    np.testing.assert_array_equal(table.f_hz, f)
    np.testing.assert_array_equal(table.k, k * 1e3)   # the same as float(cell) * 1000, exactly
    print(f"10^5 rows: {elapsed:.2f} s")              # measured in benchmarks, not asserted


@pytest.mark.parametrize("row, message", [
    ("2, x, 4", "data row 3, column 'k': 'x' is not a number"),
    ("2, nan, 4", "data row 3, column 'k': 'nan' is not finite"),
    ("2, 3, inf", "data row 3, column 'c': 'inf' is not finite"),
    ("2, 4", "data row 3: has 2 values, expected 3"),
    ("2, 3, 4, 5", "data row 3: has 4 values, expected 3"),
])
def test_a_bad_cell_names_its_row_and_column(row, message):
    text = "frequency [Hz], k [N/mm], c [N*s/m]\n1, 2, 3\n" + row + "\n3, 4, 5\n"
    with pytest.raises(pam.SystemFileError, match="^<string>: " + message.replace("(", r"\(")):
        pam.parse_measurement(text)


@pytest.mark.parametrize("header, f_hz", [
    ("frequency [rpm]", (1.0, 10.0)), ("frequency [rad/s]", (60 / (2 * np.pi), 600 / (2 * np.pi))),
    ("frequency [deg/s]", (60 / 360, 600 / 360)), ("frequency [kHz]", (60e3, 600e3)),
])
def test_angular_frequency_columns_read_in_hz(header, f_hz):
    table = pam.parse_measurement(f"{header}, k [N/mm], c [N*s/m]\n60, 280, 300\n600, 290, 250\n")
    np.testing.assert_allclose(table.f_hz, f_hz, rtol=1e-14)


def test_a_unit_with_arithmetic_is_refused():
    with pytest.raises(pam.SystemFileError, match="column 'k': unit 'N/mm/0': .*arithmetic is not"):
        pam.parse_measurement("frequency [Hz], k [N/mm/0], c [N*s/m]\n1, 2, 3\n2, 3, 4\n")
