"""Measured receptance FRFs of a receiver: NumPy ``.npz`` or a long-format CSV, in and out.

CSV (one line per frequency and matrix entry, SI: m/N; ``#`` comments)::

    frequency_hz,response,force,real,imag
    1.0,b_m1_z,Fb_m1_z,-2.1e-07,-1.3e-09
    ...

``response`` is ``b_<name>_<axis>``, ``force`` is ``Fb_<name>_<axis>``; every
frequency must give every entry of the (3 N x 3 N) matrix over the names.
``.npz`` holds the arrays ``f_hz`` (nf,), ``receptance`` (nf, 3 N, 3 N) and
``names`` (N,).  Both give a `ReceptanceReceiver` (``docs/ports.md``).
"""

from __future__ import annotations

import csv
import io
import os
import zipfile

import numpy as np

from ..errors import ModelError, ModelTypeError, SystemFileError
from ..model.body import AXES
from ..model.receivers import ReceptanceReceiver
from .files import read_text, write_atomic

__all__ = ["read_receptance", "write_receptance"]

#: The header of a receptance CSV file.
_RECEPTANCE_COLUMNS = ("frequency_hz", "response", "force", "real", "imag")


def _signal(where: str, text: str, prefix: str) -> tuple:
    head, _, axis = text.strip().rpartition("_")
    if not head.startswith(prefix + "_") or axis not in AXES or \
            len(head) <= len(prefix) + 1:
        raise SystemFileError(f"{where}: {text!r} must be {prefix}_<name>_<x|y|z>")
    return head[len(prefix) + 1:], AXES.index(axis)


def _from_csv(text: str, source: str, name: str) -> ReceptanceReceiver:
    lines = [(number, line) for number, line in enumerate(text.splitlines(), 1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise SystemFileError(f"{source}: no data")
    header = [c.strip() for c in next(csv.reader([lines[0][1]]))]
    if tuple(header) != _RECEPTANCE_COLUMNS:
        raise SystemFileError(f"{source}, line {lines[0][0]}: header {header}; must be "
                              f"{','.join(_RECEPTANCE_COLUMNS)}")
    entries, names = {}, []
    for number, line in lines[1:]:
        where = f"{source}, line {number}"
        cells = next(csv.reader([line]))
        if len(cells) != 5:
            raise SystemFileError(f"{where}: {len(cells)} columns; must be 5 "
                                  f"({','.join(_RECEPTANCE_COLUMNS)})")
        try:
            f, real, imag = float(cells[0]), float(cells[3]), float(cells[4])
        except ValueError:
            raise SystemFileError(f"{where}: frequency_hz, real and imag must be numbers, got "
                                  f"{cells[0]!r}, {cells[3]!r}, {cells[4]!r}") from None
        row, column = _signal(where, cells[1], "b"), _signal(where, cells[2], "Fb")
        for point, _ in (row, column):
            if point not in names:
                names.append(point)
        key = (f, row, column)
        if key in entries:
            raise SystemFileError(f"{where}: {cells[1].strip()} / {cells[2].strip()} at {f:g} Hz "
                                  "is given twice")
        entries[key] = complex(real, imag)
    frequencies = sorted({key[0] for key in entries})
    size = 3 * len(names)
    H = np.full((len(frequencies), size, size), np.nan + 0j)
    index = {f: k for k, f in enumerate(frequencies)}
    for (f, (rn, ra), (cn, ca)), value in entries.items():
        H[index[f], 3 * names.index(rn) + ra, 3 * names.index(cn) + ca] = value
    missing = np.argwhere(np.isnan(H.real))
    if missing.size:
        k, r, c = missing[0]
        raise SystemFileError(f"{source}: no value for b_{names[r // 3]}_{AXES[r % 3]} / "
                              f"Fb_{names[c // 3]}_{AXES[c % 3]} at "
                              f"{frequencies[k]:g} Hz ({len(missing)} entries missing); every "
                              f"frequency needs the whole {size} x {size} matrix")
    return ReceptanceReceiver(np.array(frequencies), H, names, name)


def read_receptance(path, name: str = "receiver") -> ReceptanceReceiver:
    """A `ReceptanceReceiver` from a ``.npz`` or long-format ``.csv`` file (see the module).

    Parameters
    ----------
    path : str or os.PathLike
    name : str
        The receiver's name.

    Returns
    -------
    ReceptanceReceiver
        The receiver, ready for ``MountingSystem(receiver=...)``.

    Raises
    ------
    SystemFileError
        With the file, the line and what is wrong.

    See Also
    --------
    write_receptance : the inverse
    ReceptanceReceiver : the receiver from arrays

    Examples
    --------
    >>> import numpy as np, pathlib, tempfile
    >>> import pt_active_mount as pam
    >>> f = np.linspace(1.0, 100.0, 5)
    >>> H = np.broadcast_to(np.eye(3) * -1e-7, (5, 3, 3)).astype(complex)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "body.csv"
    >>> pam.write_receptance(pam.ReceptanceReceiver(f, H, ["m1"]), path)
    >>> pam.read_receptance(path).matrix.shape
    (5, 3, 3)
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)) or path == "":
        raise ModelTypeError(f"path = {path!r}: must be a file path (str or os.PathLike)")
    source = os.fspath(path)
    try:
        if source.lower().endswith(".npz"):
            try:
                with np.load(source, allow_pickle=False) as data:
                    missing = [k for k in ("f_hz", "receptance", "names") if k not in data]
                    if missing:
                        raise SystemFileError(f"{source}: no array(s) {missing}; an .npz "
                                              "receptance holds f_hz, receptance and names")
                    return ReceptanceReceiver(data["f_hz"], data["receptance"],
                                              [str(n) for n in data["names"]], name)
            except (OSError, ValueError, zipfile.BadZipFile) as error:
                raise SystemFileError(f"{source}: not a readable .npz file ({error})") from None
        return _from_csv(read_text(path, "receptance file"), source, name)
    except (ModelError, ModelTypeError) as error:
        if isinstance(error, SystemFileError):
            raise
        raise SystemFileError(f"{source}: {error}") from None


def write_receptance(receiver: ReceptanceReceiver, path) -> None:
    """Write a receptance as ``.npz`` (by the suffix) or long-format CSV, atomically.

    Parameters
    ----------
    receiver : ReceptanceReceiver
    path : str or os.PathLike

    Returns
    -------
    None
        The file is written whole or not at all.

    See Also
    --------
    read_receptance : the inverse

    Examples
    --------
    >>> import numpy as np, pathlib, tempfile
    >>> import pt_active_mount as pam
    >>> f = np.array([1.0, 2.0])
    >>> receiver = pam.ReceptanceReceiver(f, np.zeros((2, 3, 3), complex), ["m1"])
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "body.npz"
    >>> pam.write_receptance(receiver, path)
    >>> pam.read_receptance(path).names
    ('m1',)
    """
    if not isinstance(receiver, ReceptanceReceiver):
        raise ModelTypeError(f"receiver = {receiver!r:.80}: must be a ReceptanceReceiver")
    if os.fspath(path).lower().endswith(".npz"):
        buffer = io.BytesIO()
        np.savez(buffer, f_hz=receiver.f_hz, receptance=receiver.matrix,
                 names=np.array(receiver.names))
        write_atomic(path, buffer.getvalue())
        return
    signals = [f"{n}_{a}" for n in receiver.names for a in AXES]
    lines = ["# receptance, m/N: displacement b_<name>_<axis> per force Fb_<name>_<axis>",
             ",".join(_RECEPTANCE_COLUMNS)]
    for f, matrix in zip(receiver.f_hz, receiver.matrix):
        for r, row in enumerate(signals):
            lines += [f"{float(f)!r},b_{row},Fb_{column},{float(matrix[r, c].real)!r},"
                      f"{float(matrix[r, c].imag)!r}" for c, column in enumerate(signals)]
    write_atomic(path, "\n".join(lines) + "\n")
