"""Adaptive feedforward: a multi-order, multi-actuator, multi-error filtered-x LMS in time.

The references are the engine orders, locked to the crank angle of an rpm
profile: ``cos(k theta + phi_k)`` and ``sin(k theta + phi_k)`` for each torque
order ``k``.  Actuator ``a`` is driven by ``u_a = sum_k w_c cos(psi_k) +
w_s sin(psi_k)`` (a phasor ``U = w_c - j w_s`` against the torque order), and
each weight follows ``w <- (1 - leak) w - mu_k e r``, with the reference
filtered by the secondary-path model at the order's frequency
(``r_c = Re(S e^{j psi})``, ``r_s = Im(S e^{j psi})``; "phase-shift" FxLMS).

The plant is the first-order-hold discretisation of `state_space` (inputs
linearly interpolated between samples, as `simulate` does), started from the
periodic steady state of the torque alone.  The step is normalised: order
``k`` adapts with ``mu_k = step / lambda_max(R_k)``, ``R_k`` the filtered-
reference correlation, so the averaged iteration is stable for
``0 < step < 2``; at constant speed and with an exact path the
weights converge to the least-squares optimum of `design_actuator` (where a
residual remains they ripple about it at twice the order frequency:
`FxlmsResult.final_commands` is their mean, ``weight_ripple`` the swing).  The
exact spectral radius at the mean speed is the verdict before the run (a
warning if it is unstable or too short to converge); a run whose errors blow
up against the uncontrolled error amplitude stops and says so (``diverged``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import control
import numpy as np
from tqdm import tqdm

from ..elements.actuators import VoiceCoilActuator
from ..errors import ModelError, ModelTypeError
from ..formulations.statespace import state_space
from ..model.system import require_system
from ..results import Result
from ..validation import real_number
from .engine import _check_sampling, crank_angle, profile, time_grid
from .feedback import with_actuators
from ..core.signals import phase_in_degrees
from ._plausibility import command_judgements, warn
from .secondary import path_channels
from .timedomain import TimeResponse, track_orders

__all__ = ["fxlms", "FxlmsResult", "step_bound"]

#: The normalised step below which the averaged FxLMS iteration is stable.
_STEP_BOUND = 2.0
#: An error or weight this many times its scale means divergence: the run stops.
_BLOW_UP = 1e6
#: Runs of at least this many samples show a progress bar (tqdm, on standard error).
_PROGRESS = 200_000


@dataclass(frozen=True)
class FxlmsResult(Result):
    """A filtered-x LMS run: the signals, the weights and their convergence.

    Attributes
    ----------
    t : ndarray
        Times, s.
    errors : ndarray, shape (errors, t)
        The error signals (the targets), their SI units.
    commands : ndarray, shape (actuators, t)
        Actuator displacements, m.
    orders : tuple of float
    actuators, targets : tuple of str
    weights : ndarray, complex, shape (t, orders, actuators)
        The phasor ``U = w_c - j w_s`` of every order and actuator over time (m).
    step : float
        The normalised step used.
    step_bound : float
        The exact stability bound of the step at the mean speed (`step_bound`).
    step_sizes : ndarray
        The absolute step of each order, ``step / lambda_max(R_k)``.
    diverged : bool
        Whether the run blew up (it stopped there; ``message`` says when).
    saturated : ndarray of bool, shape (actuators, t)
        Where the stroke (or an actuator model's current) limit clipped the command.
    message : str
    monitors : dict
        With actuator models: ``xa_<mount>``, ``i_<mount>``, ``Fa_<mount>`` over time.
    limits : dict
        Their peaks against the models' limits: ``{signal: {peak, limit, exceeded}}``.
    command_units : tuple of str
        The unit of each actuator's command: ``"m"`` (ideal stroke), ``"A"`` or ``"V"``.
    spectral_radius : float
        Of the exact constant-speed iteration at the mean speed and the step used
        (below 1: the loop converges; the message says so before the run does).
    final_rpm : float
        The engine speed at the last sample, rev/min.
    time_constant : float
        The time constant of the weakest direction of the averaged weights
        (``dt lambda_max / (step lambda_min)``: the eigenvalue spread), s; inf
        if unstable.  The weights settle to 1 % in about 4.6 of them; a shorter
        run warns.

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.arange(0.0, 0.5, 2e-4)
    >>> run = pam.fxlms(pam.example("park-singh-active"), t, 1500.0, {2.0: (100.0, 0.0)})
    >>> run.weights.shape, run.diverged
    ((2500, 1, 1), False)
    """

    t: np.ndarray
    errors: np.ndarray
    commands: np.ndarray
    orders: tuple
    actuators: tuple
    targets: tuple
    weights: np.ndarray
    step: float
    step_bound: float
    step_sizes: np.ndarray
    diverged: bool
    saturated: np.ndarray
    message: str
    monitors: dict
    limits: dict
    command_units: tuple = ()
    spectral_radius: float = float("nan")
    time_constant: float = float("inf")
    final_rpm: float = float("nan")
    rpm: np.ndarray | None = None

    def order_reductions(self, revolutions: float = 8.0) -> dict:
        """How much each error's orders fell from the first to the last window, dB.

        Each error signal is demodulated at every order (`track_orders`, windows of
        ``revolutions`` crank turns); the reduction is ``20 log10(|Y_first| / |Y_last|)``.

        Parameters
        ----------
        revolutions : float
            The window of `track_orders`, crank revolutions.

        Returns
        -------
        dict
            ``{target: {order: dB}}``; ``None`` for an order with no error to reduce (a zero
            torque: 0 / 0 is no number); empty when the run diverged or holds fewer than two
            windows at its lowest speed.

        See Also
        --------
        track_orders : the demodulation itself.

        Examples
        --------
        >>> import numpy as np
        >>> import pt_active_mount as pam
        >>> t = np.arange(0.0, 2.0, 2e-4)
        >>> run = pam.fxlms(pam.example("park-singh-active"), t, 1500.0, {2.0: (100.0, 0.0)})
        >>> reduction = run.order_reductions()["rx"][2.0]
        >>> bool(reduction > 5.0)          # dB over the 2 s (the loop is still converging)
        True
        """
        if self.diverged or self.rpm is None or len(self.t) < 2 or \
                self.t[-1] - self.t[0] <= 2 * revolutions * 60.0 / float(np.min(self.rpm)):
            return {}
        reductions = {}
        for name, error in zip(self.targets, self.errors):
            track = track_orders(self.t, error, self.rpm, self.orders, revolutions, name=name)
            first, last = np.abs(track.phasors[:, 0]), np.abs(track.phasors[:, -1])
            reductions[name] = {order: None if first[k] == 0.0 or last[k] == 0.0 else
                                float(20 * np.log10(first[k] / last[k]))
                                for k, order in enumerate(self.orders)}
        return reductions

    @property
    def response(self) -> TimeResponse:
        """The run as a python-control `TimeResponseData` (errors, commands, monitors)."""
        names = list(self.targets) + [f"cmd_{a}" for a in self.actuators] + list(self.monitors)
        values = np.vstack([self.errors, self.commands,
                            *[v[None] for v in self.monitors.values()]])
        return TimeResponse(self.t, values, issiso=False, output_labels=names,
                            title="filtered-x LMS")

    def _final_window(self) -> slice:
        """The last whole crank revolutions within the last tenth of the run (at least one):
        the weights ripple at sums and differences of the order frequencies, which whole
        revolutions hold whole periods of (orders in steps of 0.5)."""
        if not np.isfinite(self.final_rpm) or len(self.t) < 2:
            return slice(-1, None)
        dt = (self.t[-1] - self.t[0]) / (len(self.t) - 1)
        revolution = 2 * 60.0 / self.final_rpm / dt      # two revolutions: half orders too
        count = max(int(0.1 * len(self.t) // revolution), 1) * revolution
        return slice(-min(int(round(count)), len(self.t)), None)

    def final_commands(self) -> np.ndarray:
        """The converged weights as commands: shape (orders, actuators), ``X_A e^{j phi}``.

        The mean over the last whole revolutions (`weight_ripple` says how far the
        weights swing about it): the real-valued update makes them ripple at twice the
        order frequency by an amount proportional to the step where a residual error
        remains; their mean is the least-squares optimum.
        """
        return self.weights[self._final_window()].mean(axis=0)

    @property
    def weight_ripple(self) -> float:
        """The largest swing of the weights about `final_commands` over that window,
        relative to the largest final command (0 for one sample)."""
        window = self.weights[self._final_window()]
        scale = max(float(np.abs(window.mean(axis=0)).max()), 1e-300)
        return float(np.abs(window - window.mean(axis=0)).max() / scale)

    def table(self) -> str:
        """Per order and actuator: final amplitude and phase; per error: RMS first vs last 10 %."""
        lines = [f"filtered-x LMS, step {self.step:.4g} (stable below {self.step_bound:.4g}), "
                 + ("DIVERGED: " + self.message if self.diverged else self.message),
                 f"{'order':>6} {'actuator':>9} {'amplitude':>12} {'unit':<4} {'phase [deg]':>12}"]
        units = self.command_units or ("m",) * len(self.actuators)
        final = self.final_commands()
        for i, order in enumerate(self.orders):
            for j, mount in enumerate(self.actuators):
                U = final[i, j]
                scale, unit = (1e3, "mm") if units[j] == "m" else (1.0, units[j])
                lines.append(f"{order:6g} {mount:>9} {scale * abs(U):12.4f} {unit:<4} "
                             f"{float(phase_in_degrees(U)):12.1f}")
        lines.append(f"(mean over the last revolutions; the weights swing about it by "
                     f"{100 * self.weight_ripple:.2g} %)")
        for name, value in self.limits.items():
            lines.append(f"{name}: peak {value['peak']:.4g}"
                         + (f" (limit {value['limit']:.4g}"
                            f"{', EXCEEDED' if value['exceeded'] else ''})"
                            if value["limit"] is not None else ""))
        n = max(len(self.t) // 10, 1)
        for name, e in zip(self.targets, self.errors):
            first, last = np.sqrt(np.mean(e[:n] ** 2)), np.sqrt(np.mean(e[-n:] ** 2))
            change = f"{20 * np.log10(first / last):.1f} dB" if last > 0 and first > 0 else \
                "no error to reduce" if first == 0 else "cancelled to 0"
            lines.append(f"error {name}: RMS {first:.4e} -> {last:.4e} ({change})")
        return "\n".join(lines)

    def plot(self, **options):
        """Error spectra before and after, and the convergence of each order: `plot_fxlms`.

        The signals over time are ``self.response.plot()``.
        """
        from ..presentation.actuator_plots import plot_fxlms
        return plot_fxlms(self, **options)


def _path_response(system, f_hz, actuators, targets, dt, model, gain, phase, models=None):
    """S(e^{j w dt}) of the discrete (FOH) path from the commands to the targets, per frequency."""
    if isinstance(model, control.StateSpace):       # an identified path (identify_path)
        full, names = model, _plant(system, models)[1]
        missing = [names[a] for a in actuators if names[a] not in full.input_labels] + \
            [e for e in targets if e not in full.output_labels]
        if missing:
            raise ModelError(f"model: the state-space model has no signals {missing} (it has "
                             f"inputs {list(full.input_labels)}, outputs "
                             f"{list(full.output_labels)}); name them as the plant's")
        if not full.isctime():
            raise ModelError("model: must be a continuous-time state space (identify_path "
                             "returns one); the loop discretises it with its own dt")
    else:
        source = system if model is None else require_system(model, "model")
        full, names = _plant(source, models)
    cols = [full.input_labels.index(names[a]) for a in actuators]
    rows = [full.output_labels.index(e) for e in targets]
    path = control.c2d(control.ss(full.A, full.B[:, cols], full.C[rows],
                                  full.D[np.ix_(rows, cols)]), dt, method="foh")
    z = np.exp(2j * np.pi * np.asarray(f_hz) * dt)
    S = np.asarray(path(z)).reshape(len(rows), len(cols), len(z))
    return np.moveaxis(S, 2, 0) * gain * np.exp(1j * np.radians(phase))  # (f, errors, actuators)


def _iteration_matrix(Ad, Bu, Cd, Du, S, z, lam, step):
    """The LTI map of plant and modulated weights ``v = W e^{j psi}`` at constant speed.

    ``v_oa <- z_o (v_oa - mu_o sum_e e_e conj(S_oea))``, ``u_a = sum_o Re v_oa``,
    ``e = C x + D u``, ``x <- A x + B u``: the whole adaptive loop is linear and
    time-invariant in these states, so its spectral radius decides stability exactly.
    """
    n_o, n_e, n_a = S.shape
    m = n_o * n_a
    Mu = np.zeros((n_a, 2 * m))  # u = Mu [Re v; Im v]
    for o in range(n_o):
        for a in range(n_a):
            Mu[a, o * n_a + a] = 1.0
    K = np.zeros((m, n_e), dtype=complex)  # v gradient per error
    for o in range(n_o):
        K[o * n_a:(o + 1) * n_a] = (step / lam[o]) * S[o].conj().T
    Z = np.repeat(z, n_a)
    # v+ = Z (v - K e), e = Cd x + Du Mu vr  (vr = [Re v; Im v])
    ZK = Z[:, None] * K
    E_x, E_v = Cd, Du @ Mu
    V_x = -ZK @ E_x                                       # complex (m, n)
    V_v = np.hstack([np.diag(Z), 1j * np.diag(Z)]) - ZK @ E_v
    top = np.hstack([Ad, Bu @ Mu])
    return np.vstack([top, np.hstack([V_x.real, V_v.real]), np.hstack([V_x.imag, V_v.imag])])


def step_bound(system, rpm: float, orders, targets=None, actuators=None, dt: float = 2e-4,
               model=None, path_gain: float = 1.0, path_phase_deg: float = 0.0,
               actuator_models=None) -> float:
    """The largest normalised step for which `fxlms` is stable at a constant speed, exactly.

    At constant speed the plant and the modulated weights form a linear
    time-invariant iteration (`fxlms` module docstring); the bound is where its
    spectral radius reaches 1 (found by bisection).  It is far below the
    averaging bound 2 when the secondary path has slow,
    lightly damped dynamics, as a mount on a powertrain does.

    Parameters
    ----------
    system : MountingSystem
    rpm : float
        Engine speed, rev/min.
    orders : sequence of float
        The reference orders.
    targets, actuators, model, path_gain, path_phase_deg, actuator_models
        As for `fxlms`.
    dt : float
        The sample time, s.

    Returns
    -------
    float
        The normalised step ``mu`` at the stability limit (the loop is stable below it).

    See Also
    --------
    fxlms : the controller it bounds
    secondary_path_table : a path with a model error

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> bound = pam.step_bound(pam.example("park-singh-active"), 1500.0, [2.0])
    >>> 0.0 < bound < _STEP_BOUND
    True
    """
    require_system(system)
    rpm = real_number("rpm", rpm, minimum=0.0, strict=True)
    dt = real_number("dt", dt, minimum=0.0, strict=True)
    if isinstance(orders, (str, bytes)) or not hasattr(orders, "__iter__"):
        raise ModelTypeError(f"orders = {orders!r:.80}: must be a sequence of engine orders")
    orders = [real_number("order", o, minimum=0.0, strict=True) for o in orders]
    if not orders:
        raise ModelError("orders = []: give at least one engine order")
    for order in orders:  # as fxlms: an order at or above Nyquist would alias
        _check_sampling([0.0, dt], rpm, order, "order")
    actuators, targets = path_channels(system, actuators, targets, "targets")
    actuator_models = _models(actuator_models, actuators)
    return _ConstantSpeedLoop(system, rpm, orders, targets, actuators, dt, model, path_gain,
                              path_phase_deg, actuator_models).bound()


class _ConstantSpeedLoop:
    """Plant and modulated weights at one speed: the exact LTI iteration of `fxlms`."""

    def __init__(self, system, rpm, orders, targets, actuators, dt, model, gain, phase, models):
        Ad, Bd, Cd, Dd = _discrete_plant(system, actuators, targets, dt, models)
        self.plant = (Ad, Bd[:, 1:], Cd[:len(targets)], Dd[:len(targets), 1:])
        f = [o * rpm / 60.0 for o in orders]
        self.S = np.stack([_path_response(system, [fo], actuators, targets, dt, model, gain,
                                          phase, models)[0] for fo in f])
        self.true = np.stack([_path_response(system, [fo], actuators, targets, dt, None, 1.0,
                                             0.0, models)[0] for fo in f])
        self.lam = _normalisers(self.S)
        self.z = np.exp(2j * np.pi * np.array(f) * dt)
        self.dt, self.rpm, self.orders = dt, rpm, tuple(orders)

    def eigenvalues(self, step):
        return np.linalg.eigvals(_iteration_matrix(*self.plant, self.S, self.z, self.lam, step))

    def radius(self, step):
        return float(np.abs(self.eigenvalues(step)).max())

    def bound(self) -> float:
        """The largest stable step, by bisection of the spectral radius; refused if none."""
        low, high = 0.0, _STEP_BOUND
        if self.radius(high) < 1.0:
            return float(high)
        for _ in range(60):
            middle = 0.5 * (low + high)
            low, high = (middle, high) if self.radius(middle) < 1.0 else (low, middle)
        if low <= 1e-12 * _STEP_BOUND:
            raise ModelError(f"no stable step: with this secondary-path model every step > 0 "
                             f"makes the loop grow at {self.rpm:g} rpm (the model's phase is off "
                             f"the plant's by up to {self.phase_error_deg():.0f} deg at the "
                             f"orders {list(self.orders)}; LMS needs it within 90 deg)")
        return float(low)

    def convergence(self, step) -> tuple[float, float]:
        """``(spread, tau)``: the eigenvalue spread of the filtered references and the time
        constant of their weakest direction, ``dt lambda_max / (step lambda_min)``, s.

        The averaged weights follow ``W <- W - mu_k (R_k W - p_k)``: each direction of
        ``R_k = S_k^H S_k / 2`` settles as ``(1 - mu_k lambda)^n``; a direction that moves
        no error (``lambda = 0``) does not matter and is left out.
        """
        spread, tau = 1.0, 0.0
        for S, lam in zip(self.S, self.lam):
            values = np.linalg.eigvalsh(S.conj().T @ S) / 2
            values = values[values > 1e-12 * values.max()]
            spread = max(spread, float(values.max() / values.min()))
            tau = max(tau, float(self.dt * lam / (step * values.min())))
        return spread, tau

    def phase_error_deg(self) -> float:
        """The largest phase between the model's path and the plant's, over the orders."""
        worst = 0.0
        for S, true in zip(self.S, self.true):
            values = np.linalg.eigvals(np.linalg.pinv(true) @ S)
            worst = max(worst, float(np.degrees(np.abs(np.angle(values))).max()))
        return worst


def _models(actuator_models, actuators) -> dict:
    """``actuator_models`` checked: a dict mount -> VoiceCoilActuator on the actuators."""
    if actuator_models is None:
        return {}
    if not isinstance(actuator_models, dict):
        raise ModelTypeError(f"actuator_models = {actuator_models!r:.80}: must be a dict mount "
                             "-> VoiceCoilActuator")
    for mount, actuator in actuator_models.items():
        if mount not in actuators or not isinstance(actuator, VoiceCoilActuator):
            raise ModelError(f"actuator_models[{mount!r}]: must be a VoiceCoilActuator on one "
                             f"of the actuators {list(actuators)}")
    return dict(actuator_models)


def _normalisers(S):
    """lambda_max of the filtered-reference correlation ``R = 0.5 S^H S`` of each order."""
    lam = np.array([np.linalg.eigvalsh(S[o].conj().T @ S[o]).max() / 2 for o in range(len(S))])
    if np.any(lam <= 0):
        raise ModelError("fxlms: the secondary path is zero at an order frequency: the "
                         "actuators cannot reach the targets there")
    return lam


def _plant(system, models):
    """The plant the controller drives: ``state_space(system)``, through actuator models if any.

    Returns the state space and the name of each actuator's input (``xa_`` or ``u_``).
    """
    full = state_space(system)
    if models:
        full = with_actuators(full, models)
    return full, {a: (f"u_{a}" if models and a in models else f"xa_{a}")
                  for a in system.active_mounts}


def _monitors(models, actuators):
    """The outputs watched for limits: each model's stroke, current and force."""
    return [f"{kind}_{a}" for a in actuators if models and a in models
            for kind in ("xa", "i", "Fa")]


def _discrete_plant(system, actuators, targets, dt, models=None):
    """The FOH discretisation from [T, commands] to the targets (then the monitors)."""
    full, names = _plant(system, models)
    cols = [full.input_labels.index("T")] + [full.input_labels.index(names[a])
                                             for a in actuators]
    rows = [full.output_labels.index(e) for e in targets + _monitors(models, actuators)]
    plant = control.c2d(control.ss(full.A, full.B[:, cols], full.C[rows],
                                   full.D[np.ix_(rows, cols)]), dt, method="foh")
    return tuple(np.asarray(M) for M in (plant.A, plant.B, plant.C, plant.D))


#: Samples per block of the exact recursion (its matrices: block x (n + 1)^2 numbers).
_BLOCK = 2048
#: Most samples run between two checks of the command clip, when there is one.
_CLIP_CHECK = 64


def _adapt(Ad, Bd, Cd, Dd, x0, torque, phasors, paths, mu, leak, clip, n_e, scale_e,
           progress=None):
    """The filtered-x LMS recursion, exactly, as one matrix-vector product per sample.

    Between clips, plant state ``x`` and real weights ``w = [Re U, Im U]``
    evolve linearly: with ``u_k = P_k w_k`` (``P_k`` from the reference
    phasors) and ``w_{k+1} = (1 - leak) w_k - G_k e_k`` (``G_k`` from the
    filtered references and the steps), ``z = [x, w, 1]`` follows
    ``z_{k+1} = M_k z_k``.  The ``M_k`` of a block of samples are built at
    once; the loop is one product per sample.  Where a clip acts (checked
    every `_CLIP_CHECK` samples, and sample by sample after a clip, widening
    while none acts), the sample is redone with the clipped command and the
    run goes on from there: the results are those of the sample-by-sample
    loop.  Signals are recovered from ``z`` afterwards.

    Parameters
    ----------
    Ad, Bd, Cd, Dd : ndarray
        The discrete plant from ``[T, commands]`` to ``[targets, monitors]``.
    x0 : ndarray
        Initial plant state.
    torque : ndarray, shape (t,)
    phasors : ndarray, complex, shape (o, t)
        ``exp(j psi)`` of every order.
    paths : ndarray, complex, shape (o, t, e, a)
        The secondary-path model at each order's frequency, per sample.
    mu : ndarray, shape (o,)
    leak : float
    clip : ndarray, shape (a,)
        Command limits (inf: none).
    n_e : int
        The first ``n_e`` outputs are the errors.
    scale_e : float
        Errors beyond ``_BLOW_UP`` times it (or not finite) stop the run.
    progress : callable, optional
        Called with the number of samples done, block by block.

    Returns
    -------
    errors, commands, monitors, weights, saturated, stop
        As `FxlmsResult` holds them, cut after sample ``stop`` (the first
        diverged sample; ``None`` when the run went to the end).
    """
    n_o, count, _, n_a = paths.shape
    n_x, half = len(Ad), n_o * n_a
    q = 2 * half
    n = n_x + q + 1
    Bt, Bu, Ce = Bd[:, 0], Bd[:, 1:], Cd[:n_e]
    Dt, Du = Dd[:, 0], Dd[:, 1:]
    limited = bool(np.isfinite(clip).any())
    Z = np.empty((count + 1, n))
    u, y = np.empty((count, n_a)), np.empty((count, len(Cd)))
    Z[0, :n_x], Z[0, n_x:-1], Z[0, -1] = x0, 0.0, 1.0
    step = np.repeat(mu, n_a)                                       # of each weight (o, a)
    dot = np.dot  # with out=: the least overhead per sample (one 20x20 product is ~0.1 us)
    stop = None
    with np.errstate(over="ignore", invalid="ignore"):
        for start in range(0, count, _BLOCK):
            end = min(start + _BLOCK, count)
            length = end - start
            P = _commands_matrix(phasors[:, start:end], n_a)
            # w <- (1 - leak) w - G e: G from the filtered references S e^{j psi}
            filtered = paths[:, start:end] * phasors[:, start:end, None, None]  # (o, k, e, a)
            filtered = np.moveaxis(filtered, 0, 1).transpose(0, 1, 3, 2)       # (k, o, a, e)
            filtered = filtered.reshape(length, half, n_e) * step[None, :, None]
            G = np.concatenate([filtered.real, -filtered.imag], axis=1)        # (k, q, e)
            M = np.zeros((length, n, n))
            M[:, :n_x, :n_x] = Ad
            M[:, :n_x, n_x:-1] = np.einsum("xa,kaq->kxq", Bu, P)
            M[:, :n_x, -1] = torque[start:end, None] * Bt
            M[:, n_x:-1, :n_x] = -np.einsum("kqe,ex->kqx", G, Ce)
            GD = np.einsum("kqe,ea->kqa", G, Du[:n_e])
            M[:, n_x:-1, n_x:-1] = (1.0 - leak) * np.eye(q) - GD @ P
            M[:, n_x:-1, -1] = -(G @ Dt[:n_e]) * torque[start:end, None]
            M[:, -1, -1] = 1.0
            if not limited:
                for Mk, z, after in zip(M, Z[start:end], Z[start + 1:end + 1]):
                    dot(Mk, z, out=after)
            else:
                _clipped_steps(M, P, Bu, -GD, clip, Z[start:end + 1], n_x)
            # the block's signals, from its states: commands (before the clip) and outputs
            u[start:end] = np.einsum("kaq,kq->ka", P, Z[start:end, n_x:-1])
            y[start:end] = Z[start:end, :n_x] @ Cd.T + torque[start:end, None] * Dt \
                + np.clip(u[start:end], -clip, clip) @ Du.T
            e = y[start:end, :n_e]
            bad = ~np.isfinite(e).all(axis=1) | (np.abs(e).max(axis=1) > _BLOW_UP * scale_e)
            if progress is not None:
                progress(length)
            if bad.any():
                stop = start + int(np.flatnonzero(bad)[0])
                break
    last = count if stop is None else stop + 1
    u, y = u[:last], y[:last]
    clipped = np.clip(u, -clip, clip)
    after = Z[1:last + 1, n_x:-1]
    weights = (after[:, :half] + 1j * after[:, half:]).reshape(last, n_o, n_a)
    return (y[:, :n_e].T.copy(), clipped.T.copy(), y[:, n_e:].T.copy(), weights,
            (clipped != u).T.copy(), stop)


def _clipped_steps(M, P, Bu, GD, clip, Z, n_x) -> None:
    """The steps ``Z[k + 1] = M_k Z[k]`` of one block, with the command clip.

    A clipped sample is the unclipped step plus the effect of the clip,
    ``[Bu; -G_k Du] (u_clipped - u)``.  Samples are checked in windows of up
    to `_CLIP_CHECK`; after a clip, sample by sample until a few pass clean
    (clips come in runs).
    """
    length, dot = len(M), np.dot
    i, span, clean = 0, _CLIP_CHECK, 0
    while i < length:
        if span == 1:
            z = Z[i]
            u = P[i] @ z[n_x:-1]
            dot(M[i], z, out=Z[i + 1])
            change = np.clip(u, -clip, clip) - u
            if change.any():
                Z[i + 1, :n_x] += Bu @ change
                Z[i + 1, n_x:-1] += GD[i] @ change
                clean = 0
            else:
                clean += 1
                span = 2 if clean >= 8 else 1
            i += 1
            continue
        last = min(i + span, length)
        for Mk, z, after in zip(M[i:last], Z[i:last], Z[i + 1:last + 1]):
            dot(Mk, z, out=after)
        u = np.einsum("kaq,kq->ka", P[i:last], Z[i:last, n_x:-1])
        over = np.flatnonzero((np.abs(u) > clip).any(axis=1))
        if not over.size:
            i, span = last, min(2 * span, _CLIP_CHECK)
            continue
        i, span, clean = i + int(over[0]), 1, 0   # redo from the first clipped sample


def _commands_matrix(phasors, n_a) -> np.ndarray:
    """``P_k`` of ``u_k = P_k w_k`` for every sample, shape (t, a, 2 o a).

    ``u_a = sum_o Re(U_oa e^{j psi_o}) = sum_o Re U_oa cos psi_o - Im U_oa sin psi_o``.
    """
    n_o, count = phasors.shape
    half = n_o * n_a
    P = np.zeros((count, n_a, 2 * half))
    actuator, columns = np.tile(np.arange(n_a), n_o), np.arange(half)
    P[:, actuator, columns] = np.repeat(phasors.real.T, n_a, axis=1)
    P[:, actuator, half + columns] = -np.repeat(phasors.imag.T, n_a, axis=1)
    return P


def fxlms(system, t, rpm, torque_orders: dict, targets=None, actuators=None, step=None,
          leak: float = 0.0, stroke_limit: float | None = None, model=None,
          path_gain: float = 1.0, path_phase_deg: float = 0.0,
          actuator_models=None) -> FxlmsResult:
    """Run a filtered-x LMS controller against the discrete plant (see the module docstring).

    Parameters
    ----------
    system : MountingSystem
    t : array_like
        Uniform time grid, s (the controller's sample time is its step).
    rpm : float or array_like
        Engine speed, constant or one value per time (a run-up).
    torque_orders : dict
        ``{order: (amplitude_Nm, phase_deg)}`` of the torque; each is a reference.
    targets : sequence of str, optional
        The error sensors (outputs; default the roll, `MountingSystem.roll_dof`).
    actuators : sequence of str, optional
        Active mounts used (default all).
    step : float, optional
        The normalised step (> 0); default a quarter of the exact stability bound
        `step_bound` at the mean speed.  Above the bound the run diverges: it stops
        and says so.
    leak : float
        Leakage per sample, 0 <= leak < 1.
    stroke_limit : float, optional
        Largest actuator displacement, m: commands are clipped to it.
    model, path_gain, path_phase_deg
        The secondary-path model the filter uses: a perturbed system, or a measured
        path identified as a continuous ``control.StateSpace`` (`identify_path`, inputs
        ``xa_<mount>``, outputs the targets), a gain and a phase error (default: exact).
    actuator_models : dict, optional
        ``{mount: VoiceCoilActuator}``: drive those mounts through the actuator
        (`with_actuators`); the commands are then its electrical input (A or V),
        clipped to its ``current_limit`` (current drive), and its stroke,
        current and force are recorded (``monitors``) and checked against its
        limits (``limits``).  ``stroke_limit`` then does not apply to them.

    Returns
    -------
    FxlmsResult

    See Also
    --------
    step_bound : the exact stability bound of its step
    secondary_path : the path it filters with
    plot_fxlms : a run drawn

    Examples
    --------
    >>> import numpy as np
    >>> import pt_active_mount as pam
    >>> t = np.arange(0.0, 10.0, 5e-4)
    >>> run = pam.fxlms(pam.example("park-singh-active"), t, 1500.0, {2.0: (100.0, 0.0)})
    >>> bool(np.std(run.errors[0, -2000:]) < 0.1 * np.std(run.errors[0, :2000]))
    True
    """
    require_system(system)
    t = time_grid(t)
    speed = profile("rpm", rpm, t)
    if np.any(speed <= 0):
        raise ModelError("rpm: engine speeds must be > 0")
    if not isinstance(torque_orders, dict) or not torque_orders:
        raise ModelTypeError(f"torque_orders = {torque_orders!r}: must be a dict order -> "
                             "(amplitude_Nm, phase_deg)")
    orders, amplitudes, phases = [], [], []
    for order, value in torque_orders.items():
        order = real_number("order", order, minimum=0.0, strict=True)
        if isinstance(value, (str, bytes)) or np.ndim(value) != 1 or len(value) != 2:
            raise ModelError(f"torque_orders[{order:g}] = {value!r}: must be (amplitude_Nm, "
                             "phase_deg)")
        _check_sampling(t, speed, order, "torque order")
        orders.append(order)
        amplitudes.append(real_number(f"torque_orders[{order:g}] amplitude", value[0],
                                      minimum=0.0))
        phases.append(np.radians(real_number(f"torque_orders[{order:g}] phase_deg", value[1])))
    actuators, targets = path_channels(system, actuators, targets, "targets")
    leak = real_number("leak", leak, minimum=0.0)
    if leak >= 1.0:
        raise ModelError(f"leak = {leak!r}: must be < 1")
    limit = np.inf if stroke_limit is None else real_number("stroke_limit", stroke_limit,
                                                             minimum=0.0, strict=True)
    path_gain = real_number("path_gain", path_gain, minimum=0.0, strict=True)
    path_phase_deg = real_number("path_phase_deg", path_phase_deg)

    dt = (t[-1] - t[0]) / (len(t) - 1)
    models = _models(actuator_models, actuators)
    monitors = _monitors(models, actuators)
    Ad, Bd, Cd, Dd = _discrete_plant(system, actuators, targets, dt, models)
    loop = _ConstantSpeedLoop(system, float(np.mean(speed)), orders, targets, actuators, dt,
                              model, path_gain, path_phase_deg, models)
    bound = loop.bound()          # refused here if no step is stable
    step = 0.25 * bound if step is None else real_number("step", step, minimum=0.0, strict=True)
    # the verdict before the run: the exact spectral radius at the mean speed, and its time
    radius = loop.radius(step)
    spread, tau = loop.convergence(step)
    duration = t[-1] - t[0]
    if radius >= 1.0:
        growth = dt / np.log(radius) if radius > 1.0 else np.inf
        verdict = (f"unstable at {np.mean(speed):g} rpm: spectral radius {radius:.8f} at step "
                   f"{step:g} (the bound is {bound:.4g}); the error grows by e every "
                   f"{growth:.3g} s")
        warnings.warn(f"fxlms: {verdict}", RuntimeWarning, stacklevel=2)
        tau = np.inf
    else:
        verdict = (f"stable at {np.mean(speed):g} rpm (spectral radius {radius:.8f}); the "
                   f"weights converge with time constant {tau:.3g} s (eigenvalue spread "
                   f"{spread:.3g}), to 1 % in about {4.6 * tau:.3g} s")
        if 4.6 * tau > duration:
            warnings.warn(f"fxlms: the run of {duration:.3g} s is shorter than the loop needs: "
                          f"{verdict}", RuntimeWarning, stacklevel=2)
    theta = crank_angle(t, speed)
    n_o, n_a = len(orders), len(actuators)
    psi = np.array(orders)[:, None] * theta[None, :] + np.array(phases)[:, None]  # (o, t)
    torque = (np.array(amplitudes)[:, None] * np.cos(psi)).sum(axis=0)
    # secondary-path model at each order's instantaneous frequency (on an rpm grid)
    grid = np.unique(np.round(speed, 6))
    if grid.size > 400:
        grid = np.linspace(speed.min(), speed.max(), 400)
    S_grid = np.stack([_path_response(system, order * grid / 60.0, actuators, targets, dt, model,
                                      path_gain, path_phase_deg, models) for order in orders])
    index = np.clip(np.searchsorted(grid, speed), 0, grid.size - 1)       # (o, f, e, a)
    # normalisation: lambda_max of R = 0.5 realify(S^H S) at the mean speed, per order
    mean = int(np.clip(np.searchsorted(grid, speed.mean()), 0, grid.size - 1))
    mu = step / _normalisers(S_grid[:, mean])
    # periodic steady state of the torque alone (no start-up transient of the light modes);
    # its error amplitude is the reference a blow-up is judged against (not the first sample,
    # which may sit at a zero crossing)
    x = np.zeros(Ad.shape[0])
    reference = np.zeros(len(targets))
    for o in range(n_o):
        z = np.exp(1j * 2 * np.pi * orders[o] * speed[0] / 60.0 * dt)
        X = np.linalg.solve(z * np.eye(Ad.shape[0]) - Ad, Bd[:, 0]) * amplitudes[o] \
            * np.exp(1j * phases[o])
        x += X.real
        reference += np.abs((Cd @ X + Dd[:, 0] * amplitudes[o] * np.exp(1j * phases[o]))
                            [:len(targets)])
    # per actuator: the command clip (the stroke for the ideal input, the current of a model)
    clip = np.array([(models[a].current_limit or np.inf) if a in models and
                     models[a].drive == "current" else np.inf if a in models else limit
                     for a in actuators])
    n_e = len(targets)
    scale_e = max(float(reference.max()), 1e-300)
    paths = S_grid[np.arange(n_o)[:, None], index[None, :]]              # (o, t, e, a)
    progress = tqdm(total=len(t), desc="fxlms", unit="sample", disable=len(t) < _PROGRESS,
                    mininterval=1.0)
    errors, commands, watched, history, saturated, stop = _adapt(
        Ad, Bd, Cd, Dd, x, torque, np.exp(1j * psi), paths, mu, leak, clip, n_e, scale_e,
        progress.update)
    diverged = stop is not None
    if diverged:
        e = errors[:, stop]
        message = (f"diverged at t = {t[stop]:.4g} s: the error grew to "
                   f"{np.abs(e).max():.3g} ({_BLOW_UP:g} x the uncontrolled error "
                   f"amplitude {scale_e:.3g}); {verdict}")
        t = t[:stop + 1]
    else:
        message = "ran to the end" + (f"; the {'current' if models else 'stroke'} limit clipped "
                                      f"{saturated.mean():.0%} of the samples"
                                      if saturated.any() else "") + f"; {verdict}"
    progress.close()
    signals = dict(zip(monitors, watched))
    limits = {}
    for a in actuators:
        if a not in models:
            continue
        for kind, key in (("xa", "stroke_limit"), ("i", "current_limit"), ("Fa", "force_limit")):
            peak = float(np.abs(signals[f"{kind}_{a}"]).max())
            bound_value = getattr(models[a], key)
            limits[f"{kind}_{a}"] = {"peak": peak, "limit": bound_value,
                                     "exceeded": bool(bound_value is not None
                                                      and peak > bound_value)}
    exceeded = [n for n, v in limits.items() if v["exceeded"]]
    if exceeded:
        message += f"; beyond the actuator limits: {', '.join(exceeded)}"
    result = FxlmsResult(t, errors, commands, tuple(orders), tuple(actuators), tuple(targets),
                         history, step, bound, mu, diverged, saturated, message, signals,
                         limits, tuple("m" if a not in models else "A"
                                       if models[a].drive == "current" else "V"
                                       for a in actuators), radius, float(tau),
                         float(speed[len(t) - 1]), np.array(speed[:len(t)]))
    if not diverged:
        # the converged strokes of the ideal actuators (a model's command is a current)
        ideal = [j for j, a in enumerate(actuators) if a not in models]
        final = np.abs(result.final_commands()).T[ideal]               # (actuators, orders)
        f_orders = np.array(orders) * result.final_rpm / 60.0
        strokes = np.full(len(ideal), limit)                   # inf without a stroke limit
        warn(system.name, [m + " (the converged command)" for m in command_judgements(
            [actuators[j] for j in ideal], final, f_orders, strokes)])
    return result
