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
    ("t [s],a [m],a [m]\n0,1,1\n1,2,2\n2,3,3\n", "column names repeat"),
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
