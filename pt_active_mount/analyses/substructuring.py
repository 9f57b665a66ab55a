"""Frequency-based substructuring: a receiver coupled by its receptance (admittance coupling).

The powertrain on held bases (the rigid ground) is known with base-motion
inputs: its outputs ``y = Y_u u + Y_b b`` and the forces it puts into the
bases ``F_b = T_u u + T_b b`` (``F_b = -sum_j e_j F_T,j`` at each attachment).
A receiver with receptance ``R`` moves by ``b = R_aa F_b + R_ap f_p`` (``f_p``
forces at its named points), so at every frequency

``(I - R_aa T_b) b = R_aa T_u u + R_ap f_p``,

one small solve (three unknowns per attachment), then ``y`` and the
receiver's points ``b_p = R_pa F_b + R_pp f_p``.  Used by Method I for
`LTIReceiver` and `ReceptanceReceiver`; for a `ModalReceiver` it is the
second witness of the coupled model.
"""

from __future__ import annotations

import numpy as np

from ..model.body import AXES
from ..model.system import require_system

__all__ = ["substructured_response"]


def substructured_response(system, s, inputs, outputs, held_response, receptance=None):
    """Responses (outputs, inputs, f) of a system on a receiver, by admittance coupling.

    Parameters
    ----------
    system : MountingSystem
        With a receiver (any kind: only its receptance is used).
    s : ndarray, shape (f,)
        Complex frequencies, 1/s.
    inputs, outputs : sequence of str
        Signal names of ``system``.
    held_response : callable
        ``held_response(held, s, inputs, outputs)`` -> (outputs, inputs, f): the
        powertrain on held bases with base-motion inputs (Method I).
    receptance : callable, optional
        ``receptance(s, rows, columns)``; default the receiver's own.

    Returns
    -------
    ndarray, complex, shape (len(outputs), len(inputs), f)

    See Also
    --------
    harmonic_response : the response of one system
    ReceptanceReceiver : a receiver from measured receptance

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> system = pam.example("park-singh-passive")
    >>> body = pam.ModalReceiver([30.0], [0.02], {m.name: np.full((3, 1), 0.01)
    ...                                           for m in system.mounts})
    >>> coupled, s = system.replace(receiver=body), 2j * np.pi * np.array([12.0])
    >>> held = lambda h, s, i, o: pam.frf(h, s.imag / (2 * np.pi), i, o,
    ...                                                  method="direct").frdata
    >>> fbs = pam.core.substructured_response(coupled, s, ["Fz"], ["z"], held)
    >>> direct = pam.frf(coupled, [12.0], ["Fz"], ["z"], method="direct").frdata
    >>> bool(np.allclose(fbs, direct, rtol=1e-10))
    True
    """
    receiver = system.receiver
    receptance = receiver.laplace_receptance if receptance is None else receptance
    held = require_system(system).held()
    attached, points = list(system.attached_mounts), list(system.receiver_points)
    base = [f"xb_{m}_{a}" for m in attached for a in AXES]
    point_loads = list(system.receiver_load_names)
    ordinary = [u for u in inputs if u not in point_loads]
    held_outputs = list(held.output_names)
    Y = np.moveaxis(held_response(held, s, ordinary + base, held_outputs), 2, 0)  # (f, p, m)
    m, n = len(inputs), len(base)                                      # n = 3 x attachments
    columns = [inputs.index(u) for u in ordinary]
    Y_u = np.zeros(Y.shape[:2] + (m,), dtype=complex)
    Y_u[:, :, columns] = Y[:, :, :len(ordinary)]
    Y_b = Y[:, :, len(ordinary):]
    # forces into the receiver at the attachments, global axes: F_b = -E^T F_T
    E = held.assembly().base_weights(base)[0]                          # (slots, 3 n)
    rows = [held_outputs.index(f) for f in held.force_output_names]
    T_u, T_b = -E.T @ Y_u[:, rows], -E.T @ Y_b[:, rows]                 # (f, 3n, m), (f, 3n, 3n)
    loads = np.zeros((3 * len(points), m))                              # f_p per input
    for k, u in enumerate(inputs):
        if u in point_loads:
            loads[point_loads.index(u), k] = 1.0
    R_aa = receptance(s, attached, attached)
    right = R_aa @ T_u
    if points:
        right = right + receptance(s, attached, points) @ loads
    b = np.linalg.solve(np.eye(n) - R_aa @ T_b, right)                 # (f, 3 attachments, m)
    y = Y_u + Y_b @ b
    parts = [y, b]
    if points:
        forces = T_u + T_b @ b
        parts.append(receptance(s, points, attached) @ forces
                     + receptance(s, points, points) @ loads)
    everything = np.concatenate(parts, axis=1)                          # (f, all outputs, m)
    natural = held_outputs + list(system.receiver_output_names)
    picked = everything[:, [natural.index(o) for o in outputs]]
    return np.moveaxis(picked, 0, 2)
