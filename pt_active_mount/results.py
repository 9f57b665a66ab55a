"""The habits every result object shares: it prints as its table and plots itself.

A result class defines ``table()`` (the human-readable table, plain text) and
``plot()`` (a figure, delegating to `pt_active_mount.presentation`); `Result`
makes ``str(result)``, ``print(result)`` and a notebook's rich display show
that table.
"""

from __future__ import annotations

import html

__all__ = ["Result", "magnitude_text", "ZERO_TEXT"]


class Result:
    """Mixin for result objects: ``str()`` and the notebook display are ``table()``.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> modes = pam.complex_modes(pam.example("park-singh-passive"))
    >>> str(modes) == modes.table()
    True
    """

    def table(self) -> str:  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def __str__(self) -> str:
        return self.table()

    def _repr_html_(self) -> str:
        return f"<pre>{html.escape(self.table())}</pre>"


#: How a table prints a magnitude that is exactly 0 (or round-off, set to 0): a DOF that a
#: symmetric layout keeps still.
ZERO_TEXT = "0 (by symmetry)"


def magnitude_text(value: float, spec: str = ".4e", zero: str = ZERO_TEXT) -> str:
    """A magnitude for a table: ``format(value, spec)``, or ``zero`` for an exact 0.

    Parameters
    ----------
    value : float
        A magnitude with round-off already set to 0 (`without_roundoff`).
    spec : str
        The format of a non-zero value.
    zero : str
        The text of an exact 0.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> pam.magnitude_text(0.0), pam.magnitude_text(0.0942, ".3g")
    ('0 (by symmetry)', '0.0942')
    """
    return zero if value == 0 else format(value, spec)
