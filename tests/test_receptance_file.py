"""Receptance files: NumPy and CSV round trips, and every documented bad-input message."""

import re

import numpy as np
import pytest

import pt_active_mount as pam


def measured():
    f = np.linspace(0.0, 50.0, 6)
    rng = np.random.default_rng(0)
    H = rng.normal(size=(6, 6, 6)) + 1j * rng.normal(size=(6, 6, 6))
    return pam.ReceptanceReceiver(f, H * 1e-7, ["m1", "seat_rail"], "body")


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_round_trip_is_exact(suffix, tmp_path):
    receiver = measured()
    path = tmp_path / f"body{suffix}"
    pam.write_receptance(receiver, path)
    back = pam.read_receptance(path, "body")
    assert back == receiver


CSV_HEADER = "frequency_hz,response,force,real,imag\n"


@pytest.mark.parametrize("text, message", [
    ("f,response,force,real,imag\n", "header ['f', 'response', 'force', 'real', 'imag']"),
    (CSV_HEADER + "1.0,b_m1_z,Fb_m1_z,1e-7\n", "line 2: 4 columns; must be 5"),
    (CSV_HEADER + "1.0,b_m1_w,Fb_m1_z,1e-7,0\n", "line 2: 'b_m1_w' must be b_<name>_<x|y|z>"),
    (CSV_HEADER + "one,b_m1_z,Fb_m1_z,1e-7,0\n", "line 2: frequency_hz, real and imag must be"),
    (CSV_HEADER + "1.0,b_m1_z,Fb_m1_z,1e-7,0\n1.0,b_m1_z,Fb_m1_z,2e-7,0\n",
     "line 3: b_m1_z / Fb_m1_z at 1 Hz is given twice"),
    (CSV_HEADER + "1.0,b_m1_z,Fb_m1_z,1e-7,0\n", "no value for b_m1_x / Fb_m1_x at 1 Hz"),
    ("# nothing\n", "no data"),
])
def test_bad_csv_files(text, message, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.read_receptance(path)


def test_bad_npz_files(tmp_path):
    path = tmp_path / "bad.npz"
    np.savez(path, f_hz=np.array([1.0, 2.0]), names=np.array(["m1"]))
    with pytest.raises(pam.SystemFileError, match=re.escape("no array(s) ['receptance']")):
        pam.read_receptance(path)
    np.savez(path, f_hz=np.array([1.0, 2.0]), names=np.array(["m1"]),
             receptance=np.zeros((2, 6, 6)))
    with pytest.raises(pam.SystemFileError, match=re.escape("has shape (2, 6, 6); must be (2, 3, 3)")):
        pam.read_receptance(path)
    with pytest.raises(pam.ModelTypeError, match="must be a ReceptanceReceiver"):
        pam.write_receptance("body", tmp_path / "x.npz")
