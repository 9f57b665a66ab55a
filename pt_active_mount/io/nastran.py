"""The mounting system as a Nastran bulk-data deck (an INCLUDE file), and a strict reader for it.

Cards written (large-field format, 16 characters per field, implicit
``*`` continuations; the field-by-field layout is in ``docs/cae-export.md``):

- ``GRID`` at each body's CG (the powertrain's at the origin of the system's
  frame), at each mount's near end and at its far end;
- per body a ``CONM2`` at its CG with the mass and the full inertia tensor
  (Nastran's ``I21, I31, I32`` are products of inertia ``+integral(x y dm)``,
  i.e. minus the tensor's off-diagonal entries) and an ``RBE2`` from the CG
  (independent, 123456) to the mount ends on that body;
- ``SPC1`` 123456 at the far ends on the rigid base (set ``first_id``) and on a
  receiver (set ``first_id + 1``, with ``SPCADD first_id + 2`` of both);
- per mount a ``CORD2R`` whose x, y, z are the mount's principal (local) axes,
  a ``CBUSH`` from the near to the far end in that system and a ``PBUSH``
  with ``K1..K3`` the static rates K(0) along local x, y, z and ``B1..B3`` the
  viscous damping (the rubber ``c``, or ``Im K / w`` at the first table
  frequency); the rotational terms are 0 (the paper's mounts are
  translational springs);
- for a mount with a frequency-dependent element, ``PBUSHT`` with one
  ``TABLED1`` per axis for ``K(f) = Re K(j 2 pi f)`` and ``B(f) = Im K / w``
  (f in Hz, cycles per unit time as Nastran reads it).

Only the passive path of an active element is written (a CBUSH has no actuator).
Units: ``"SI"`` (N, m, kg, s) or ``"mm-t-s"`` (N, mm, tonne, s).  The tests
read every deck back with pyNastran.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..elements.analytic import Rubber
from ..errors import ModelError, ModelTypeError, SystemFileError
from ..model.body import BASE, MAIN_BODY
from ..model.body import AXES
from ..model.system import require_system
from ..validation import frequency_grid
from .files import one_line, write_atomic

__all__ = ["format_nastran", "write_nastran", "UNIT_SYSTEMS"]

#: Scale factors from SI of each unit system written: length and mass (force stays N).
UNIT_SYSTEMS = {"SI": {"length": 1.0, "mass": 1.0, "names": "N, m, kg, s"},
                "mm-t-s": {"length": 1e3, "mass": 1e-3, "names": "N, mm, tonne, s"}}

_WIDTH = 16
#: Frequencies of the PBUSHT tables unless given (Hz).
DEFAULT_TABLE_HZ = np.geomspace(1.0, 200.0, 60)


class _BulkCard(NamedTuple):
    """One bulk-data card as read back: its name and its fields (strings, blanks as "").

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> card = _parse_bulk_data(pam.format_nastran(pam.example("park-singh-passive")))[0]
    >>> card.name, card.fields[:2]
    ('GRID', ['1', ''])
    """

    name: str
    fields: list

    def number(self, index: int) -> float:
        """Field ``index`` (1 = the first after the name) as a float; blank is 0."""
        text = self.fields[index - 1].strip() if index - 1 < len(self.fields) else ""
        return float(text) if text else 0.0


def _field(value) -> str:
    if value is None or value == "":
        return " " * _WIDTH
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        text = str(int(value))
    elif isinstance(value, str):
        text = value
    else:
        text = f"{float(value) + 0.0:.9E}"  # + 0.0: no "-0.0"
    if len(text) > _WIDTH:
        raise ModelError(f"value {value!r} does not fit a {_WIDTH}-character Nastran field")
    return text.ljust(_WIDTH)


def _card(name: str, *fields) -> list:
    """The lines of one large-field card: 4 fields per line, ``*`` continuations."""
    fields = list(fields)
    while fields and (fields[-1] is None or fields[-1] == ""):
        fields.pop()
    groups = [fields[k:k + 4] for k in range(0, max(len(fields), 1), 4)]
    lines = []
    for k, group in enumerate(groups):
        head = f"{name}*".ljust(8) if k == 0 else "*".ljust(8)
        lines.append((head + "".join(_field(v) for v in group)).rstrip())
    return lines


def _element_rates(element, f_hz=None):
    """``(k, b)``: the static rate K(0) (N/m) and the damping (N s/m) a PBUSH gets.

    With ``f_hz``, also ``K(f) = Re K(j 2 pi f)`` and ``B(f) = Im K / w`` on that
    grid (the PBUSHT tables); ``b`` is then ``B`` at the first frequency, and for a
    rubber element its ``c``.  A missing element is ``(0, 0)``.

    Parameters
    ----------
    element : Element, FrequencyDomainElement or None
    f_hz : array_like, optional
        Frequencies (Hz, > 0) of the tables.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> _element_rates(pam.Rubber(280e3, 30.0))
    (280000.0, 30.0)
    """
    if element is None:
        return (0.0, 0.0) if f_hz is None else (0.0, 0.0, None, None)
    static = element.static_stiffness
    if static is None:
        raise ModelError(f"element {element!r}: has no static stiffness K(0) for the PBUSH K; "
                         "give the table a static_stiffness")
    if isinstance(element, Rubber):
        damping = element.c
        tables = (None, None)
    else:
        f = frequency_grid(DEFAULT_TABLE_HZ if f_hz is None else f_hz)
        if np.any(f <= 0):
            raise ModelError("f_hz: the tables of a PBUSHT need frequencies > 0 Hz")
        omega = 2 * np.pi * f
        K = element.laplace_stiffness(1j * omega)
        tables = (K.real, K.imag / omega)
        damping = float(tables[1][0])
    if f_hz is None:
        return float(static), float(damping)
    return float(static), float(damping), tables[0], tables[1]


def format_nastran(system, units: str = "SI", first_id: int = 1, f_hz=None) -> str:
    """The bulk-data deck of a system: an INCLUDE file for a full-vehicle model.

    Every rigid body (the powertrain and each `PlacedBody`) gets a GRID at its
    CG with a CONM2 and an RBE2 to the mount ends on it; each mount a CBUSH
    from its near-end grid to its far-end grid.  Far ends on the rigid base
    are held by ``SPC1`` set ``first_id``; far ends on a receiver (whose model
    the deck does not carry) by set ``first_id + 1``, and ``SPCADD first_id +
    2`` holds both (join those grids to your body model and select set
    ``first_id`` instead).  The layout, ids and signs are in
    ``docs/cae-export.md``.

    Parameters
    ----------
    system : MountingSystem
    units : {"SI", "mm-t-s"}
        The unit system of the numbers written (``"SI"`` or ``"mm-t-s"``).
    first_id : int
        The first GRID, element, property, coordinate-system and table id
        (each kind counts up from it), so the deck can join a larger model.
    f_hz : array_like, optional
        Frequencies (Hz) of the PBUSHT tables (default 60 log-spaced, 1-200 Hz).

    Returns
    -------
    str
        The deck, large-field format, one card per group of lines.

    See Also
    --------
    write_nastran : the same, written to a file.
    format_adams : the system as an Adams/Solver dataset.

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> deck = pam.format_nastran(pam.example("park-singh-active"), units="mm-t-s")
    >>> conm2 = [c for c in _parse_bulk_data(deck) if c.name == "CONM2"][0]
    >>> conm2.number(4)   # the mass in tonnes
    0.1005
    """
    require_system(system)
    if units not in UNIT_SYSTEMS:
        raise ModelError(f"units = {units!r}: must be one of {list(UNIT_SYSTEMS)}")
    bodies = [(MAIN_BODY, system.body, np.zeros(3))] + [
        (name, placed.body, np.array(placed.cg)) for name, placed in system.bodies.items()]
    nb, n = len(bodies), len(system.mounts)
    last = 10**8 - 1 - 6 * (n + nb)
    if isinstance(first_id, bool) or not isinstance(first_id, (int, np.integer)) or \
            not 1 <= first_id <= last:
        raise ModelError(f"first_id = {first_id!r}: must be a whole number from 1 to "
                         f"{last:,} (Nastran ids have 8 digits)")
    grid = DEFAULT_TABLE_HZ if f_hz is None else frequency_grid(f_hz)
    if np.any(grid <= 0) or np.any(np.diff(grid) <= 0):
        raise ModelError("f_hz: the PBUSHT tables need increasing frequencies > 0 Hz")
    scale = UNIT_SYSTEMS[units]
    length, mass = scale["length"], scale["mass"]
    stiffness, inertia = 1.0 / length, mass * length ** 2  # force is N in both systems
    # ids: GRIDs = body CGs, near ends, far ends; elements = CONM2s, CBUSHes, RBE2s
    cg_grid = {name: first_id + b for b, (name, _, _) in enumerate(bodies)}
    near_grid = [first_id + nb + i for i in range(n)]
    far_grid = [first_id + nb + n + i for i in range(n)]
    bush_id = [first_id + nb + i for i in range(n)]
    attached = set(system.attached_mounts)
    lines = [f"$ pt_active_mount: {one_line(system.name)}",
             f"$ units: {scale['names']}; include in the bulk data section",
             "$ CONM2 I21, I31, I32 are +integral(x y dm) (Nastran's sign)"]
    if system.description:
        lines.insert(1, "$ " + one_line(system.description))
    for name, _, cg in bodies:
        lines += _card("GRID", cg_grid[name], None, *(cg * length))
    for i, mount in enumerate(system.mounts):
        lines += _card("GRID", near_grid[i], None, *(np.asarray(mount.location) * length))
    for i, mount in enumerate(system.mounts):
        lines += _card("GRID", far_grid[i], None, *(np.asarray(mount.far_location) * length))
    for b, (name, body, _) in enumerate(bodies):
        J = np.asarray(body.inertia_tensor) * inertia
        lines.append(f"$ body {name}")
        lines += _card("CONM2", first_id + b, cg_grid[name], 0, body.mass * mass, 0.0, 0.0, 0.0,
                       None, J[0, 0], -J[1, 0], J[1, 1], -J[2, 0], -J[2, 1], J[2, 2])
    for b, (name, _, _) in enumerate(bodies):
        ends = [near_grid[i] for i, m in enumerate(system.mounts) if m.between[0] == name] + \
            [far_grid[i] for i, m in enumerate(system.mounts) if m.between[1] == name]
        lines += _card("RBE2", first_id + nb + n + b, cg_grid[name], "123456", *sorted(ends))
    on_base = [far_grid[i] for i, m in enumerate(system.mounts)
               if m.between[1] == BASE and m.name not in attached]
    on_receiver = [far_grid[i] for i, m in enumerate(system.mounts) if m.name in attached]
    if on_base:
        lines += _card("SPC1", first_id, "123456", *on_base)
    if on_receiver:
        lines.append(f"$ the mount ends on receiver {one_line(system.receiver.name)}: held by "
                     f"set {first_id + 1}; SPCADD {first_id + 2} holds every end")
        lines += _card("SPC1", first_id + 1, "123456", *on_receiver)
        lines += _card("SPCADD", first_id + 2, *([first_id] if on_base else []), first_id + 1)
    table = first_id
    for i, mount in enumerate(system.mounts):
        element_id = bush_id[i]
        origin = np.asarray(mount.location) * length
        axes = mount.rotation  # columns: local x, y, z in global coordinates
        kinds = ", ".join(f"{a} = {type(e).__name__ if e is not None else 'none'}"
                          for a, e in zip(AXES, mount.elements))
        lines.append(f"$ mount {mount.name} ({mount.between[0]} to {mount.between[1]}): {kinds}")
        # B on the local z axis and C in the local x-z plane, 1 m away (all digits kept)
        lines += _card("CORD2R", element_id, 0, *origin, *(origin + length * axes[:, 2]),
                       *(origin + length * axes[:, 0]))
        # the spring sits at the near end (S = 0): both bodies' motions are taken there
        offset = mount.base_location is not None and mount.base_location != mount.location
        lines += _card("CBUSH", element_id, element_id, near_grid[i], far_grid[i],
                       None, None, None, element_id, *((0.0,) if offset else ()))
        rates = [_element_rates(e, grid) if e is not None and not isinstance(e, Rubber)
                 else _element_rates(e) + (None, None) for e in mount.elements]
        k = [r[0] * stiffness for r in rates]
        b = [r[1] * stiffness for r in rates]
        # PBUSH/PBUSHT: each line of the small-field card has 8 fields; the flags K, B sit in
        # the second field of theirs (the first of a continuation is blank)
        lines += _card("PBUSH", element_id, "K", *k, 0.0, 0.0, 0.0,
                       None, "B", *b, 0.0, 0.0, 0.0)
        if any(r[2] is not None for r in rates):
            ids_k, ids_b = [], []
            for r in rates:
                if r[2] is None:
                    ids_k.append(None)
                    ids_b.append(None)
                    continue
                for values, ids in ((r[2], ids_k), (r[3], ids_b)):
                    pairs = [v for fk, vk in zip(grid, values * stiffness) for v in (fk, vk)]
                    lines += _card("TABLED1", table, None, None, None, None, None, None, None,
                                   *pairs, "ENDT")
                    ids.append(table)
                    table += 1
            lines += _card("PBUSHT", element_id, "K", *ids_k, None, None, None,
                           None, "B", *ids_b)
    return "\n".join(lines) + "\n"


def write_nastran(system, path, units: str = "SI", first_id: int = 1, f_hz=None):
    """Write `format_nastran` to ``path`` atomically; returns the path.

    Parameters
    ----------
    system : MountingSystem
    path : str or os.PathLike
        The deck (``.bdf``/``.dat``/``.inc``); its folder must exist.
    units, first_id, f_hz
        As for `format_nastran`.

    Returns
    -------
    pathlib.Path
        The path written (whole or not at all).

    See Also
    --------
    format_nastran : the deck's text
    write_adams : the Adams dataset

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import pt_active_mount as pam
    >>> path = pam.write_nastran(pam.example("park-singh-passive"),
    ...                          pathlib.Path(tempfile.mkdtemp()) / "mounts.bdf")
    >>> path.read_text().count("CBUSH*")
    4
    """
    return write_atomic(path, format_nastran(system, units, first_id, f_hz), "path")


def _parse_bulk_data(text: str, source: str = "<string>") -> list:
    """Read a large-field bulk-data deck strictly, as written by `format_nastran`.

    Comment lines (``$``) are skipped.  Every card line must be a large-field
    line: an 8-character name field ending in ``*`` (or a ``*`` continuation),
    then at most four 16-character fields; anything else is refused with the
    line number.

    Parameters
    ----------
    text : str
        The deck.
    source : str
        Where it came from, for messages.

    Returns
    -------
    list of _BulkCard

    Examples
    --------
    >>> import pt_active_mount as pam
    >>> cards = _parse_bulk_data(pam.format_nastran(pam.example("park-singh-passive")))
    >>> sorted({c.name for c in cards})
    ['CBUSH', 'CONM2', 'CORD2R', 'GRID', 'PBUSH', 'RBE2', 'SPC1']
    """
    if not isinstance(text, str):
        raise ModelTypeError(f"text = {text!r:.80}: must be the text of a deck (str)")
    cards = []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip() or line.startswith("$"):
            continue
        head, body = line[:8], line[8:]
        if len(body) > 4 * _WIDTH:
            raise SystemFileError(f"{source}: line {number}: {len(body)} characters after the "
                                  f"name field; a large-field line has at most {4 * _WIDTH}")
        fields = [body[k:k + _WIDTH].strip() for k in range(0, len(body), _WIDTH)]
        fields += [""] * (4 - len(fields))
        if head.strip() == "*":
            if not cards:
                raise SystemFileError(f"{source}: line {number}: a continuation before any card")
            cards[-1].fields.extend(fields)
            continue
        name = head.strip()
        if not name.endswith("*") or not name[:-1].isalnum():
            raise SystemFileError(f"{source}: line {number}: {head!r} is not a large-field card "
                                  "name (NAME*)")
        cards.append(_BulkCard(name[:-1], fields))
    for card in cards:
        while card.fields and card.fields[-1] == "":
            card.fields.pop()
    return cards
