"""Results in a notebook: real HTML tables with units, as a reader (the standard library's
HTML parser) sees them, and the same tables as pandas DataFrames."""

import html.parser
import re
import warnings

import numpy as np
import pytest
from conftest import optional_import

import pt_active_mount as pam

SYSTEM = pam.example("park-singh-active")


class _Tables(html.parser.HTMLParser):
    """Every <table>: its caption and rows of cell texts; any <pre> counted."""

    def __init__(self):
        super().__init__()
        self.tables, self.pre, self._cell, self._caption = [], 0, None, None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append({"caption": "", "rows": []})
        elif tag == "caption":
            self._caption = []
        elif tag == "tr":
            self.tables[-1]["rows"].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "pre":
            self.pre += 1

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.tables[-1]["rows"][-1].append("".join(self._cell))
            self._cell = None
        elif tag == "caption":
            self.tables[-1]["caption"] = "".join(self._caption)
            self._caption = None

    def handle_data(self, data):
        for part in (self._cell, self._caption):
            if part is not None:
                part.append(data)


def _read(obj):
    reader = _Tables()
    reader.feed(obj._repr_html_())
    assert reader.pre == 0 and reader.tables, "not an HTML table"
    return reader.tables


def _design():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pam.PlausibilityWarning)
        return pam.design_actuator(SYSTEM, np.linspace(1.0, 50.0, 50), stroke_limit=1e-3)


RESULTS = {
    "modes": lambda: pam.complex_modes(SYSTEM),
    "statics": lambda: pam.static_analysis(SYSTEM),
    "design": _design,
    "decoupling": lambda: pam.decoupling_report(SYSTEM),
    "fit": lambda: pam.fit_dynamic_stiffness(pam.read_measurement(pam.sample_data("rubber")),
                                             (1, 0)),
    "system": lambda: pam.example("transverse-rod"),
    "mount": lambda: pam.example("transverse-rod").mounts[2],
    "body": lambda: SYSTEM.body,
}


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_a_notebook_shows_real_tables_with_units(name):
    tables = _read(RESULTS[name]())
    for table in tables:
        header, *rows = table["rows"]
        assert rows and all(len(row) == len(header) for row in rows)
        assert table["caption"]
        assert not any(cell == "-0.0" or cell.startswith("-0.00") and set(cell) <= set("-0.")
                       for row in rows for cell in row)
    # units in the headers, or in the quantity column of a (quantity, value) table
    assert any("[" in cell for t in tables for row in t["rows"][:1] + [r[:1] for r in t["rows"]]
               for cell in row)


def test_the_modes_table_holds_the_api_numbers():
    modes = pam.complex_modes(SYSTEM)
    [table] = _read(modes)
    header, *rows = table["rows"]
    assert header[:3] == ["#", "f [Hz]", "zeta [%]"]
    assert [row[1] for row in rows] == [f"{m.frequency_hz:.3f}" for m in modes]
    assert [row[2] for row in rows] == [f"{100 * m.damping_ratio:.3f}" for m in modes]


def test_a_rod_and_the_carried_torque_read_in_the_statics_tables():
    static = pam.static_analysis(pam.example("transverse-rod"), torque=-180.0, gear_ratio=3.9)
    displacement, elements = _read(static)
    assert "702 N m" in displacement["caption"]
    rows = {row[0]: row for row in elements["rows"][1:]}
    assert rows["rod_x"][3] == "rod in tension (normal)"
    assert float(rows["rod_x"][2]) == pytest.approx(round(static.rods["rod"], 2))


def test_the_system_tables_name_every_mount_and_the_engine():
    system = pam.example("transverse-rod")
    tables = _read(system)
    mounts = tables[-1]["rows"]
    assert mounts[0][:2] == ["mount", "kind"]
    assert [row[:2] for row in mounts[1:]] == [["engine", "mount"], ["gearbox", "mount"],
                                                ["rod", "torque rod"]]
    powertrain = dict(row for row in tables[0]["rows"][1:])
    assert powertrain["mass [kg]"] == "160" and "4-cylinder" in powertrain["engine"]


@pytest.mark.parametrize("name", ["modes", "statics", "design", "decoupling", "fit"])
def test_to_pandas_gives_the_main_table_with_numbers_as_numbers(name):
    pandas = optional_import("pandas")
    result = RESULTS[name]()
    frame = result.to_pandas()
    main = result.tables()[0]
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(main.header) and len(frame) == len(main.rows)
    if name == "modes":
        np.testing.assert_allclose(frame["f [Hz]"], result.frequencies_hz)
        assert frame["f [Hz]"].dtype.kind == "f"
    if name == "statics":
        np.testing.assert_allclose(frame["z [mm]"].iloc[0], 1e3 * result.displacement[2])


def test_to_pandas_says_what_is_missing_without_pandas(monkeypatch):
    import builtins
    real = builtins.__import__

    def without_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("no pandas here")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", without_pandas)
    with pytest.raises(ImportError, match="to_pandas\\(\\) needs pandas.*pip install pandas"):
        pam.complex_modes(SYSTEM).to_pandas()
    with pytest.raises(TypeError, match="has no tables"):
        pam.harmonic_response(SYSTEM, [10.0]).to_pandas()


@pytest.mark.parametrize("rows, message", [
    (((1,),), "Table 'x': row 0 has 1 values for 2 columns ('a', 'b')"),
    (((1, 2), (1, 2, 3)), "row 1 has 3 values for 2 columns"),
])
def test_a_table_with_a_short_or_long_row_is_refused(rows, message):
    with pytest.raises(pam.ModelError, match=re.escape(message)):
        pam.Table("x", ("a", "b"), rows)
