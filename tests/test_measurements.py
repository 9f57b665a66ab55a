"""Measurement files (pt_active_mount.io.measurements): vectorised reading, exact conversions."""

import dataclasses
import time

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount.io.measurements import parse_amplitude_tables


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
    ("2, x, 4", "line 3, column 'k': 'x' is not a number"),
    ("2, nan, 4", "line 3, column 'k': 'nan' is not finite"),
    ("2, 3, inf", "line 3, column 'c': 'inf' is not finite"),
    ("2, 4", "line 3: has 2 values, expected 3"),
    ("2, 3, 4, 5", "line 3: has 4 values, expected 3"),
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


@pytest.mark.parametrize("name", ["rig-semicolon", "rig-polar"])
def test_every_sample_layout_loads_to_the_same_numbers(name):
    reference = pam.read_measurement(pam.sample_data("hydraulic"))
    table = pam.read_measurement(pam.sample_data(name))
    np.testing.assert_array_equal(table.f_hz, reference.f_hz)
    np.testing.assert_allclose(table.k, reference.k, rtol=1e-13)
    np.testing.assert_allclose(table.c, reference.c, rtol=1e-13)


K_TRUE = np.array([2.8e5 + 1j * 2 * np.pi * 1.0 * 300.0, 2.9e5 + 1j * 2 * np.pi * 10.0 * 250.0])


def _layouts():
    f = [1.0, 10.0]
    k = K_TRUE.real
    c = K_TRUE.imag / (2 * np.pi * np.array(f))
    mag, ang = np.abs(K_TRUE), np.degrees(np.angle(K_TRUE))
    rows = [tuple(map(float, r)) for r in zip(f, k, c, mag, ang, K_TRUE.imag / K_TRUE.real,
                                             K_TRUE.imag)]
    yield "k, c; brackets", "Frequency [Hz], k [N/m], c [N*s/m]\n" + "".join(
        f"{r[0]!r}, {r[1]!r}, {r[2]!r}\n" for r in rows)
    yield "parentheses, kN, order swapped", "c (N*s/m),freq (Hz),Stiffness (kN/m)\n" + "".join(
        f"{r[2]!r},{r[0]!r},{r[1] / 1e3!r}\n" for r in rows)
    yield "semicolon, decimal comma", "Freq [Hz];Kdyn [N/mm];Loss angle [deg]\n" + "".join(
        f"{r[0]!r};{r[3] / 1e3!r};{r[4]!r}\n".replace(".", ",") for r in rows)
    yield "tab, tan delta", "# exported\nf (Hz)\t|K*| (N/m)\ttan delta (-)\n" + "".join(
        f"{r[0]!r}\t{r[3]!r}\t{r[5]!r}\n" for r in rows)
    yield "spaces, K' K''", "! rig\nfrequency[Hz]   K'[N/mm]   K''[N/mm]\n" + "".join(
        f"{r[0]!r}   {r[1] / 1e3!r}   {r[6] / 1e3!r}\n" for r in rows)
    yield "rad/s, phase", "frequency [rad/s], |K| [N/m], phase [rad]\n" + "".join(
        f"{2 * np.pi * r[0]!r}, {r[3]!r}, {float(np.radians(r[4]))!r}\n" for r in rows)


@pytest.mark.parametrize("label, text", list(_layouts()), ids=[x for x, _ in _layouts()])
def test_rig_layouts_are_read_by_their_headers(label, text):
    table = pam.parse_measurement(text)
    np.testing.assert_allclose(table.f_hz, [1.0, 10.0], rtol=1e-14)
    np.testing.assert_allclose(table.laplace_stiffness(2j * np.pi * np.array([1.0, 10.0])),
                               K_TRUE, rtol=1e-12)


def test_columns_names_what_the_synonyms_do_not_cover():
    text = "Hz-Kanal [Hz]; Steifigkeit [N/mm]; Daempfung [N*s/m]\n1;280;300\n10;290;250\n"
    with pytest.raises(pam.SystemFileError, match="no frequency column"):
        pam.parse_measurement(text)
    table = pam.parse_measurement(text, columns={"frequency": "Hz-Kanal", "k": 1,
                                                 "c": "Daempfung"})
    np.testing.assert_allclose(table.k, [2.8e5, 2.9e5])
    np.testing.assert_allclose(table.c, [300.0, 250.0])


BLOCKS = ("frequency [Hz], k [N/mm], c [N*s/m]\n"
          "# amplitude = 0.1 mm\n1, 280, 300\n50, 300, 250\n"
          "# amplitude = 1 mm\n1, 240, 400\n50, 260, 350\n")


def test_amplitude_blocks_by_comment_headers_and_by_a_column_agree():
    column = ("frequency [Hz], amplitude [mm], k [N/mm], c [N*s/m]\n"
              "1, 0.1, 280, 300\n50, 0.1, 300, 250\n1, 1, 240, 400\n50, 1, 260, 350\n")
    a = parse_amplitude_tables(BLOCKS, amplitude=0.55e-3)
    b = parse_amplitude_tables(column, amplitude=0.55e-3)
    assert a == b and a.amplitudes == (1e-4, 1e-3)
    one = pam.parse_measurement(BLOCKS, amplitude=1e-3)
    assert one == a.table_at(1e-3)
    with pytest.raises(pam.SystemFileError, match="2 blocks at"):
        pam.parse_measurement(BLOCKS)


def test_amplitude_interpolation_reproduces_the_nodes_and_is_monotone_between():
    element = pam.read_amplitude_tables(pam.sample_data("rig-amplitudes"), amplitude=1e-4)
    s = 2j * np.pi * np.array(element.tables[0].f_hz)
    for amplitude, table in zip(element.amplitudes, element.tables):
        np.testing.assert_allclose(element.with_operating_point(amplitude).laplace_stiffness(s),
                                   table.laplace_stiffness(s), rtol=1e-14)
    amplitudes = np.linspace(1e-4, 1e-3, 37)
    storage = np.array([element.with_operating_point(a).laplace_stiffness(s).real
                        for a in amplitudes])
    steps = np.diff(storage, axis=0)
    assert np.all((steps <= 1e-9 * np.abs(storage[:-1])) | (steps >= -1e-9 * np.abs(storage[:-1])))
    for k in range(storage.shape[1]):  # between two nodes the value lies between theirs
        for low, high in ((0, 1), (1, 2)):
            inside = (amplitudes >= element.amplitudes[low]) & \
                (amplitudes <= element.amplitudes[high])
            ends = sorted([element.tables[low].laplace_stiffness(s[k]).real,
                           element.tables[high].laplace_stiffness(s[k]).real])
            assert np.all(storage[inside, k] >= ends[0] - 1e-9 * abs(ends[0]))
            assert np.all(storage[inside, k] <= ends[1] + 1e-9 * abs(ends[1]))


def test_outside_the_measured_amplitudes_is_an_error_unless_asked():
    element = parse_amplitude_tables(BLOCKS, amplitude=2e-3)
    with pytest.raises(pam.ModelError, match="amplitude = 0.002: outside the measured range"):
        element.laplace_stiffness(2j * np.pi * 5.0)
    held = parse_amplitude_tables(BLOCKS, amplitude=2e-3, extrapolate=True)
    np.testing.assert_allclose(held.laplace_stiffness(2j * np.pi * 5.0),
                               held.table_at(1e-3).laplace_stiffness(2j * np.pi * 5.0))
    with pytest.raises(pam.ModelError, match="no operating amplitude"):
        parse_amplitude_tables(BLOCKS).laplace_stiffness(2j * np.pi * 5.0)


def test_preload_grid_is_bilinear():
    text = "frequency [Hz], amplitude [mm], preload [N], k [N/mm], c [N*s/m]\n" + "".join(
        f"{f}, {a}, {p}, {k + dk}, 300\n" for a, p, dk in
        ((0.1, 0, 0), (0.1, 1000, 40), (1, 0, -40), (1, 1000, 0)) for f, k in ((1, 280), (50, 300)))
    element = parse_amplitude_tables(text, amplitude=0.55e-3, preload=500.0)
    assert element.preloads == (0.0, 1000.0, 0.0, 1000.0)
    np.testing.assert_allclose(element.laplace_stiffness(2j * np.pi * 1.0).real, 280e3)
    moved = element.with_operating_point(amplitude=1e-4, preload=1000.0)
    np.testing.assert_allclose(moved.laplace_stiffness(2j * np.pi * 1.0).real, 320e3)


def test_an_amplitude_table_element_in_a_system_file_and_method_i(tmp_path):
    element = parse_amplitude_tables(BLOCKS, amplitude=0.55e-3)
    base = pam.example("park-singh-passive")
    statics = [dataclasses.replace(t, static_stiffness=2.7e5) for t in element.tables]
    element = dataclasses.replace(element, tables=tuple(statics))
    mounts = [pam.Mount(m.name, m.location, x=m.x, y=m.y, z=element) for m in base.mounts]
    system = base.replace(mounts=mounts)
    pam.write_system(system, tmp_path / "s.toml")
    assert pam.read_system(tmp_path / "s.toml") == system
    response = pam.harmonic_response(system, [5.0, 10.0], method="direct")
    assert np.all(response.magnitude("rx") > 0)


def test_fits_per_amplitude():
    element = pam.read_amplitude_tables(pam.sample_data("rig-amplitudes"))
    fits = [pam.fit_dynamic_stiffness(element.table_at(a), (3, 2), passive=True)
            for a in element.amplitudes]
    statics = [fit.element.static_stiffness for fit in fits]
    assert statics[0] > statics[1] > statics[2]  # the rubber rate drops 10 % per step


def test_a_loss_factor_in_percent_is_the_same_as_plain():
    percent = pam.parse_measurement("f [Hz], |K| [N/mm], tan delta [%]\n1, 200, 10\n"
                                    "2, 250, 12\n")
    plain = pam.parse_measurement("f [Hz], |K| [N/mm], tan delta [-]\n1, 200, 0.1\n"
                                  "2, 250, 0.12\n")
    np.testing.assert_allclose(percent.k, plain.k, rtol=1e-15)
    np.testing.assert_allclose(percent.c, plain.c, rtol=1e-15)
    # and against the definition: K = |K| (1 + j tan delta) / sqrt(1 + tan^2 delta)
    K = 250e3 * np.exp(1j * np.arctan(0.12))
    np.testing.assert_allclose([plain.k[1], plain.c[1] * 2 * np.pi * 2], [K.real, K.imag],
                               rtol=1e-12)


@pytest.mark.parametrize("header", ["f [Hz], |K| [%], tan delta [-]",
                                    "f [%], |K| [N/mm], tan delta [-]",
                                    "f [Hz], k [%], c [N*s/m]"])
def test_percent_is_refused_where_a_quantity_is_no_ratio(header):
    with pytest.raises(pam.SystemFileError, match="'%' is the unit of a ratio"):
        pam.parse_measurement(f"{header}\n1, 200, 10\n2, 250, 12\n")


GERMAN = ("Prüfstand 3 / Kanal 2\nMessung vom 12.03.2026, Lager Motorseite\n\n"
          "Frequenz [Hz];Dyn. Steifigkeit [N/mm];Verlustwinkel [°]\n"
          "1,0;184,2;7,5\n2,0;185,1;8,0\n5,0;190,0;9,1\n")


@pytest.mark.parametrize("encoding", ["utf-8", "utf-8-sig", "utf-16", "cp1252"])
def test_supplier_files_in_the_encodings_they_arrive_in(encoding, tmp_path):
    """A German rig export with a title preamble, decimal commas and a degree sign."""
    path = tmp_path / "lager.csv"
    path.write_bytes(GERMAN.encode(encoding))
    table = pam.read_measurement(path)          # encoding="auto"
    assert table == pam.read_measurement(path, encoding=encoding)
    np.testing.assert_array_equal(table.f_hz, [1.0, 2.0, 5.0])
    K = 184.2e3 * np.exp(1j * np.radians(7.5))  # |K| and the loss angle, by definition
    np.testing.assert_allclose([table.k[0], table.c[0] * 2 * np.pi], [K.real, K.imag],
                               rtol=1e-12)


@pytest.mark.parametrize("header, pair", [
    ("Frequenz [Hz];Steifigkeit [N/mm];Dämpfung [N*s/m]", ("k", "c")),
    ("Frequenz [Hz];Steifigkeit [N/mm];Verlustfaktor [-]", ("magnitude", "tan delta")),
    ("Fréquence [Hz];Raideur dynamique [N/mm];Angle de perte [deg]", ("magnitude", "loss")),
    ("Fréquence [Hz];Raideur [N/mm];Amortissement [N*s/m]", ("k", "c")),
    ("Fréquence [Hz];Raideur [N/mm];Facteur de perte [-]", ("magnitude", "tan delta")),
])
def test_german_and_french_column_names(header, pair):
    text = header + "\n1;200;0,1\n2;210;0,12\n"
    table = pam.parse_measurement(text)
    second = np.array([0.1, 0.12])
    K = np.array([200e3, 210e3]) * (1 + 0j)
    if pair == ("k", "c"):
        K = K + 1j * 2 * np.pi * np.array([1.0, 2.0]) * second
    elif pair[1] == "tan delta":
        K = K * np.exp(1j * np.arctan(second))
    else:
        K = K * np.exp(1j * np.radians(second))
    np.testing.assert_allclose(table.k, K.real, rtol=1e-12)
    np.testing.assert_allclose(np.array(table.c) * 2 * np.pi * np.array([1.0, 2.0]), K.imag,
                               rtol=1e-12)


def test_a_title_before_the_header_is_passed_over():
    text = "Frequency sweep, rig 2\nfrequency [Hz], k [N/mm], c [N*s/m]\n1, 200, 30\n2, 210, 31\n"
    np.testing.assert_array_equal(pam.parse_measurement(text).k, [200e3, 210e3])


def test_skip_rows_passes_over_a_preamble_that_looks_like_a_header():
    text = "f, k, c: rig 2 export\nfrequency [Hz], k [N/mm], c [N*s/m]\n1, 200, 30\n2, 210, 31\n"
    # the first line names a frequency but is not the header: skip it
    with pytest.raises(pam.SystemFileError):
        pam.parse_measurement(text)
    table = pam.parse_measurement(text, skip_rows=1)
    np.testing.assert_array_equal(table.k, [200e3, 210e3])


@pytest.mark.parametrize("amplitude, held", [(5e-5, 1e-4), (2e-3, 1e-3)])
def test_either_side_of_the_measured_amplitudes_holds_the_nearest_table_only_when_asked(
        amplitude, held):
    s = 2j * np.pi * np.array([1.0, 5.0, 50.0])
    with pytest.raises(pam.ModelError, match=f"amplitude = {amplitude:g}: outside the measured "
                                             r"range \[0.0001, 0.001\]"):
        parse_amplitude_tables(BLOCKS, amplitude=amplitude).laplace_stiffness(s)
    element = parse_amplitude_tables(BLOCKS, amplitude=amplitude, extrapolate=True)
    np.testing.assert_allclose(element.laplace_stiffness(s),
                               element.table_at(held).laplace_stiffness(s), rtol=1e-15)


@pytest.mark.parametrize("amplitude", [1e-4, 1e-3])
def test_at_each_end_of_the_measured_amplitudes_the_table_is_that_one(amplitude):
    s = 2j * np.pi * np.array([1.0, 50.0])
    element = parse_amplitude_tables(BLOCKS, amplitude=amplitude)
    np.testing.assert_allclose(element.laplace_stiffness(s),
                               element.table_at(amplitude).laplace_stiffness(s), rtol=1e-15)
