"""Closing feedback loops on the powertrain by signal name, and what they do at the port.

Convention: the controller's outputs are **added** to the plant inputs they
drive, ``u = r + C y``, so the controller carries its own sign (velocity or
force feedback that damps is ``C = -g``).  The loop transfer at the port is
``L = -C P`` (``P`` from the driven inputs to the measured outputs), so that a
negative-feedback design ``C = -K`` has the textbook ``L = K P``; the
sensitivity is ``S = (I + L)^-1`` and the complementary sensitivity
``T = L (I + L)^-1``.

python-control's ``feedback`` drops signal names and ``interconnect`` refuses
an algebraic loop (a controller with feedthrough on a plant path with
feedthrough, e.g. a static gain on a mount force); `close_loop` keeps every
name and closes such a loop by solving it exactly.
"""

from __future__ import annotations

import control
import numpy as np

from ..elements.actuators import InertialActuator, VoiceCoilActuator
from ..errors import ModelError, ModelTypeError
from ..model.body import DOF_NAMES
from ..validation import frequency_grid, label, name_selection
from ..core.signals import ROUNDOFF

__all__ = ["close_loop", "loop_transfer", "sensitivity", "port_margins", "with_actuators",
           "with_sensors"]


def _as_lti(controller, measure, drive, dt=0):
    """The controller as a StateSpace of the plant's sample time ``dt`` (0: continuous)."""
    if isinstance(controller, (int, float, np.integer, np.floating)) and \
            not isinstance(controller, bool):
        controller = control.ss([], [], [], np.full((len(drive), len(measure)),
                                                    float(controller)), dt)
    if not isinstance(controller, (control.StateSpace, control.TransferFunction)):
        raise ModelTypeError(f"controller = {controller!r}: must be a control.StateSpace, "
                             "control.TransferFunction or a number (a static gain)")
    if isinstance(controller, control.TransferFunction) and not all(
            np.all(np.isfinite(np.asarray(c, dtype=float)))
            for rows in (controller.num, controller.den) for row in rows for c in row):
        # (python-control's conversion of such a transfer function never returns)
        raise ModelError("controller: its coefficients hold NaN or inf; give a finite "
                         "controller")
    ss = control.ss(controller)
    matrices = [np.asarray(M, dtype=float) for M in (ss.A, ss.B, ss.C, ss.D)]
    if not all(np.all(np.isfinite(M)) for M in matrices):
        raise ModelError("controller: its matrices hold NaN or inf; give a finite controller")
    if not (ss.dt == dt or ss.dt is None or (ss.dt is True and dt)):
        plant_kind = "continuous-time" if not dt else f"discrete-time with dt = {dt!r} s"
        raise ModelError(f"controller: dt = {ss.dt!r}, but the plant is {plant_kind}; give "
                         "the controller the plant's sample time (discretise the plant with "
                         "secondary_path(..., dt=) for a discrete design)")
    if (ss.ninputs, ss.noutputs) != (len(measure), len(drive)):
        raise ModelError(f"controller: has {ss.ninputs} inputs and {ss.noutputs} outputs; "
                         f"measure = {list(measure)} and drive = {list(drive)} need "
                         f"{len(measure)} and {len(drive)}")
    return ss


def _dt(plant) -> float:
    """The plant's sample time: 0 for continuous time (also python-control's ``None``)."""
    return 0 if plant.dt in (0, None) else plant.dt


def _names(plant, measure, drive):
    if not isinstance(plant, control.StateSpace):
        raise ModelTypeError(f"plant = {plant!r}: must be a named control.StateSpace (e.g. "
                             "pam.state_space(system))")
    measure = name_selection("measure", measure, tuple(plant.output_labels),
                             what="outputs of the plant")
    drive = name_selection("drive", drive, tuple(plant.input_labels),
                           what="inputs of the plant")
    return list(measure), list(drive)


def close_loop(plant, controller, measure, drive, name: str | None = None) -> control.StateSpace:
    """The plant with ``controller`` from the outputs ``measure`` to the inputs ``drive``.

    Parameters
    ----------
    plant : control.StateSpace
        A named plant, e.g. ``pam.state_space(system)``.
    controller : control.StateSpace, control.TransferFunction or float
        ``len(measure)`` inputs, ``len(drive)`` outputs, continuous time; a
        number is a static gain on every pair.  Its outputs are added to the
        driven inputs (the module docstring gives the sign convention).
    measure : str or sequence of str
        Plant outputs fed to the controller (e.g. ``["F_m1_z"]``).
    drive : str or sequence of str
        Plant inputs the controller drives (e.g. ``["xa_m1"]``).
    name : str, optional
        The closed loop's name (default ``"<plant>-closed"``).

    Returns
    -------
    control.StateSpace
        Inputs: every plant input, by its name (a driven input is now the
        reference added to the controller's command); outputs: every plant
        output, then the commands ``cmd_<drive>``; states: the plant's, then the
        controller's ``ctrl_<k>``.

    See Also
    --------
    loop_transfer : the loop broken at the port
    port_margins : its gain and phase margins
    with_actuators : the plant through actuator models

    Examples
    --------
    >>> import control
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> loop = pam.close_loop(plant, control.tf([-2e-7], [1 / 300.0, 1]), "F_m1_z", "xa_m1")
    >>> loop.input_labels == plant.input_labels, loop.output_labels[-1]
    (True, 'cmd_xa_m1')
    """
    measure, drive = _names(plant, measure, drive)
    C = _as_lti(controller, measure, drive, _dt(plant))
    rows = [plant.output_labels.index(m) for m in measure]
    cols = [plant.input_labels.index(d) for d in drive]
    A, B, Cp, D = (np.asarray(M, dtype=float) for M in (plant.A, plant.B, plant.C, plant.D))
    Ac, Bc, Cc, Dc = (np.asarray(M, dtype=float).reshape(shape) for M, shape in (
        (C.A, (C.nstates, C.nstates)), (C.B, (C.nstates, C.ninputs)),
        (C.C, (C.noutputs, C.nstates)), (C.D, (C.noutputs, C.ninputs))))
    Cm, Dmd, Dm = Cp[rows], D[np.ix_(rows, cols)], D[rows]
    # u_d = r_d + Cc xc + Dc y_m,  y_m = Cm x + Dm u  ->  solve the algebraic part once
    loop = np.eye(len(drive)) - Dc @ Dmd
    # relative to the terms that cancel, whatever the size of D
    if np.linalg.svd(loop, compute_uv=False).min() <= 1e-12 * max(
            1.0, np.linalg.norm(Dc @ Dmd, 2)):
        raise ModelError("close_loop: the loop is algebraic and singular (I - Dc D = 0): the "
                         "controller's feedthrough cancels the plant's; the loop is ill-posed")
    # the full input vector u = keep r + replace u_d: the driven channels replaced
    select = _select(cols, B.shape[1])
    replace, keep = select.T, np.eye(B.shape[1]) - select.T @ select
    G = np.linalg.solve(loop, np.hstack([Dc @ Cm, Cc, Dc @ Dm @ keep + select]))
    n = A.shape[0]
    gx, gc, gu = G[:, :n], G[:, n:n + C.nstates], G[:, n + C.nstates:]
    Ux, Uc, Uu = replace @ gx, replace @ gc, keep + replace @ gu     # u = Ux x + Uc xc + Uu r
    ym_x, ym_c, ym_u = Cm + Dm @ Ux, Dm @ Uc, Dm @ Uu
    A_cl = np.block([[A + B @ Ux, B @ Uc], [Bc @ ym_x, Ac + Bc @ ym_c]])
    B_cl = np.vstack([B @ Uu, Bc @ ym_u])
    C_cl = np.vstack([np.hstack([Cp + D @ Ux, D @ Uc]), np.hstack([gx, gc])])
    D_cl = np.vstack([D @ Uu, gu - select])  # the command is u_d minus its reference
    states = list(plant.state_labels) + [f"ctrl_{k}" for k in range(C.nstates)]
    return control.ss(A_cl, B_cl, C_cl, D_cl, inputs=list(plant.input_labels),
                      outputs=list(plant.output_labels) + [f"cmd_{d}" for d in drive],
                      states=states, name=f"{plant.name}-closed" if name is None else
                      label("name", name), dt=_dt(plant))


def _select(cols, width):
    """Rows picking the driven channels out of the full input vector."""
    S = np.zeros((len(cols), width))
    S[range(len(cols)), cols] = 1.0
    return S


def loop_transfer(plant, controller, measure, drive) -> control.StateSpace:
    """``L = -C P`` at the port (broken at the driven inputs), a named system.

    Parameters
    ----------
    plant, controller, measure, drive
        As for `close_loop`.

    Returns
    -------
    control.StateSpace
        ``L`` with inputs ``drive`` and outputs ``L_<drive>``.

    See Also
    --------
    sensitivity : ``S`` and ``T`` at the same port
    port_margins : its margins
    close_loop : the loop closed

    Examples
    --------
    >>> import control
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> L = pam.loop_transfer(plant, control.tf([-2e-7], [1 / 300.0, 1]), "F_m1_z", "xa_m1")
    >>> L.input_labels, L.output_labels
    (['xa_m1'], ['L_xa_m1'])
    """
    measure, drive = _names(plant, measure, drive)
    dt = _dt(plant)
    C = _as_lti(controller, measure, drive, dt)
    P = control.ss(plant.A, plant.B[:, [plant.input_labels.index(d) for d in drive]],
                   plant.C[[plant.output_labels.index(m) for m in measure]],
                   plant.D[np.ix_([plant.output_labels.index(m) for m in measure],
                                  [plant.input_labels.index(d) for d in drive])], dt)
    L = control.series(P, -C)
    return control.ss(L.A, L.B, L.C, L.D, inputs=drive, outputs=[f"L_{d}" for d in drive],
                      name="loop", dt=dt)


def sensitivity(plant, controller, measure, drive, f_hz):
    """``S = (I + L)^-1`` and ``T = L (I + L)^-1`` at the port, as two FrequencyResponseData.

    Parameters
    ----------
    plant, controller, measure, drive
        As for `close_loop`.
    f_hz : array_like
        Frequencies, Hz.

    Returns
    -------
    tuple of control.FrequencyResponseData
        ``(S, T)``, named by the port's signals.

    See Also
    --------
    loop_transfer : ``L`` itself
    close_loop : the loop closed

    Examples
    --------
    >>> import control, numpy as np
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> S, T = pam.sensitivity(plant, control.tf([-2e-7], [1 / 300.0, 1]), "F_m1_z",
    ...                        "xa_m1", [10.0, 20.0])
    >>> bool(np.allclose(S.frdata + T.frdata, 1.0))
    True
    """
    f = frequency_grid(f_hz)
    L = loop_transfer(plant, controller, measure, drive)
    if L.dt:  # a discrete loop is evaluated on the unit circle, up to the Nyquist frequency
        if f.max() > 0.5 / L.dt:
            raise ModelError(f"f_hz: {f.max():g} Hz is above the Nyquist frequency "
                             f"{0.5 / L.dt:g} Hz of the plant's dt = {L.dt:g} s")
        points = np.exp(2j * np.pi * f * L.dt)
    else:
        points = 2j * np.pi * f
    values = np.moveaxis(np.asarray(L(points)).reshape(L.noutputs, L.ninputs, len(f)), 2, 0)
    S = np.linalg.inv(np.eye(L.ninputs) + values)
    T = values @ S
    make = lambda data, label: control.frd(np.moveaxis(data, 0, 2), 2 * np.pi * f,  # noqa: E731
                                           inputs=L.input_labels,
                                           outputs=[f"{label}_{d}" for d in L.input_labels])
    return make(S, "S"), make(T, "T")


def port_margins(plant, controller, measure, drive) -> dict:
    """Gain and phase margins of a single-loop port (``control.stability_margins`` of L).

    Parameters
    ----------
    plant, controller, measure, drive
        As for `close_loop`, one measured output and one driven input.

    Returns
    -------
    dict
        ``gain_margin`` (factor, at ``phase_crossover_hz``), ``phase_margin_deg``
        (at ``gain_crossover_hz``) and ``stability_margin`` (the least distance of
        L to -1); ``inf``/``nan`` where python-control finds none.  A discrete
        loop (a plant with ``dt``) is judged on the unit circle, on 20001
        frequencies up to its Nyquist frequency.

    See Also
    --------
    loop_transfer : the loop the margins are of
    close_loop : the loop closed

    Examples
    --------
    >>> import control
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> sorted(pam.port_margins(plant, control.tf([-2e-7], [1 / 300.0, 1]), "F_m1_z",
    ...                         "xa_m1"))
    ['gain_crossover_hz', 'gain_margin', 'phase_crossover_hz', 'phase_margin_deg', 'stability_margin']
    """
    L = loop_transfer(plant, controller, measure, drive)
    if L.ninputs != 1:
        raise ModelError("port_margins: one measured output and one driven input (SISO)")
    if L.dt:
        # python-control's polynomial route misplaces the crossings of a fast-sampled loop
        # with poles near z = 1; its FRD route on a dense grid up to Nyquist does not
        poles = np.log(np.linalg.eigvals(L.A).astype(complex)) / L.dt if L.nstates else []
        moving = np.abs(poles)[np.abs(poles) > 0]
        low = min(moving.min() / 100 if moving.size else 2 * np.pi * 0.01, 2 * np.pi * 0.01)
        w = np.geomspace(low, np.pi / L.dt, 20001)
        L = control.frd(np.asarray(L(np.exp(1j * w * L.dt))).reshape(1, 1, -1), w)
    gm, pm, sm, wpc, wgc, _ = control.stability_margins(L)
    return {"gain_margin": float(gm), "phase_margin_deg": float(pm),
            "stability_margin": float(sm), "phase_crossover_hz": float(wpc) / (2 * np.pi),
            "gain_crossover_hz": float(wgc) / (2 * np.pi)}


def with_actuators(plant, actuators: dict, name: str | None = None) -> control.StateSpace:
    """The plant driven through actuator models, by signal name (`control.interconnect`).

    A `VoiceCoilActuator` on an active mount replaces the input ``xa_<mount>``
    by its electrical input ``u_<mount>`` (its stroke feeds ``xa_<mount>``) and
    adds the outputs ``xa_<mount>`` (the stroke), ``i_<mount>`` and ``Fa_<mount>``.  An `InertialActuator`
    under any name adds the input ``u_<name>`` and the outputs ``s_<name>``
    (proof-mass stroke) and ``Fa_<name>``; it reads the body's motion and
    velocity and pushes back on ``Fx``..``Mz`` (the external loads stay inputs).

    Parameters
    ----------
    plant : control.StateSpace
        A named plant with the CG motions ``x``..``rz`` and loads ``Fx``..``Mz``,
        e.g. ``pam.state_space(system)``.
    actuators : dict
        ``{mount or name: VoiceCoilActuator or InertialActuator}``.
    name : str, optional

    Returns
    -------
    control.StateSpace
        The plant with the actuator models' inputs in place of ``xa_<mount>``, named.

    See Also
    --------
    VoiceCoilActuator : a model of the actuator's dynamics
    close_loop : close a loop on the result
    with_sensors : add sensor outputs

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> driven = pam.with_actuators(plant, {"m1": pam.VoiceCoilActuator(0.2, 2e5, 20.0, 50.0)})
    >>> driven.input_labels[-1], driven.output_labels[-2:]
    ('u_m1', ['i_m1', 'Fa_m1'])
    """
    if not isinstance(plant, control.StateSpace):
        raise ModelTypeError(f"plant = {plant!r}: must be a named control.StateSpace")
    if not isinstance(actuators, dict) or not actuators:
        raise ModelTypeError(f"actuators = {actuators!r}: must be a dict mount -> actuator")
    dofs, loads = list(DOF_NAMES), ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    coils = {m: a for m, a in actuators.items() if isinstance(a, VoiceCoilActuator)}
    shakers = {m: a for m, a in actuators.items() if isinstance(a, InertialActuator)}
    for mount, actuator in actuators.items():
        if mount not in coils and mount not in shakers:
            raise ModelTypeError(f"actuators[{mount!r}] = {actuator!r}: must be an actuator "
                                 "model (VoiceCoilActuator or InertialActuator)")
        if mount in coils and f"xa_{mount}" not in plant.input_labels:
            raise ModelError(f"actuators[{mount!r}]: the plant has no input xa_{mount}; its "
                             f"inputs are {list(plant.input_labels)}")
    blocks, inner = [], list(plant.input_labels)
    A, B, C, D = (np.asarray(M, dtype=float) for M in (plant.A, plant.B, plant.C, plant.D))
    outputs_p = list(plant.output_labels)
    if shakers:
        missing = [n for n in dofs if n not in outputs_p] + [n for n in loads if n not in inner]
        if missing:
            raise ModelError(f"an inertial actuator needs the plant signals {missing}")
        rows = [outputs_p.index(d) for d in dofs]  # the velocities: d/dt (C x) = C A x + C B u
        C, D = np.vstack([C, C[rows] @ A]), np.vstack([D, C[rows] @ B])
        outputs_p += [f"v_{d}" for d in dofs]
        inner = [f"{n}__plant" if n in loads else n for n in inner]
        for load in loads:
            blocks.append(control.summing_junction(
                inputs=[load] + [f"Fi_{m}_{load}" for m in shakers], output=f"{load}__plant",
                name=f"sum_{load}"))
    blocks.insert(0, control.ss(A, B, C, D, inputs=inner, outputs=outputs_p, name="plant"))
    blocks += [a.system(m) for m, a in {**coils, **shakers}.items()]
    inputs = [f"u_{n[3:]}" if n.startswith("xa_") and n[3:] in coils else n
              for n in plant.input_labels] + [f"u_{m}" for m in shakers]
    outputs = list(plant.output_labels) + [f"{kind}_{m}" for m in coils
                                           for kind in ("xa", "i", "Fa")] \
        + [f"{kind}_{m}" for m in shakers for kind in ("s", "Fa")]
    driven = control.interconnect(blocks, inplist=inputs, outlist=outputs, inputs=inputs,
                                  outputs=outputs)
    return control.ss(driven.A, driven.B, driven.C, driven.D, inputs=inputs, outputs=outputs,
                      name=f"{plant.name}-with-actuators" if name is None else label("name", name))


def with_sensors(plant, velocities=(), accelerations=(), name: str | None = None
                 ) -> control.StateSpace:
    """The plant with velocity (``v_<output>``) and accelerometer (``a_<output>``) outputs.

    ``d/dt (C x + D u) = C A x + C B u`` when ``D`` is 0, and again for the
    acceleration, which also needs ``C B = 0`` (a displacement output: every
    motion, mount deflection and point of the plant is one).  Mount forces
    (``F_<mount>_<axis>``) are the force sensors.

    Parameters
    ----------
    plant : control.StateSpace
    velocities, accelerations : sequence of str
        Outputs to differentiate once or twice (``"z"``, ``"x_sensor"``, ...).
    name : str, optional

    Returns
    -------
    control.StateSpace
        The plant with ``v_<output>`` and ``a_<output>`` added to its outputs.

    See Also
    --------
    with_actuators : actuator dynamics at the inputs
    close_loop : feed the sensors back

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> plant = pam.state_space(pam.example("park-singh-active"))
    >>> pam.with_sensors(plant, velocities=["z"], accelerations=["rx"]).output_labels[-2:]
    ['v_z', 'a_rx']
    """
    if not isinstance(plant, control.StateSpace):
        raise ModelTypeError(f"plant = {plant!r}: must be a named control.StateSpace")
    A, B, C, D = (np.asarray(M, dtype=float) for M in (plant.A, plant.B, plant.C, plant.D))
    rows, names = [C], list(plant.output_labels)
    feed = [D]
    for kind, outputs, order in (("v", velocities, 1), ("a", accelerations, 2)):
        for output in ([outputs] if isinstance(outputs, str) else list(outputs)):
            if output not in plant.output_labels:
                raise ModelError(f"{kind}_{output}: {output!r} is not an output of the plant")
            c = C[plant.output_labels.index(output)]
            d = D[plant.output_labels.index(output)]
            rate_feed = np.abs(c @ B).max(initial=0.0)  # the velocity's feedthrough
            if np.abs(d).max(initial=0.0) > 0 or (order == 2 and rate_feed > ROUNDOFF * max(
                    np.abs(c @ A @ B).max(initial=0.0), 1e-300)):
                raise ModelError(f"{kind}_{output}: {output!r} feeds through from an input; "
                                 "its derivative would need the input's derivative")
            rows.append((c @ np.linalg.matrix_power(A, order))[None])
            feed.append((c @ (A @ B if order == 2 else B))[None])
            names.append(f"{kind}_{output}")
    return control.ss(A, B, np.vstack(rows), np.vstack(feed), inputs=list(plant.input_labels),
                      outputs=names, states=list(plant.state_labels),
                      name=plant.name if name is None else label("name", name))
