"""The habits every result object shares: it prints as its table and plots itself.

A result class defines ``table()`` (the human-readable table, plain text) and
``plot()`` (a figure, delegating to `pt_active_mount.presentation`); `Result`
makes ``str(result)`` and ``print(result)`` show that table.  A result that
also defines ``tables()`` (its data as `Table` objects, units in the headers)
shows real HTML tables in a notebook and gives ``to_pandas()``; the report
prints the same tables.
"""

from __future__ import annotations

import html
import numbers
from dataclasses import dataclass

from .errors import ModelError, ModelTypeError

__all__ = ["Result", "Table", "magnitude_text", "ZERO_TEXT"]


@dataclass(frozen=True)
class Table:
    """A table of a result: a caption, a header with units, rows of values, their formats.

    Parameters
    ----------
    caption : str
        What the table shows.
    header : tuple of str
        Column names with their units (``"f [Hz]"``).
    rows : tuple of tuple
        The values: numbers (kept as numbers for `to_pandas`) or text.
    formats : tuple of str, optional
        A format spec per column for its numbers (``".3f"``); ``""`` or a
        missing entry prints the number as it is.

    Examples
    --------
    >>> from pt_active_mount import Table
    >>> table = Table("modes", ("#", "f [Hz]"), ((1, 6.2134),), ("d", ".2f"))
    >>> table.cells()
    [['1', '6.21']]
    """

    caption: str
    header: tuple
    rows: tuple
    formats: tuple = ()

    def __post_init__(self):
        header, rows = tuple(self.header), tuple(tuple(row) for row in self.rows)
        if not header or not all(isinstance(h, str) for h in header):
            raise ModelTypeError(f"Table {self.caption!r:.40}: header = {self.header!r:.60}: "
                                 "must be column names (str)")
        for k, row in enumerate(rows):
            if len(row) != len(header):
                raise ModelError(f"Table {self.caption!r:.40}: row {k} has {len(row)} values "
                                 f"for {len(header)} columns {header}")
        object.__setattr__(self, "header", header)
        object.__setattr__(self, "rows", rows)
        object.__setattr__(self, "formats", tuple(self.formats))

    def cells(self) -> list:
        """Every value as the text it prints as (numbers in their column's format)."""
        def text(value, spec):
            if value is None:
                return ""
            if isinstance(value, numbers.Real) and not isinstance(value, bool):
                return format(value + 0 if isinstance(value, numbers.Integral) else
                              float(value) + 0.0, spec)       # + 0.0: no "-0.0"
            return str(value)
        specs = list(self.formats) + [""] * len(self.header)
        return [[text(v, specs[k]) for k, v in enumerate(row)] for row in self.rows]

    def text(self) -> str:
        """The table as fixed-width text: the caption, the header, a rule, the rows.

        Numbers are right-aligned, text left-aligned; it is what ``print(table)`` shows.

        Returns
        -------
        str
            One line per row, columns padded to their widest cell.

        See Also
        --------
        html, to_pandas

        Examples
        --------
        >>> from pt_active_mount import Table
        >>> print(Table("modes", ("#", "f [Hz]"), ((1, 6.2134),), ("d", ".2f")))
        modes
        #  f [Hz]
        ---------
        1    6.21
        """
        cells = self.cells()
        header = [str(h) for h in self.header]
        widths = [max([len(h)] + [len(row[k]) for row in cells if k < len(row)])
                  for k, h in enumerate(header)]
        numeric = [all(isinstance(row[k], numbers.Real) and not isinstance(row[k], bool)
                       for row in self.rows if k < len(row) and row[k] is not None)
                   for k in range(len(header))]

        def line(values):
            return "  ".join(v.rjust(w) if right else v.ljust(w)
                             for v, w, right in zip(values, widths, numeric)).rstrip()
        head = line(header)
        return "\n".join([self.caption, head, "-" * len(head)] + [line(row) for row in cells])

    def __str__(self) -> str:
        return self.text()

    def html(self) -> str:
        """A ``<table>`` with its caption; numbers right-aligned."""
        head = "".join(f"<th>{html.escape(str(h))}</th>" for h in self.header)
        body = "".join(
            "<tr>" + "".join(f'<td style="text-align:right">{html.escape(c)}</td>'
                             if isinstance(v, numbers.Real) and not isinstance(v, bool)
                             else f"<td>{html.escape(c)}</td>" for v, c in zip(row, cells))
            + "</tr>" for row, cells in zip(self.rows, self.cells()))
        return (f"<table><caption>{html.escape(self.caption)}</caption><thead><tr>{head}"
                f"</tr></thead><tbody>{body}</tbody></table>")

    def to_pandas(self):
        """The table as a ``pandas.DataFrame`` (pandas is optional: ``pip install pandas``)."""
        try:
            import pandas
        except ImportError:
            raise ImportError("to_pandas() needs pandas, which is not installed: "
                              "pip install pandas") from None
        return pandas.DataFrame([list(row) for row in self.rows], columns=list(self.header))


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

    def tables(self) -> tuple:
        """The result's data as `Table` objects (results that have them override this)."""
        return ()

    def _repr_html_(self) -> str:
        tables = self.tables()
        if tables:
            return "".join(table.html() for table in tables)
        return f"<pre>{html.escape(self.table())}</pre>"

    def to_pandas(self):
        """The result's main table (its first `Table`) as a ``pandas.DataFrame``.

        pandas is optional (``pip install pandas``), as in python-control.
        """
        tables = self.tables()
        if not tables:
            raise TypeError(f"{type(self).__name__} has no tables to give pandas; print it "
                            "or use its attributes")
        return tables[0].to_pandas()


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
    >>> magnitude_text(0.0), magnitude_text(0.0942, ".3g")
    ('0 (by symmetry)', '0.0942')
    """
    return zero if value == 0 else format(value, spec)
