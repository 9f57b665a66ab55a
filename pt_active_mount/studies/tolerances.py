"""Robustness of the modes to mount stiffness tolerances: all corners or Monte Carlo."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ..analyses.decoupling import roll_purity
from ..analyses.modes import complex_modes
from ..errors import ModelError
from ..model.system import require_system
from ..results import Result
from ..validation import real_number
from .sweeps import _MAX_VARIANTS, sweep

__all__ = ["tolerance_study", "ToleranceStudy"]

# "auto" studies every corner up to this many elements, Monte Carlo beyond
_MAX_CORNER_ELEMENTS = 12


@dataclass(frozen=True)
class ToleranceStudy(Result):
    """Frequencies and roll purities of toleranced variants of a layout.

    Attributes
    ----------
    elements : tuple of str
        ``<mount>_<axis>`` of the toleranced elements (columns of ``factors``).
    factors : ndarray, shape (variants, elements)
        Stiffness factors of each variant.
    frequencies_hz : ndarray, shape (variants, 6)
        Body-mode frequencies of each variant, ascending.
    purities : ndarray, shape (variants,)
        Roll-mode purity of each variant.
    nominal_frequencies_hz, nominal_purity
        Of the untoleranced layout.
    study : str
        ``"corners"`` or ``"monte-carlo"``.
    tolerance : float
    seed : int or None

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> study = pam.tolerance_study(pam.example("park-singh-passive"), 0.1, elements=["m1_z"],
    ...                             progress=False)
    >>> study.frequencies_hz.shape
    (2, 6)
    """

    elements: tuple
    factors: np.ndarray
    frequencies_hz: np.ndarray
    purities: np.ndarray
    nominal_frequencies_hz: np.ndarray
    nominal_purity: float
    study: str
    tolerance: float
    seed: int | None

    def plot(self, **options):
        """The spread of every body-mode frequency and of the roll purity: `plot_tolerance_study`."""
        from ..presentation.study_plots import plot_tolerance_study
        return plot_tolerance_study(self, **options)

    def table(self) -> str:
        """Per body mode: nominal, min, max and standard deviation; then the purity."""
        lines = [f"{self.study} study, {len(self.factors)} variants, stiffness +-"
                 f"{100 * self.tolerance:g} % on {len(self.elements)} elements",
                 f"{'mode':>4} {'nominal':>9} {'min':>9} {'max':>9} {'std':>8}  [Hz]"]
        for k in range(self.frequencies_hz.shape[1]):
            column = self.frequencies_hz[:, k]
            lines.append(f"{k + 1:>4} {self.nominal_frequencies_hz[k]:9.3f} {column.min():9.3f} "
                         f"{column.max():9.3f} {column.std():8.3f}")
        lines.append(f"roll purity: nominal {self.nominal_purity:.6f}, min "
                     f"{self.purities.min():.6f}, mean {self.purities.mean():.6f}")
        return "\n".join(lines)


def _body_frequencies(system):
    modes = complex_modes(system)
    return np.sort([m.frequency_hz for m in modes if m.kind == "body"]), roll_purity(system,
                                                                                      modes)[1]


def tolerance_study(system, tolerance: float = 0.1, elements=None, study: str = "auto",
                    samples: int | None = None, seed: int | None = 0,
                    progress=None) -> ToleranceStudy:
    """Stiffness tolerances: every corner (small counts) or Monte Carlo (larger ones).

    Parameters
    ----------
    system : MountingSystem
        The mounting system.
    tolerance : float
        Each element's dynamic stiffness varies by ``+-tolerance`` (a fraction,
        0.1 = 10 %), storage and loss together (`scale_element`).
    elements : sequence of str, optional
        ``<mount>_<axis>`` labels (default every element).
    study : {"auto", "corners", "monte-carlo"}
        ``"corners"``: all ``2^n`` combinations of ``1 +- tolerance``;
        ``"monte-carlo"``: ``samples`` uniform draws; ``"auto"``: corners up to
        12 elements (4096 variants).
    seed : int, optional
        Seed of the Monte Carlo draws (repeatable results).
    progress : bool, optional
        Show a tqdm progress bar over the batched chunks (default: for more
        than 20000 variants).  The variants are evaluated in batches by
        `sweep` (no system is built per variant).
    samples : int, optional
        Monte-Carlo variants (default 1000, at most 10,000,000); giving it
        for a corners study is refused (the corners are all ``2^n`` combinations).

    Returns
    -------
    ToleranceStudy

    See Also
    --------
    sweep : the batched evaluation it uses
    plot_tolerance_study : the spread drawn

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> study = pam.tolerance_study(pam.example("park-singh-decoupled"), 0.1,
    ...                             elements=["m1_z", "m2_z"], progress=False)
    >>> study.study, study.factors.shape
    ('corners', (4, 2))
    """
    require_system(system)
    tolerance = real_number("tolerance", tolerance, minimum=0.0)
    if tolerance >= 1.0:
        raise ModelError(f"tolerance = {tolerance!r}: must be < 1 (a fraction: 0.1 is 10 %)")
    labels = [slot.label for slot in system.element_slots()]
    if elements is None:
        chosen = labels
    else:
        chosen = [elements] if isinstance(elements, str) else list(elements)
        unknown = [e for e in chosen if e not in labels]
        if unknown or not chosen:
            raise ModelError(f"elements {chosen}: must be element labels of {system.name!r}: "
                             f"{labels}")
    if study not in ("auto", "corners", "monte-carlo"):
        raise ModelError(f"study = {study!r}: must be 'auto', 'corners' or 'monte-carlo'")
    if study == "auto":
        study = "corners" if len(chosen) <= _MAX_CORNER_ELEMENTS else "monte-carlo"
    if study == "corners":
        if samples is not None:
            raise ModelError(f"samples = {samples!r}: a corners study takes all "
                             f"2^{len(chosen)} = {2 ** len(chosen)} corners, not samples; pass "
                             "study='monte-carlo' for random samples")
        factors = np.array(list(itertools.product((1 - tolerance, 1 + tolerance),
                                                  repeat=len(chosen))))
    else:
        samples = 1000 if samples is None else samples
        if isinstance(samples, bool) or not isinstance(samples, int) or not \
                1 <= samples <= _MAX_VARIANTS:
            raise ModelError(f"samples = {samples!r}: must be a whole number from 1 to "
                             f"{_MAX_VARIANTS:,}")
        rng = np.random.default_rng(seed)
        factors = rng.uniform(1 - tolerance, 1 + tolerance, size=(samples, len(chosen)))

    result = sweep(system, {f"{label}.scale": factors[:, k] for k, label in enumerate(chosen)},
                   grid=False, progress=progress if progress is not None
                   else (True if len(factors) > 20000 else False))
    frequencies, purities = result.body_frequencies_hz(), result.roll_purity
    nominal_frequencies, nominal_purity = _body_frequencies(system)
    return ToleranceStudy(tuple(chosen), factors, frequencies, purities, nominal_frequencies,
                          nominal_purity, study, tolerance, seed if study == "monte-carlo"
                          else None)
