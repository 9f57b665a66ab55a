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

from ..errors import ModelError
from ..model.assembly import BASE_PORTS
from ..model.body import AXES
from ..model.body import DOF_NAMES
from ..model.system import require_system
from ..validation import flag

__all__ = ["state_space", "base_ports"]


def _build(system, base_motion: bool = False) -> control.StateSpace:
    system.require_transfer_functions("state_space()")
    assembly = system.assembly()
    slots = assembly.slots
    d = assembly.dof
    mass = assembly.mass[0] + assembly.added_mass()[0]
    inverse_mass = np.linalg.inv(mass)
    structural_stiffness, structural_damping = (m[0] for m in assembly.structural())
    labels = [slot.label for slot in slots]
    G = assembly.kinematics[0]
    massive = [i for i, slot in enumerate(slots) if slot.polynomial[0, 2] != 0.0]
    base = assembly.base_inputs if base_motion else ()
    W = assembly.base_weights(base)[0]                                 # (slots, base inputs)
    nb = len(base)
    ports = base_ports(system) if base_motion else ()
    base_names = [name.replace("xb_", f"{port}_", 1) for port in ports for name in base]
    # the s^2 part of the compression -p2 G q'' + p2 w x_b'': its q'' term is body mass, its
    # base-acceleration term a force on the body
    p2 = np.array([slot.polynomial[0, 2] for slot in slots])
    force_map = np.column_stack([assembly.load_matrix, G.T, np.zeros((d, 2 * nb))]
                                + ([G.T @ (p2[:, None] * W)] if "ab" in ports else []))
    n_in = force_map.shape[1]
    base_columns = {port: slice(n_in - nb * (len(ports) - k), n_in - nb * (len(ports) - k - 1))
                    for k, port in enumerate(ports)}

    # q'' = M^-1 (force inputs - K_s q - C_s q'), K_s and C_s structural (a receiver's modes)
    structure = -inverse_mass @ np.hstack([structural_stiffness, structural_damping])
    A = np.block([[np.zeros((d, d)), np.eye(d)], [structure]])
    B = np.vstack([np.zeros((d, n_in)), inverse_mass @ force_map])
    C_rows = [np.eye(6, 2 * d), np.hstack([-G, np.zeros_like(G)]),
              np.hstack([np.zeros_like(G), -G])]
    # compression c = -G q + w x_b and its rate -G q' + w x_b'
    compression = np.zeros((2 * len(slots), n_in))
    if base_motion:
        compression[:len(slots), base_columns["xb"]] = W
        compression[len(slots):, base_columns["vb"]] = W
    D_rows = [np.zeros((6, n_in)), compression]
    outputs = list(DOF_NAMES) + [f"c_{l}" for l in labels] + [f"cdot_{l}" for l in labels]
    P = assembly.point_matrix
    C_rows.append(np.hstack([P, np.zeros_like(P)]))
    D_rows.append(np.zeros((len(P), n_in)))
    outputs += list(system.displacement_output_names)
    for i in massive:  # p2 * d2c/dt2 = -p2 G q'' + p2 w x_b'' = -p2 G M^-1 (force inputs) + ...
        C_rows.append(-slots[i].polynomial[0, 2] * (G[i] @ structure)[None])
        row = -slots[i].polynomial[0, 2] * (G[i] @ inverse_mass @ force_map)[None]
        if "ab" in ports:
            row[0, base_columns["ab"]] += p2[i] * W[i]
        D_rows.append(row)
        outputs.append(f"a_{labels[i]}")
    body = control.ss(A, B, np.vstack(C_rows), np.vstack(D_rows), name="body",
                      inputs=list(assembly.load_names) + [f"f_{l}" for l in labels]
                      + base_names,
                      outputs=outputs, states=list(assembly.coordinates)
                      + [f"v{c}" for c in assembly.coordinates])

    blocks = [body]
    connections = []
    inplist = [f"body.{u}" for u in assembly.load_names]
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
    inplist += [f"body.{name}" for name in base_names]
    for i, slot in enumerate(slots):
        outlist.append([source[i], f"body.a_{slot.label}"] if i in massive else source[i])
    outlist += [f"body.{name}" for name in system.displacement_output_names]
    return control.interconnect(blocks, connections=connections, inplist=inplist,
                                outlist=outlist, inputs=list(system.input_names) + base_names,
                                outputs=list(system.output_names), name=system.name)


def base_ports(system) -> tuple:
    """The base-motion ports of ``state_space(system, base_motion=True)``: ``("xb", "vb"[, "ab"])``.

    A displacement ``xb`` (m) and a velocity ``vb`` (m/s) port per mount and
    global axis, and an acceleration port ``ab`` (m/s^2) when an element has
    a mass-like ``s^2`` term: an element's rate terms pass the base rates
    straight into its force, so with displacement inputs alone the force
    outputs would be improper.  Feed consistent signals (``vb = d xb/dt``);
    the frequency-domain functions do it themselves.

    Parameters
    ----------
    system : MountingSystem

    Returns
    -------
    tuple of str
        ``("xb", "vb")``, with ``"ab"`` where an element has mass.

    See Also
    --------
    state_space : with ``base_motion=True``

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.core.base_ports(pam.example("park-singh-active"))
    ('xb', 'vb')
    """
    require_system(system)
    system.require_transfer_functions("base_ports()")
    massive = any(slot.polynomial[0, 2] != 0.0 for slot in system.assembly().slots)
    return BASE_PORTS if massive else BASE_PORTS[:2]


def state_space(system, base_motion: bool = False) -> control.StateSpace:
    """The MIMO state space of a system, built with `control.interconnect` (computed once).

    Inputs ``T``, ``Fx``..``Mz``, ``xa_<mount>``; outputs ``x``..``rz``,
    ``F_<mount>_<axis>`` and the named points (see ``docs/conventions.md``).
    States are named ``body_<dof>``, ``body_v<dof>`` and ``<mount>_<axis>_xi<k>``.

    Parameters
    ----------
    system : MountingSystem
        With transfer-function elements only.
    base_motion : bool
        Add the base-motion ports after the inputs above: ``xb_<mount>_<axis>``
        (m), ``vb_<mount>_<axis>`` (m/s) and, if an element has an ``s^2``
        term, ``ab_<mount>_<axis>`` (m/s^2), in `base_ports` order (see
        ``docs/ports.md``).  The states and poles are the same.

    Returns
    -------
    control.StateSpace
        Minimal: its ``poles()`` are the system eigenvalues.  Each call hands out a copy
        of the one the system keeps (read-only arrays): setting its ``dt`` or names
        changes no later result of the system.

    See Also
    --------
    frf : the frequency response from the same model
    complex_modes : the eigenvalues its poles equal
    secondary_path : the path from the actuators to error sensors

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> ss = pam.state_space(pam.example("park-singh-active"))
    >>> ss.nstates, ss.input_labels[-1], ss.output_labels[:2]
    (14, 'xa_m1', ['x', 'y'])
    >>> pam.state_space(pam.example("park-singh-active"), base_motion=True).input_labels[-1]
    'vb_m4_z'
    """
    require_system(system)
    moved = flag("base_motion", base_motion)
    if system.receiver is not None and not system.receiver.in_coordinates:
        kept = system.cached(f"state_space_lti_{moved}", lambda s: _on_receiver(s, moved))
    elif moved:
        kept = system.cached("state_space_base_motion", lambda s: _build(s, base_motion=True))
    else:
        kept = system.cached("state_space", _build)
    return _handed_out(kept)


def _handed_out(kept: control.StateSpace) -> control.StateSpace:
    """A copy of the kept state space for one caller (0.05 ms): its attributes (``dt``,
    names) are the caller's to set, its arrays read-only, the kept one never handed out."""
    copy = control.StateSpace(kept)
    for array in (copy.A, copy.B, copy.C, copy.D):
        array.setflags(write=False)
    return copy


def _on_receiver(system, base_motion: bool) -> control.StateSpace:
    """The powertrain on held bases and an `LTIReceiver`, joined by `control.interconnect`.

    The receiver's displacements and velocities drive the base ports of the
    attached mounts; the mount forces, summed into global forces
    ``-sum_j e_j F_T,j`` per attachment by a static block, drive the receiver.
    """
    receiver = system.receiver
    if receiver.kind != "lti":
        system.require_coordinates("state_space()")
    system.require_transfer_functions("state_space()")
    held = system.held()
    if "ab" in base_ports(held):
        raise ModelError(f"state_space(): an element of {system.name!r} has an s^2 (mass) term, "
                         f"which on LTIReceiver {receiver.name!r} would need the receiver's "
                         "acceleration as an input (an algebraic loop); use "
                         "frf(..., method='direct')")
    plant = state_space(held, base_motion=True)
    plant = control.ss(plant.A, plant.B, plant.C, plant.D, inputs=plant.input_labels,
                       outputs=plant.output_labels, states=plant.state_labels, name="powertrain")
    moving = receiver.velocity_system()
    moving = control.ss(moving.A, moving.B, moving.C, moving.D, inputs=moving.input_labels,
                        outputs=moving.output_labels, states=moving.state_labels,
                        name="receiver")
    base = [f"xb_{m}_{a}" for m in system.attached_mounts for a in AXES]
    E = held.assembly().base_weights(base)[0]                          # (slots, 3 attachments)
    forces = list(held.force_output_names)
    transfer = control.ss(np.zeros((0, 0)), np.zeros((0, len(forces))),
                          np.zeros((len(base), 0)), -E.T, inputs=forces,
                          outputs=[f"Fb_{name[3:]}" for name in base], name="transfer")
    connections = [[f"transfer.{f}", f"powertrain.{f}"] for f in forces]
    connections += [[f"receiver.Fb_{name[3:]}", f"transfer.Fb_{name[3:]}"] for name in base]
    for name in base:   # the base of an attached mount moves with the receiver
        connections += [[f"powertrain.{name}", f"receiver.b_{name[3:]}"],
                        [f"powertrain.v{name[1:]}", f"receiver.vb_{name[3:]}"]]
    inputs = list(system.input_names)
    inplist = [f"receiver.{u}" if u.startswith("Fb_") else f"powertrain.{u}" for u in inputs]
    if base_motion:
        grounded = [name.replace("xb_", f"{port}_", 1) for port in base_ports(held)
                    for name in system.base_input_names]
        inputs += grounded
        inplist += [f"powertrain.{u}" for u in grounded]
    outlist = [f"powertrain.{o}" for o in held.output_names]
    outlist += [f"receiver.{o}" for o in system.receiver_output_names]
    return control.interconnect([plant, moving, transfer], connections=connections,
                                inplist=inplist, outlist=outlist, inputs=inputs,
                                outputs=list(system.output_names), name=system.name,
                                check_unused=False)
