"""System files: round trips, units, and every documented bad-input message."""

import re

import numpy as np
import pytest
from conftest import random_system, scaled_examples

import pt_active_mount as pam

GOOD = """
format = 2
name = "bench"
crank_axis = [0.0, 1.0, 0.0]

[body]
mass = "150 kg"
Ixx = "5 kg*m^2"
Iyy = 6.0
Izz = "7000000 kg*mm^2"
Ixy = "0.2 kg*m^2"
products_of_inertia = "integral"

[[mount]]
name = "front"
location = ["300 mm", "0 mm", "-0.1 m"]
angles = [15, "0 deg", "0.5 rad"]

[mount.x]
type = "rubber"
k = "112 N/mm"
c = "12 N*s/m"

[mount.z]
type = "active-hydraulic"
k_r = "200 N/mm"
A_r = "45 cm^2"
A_A = "17 cm^2"
C_1 = 3e-11
C_2 = "6e-10 m^5/N"
I_i = 2.5e6
R_i = "2e8 N*s/m^5"

[[mount]]
name = "left"
location = [-0.3, 0.25, 0.0]
[mount.z]
type = "rubber"
k = "280 N/mm"
c = 30
[mount.x]
type = "rational"
numerator = [2.0, 3.0e3, 2.0e6]
denominator = [1.0e-3, 1.0]
[mount.y]
type = "parallel-active"
passive = { type = "rubber", k = "100 N/mm", c = 20 }
actuator_numerator = [3e5]
actuator_denominator = [0.00166, 1.0]

[[mount]]
name = "right"
location = [-0.3, -0.25, 0.0]
[mount.x]
type = "hydraulic-coefficients"
alpha = [16.2, 103.0, 2590.0]
beta = [2.12e-7, 1.36e-6, 8.18e-4]
A_r = "4123 mm^2"
k_r = "127.4 N/mm"
[mount.y]
type = "rubber"
k = 1e5
[mount.z]
type = "hydraulic"
k_r = 2e5
A_r = 4.5e-3
C_1 = 3e-11
C_2 = 6e-10
I_i = 2.5e6
R_i = 2e8
m_r = "300 g"
"""


def test_units_are_converted_to_si():
    system = pam.parse_system(GOOD)
    assert system.crank_axis == (0.0, 1.0, 0.0)
    assert system.body.mass == 150.0
    np.testing.assert_allclose(system.body.inertia_tensor[2, 2], 7.0)
    np.testing.assert_allclose(system.body.inertia_tensor[0, 1], -0.2)  # integral convention
    front = system.mounts[0]
    np.testing.assert_allclose(front.location, (0.3, 0.0, -0.1))
    np.testing.assert_allclose(front.angles_deg, (15.0, 0.0, np.degrees(0.5)))
    assert front.x == pam.Rubber(112e3, 12.0)
    np.testing.assert_allclose(front.z.A_r, 45e-4)
    np.testing.assert_allclose(system.mounts[2].z.m_r, 0.3)
    assert system.active_mounts == ("front", "left")


@pytest.mark.parametrize("system", [pam.example(n) for n in pam.example_names()]
                         + [random_system(s) for s in (1, 2, 3)], ids=lambda s: s.name)
def test_round_trip_is_identical(system, tmp_path):
    path = tmp_path / "system.toml"
    pam.write_system(system, path)
    again = pam.read_system(path)
    assert again == system
    np.testing.assert_array_equal(pam.state_space(again).A, pam.state_space(system).A)


def test_round_trip_of_a_file_with_units():
    system = pam.parse_system(GOOD)
    assert pam.parse_system(pam.format_system(system)) == system


def replace_line(old, new):
    assert old in GOOD, old
    return GOOD.replace(old, new, 1)


BAD = [
    (replace_line('k = "112 N/mm"', 'k = "112 N"'),
     "mount[0] (front).x.k = '112 N': has dimension [mass] * [length] / [time] ** 2, "
     "expected that of N/m"),
    (replace_line('k = "112 N/mm"', 'k = "112 Nm/mmm"'), "k = '112 Nm/mmm': unknown unit"),
    (replace_line('k = "112 N/mm"', 'k = "112"'), "has no unit"),
    (replace_line('k = "112 N/mm"', "k = nan"), "x.k = nan: must be finite"),
    (replace_line('k = "112 N/mm"', "k = true"), "not a boolean"),
    (replace_line('k = "112 N/mm"', 'k = "-112 N/mm"'), "front).x: k = -112000.0: must be >= 0"),
    (replace_line('k = "112 N/mm"', 'stiffness = "112 N/mm"'), "unknown key(s) ['stiffness']"),
    (replace_line('c = "12 N*s/m"\n', 'c = "12 N*s/m"\ncolour = "red"\n'), "['colour']"),
    (replace_line('type = "rubber"\nk = "112', 'type = "bushing"\nk = "112'),
     "type = 'bushing': unknown; known types are"),
    (replace_line('R_i = "2e8 N*s/m^5"\n', ''), "(front).z: missing key(s) ['R_i']"),
    (replace_line('mass = "150 kg"\n', ''), "body: missing key(s) ['mass']"),
    (replace_line('mass = "150 kg"', 'mass = "-150 kg"'), "body: mass = -150.0: must be > 0"),
    (replace_line('Izz = "7000000 kg*mm^2"', 'Izz = 60'), "triangle inequality"),
    (replace_line('products_of_inertia = "integral"\n', ''), "products_of_inertia is missing"),
    (replace_line("format = 2", "format = 3"), "format = 3: this version reads format = 2"),
    (replace_line("format = 2", "format = 1"),
     "a format 1 file reads as format 2 once each mount's angles_deg is renamed angles"),
    (replace_line('format = 2\n', ''), "file: missing key(s) ['format']"),
    (replace_line('location = [-0.3, 0.25, 0.0]', 'location = [-0.3, 0.25]'),
     "location = [-0.3, 0.25]: must have 3 items"),
    (replace_line('name = "left"', 'name = "front"'), "mount names ['front']: must be unique"),
    (replace_line('name = "left"', 'name = "left mount"'), "must start with a letter"),
    (replace_line('crank_axis = [0.0, 1.0, 0.0]', 'crank_axis = [0.0, 2.0, 0.0]'),
     "crank_axis = (0.0, 2.0, 0.0): must be a unit vector"),
    (replace_line('numerator = [2.0, 3.0e3, 2.0e6]', 'numerator = [2.0, "3 kN", 2.0e6]'),
     "numerator[1] = '3 kN': coefficients must be plain numbers"),
    (replace_line('denominator = [1.0e-3, 1.0]', 'denominator = [-1.0e-3, 1.0]'),
     "must be stable"),
    (replace_line('[mount.x]\ntype = "rubber"', '[mount.w]\ntype = "rubber"'),
     "unknown key(s) ['w']"),
    (GOOD + "\n[[mount\n", "not valid TOML"),
    (replace_line("angles = [15,", "angles = [\"15 mm\","),
     "angles[0] = '15 mm': has dimension [length], expected that of deg"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_files_give_one_clear_message(text, message):
    with pytest.raises(pam.SystemFileError, match=re.escape(message)) as info:
        pam.parse_system(text, source="bad.toml")
    assert str(info.value).startswith("bad.toml: ")


def test_missing_and_non_utf8_files(tmp_path):
    with pytest.raises(pam.SystemFileError, match="nothing.toml: cannot be read"):
        pam.read_system(tmp_path / "nothing.toml")
    path = tmp_path / "latin.toml"
    path.write_bytes(b"name = \"\xe9\"")
    with pytest.raises(pam.SystemFileError, match="not UTF-8"):
        pam.read_system(path)


def test_system_file_errors_are_value_errors():
    assert issubclass(pam.SystemFileError, ValueError)
    with pytest.raises(pam.ModelTypeError, match="must be a MountingSystem"):
        pam.format_system("park-singh-active")


def test_tables_structural_damping_and_points_round_trip():
    table = pam.MeasuredStiffness((1.0, 10.0, 50.0), k=(2.8e5, 2.9e5, 3.1e5), c=(300.0, 250.0, 200.0),
                                  static_stiffness=2.7e5)
    polar = pam.MeasuredStiffness((2.0, 20.0), magnitude=(1e5, 1.2e5), loss_angle_deg=(5.0, 12.0),
                                  extrapolate=True)
    base = pam.example("park-singh-passive")
    mounts = [pam.Mount("m1", base.mounts[0].location, x=polar, y=pam.StructuralDamping(1e5, 0.1),
                        z=table)] + list(base.mounts[1:])
    system = base.replace(mounts=mounts, points={"sensor": (0.5, 0.0, 0.2)})
    text = pam.format_system(system)
    assert "[points]" in text and "extrapolate = true" in text
    assert pam.parse_system(text) == system


def test_table_with_units_in_a_file():
    text = GOOD.replace('''[mount.x]
type = "rubber"
k = "112 N/mm"
c = "12 N*s/m"''', '''[mount.x]
type = "table"
frequency_hz = ["1 Hz", 10, 50]
k = ["112 N/mm", "115 N/mm", "120 N/mm"]
c = [12, 11, 10]
static_stiffness = "110 N/mm"''') + '\n[points]\nhead = ["0.4 m", 0, "200 mm"]\n'
    system = pam.parse_system(text)
    table = system.mounts[0].x
    assert table.k == (112e3, 115e3, 120e3) and table.static_stiffness == 110e3
    assert system.points == {"head": (0.4, 0.0, 0.2)}
    with pytest.raises(pam.SystemFileError, match=re.escape("extrapolate = 'yes': must be true")):
        pam.parse_system(text.replace('static_stiffness = "110 N/mm"', 'extrapolate = "yes"'))


@pytest.mark.parametrize("text, hz", [
    ("60 rpm", 1.0), ("600 rpm", 10.0), ("6.283185307179586 rad/s", 1.0), ("360 deg/s", 1.0),
    ("2 turn/s", 2.0), ("10 Hz", 10.0), ("1.5 kHz", 1500.0), ("120 1/min", 2.0)])
def test_angular_frequencies_convert_to_hz_without_a_2_pi_error(text, hz):
    """pint drops the radian: 60 rpm must be 1 Hz (one turn per second), not 2 pi Hz."""
    from pt_active_mount.units import to_si

    np.testing.assert_allclose(to_si("f", text, "Hz"), hz, rtol=1e-12)


def test_a_measurement_in_rpm_reads_in_hz():
    table = pam.parse_measurement("frequency [rpm], k [N/mm], c [N*s/m]\n60, 280, 300\n"
                                  "600, 285, 290\n")
    np.testing.assert_allclose(table.f_hz, [1.0, 10.0], rtol=1e-12)


def test_an_element_allowed_to_be_active_round_trips_labelled():
    base = pam.example("park-singh-passive")
    active = pam.Rational([-30.0, 280e3], [1.0], allow_active=True)
    mounts = [pam.Mount("m1", base.mounts[0].location, x=base.mounts[0].x, y=base.mounts[0].y,
                        z=active)] + list(base.mounts[1:])
    system = base.replace(mounts=mounts)
    text = pam.format_system(system)
    assert text.count("allow_active = true") == 1 and "allow_active = false" not in text
    assert pam.parse_system(text) == system
    with pytest.warns(pam.NonPassiveWarning, match="allow_active=True"):
        pam.parse_system(text.replace("allow_active = true\n", ""))
    with pytest.raises(pam.SystemFileError, match="allow_active = 'yes': must be true or false"):
        pam.parse_system(text.replace("allow_active = true", 'allow_active = "yes"'))


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=40)


@settings(max_examples=scaled_examples(60), deadline=None)
@given(name=_TEXT.filter(bool), description=_TEXT)
def test_any_unicode_name_and_description_round_trip_exactly(name, description):
    system = pam.example("park-singh-passive").replace(name=name, description=description)
    again = pam.parse_system(pam.format_system(system))
    assert again.name == name and again.description == description


@pytest.mark.parametrize("text", ["Motor «V6» – 2.0 l", "😀", 'a"b\\c', "tab\there", "\x7f",
                                  "\x00", "\u2028", "line\nbreak\r\n"])
def test_awkward_strings_round_trip_through_a_file(text, tmp_path):
    system = pam.example("park-singh-passive").replace(name=text, description=text * 2)
    pam.write_system(system, tmp_path / "s.toml")
    again = pam.read_system(tmp_path / "s.toml")
    assert (again.name, again.description) == (text, text * 2)


def test_a_lone_surrogate_is_refused():
    with pytest.raises(pam.ModelError, match="lone surrogate"):
        pam.example("park-singh-passive").replace(name="a\ud800b")


# -- receivers ------------------------------------------------------------------------------

def _receivers():
    from test_receivers import ACTIVE, receiver_for
    modal = receiver_for(ACTIVE, seed=8)
    return ACTIVE, [modal, pam.LTIReceiver(modal.state_space(), name="body"),
                    pam.ReceptanceReceiver.from_receiver(modal, np.linspace(0.0, 60.0, 13))]


@pytest.mark.parametrize("kind", ["modal", "state-space", "receptance"])
def test_receivers_round_trip(kind, tmp_path):
    system, receivers = _receivers()
    receiver = receivers[["modal", "state-space", "receptance"].index(kind)]
    coupled = system.replace(receiver=receiver)
    path = tmp_path / "car.toml"
    pam.write_system(coupled, path)
    assert f'type = "{kind}"' in path.read_text()
    back = pam.read_system(path)
    assert back == coupled and type(back.receiver) is type(receiver)
    f = [5.0, 20.0]
    np.testing.assert_array_equal(pam.frf(back, f, method="direct").frdata,
                                  pam.frf(coupled, f, method="direct").frdata)
    if kind == "receptance":
        assert sorted(p.name for p in tmp_path.iterdir()) == ["car.receptance.npz", "car.toml"]
        with pytest.raises(pam.ModelError, match="measured receptance, which is not TOML"):
            pam.format_system(coupled)


RECEIVER_BASE = pam.format_system(pam.example("park-singh-passive"))


@pytest.mark.parametrize("table, message", [
    ('[receiver]\ntype = "flexible"', "receiver.type = 'flexible': must be one of"),
    ('[receiver]\ntype = "modal"\nfrequencies_hz = [30.0]\ndamping_ratios = [0.02]',
     "receiver: missing key(s) ['shapes']"),
    ('[receiver]\ntype = "modal"\nfrequencies_hz = [30.0]\ndamping_ratios = [0.02]\n'
     '[receiver.shapes]\nm1 = [[0.0], [0.0]]', "receiver.shapes.m1: has shape (2, 1); must be (3, 1)"),
    ('[receiver]\ntype = "modal"\nfrequencies_hz = ["30 Hz"]\ndamping_ratios = [0.02]\n'
     '[receiver.shapes]\nm9 = [[0.0], [0.0], [0.01]]', "shapes for mounts ['m9']"),
    ('[receiver]\ntype = "modal"\nfrequencies_hz = [30.0]\ndamping_ratios = [-0.5]\n'
     '[receiver.shapes]\nm1 = [[0.0], [0.0], [0.01]]', "damping_ratios[0] = -0.5"),
    ('[receiver]\ntype = "receptance"\nfile = "missing.npz"', "missing.npz: not a readable"),
    ('[receiver]\ntype = "state-space"\nnames = ["m1"]\nA = [[-1.0]]\nB = [[1.0, 0.0]]\n'
     'C = [[1.0], [0.0], [0.0]]', "receiver.B: has shape (1, 2); must be (1, 3)"),
])
def test_bad_receiver_tables(table, message, tmp_path):
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_system(RECEIVER_BASE + "\n" + table + "\n", "car.toml", str(tmp_path))


def test_several_bodies_round_trip(tmp_path):
    from test_body import TWO
    system = TWO.replace(mounts=[*TWO.mounts[:-1], pam.Mount(
        "b4", (0.4, -0.3, -0.35), z=pam.Rubber(1.2e6, 600.0), x=pam.Rubber(6e5, 300.0),
        y=pam.Rubber(6e5, 300.0), between=("subframe", "base"), base_location=(0.4, -0.3, -0.4))])
    path = tmp_path / "two.toml"
    pam.write_system(system, path)
    text = path.read_text()
    assert "[[placed_body]]" in text and 'between = ["subframe", "base"]' in text
    assert pam.read_system(path) == system


@pytest.mark.parametrize("extra, message", [
    ('[[placed_body]]\nname = "subframe"\nmass = 30.0\nIxx = 1.0\nIyy = 1.0\nIzz = 1.0',
     "placed_body[0] (subframe): missing key(s) ['cg']"),
    ('[[placed_body]]\nname = "subframe"\ncg = [0, 0]\nmass = 30.0\nIxx = 1.0\nIyy = 1.0\n'
     'Izz = 1.0', "placed_body[0] (subframe).cg = [0, 0]: must have 3 items"),
])
def test_bad_placed_bodies(extra, message):
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_system(RECEIVER_BASE + "\n" + extra + "\n")


def test_saving_never_replaces_another_receptance_beside_the_file(tmp_path):
    system, receivers = _receivers()
    coupled = system.replace(receiver=receivers[2])
    path = tmp_path / "car.toml"
    pam.write_system(coupled, path)
    pam.write_system(coupled, path)            # the same receptance: saved again, nothing refused
    beside = tmp_path / "car.receptance.npz"
    before = beside.read_bytes()
    other = pam.ReceptanceReceiver(receivers[2].f_hz, receivers[2].matrix * 2.0,
                                   receivers[2].names, receivers[2].name)
    old_text = path.read_text()
    with pytest.raises(pam.OutputError, match="car.receptance.npz exists and holds another "
                                               "receptance"):
        pam.write_system(coupled.replace(receiver=other), path)
    assert beside.read_bytes() == before and path.read_text() == old_text


def test_an_engine_reads_with_units_and_round_trips(tmp_path):
    import tomllib
    text = pam.format_system(pam.example("park-singh-passive")) + (
        '\n[engine]\ncylinders = 6\nstrokes = 4\nrpm = ["700 rpm", "100 Hz"]\n'
        'torque = "0.09 kN*m"\nmean_torque = 250\ngear_ratio = 4\n')
    system = pam.parse_system(text)
    engine = system.engine
    assert engine == pam.Engine(cylinders=6, strokes=4, rpm=(700.0, 6000.0), torque=90.0,
                                mean_torque=250.0, gear_ratio=4.0)
    # order 3 at 6000 rpm: 300 Hz; the mounts carry 4 x 250 N m
    assert engine.band_hz[1] == pytest.approx(300.0) and engine.carried_torque == 1000.0
    path = tmp_path / "six.toml"
    pam.write_system(system, path)
    assert tomllib.loads(path.read_text())["engine"] == {
        "cylinders": 6, "strokes": 4, "rpm": [700.0, 6000.0], "torque": 90.0,
        "mean_torque": 250.0, "gear_ratio": 4.0}
    assert pam.read_system(path) == system and pam.read_system(path).engine == engine
    assert system != system.replace(engine=None)


@pytest.mark.parametrize("table, message", [
    ("cylinders = 4.5", "engine.cylinders = 4.5: must be a whole number"),
    ("strokes = 3", "engine: strokes = 3: must be 2 or 4"),
    ("rpm = 800", "engine.rpm = 800: must be [idle, highest]"),
    ("rpm = [900, 800]", "engine: engine rpm[1] (highest) = 800.0: must be > 900"),
    ('torque = "60 N"', "engine.torque = '60 N': has dimension"),
    ("torque = 0", "engine: engine torque = 0.0: must be > 0"),
    ('gear_ratio = "3.9"', "engine.gear_ratio = '3.9': must be a plain number"),
    ("idle = 800", "engine: unknown key(s) ['idle']"),
])
def test_bad_engine_tables(table, message):
    text = pam.format_system(pam.example("park-singh-passive")) + f"\n[engine]\n{table}\n"
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_system(text)


@pytest.mark.parametrize("kwargs, error, message", [
    (dict(rpm=(800.0,)), pam.ModelTypeError, "engine rpm = (800.0,): must be a pair"),
    (dict(rpm=(0.0, 100.0)), pam.ModelError, "engine rpm[0] (idle) = 0.0: must be > 0"),
    (dict(mean_torque=float("nan")), pam.ModelError, "engine mean_torque = nan: must be finite"),
    (dict(gear_ratio=-1.0), pam.ModelError, "engine gear_ratio = -1.0: must be > 0"),
    (dict(cylinders=True), pam.ModelError, "cylinders = True: must be a whole number >= 1"),
])
def test_an_engine_refuses_what_no_engine_is(kwargs, error, message):
    with pytest.raises(error, match=re.escape(message)):
        pam.Engine(**kwargs)
    with pytest.raises(pam.ModelTypeError, match="engine = 'V6': must be an Engine"):
        pam.example("park-singh-passive").replace(engine="V6")


def test_a_rubber_mount_in_one_line():
    """``rates = [...]`` (and ``damping``) is the three rubber elements along x, y, z."""
    compact = pam.format_system(pam.example("park-singh-passive")).split("[[mount]]")[0] + "\n".join(
        f'[[mount]]\nname = "{m.name}"\nlocation = {list(m.location)}\n'
        'rates = ["112 N/mm", "112 N/mm", "280 N/mm"]\ndamping = [12, 12, "30 N*s/m"]\n'
        for m in pam.example("park-singh-passive").mounts)
    assert pam.parse_system(compact).mounts == pam.example("park-singh-passive").mounts
    rod = pam.parse_system(compact.replace('rates = ["112 N/mm", "112 N/mm", "280 N/mm"]\ndamping = '
                                    '[12, 12, "30 N*s/m"]', 'rates = ["700 N/mm", 0, 0]', 1))
    assert rod.mounts[0].is_rod and rod.mounts[0].x == pam.Rubber(700e3, 0.0)


@pytest.mark.parametrize("lines, message", [
    ('rates = [1e5, 1e5]', "rates = [100000.0, 100000.0]: must have 3 items"),
    ('rates = ["1 N", 1e5, 1e5]', "rates[0] = '1 N': has dimension"),
    ('rates = [-1e5, 1e5, 1e5]', "rates (x): k = -100000.0: must be >= 0"),
    ('damping = [1, 1, 1]', "damping: goes with rates"),
    ('rates = [1e5, 1e5, 1e5]\n[mount.z]\ntype = "rubber"\nk = 1e5\nc = 1',
     "rates gives every axis's rubber; it cannot go with [mount.z]"),
])
def test_bad_compact_rubber(lines, message):
    text = pam.format_system(pam.example("park-singh-passive"))
    head, first, *rest = text.split("[[mount]]")
    mount = '[[mount]]\nname = "m1"\nlocation = [0.318, -0.198, -0.094]\n' + lines + "\n"
    with pytest.raises(pam.SystemFileError, match=re.escape(message)):
        pam.parse_system(head + mount + "".join("[[mount]]" + r for r in rest))
