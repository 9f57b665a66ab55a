"""An identified secondary path as a file: a NumPy ``.npz`` of its state-space matrices.

The archive holds ``A``, ``B``, ``C``, ``D`` (float arrays), ``inputs``, ``outputs`` and
``states`` (string arrays) and ``format`` (1): what ``numpy.load`` reads, so any tool can
use it; `read_path` gives back the named ``control.StateSpace`` that `fxlms` and
`step_bound` take as ``model=`` (``pt-active-mount control --path-model``).
"""

from __future__ import annotations

import io
import os

import control
import numpy as np

from ..errors import ModelError, ModelTypeError, SystemFileError
from ..io.files import write_atomic
from .identification import PathIdentification

__all__ = ["write_path", "read_path"]

_FORMAT = 1


def write_path(path, model) -> "os.PathLike":
    """Write an identified path (or any continuous named state space) as ``.npz``, atomically.

    Parameters
    ----------
    path : str or os.PathLike
    model : PathIdentification or control.StateSpace

    Returns
    -------
    pathlib.Path
        The path written.

    See Also
    --------
    read_path : the inverse
    identify_path : the model to write

    Examples
    --------
    >>> import os, tempfile, control, numpy as np
    >>> from pt_active_mount import rig
    >>> ss = control.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]], inputs=["xa_m1"], outputs=["rx"])
    >>> path = rig.write_path(os.path.join(tempfile.mkdtemp(), "path.npz"), ss)
    >>> sorted(np.load(path).files)
    ['A', 'B', 'C', 'D', 'format', 'inputs', 'outputs', 'states']
    """
    system = model.system if isinstance(model, PathIdentification) else model
    if not isinstance(system, control.StateSpace) or not system.isctime(strict=True):
        raise ModelTypeError(f"model = {model!r:.80}: must be a PathIdentification or a "
                             "continuous-time control.StateSpace")
    if not all(np.all(np.isfinite(m)) for m in (system.A, system.B, system.C, system.D)):
        raise ModelError("model: its state space holds NaN or inf; a path file holds finite "
                         "numbers")
    buffer = io.BytesIO()
    np.savez(buffer, A=system.A, B=system.B, C=system.C, D=system.D,
             inputs=np.array(system.input_labels), outputs=np.array(system.output_labels),
             states=np.array(system.state_labels), format=np.array(_FORMAT))
    return write_atomic(path, buffer.getvalue(), "path")


def read_path(path) -> control.StateSpace:
    """Read a path written by `write_path` as a named ``control.StateSpace``.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    control.StateSpace
        Continuous time, inputs, outputs and states named as written.

    See Also
    --------
    write_path : the inverse
    fxlms : takes it as ``model=``

    Examples
    --------
    >>> import os, tempfile, control
    >>> from pt_active_mount import rig
    >>> ss = control.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]], inputs=["xa_m1"], outputs=["rx"])
    >>> path = rig.write_path(os.path.join(tempfile.mkdtemp(), "path.npz"), ss)
    >>> rig.read_path(path).output_labels
    ['rx']
    """
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise ModelTypeError(f"path = {path!r:.80}: must be a file path (str or os.PathLike)")
    source = os.fspath(path)
    if not os.path.isfile(source):
        raise SystemFileError(f"{source}: no such file")
    try:
        with np.load(source, allow_pickle=False) as archive:
            if not hasattr(archive, "files"):
                raise ValueError("a single array, not an .npz archive")
            data = {k: archive[k] for k in archive.files}
    except Exception as error:        # numpy and zipfile raise many kinds on a damaged file
        raise SystemFileError(f"{source}: not a path file numpy can read "
                              f"({type(error).__name__}: {error})") from None
    missing = [k for k in ("A", "B", "C", "D", "inputs", "outputs", "format") if k not in data]
    if missing:
        raise SystemFileError(f"{source}: field {missing[0]!r} is missing (a path file holds A, "
                              "B, C, D, inputs, outputs, states, format)")
    if data["format"].shape != () or data["format"].dtype.kind not in "iu" or \
            int(data["format"]) != _FORMAT:
        raise SystemFileError(f"{source}: field 'format' = {data['format']!r:.40}: this version "
                              f"reads format {_FORMAT}")
    try:
        A, B, C, D = (np.asarray(data[k], dtype=float) for k in ("A", "B", "C", "D"))
    except (TypeError, ValueError):
        raise SystemFileError(f"{source}: fields A, B, C, D must hold numbers") from None
    for key, value in zip("ABCD", (A, B, C, D)):
        if value.ndim != 2 or not np.all(np.isfinite(value)):
            raise SystemFileError(f"{source}: field {key!r} must be a 2-D array of finite "
                                  f"numbers (shape {value.shape}"
                                  f"{', NaN or inf in it' if value.ndim == 2 else ''})")
    n = A.shape[0]
    if A.shape != (n, n) or B.shape[0] != n or C.shape[1] != n or \
            D.shape != (C.shape[0], B.shape[1]):
        raise SystemFileError(f"{source}: fields A {A.shape}, B {B.shape}, C {C.shape}, D "
                              f"{D.shape} do not make a state space")
    inputs, outputs = [str(v) for v in data["inputs"]], [str(v) for v in data["outputs"]]
    if len(inputs) != B.shape[1] or len(outputs) != C.shape[0]:
        raise SystemFileError(f"{source}: {len(inputs)} input and {len(outputs)} output names "
                              f"for B {B.shape} and C {C.shape}")
    states = [str(v) for v in data["states"]] if "states" in data else None
    return control.ss(A, B, C, D, inputs=inputs, outputs=outputs, states=states,
                      name=os.path.splitext(os.path.basename(source))[0])
