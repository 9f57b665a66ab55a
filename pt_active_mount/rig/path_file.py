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

from ..errors import ModelTypeError, SystemFileError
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
    source = os.fspath(path)
    try:
        with np.load(source, allow_pickle=False) as archive:
            data = {k: archive[k] for k in archive.files}
    except (OSError, ValueError) as error:
        raise SystemFileError(f"{source}: not a path file numpy can read ({error})") from None
    missing = [k for k in ("A", "B", "C", "D", "inputs", "outputs", "format") if k not in data]
    if missing:
        raise SystemFileError(f"{source}: field {missing[0]!r} is missing (a path file holds A, "
                              "B, C, D, inputs, outputs, states, format)")
    if int(data["format"]) != _FORMAT:
        raise SystemFileError(f"{source}: field 'format' = {int(data['format'])}: this version "
                              f"reads format {_FORMAT}")
    A, B, C, D = (np.asarray(data[k], dtype=float) for k in ("A", "B", "C", "D"))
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
