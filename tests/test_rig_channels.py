"""Channel CSVs: units to SI, separators found, the csv module as the witness of the text."""

import csv
import io

import numpy as np
import pytest

import pt_active_mount as pam
from pt_active_mount import rig


@pytest.mark.parametrize("separator", [",", ";", "\t"])
def test_channels_read_in_si_with_any_separator(separator):
    rows = [["time [s]", "F (kN)", "a [g]", "x [mm]", "engine [U/min]", "tacho [V]"],
            ["0.000", "1", "1", "2", "1500", "0"], ["0.001", "2", "0", "3", "1510", "5"],
            ["0.002", "3", "-1", "4", "1520", "0"]]
    text = io.StringIO()
    csv.writer(text, delimiter=separator).writerows(rows)
    data = rig.parse_channels("# a rig file\n" + text.getvalue())
    np.testing.assert_allclose(data.t, [0.0, 0.001, 0.002])
    np.testing.assert_allclose(data["F"], [1e3, 2e3, 3e3])
    np.testing.assert_allclose(data["a"], [9.80665, 0.0, -9.80665])
    np.testing.assert_allclose(data["x"], [2e-3, 3e-3, 4e-3])
    np.testing.assert_allclose(data["engine"], [1500, 1510, 1520])
    assert data.units == {"F": "N", "a": "m/s^2", "x": "m", "engine": "rpm", "tacho": "V"}
    assert data.fs == pytest.approx(1000.0)


@pytest.mark.parametrize("text, message", [
    ("t [s]\n1\n", "needs a header line and at least two rows"),
    ("a [m],b [m]\n1,2\n2,3\n3,4\n", "no time column"),
    ("t [s],a [m]\n0,1\n1,x\n2,3\n", "line 3, column 'a': 'x' is not a number"),
    ("t [s],a [furlong/fortnight^3]\n0,1\n1,2\n2,3\n", "column 'a': unit"),
    ("t [s],a [m]\n0,1\n1,2\n3,3\n", "must be uniform and increasing"),
    ("t [s],a [m],a [m]\n0,1,1\n1,2,2\n2,3,3\n", "appear more than once"),
    ("t [s],a [m],b [N],a [m]\n0,1,1,1\n1,2,2,2\n2,3,3,3\n", "columns ['a'] appear"),
    ("time [mm],a [m]\n0,1\n1,2\n2,3\n", "time column 'time': unit 'mm': has dimension"),
    ("time [kg],a [m]\n0,1\n1,2\n2,3\n", "the time column holds times"),
    ("time [V],a [m]\n0,1\n1,2\n2,3\n", "time column 'time': unit 'V'"),
    ("time [s],a [%]\n0,1\n1,2\n2,3\n", "column 'a': unit '%'"),
    ("time [Hz],a [m]\n0,1\n1,2\n2,3\n", "time column 'time'"),
])
def test_bad_channel_files_say_where(text, message):
    with pytest.raises(pam.SystemFileError, match=__import__("re").escape(message)):
        rig.parse_channels(text, "rig.csv")


def test_a_channel_file_reads_from_disk(tmp_path):
    path = tmp_path / "run.csv"
    path.write_text("t [s],F [N]\n0,1\n0.5,2\n1.0,3\n", encoding="utf-8")
    data = rig.read_channels(path)
    assert data.name == str(path) and data["F"].tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError):
        data["F"][0] = 5.0                                  # handed out read-only


@pytest.mark.parametrize("unit, factor", [("s", 1.0), ("ms", 1e-3), ("min", 60.0), ("", 1.0),
                                          ("us", 1e-6)])
def test_the_time_column_reads_as_time(unit, factor):
    heading = f"time [{unit}]" if unit else "time"
    data = rig.parse_channels(f"{heading},a [m]\n0,1\n2,2\n4,3\n")
    np.testing.assert_allclose(data.t, np.array([0.0, 2.0, 4.0]) * factor, rtol=1e-15)


def test_logger_epoch_time_stamps_read_as_the_grid_time_grid_accepts():
    """A data logger's Unix times at 1 kHz, written to 1 ms: uniform to what a float holds."""
    start = 1766650000
    rows = [f"{start}.{k:03d},{k}" for k in range(1000)]
    data = rig.parse_channels("time [s],x [mm]\n" + "\n".join(rows))
    np.testing.assert_allclose(pam.time_grid(data.t), data.t)
    assert data.fs == pytest.approx(1000.0, rel=1e-6)      # a float at 1.8e9 s holds 2e-7 s
    with pytest.raises(pam.SystemFileError, match="uniform"):       # a real gap still is one
        rig.parse_channels("time [s],x [mm]\n" + "\n".join(rows[:500] + rows[501:]))


@pytest.mark.parametrize("unit, factor, si", [
    ("Hz", 2 * np.pi, "rad/s"), ("rad/s", 1.0, "rad/s"), ("deg", np.pi / 180, "rad"),
    ("mNm", 1e-3, "N*m"), ("mN m", 1e-3, "N*m"), ("kNm", 1e3, "N*m"),
    ("m/s\u00b2", 1.0, "m/s^2"), ("g", 9.80665, "m/s^2"), ("bar", 1e5, "Pa"),
])
def test_channel_units_convert_as_the_unit_says(unit, factor, si):
    data = rig.parse_channels(f"t [s],a [{unit}]\n0,1\n1,2\n2,3\n")
    np.testing.assert_allclose(data["a"], np.array([1.0, 2.0, 3.0]) * factor, rtol=1e-13)
    assert data.units["a"] == si


@pytest.mark.parametrize("call, message", [
    (lambda: rig.parse_channels(b"t [s],a [m]\n0,1\n1,2\n"), "text = b't"),
    (lambda: rig.parse_channels("t [s],a [m]\n0,1\n1,2\n", source=3), "source = 3"),
    (lambda: rig.parse_channels("t [s],a [m]\n0,1\n1,2\n", time=0), "time = 0"),
])
def test_wrong_argument_types_are_named(call, message):
    with pytest.raises(pam.ModelTypeError, match=__import__("re").escape(message)):
        call()


def test_a_header_and_two_rows_are_a_record():
    data = rig.parse_channels("t [s],a [m]\n0,1\n1,2\n")
    assert data.t.tolist() == [0.0, 1.0] and data["a"].tolist() == [1.0, 2.0]


def test_the_table_gives_each_channel_s_rms_and_peak():
    values = np.array([3.0, -4.0, 0.0, 1.0])
    data = rig.ChannelData(np.arange(4) * 1e-3, {"F": values}, {"F": "N"})
    [(name, unit, rms, peak)] = data.tables()[0].rows
    assert (name, unit) == ("F", "N")
    np.testing.assert_allclose([rms, peak], [np.sqrt(26.0 / 4), 4.0], rtol=1e-15)


@pytest.mark.parametrize("t", [[1.0, 1.0, 1.0], [0.0, 1.0, 1.0, 2.0]])
def test_repeated_times_are_no_record(t):
    with pytest.raises(pam.ModelError, match="must be uniform and increasing"):
        rig.ChannelData(t, {"a": np.ones(len(t))})
