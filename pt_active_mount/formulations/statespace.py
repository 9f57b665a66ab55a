"""The MIMO state space of a system, built with `control.interconnect` from named blocks.

Blocks: ``body`` (states ``x..rz`` and ``vx..vrz``; inputs the external
forces and one force per element; outputs ``q``, each element's compression
``c`` and its rate), one block ``<mount>_<axis>`` per element with internal
states or an actuator (inputs ``c``, ``cdot`` and ``xa`` if active; output
``F``), and one static block ``elements`` for all the others (rubber
``k + c s`` and any polynomial K(s): inputs ``c_<label>``, ``cdot_<label>``,
outputs ``F_<label>``).  An element block is the
polynomial part ``p0 c + p1 dc/dt`` of K_TP(s) plus a minimal realisation of
the strictly proper rest, with K_TA(s) sharing its states; an ``s^2`` (mass)
term goes into the body's mass matrix and its force into the output.  So no
block is improper, no loop is static, and the realisation is minimal:
``poles()`` are the system eigenvalues.
"""

from __future__ import annotations

import control
import numpy as np

from ..model.body import DOF_NAMES
from ..model.system import EXTERNAL_INPUTS, require_system

__all__ = ["state_space"]


def _build(system) -> control.StateSpace:
    system.require_transfer_functions("state_space()")
    assembly = system.assembly()
    slots = assembly.slots
    mass = system.mass_matrix() + assembly.added_mass()[0]
    inverse_mass = np.linalg.inv(mass)
    labels = [slot.label for slot in slots]
    G = assembly.kinematics[0]
    force_map = np.column_stack([assembly.load_matrix, G.T])
    n_in = force_map.shape[1]

    A = np.block([[np.zeros((6, 6)), np.eye(6)], [np.zeros((6, 12))]])
    B = np.vstack([np.zeros((6, n_in)), inverse_mass @ force_map])
    C_rows = [np.hstack([np.eye(6), np.zeros((6, 6))]), np.hstack([-G, np.zeros_like(G)]),
              np.hstack([np.zeros_like(G), -G])]
    D_rows = [np.zeros((6 + 2 * len(slots), n_in))]
    outputs = list(DOF_NAMES) + [f"c_{l}" for l in labels] + [f"cdot_{l}" for l in labels]
    P = assembly.point_matrix
    C_rows.append(np.hstack([P, np.zeros_like(P)]))
    D_rows.append(np.zeros((len(P), n_in)))
    outputs += list(system.point_output_names)
    massive = [i for i, slot in enumerate(slots) if slot.polynomial[0, 2] != 0.0]
    for i in massive:  # p2 * d2c/dt2 = -p2 G q'' = -p2 G M^-1 (force inputs)
        C_rows.append(np.zeros((1, 12)))
        D_rows.append(-slots[i].polynomial[0, 2] * (G[i] @ inverse_mass @ force_map)[None])
        outputs.append(f"a_{labels[i]}")
    body = control.ss(A, B, np.vstack(C_rows), np.vstack(D_rows), name="body",
                      inputs=list(EXTERNAL_INPUTS) + [f"f_{l}" for l in labels],
                      outputs=outputs, states=list(DOF_NAMES) + [f"v{d}" for d in DOF_NAMES])

    blocks = [body]
    connections = []
    inplist = [f"body.{u}" for u in EXTERNAL_INPUTS]
    outlist = [f"body.{d}" for d in DOF_NAMES]
    # elements without internal states (rubber k + c s, any polynomial K(s)) share one static
    # block "elements": fewer subsystems for interconnect, the same signals
    static = [i for i, slot in enumerate(slots) if not slot.order and not slot.active]
    if static:
        D = np.zeros((len(static), 2 * len(static)))
        for row, i in enumerate(static):
            D[row, 2 * row:2 * row + 2] = slots[i].polynomial[0, :2]
        blocks.append(control.ss(np.zeros((0, 0)), np.zeros((0, 2 * len(static))),
                                 np.zeros((len(static), 0)), D, name="elements",
                                 inputs=[f"{kind}_{labels[i]}" for i in static
                                         for kind in ("c", "cdot")],
                                 outputs=[f"F_{labels[i]}" for i in static]))
    source = {}
    for i, slot in enumerate(slots):
        label = slot.label
        if i in static:
            connections += [[f"elements.c_{label}", f"body.c_{label}"],
                            [f"elements.cdot_{label}", f"body.cdot_{label}"],
                            [f"body.f_{label}", f"elements.F_{label}"]]
            source[i] = f"elements.F_{label}"
            continue
        p0, p1, _ = slot.polynomial[0]
        n = slot.order
        Ab, Bs, Cb = slot.A[0], slot.B[0], slot.C[0]
        inputs = ["c", "cdot"]
        Bb = np.hstack([Bs[:, :1], np.zeros((n, 1))])
        Db = [[p0, p1]]
        if slot.active:
            inputs.append("xa")
            Bb = np.hstack([Bb, Bs[:, 1:2]])
            Db = [[p0, p1, slot.d_a[0]]]
            inplist.append(f"{label}.xa")
        blocks.append(control.ss(Ab, Bb, Cb, Db, name=label, inputs=inputs,
                                 outputs=["F"], states=[f"xi{k}" for k in range(n)]))
        connections += [[f"{label}.c", f"body.c_{label}"],
                        [f"{label}.cdot", f"body.cdot_{label}"],
                        [f"body.f_{label}", f"{label}.F"]]
        source[i] = f"{label}.F"
    for i, slot in enumerate(slots):
        outlist.append([source[i], f"body.a_{slot.label}"] if i in massive else source[i])
    outlist += [f"body.{name}" for name in system.point_output_names]
    return control.interconnect(blocks, connections=connections, inplist=inplist,
                                outlist=outlist, inputs=list(system.input_names),
                                outputs=list(system.output_names), name=system.name)


def state_space(system) -> control.StateSpace:
    """The MIMO state space of a system, built with `control.interconnect` (computed once).

    Inputs ``T``, ``Fx``..``Mz``, ``xa_<mount>``; outputs ``x``..``rz``,
    ``F_<mount>_<axis>`` and the named points (see ``docs/conventions.md``).
    States are named ``body_<dof>``, ``body_v<dof>`` and ``<mount>_<axis>_xi<k>``.

    Parameters
    ----------
    system : MountingSystem
        With transfer-function elements only.

    Returns
    -------
    control.StateSpace
        Minimal: its ``poles()`` are the system eigenvalues.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> ss = pam.state_space(pam.example("park-singh-active"))
    >>> ss.nstates, ss.input_labels[-1], ss.output_labels[:2]
    (14, 'xa_m1', ['x', 'y'])
    """
    require_system(system)
    return system.cached("state_space", _build)
