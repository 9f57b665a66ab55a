"""UFF files: pyuff writes known arrays and ours reads them back; ours is read by pyuff."""

import re

import control
import numpy as np
import pytest
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

pyuff = pytest.importorskip("pyuff")


def _write(path, sets):
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


def _nodes(numbers, xyz_mm):
    xyz = np.asarray(xyz_mm, dtype=float)
    return pyuff.prepare_2411(node_nums=np.array(numbers), def_cs=np.ones(len(numbers), int),
                              disp_cs=np.ones(len(numbers), int), color=np.ones(len(numbers), int),
                              x=xyz[:, 0], y=xyz[:, 1], z=xyz[:, 2])


ODD_TEMPERATURE = pyuff.prepare_164(units_code=1, units_description="SI, deg F", temp_mode=2,
                                    length=1.0, force=1.0, temp=1.8, temp_offset=255.372)
KN = pyuff.prepare_164(units_code=5, units_description="mm kN", temp_mode=1, length=1000.0,
                       force=1e-3, temp=1.0, temp_offset=273.15)
MM = pyuff.prepare_164(units_code=5, units_description="mm", temp_mode=1, length=1000.0,
                       force=1.0, temp=1.0, temp_offset=273.15)


@pytest.mark.parametrize("spec, kind, power", [(8, "receptance", 0), (11, "mobility", 1),
                                               (12, "accelerance", 2)])
def test_an_frf_pyuff_wrote_reads_back_in_si_and_converts_between_kinds(tmp_path, spec, kind,
                                                                          power):
    f = np.linspace(1.0, 50.0, 50)
    w = 2 * np.pi * f
    receptance = 1e-6 / (1 - (f / 20.0) ** 2 + 0.05j * f / 20.0)           # m/N
    written = receptance * (1j * w) ** power * 1e3                          # in mm units
    path = _write(tmp_path / "frf.uff", [MM, _nodes([1, 2], [[0, 0, 0], [100, 0, 0]]),
                                         pyuff.prepare_58(
        binary=0, func_type=4, rsp_node=2, rsp_dir=3, ref_node=1, ref_dir=-2,
        abscissa_spacing=1, abscissa_spec_data_type=18, ordinate_spec_data_type=spec,
        ordinate_len_unit_exp=1, orddenom_spec_data_type=13, orddenom_force_unit_exp=1,
        data=written, x=f)])
    data = rig.read_uff(path)
    assert data.nodes == {1: (0.0, 0.0, 0.0), 2: (0.1, 0.0, 0.0)}
    assert data.functions[0].kind == kind
    frd = data.frf("as measured")
    assert frd.output_labels == ["2:+Z"] and frd.input_labels == ["1:-Y"]
    np.testing.assert_allclose(frd.omega, w)
    np.testing.assert_allclose(np.asarray(frd.frdata)[0, 0], receptance * (1j * w) ** power,
                               rtol=1e-5)
    np.testing.assert_allclose(np.asarray(data.frf("receptance").frdata)[0, 0], receptance,
                               rtol=1e-5)


def test_modes_and_nodes_pyuff_wrote_read_back_as_measured_modes(tmp_path):
    shapes = np.array([[1.0, 0.2 + 0.1j], [0.5, -1.0], [0.0, 0.3]])          # node 1 x, y, z
    sets = [MM, _nodes([1], [[300.0, -200.0, 100.0]])]
    for k, (f, zeta) in enumerate([(10.0, 0.01), (25.0, 0.02)]):
        w = 2 * np.pi * f
        sets.append(pyuff.prepare_55(
            model_type=1, id1="mode", analysis_type=3, data_ch=2, spec_data_type=8,
            data_type=5, n_data_per_node=3, node_nums=np.array([1]), load_case=1,
            mode_n=k + 1, eig=complex(-zeta * w, w * np.sqrt(1 - zeta ** 2)), modal_a=1 + 0j,
            modal_b=0j, r1=shapes[0:1, k], r2=shapes[1:2, k], r3=shapes[2:3, k]))
    modes = rig.read_uff(_write(tmp_path / "modes.uff", sets)).modes
    np.testing.assert_allclose(modes.frequencies_hz, [10.0, 25.0], rtol=1e-5)
    np.testing.assert_allclose(modes.damping_ratios, [0.01, 0.02], rtol=1e-4)
    assert modes.dofs == ((1, 1), (1, 2), (1, 3))
    assert modes.coordinates == {1: (0.3, -0.2, 0.1)}
    np.testing.assert_allclose(modes.shapes, shapes / 1000.0, rtol=1e-5)   # mm -> m


def test_a_time_history_pyuff_wrote_reads_back_as_channels(tmp_path):
    t = np.arange(200) * 1e-3
    path = _write(tmp_path / "time.uff", [pyuff.prepare_58(
        binary=0, func_type=1, rsp_node=7, rsp_dir=3, ref_node=0, ref_dir=0,
        abscissa_spacing=1, abscissa_spec_data_type=17, ordinate_spec_data_type=12,
        orddenom_spec_data_type=0, data=np.sin(40 * t), x=t)])
    data = rig.read_uff(path).time()
    assert data.names == ("7:+Z",) and data.units == {"7:+Z": "m/s^2"}
    np.testing.assert_allclose(data["7:+Z"], np.sin(40 * t), rtol=1e-6, atol=1e-9)


def test_what_we_write_pyuff_reads_as_the_arrays(tmp_path):
    system = pam.example("park-singh-active")
    nodes = {1: (0.3, -0.2, 0.1), 2: (0.3, 0.2, 0.1)}
    dofs = [(n, d) for n in nodes for d in (1, 2, 3)]
    modes = pam.complex_modes(system)
    test = rig.MeasuredModes(modes.frequencies_hz, modes.damping_ratios,
                             rig.model_shapes(system, dofs, nodes), dofs, nodes)
    f = np.linspace(2.0, 40.0, 20)
    frd = rig.model_frfs(system, control.frd(np.zeros((2, 1, f.size)), 2 * np.pi * f,
                                             inputs=["1:+Z"], outputs=["2:+Z", "1:+Y"]), nodes)
    path = rig.write_uff(tmp_path / "model.uff", modes=test, frf=frd)
    sets = pyuff.UFF(str(path)).read_sets()
    assert [s["type"] for s in sets] == [151, 164, 2411] + [55] * 7 + [58] * 2
    assert sets[1]["length"] == 1.0 and sets[1]["force"] == 1.0
    np.testing.assert_allclose(sets[2]["x"], [0.3, 0.3])
    for k, record in enumerate(sets[3:10]):
        eig = record["eig"]
        np.testing.assert_allclose(abs(eig) / (2 * np.pi), modes.frequencies_hz[k], rtol=1e-5)
        np.testing.assert_allclose(np.column_stack([record["r1"], record["r2"], record["r3"]])
                                   .ravel(), test.shapes[:, k], rtol=1e-4,
                                   atol=1e-5 * np.abs(test.shapes[:, k]).max())
    record = sets[10]
    assert (record["rsp_node"], record["rsp_dir"], record["ref_node"], record["ref_dir"]) == \
        (2, 3, 1, 3)
    # displacement (8) over force (13), function type 4: a receptance as pyuff reads it
    assert (record["func_type"], record["ordinate_spec_data_type"],
            record["orddenom_spec_data_type"]) == (4, 8, 13)
    np.testing.assert_allclose(record["x"], f)
    np.testing.assert_allclose(record["data"], np.asarray(frd.frdata)[0, 0], rtol=1e-5)


def test_nothing_is_left_behind_when_a_write_fails(tmp_path):
    path = tmp_path / "kept.uff"
    path.write_text("before")
    bad = control.frd(np.ones((1, 1, 2)), [1.0, 2.0], inputs=["u"], outputs=["1:+Z"])
    with expect_error("frf input: signal 'u': not a DOF name '<node>:<direction>'"):
        rig.write_uff(path, frf=bad)
    assert path.read_text() == "before" and sorted(p.name for p in tmp_path.iterdir()) == \
        ["kept.uff"]


def _refused(message):
    return pytest.raises(pam.SystemFileError, match=re.escape(message))


def test_errors_name_the_file_the_dataset_and_the_field(tmp_path):
    path = _write(tmp_path / "bad.uff", [pyuff.prepare_58(
        binary=0, func_type=4, rsp_node=1, rsp_dir=3, ref_node=1, ref_dir=3,
        abscissa_spacing=1, abscissa_spec_data_type=18, ordinate_spec_data_type=15,
        orddenom_spec_data_type=13, data=np.ones(4) + 0j, x=np.arange(1.0, 5.0))])
    with _refused("bad.uff: dataset 0 (58): field 'ordinate_spec_data_type' = 15"):
        rig.read_uff(path)
    nodeless = _write(tmp_path / "nodeless.uff", [pyuff.prepare_55(
        model_type=1, id1="mode", analysis_type=2, data_ch=2, spec_data_type=8, data_type=2,
        n_data_per_node=3, node_nums=np.array([9]), load_case=1, mode_n=1, freq=10.0,
        modal_m=1.0, modal_damp_vis=0.01, modal_damp_his=0.0, r1=np.ones(1), r2=np.ones(1),
        r3=np.ones(1))])
    with _refused("nodeless.uff: dataset 0 (55): nodes [9] have no coordinates"):
        rig.read_uff(nodeless)
    (tmp_path / "text.uff").write_text("not a universal file\n")
    with _refused("text.uff: holds no UFF dataset"):
        rig.read_uff(tmp_path / "text.uff")
    with _refused("no such file"):
        rig.read_uff(tmp_path / "missing.uff")


def test_a_measured_receptance_becomes_a_receiver(tmp_path):
    f = np.linspace(1.0, 100.0, 12)
    H = np.array([[1e-7 * (1 + i + 3 * j) for j in range(3)] for i in range(3)])
    sets = [_nodes([4], [[0.0, 0.0, 0.0]])]
    for i in range(3):
        for j in range(3):
            sets.append(pyuff.prepare_58(
                binary=0, func_type=4, rsp_node=4, rsp_dir=i + 1, ref_node=4, ref_dir=j + 1,
                abscissa_spacing=1, abscissa_spec_data_type=18, ordinate_spec_data_type=8,
                ordinate_len_unit_exp=1, orddenom_spec_data_type=13, orddenom_force_unit_exp=1,
                data=np.full(f.size, H[i, j], dtype=complex), x=f))
    receiver = rig.read_uff(_write(tmp_path / "body.uff", sets)).receptance_receiver({4: "m1"})
    np.testing.assert_allclose(receiver.laplace_receptance(2j * np.pi * np.array([50.0]))[0], H,
                               rtol=1e-5)


def _time_set(values, spec, direction=0, node=7, binary=0, label="", exponents=(0, 0, 0)):
    t = np.arange(len(values)) * 1e-3
    record = pyuff.prepare_58(binary=binary, func_type=1, id1="channel", rsp_node=node,
                            rsp_dir=direction, ref_node=0, ref_dir=0, abscissa_spacing=1,
                            abscissa_spec_data_type=17, ordinate_spec_data_type=min(spec, 20),
                            ordinate_len_unit_exp=exponents[0],
                            ordinate_force_unit_exp=exponents[1],
                            ordinate_temp_unit_exp=exponents[2], ordinate_axis_units_lab=label,
                            orddenom_spec_data_type=0, data=np.asarray(values, dtype=float),
                            x=t)
    # pyuff's prepare_58 checks types up to 20; its writer takes 21 (sound pressure) as is
    return {**record, "ordinate_spec_data_type": spec}


@pytest.mark.parametrize("sets, quantity, unit, expected", [
    # a microphone: sound pressure, a scalar channel (direction 0), SI file
    ([_time_set([2000.0, -1000.0], 21)], "sound pressure", "Pa", [2000.0, -1000.0]),
    # the same pressure in a mm-N file, exponents given: 0.002 N/mm^2 is 2000 Pa
    ([MM, _time_set([0.002, -0.001], 15, exponents=(-2, 1, 0))], "pressure", "Pa",
     [2000.0, -1000.0]),
    # and without exponents, the quantity's own dimension (L^-2 F): the same
    ([MM, _time_set([0.002, -0.001], 15)], "pressure", "Pa", [2000.0, -1000.0]),
    # a voltage: a general ordinate labelled V, no length or force in it
    ([MM, _time_set([1.5, -0.5], 1, label="V")], "voltage", "V", [1.5, -0.5]),
    # a strain gauge: dimensionless
    ([MM, _time_set([1e-4, 2e-4], 3, direction=1)], "strain", "", [1e-4, 2e-4]),
    # a thermocouple in deg C under the 164's offset of 273.15
    ([MM, _time_set([20.0, 25.0], 5, exponents=(0, 0, 1))], "temperature", "K",
     [293.15, 298.15]),
    # a velocity in mm/s, binary 58b
    ([MM, _time_set([5.0, -2.0], 11, direction=3, binary=1)], "velocity", "m/s",
     [0.005, -0.002]),
    # a force in N in a mm-N file: unchanged
    ([MM, _time_set([10.0, 20.0], 13, direction=-3)], "force", "N", [10.0, 20.0]),
    # dataset 58's other force type (9) in a mm-N file: N, no length in it
    ([MM, _time_set([10.0, 20.0], 9, direction=2)], "force", "N", [10.0, 20.0]),
    # forces of both types in a file whose temperature factor is not 1: no temperature in them
    ([ODD_TEMPERATURE, _time_set([10.0, 20.0], 9, direction=2)], "force", "N", [10.0, 20.0]),
    ([ODD_TEMPERATURE, _time_set([10.0, 20.0], 13, direction=2)], "force", "N", [10.0, 20.0]),
    # a force in a kN file (force factor 1e-3): 0.01 kN is 10 N
    ([KN, _time_set([0.01, 0.02], 13, direction=-3)], "force", "N", [10.0, 20.0]),
    # a pressure in kN/mm^2: L^-2 F
    ([KN, _time_set([2e-6, -1e-6], 15)], "pressure", "Pa", [2000.0, -1000.0]),
], ids=["sound-pressure-scalar", "pressure-mm", "pressure-mm-no-exponents", "voltage",
        "strain", "temperature", "velocity-58b", "force", "force-9", "force-9-degF",
        "force-13-degF", "force-kN", "pressure-kN-mm"])
def test_every_ordinate_quantity_reads_in_its_own_si_unit(tmp_path, sets, quantity, unit,
                                                          expected):
    """Written by pyuff, read back: the quantity named as it is, scaled by dataset 164's
    factor to the power of its own dimension (2000 Pa once read back as 2.0 m)."""
    data = rig.read_uff(_write(tmp_path / "channels.uff", sets))
    [function] = data.functions
    assert (function.kind, function.quantity, function.unit) == ("time", quantity, unit)
    np.testing.assert_allclose(function.data, expected, rtol=1e-6)
    channels = data.time()
    [name] = channels.channels
    assert channels.units[name] == unit


def test_a_scalar_channel_is_named_by_its_node_and_s(tmp_path):
    data = rig.read_uff(_write(tmp_path / "mic.uff", [_time_set([1.0, 2.0], 21, node=12)]))
    assert list(data.time().channels) == ["12:S"] and rig.dof_name(12, 0) == "12:S"


@pytest.mark.parametrize("spec, words", [
    (0, "field 'ordinate_spec_data_type' = 0 (unknown): not a quantity"),
    (20, "field 'ordinate_spec_data_type' = 20: not a quantity"),      # an order axis
])
def test_an_ordinate_type_it_cannot_convert_is_refused_by_name(tmp_path, spec, words):
    path = _write(tmp_path / "odd.uff", [_time_set([1.0, 2.0], spec)])
    with pytest.raises(pam.SystemFileError, match=re.escape(words)):
        rig.read_uff(path)


def test_modes_whose_nodes_live_in_another_file_read_with_geometry(tmp_path):
    """A mode file without nodes, its geometry apart in mm (each file its own 164)."""
    geometry = _write(tmp_path / "geometry.uff", [MM, _nodes([1, 2], [[300.0, -200.0, 100.0],
                                                                     [-300.0, 200.0, 0.0]])])
    w = 2 * np.pi * 12.0
    mode = pyuff.prepare_55(model_type=1, id1="mode", analysis_type=3, data_ch=2,
                            spec_data_type=8, data_type=5, n_data_per_node=3,
                            node_nums=np.array([1, 2]), load_case=1, mode_n=1,
                            eig=complex(-0.02 * w, w), modal_a=1 + 0j, modal_b=0j,
                            r1=np.array([1.0, 0.5]), r2=np.array([0.0, 0.1]),
                            r3=np.array([0.2, -0.3]))
    modes_file = _write(tmp_path / "modes.uff", [mode])
    with pytest.raises(pam.SystemFileError, match=r"have no coordinates .*geometry="):
        rig.read_uff(modes_file)
    modes = rig.read_uff(modes_file, geometry=geometry).modes
    assert modes.coordinates == {1: (0.3, -0.2, 0.1), 2: (-0.3, 0.2, 0.0)}
    np.testing.assert_allclose(modes.frequencies_hz, [abs(complex(-0.02 * w, w)) / (2 * np.pi)],
                               rtol=1e-5)


def test_time_channels_are_written_as_what_they_are(tmp_path):
    """Volts as a general ordinate labelled V, pascals as pressure: pyuff reads the types."""
    channels = rig.ChannelData(np.arange(4) * 1e-3, {"3:S": np.ones(4), "4:S": np.ones(4),
                                                     "5:+Z": np.ones(4)},
                               {"3:S": "V", "4:S": "Pa", "5:+Z": "m/s^2"})
    path = rig.write_uff(tmp_path / "out.uff", time=channels)
    sets = pyuff.UFF(str(path)).read_sets()
    types = {(s["rsp_node"], s["rsp_dir"]): s["ordinate_spec_data_type"] for s in sets
             if s["type"] == 58}
    assert types == {(3, 0): 1, (4, 0): 15, (5, 3): 12}
    back = rig.read_uff(path).time()
    assert back.units == {"3:S": "V", "4:S": "Pa", "5:+Z": "m/s^2"}
    bad = rig.ChannelData(np.arange(4) * 1e-3, {"3:S": np.ones(4)}, {"3:S": "kg/s"})
    with expect_error("channel '3:S' is in 'kg/s', which dataset 58 has no data type for"):
        rig.write_uff(tmp_path / "bad.uff", time=bad)
    assert not (tmp_path / "bad.uff").exists()


@pytest.mark.parametrize("spec, values, unit, expected", [
    (8, [0.5, -0.25], "rad", [0.5, -0.25]),          # a rotation: radians, no length factor
    (13, [2000.0, 1000.0], "N m", [2.0, 1.0]),       # a moment in N mm: N m
])
def test_a_rotational_channel_reads_in_radians_and_newton_metres(tmp_path, spec, values, unit,
                                                                  expected):
    data = rig.read_uff(_write(tmp_path / "rot.uff", [MM, _time_set(values, spec, direction=4)]))
    [function] = data.functions
    assert function.unit == unit
    np.testing.assert_allclose(function.data, expected, rtol=1e-9)


@pytest.mark.parametrize("values, binary, id1", [
    (np.arange(7.0), 0, "Kanal Ä (non-ASCII header)"),      # a last line not filled, ASCII
    (np.arange(1.0, 12.0), 1, "binary 58b, 11 values"),
])
def test_the_field_s_awkward_datasets_read_whole(tmp_path, values, binary, id1):
    """As pyuff's own sample files have them (non_ascii_header.uff,
    time-history-not-all-columns-filled.uff, binary8byte.uff): every value read, in order."""
    record = {**_time_set(values, 12, direction=3, binary=binary), "id1": id1}
    # (pyuff reads no 58b written as the first dataset of a file: a 164 goes first)
    [function] = rig.read_uff(_write(tmp_path / "awkward.uff", [MM, record])).functions
    np.testing.assert_allclose(function.data, values / 1000.0, rtol=1e-6)   # mm/s^2 in
    assert function.unit == "m/s^2" and len(function.x) == len(values)


def test_a_geometry_that_is_not_a_path_is_refused(tmp_path):
    path = _write(tmp_path / "m.uff", [MM, _nodes([1], [[0.0, 0.0, 0.0]])])
    with pytest.raises(pam.ModelTypeError, match=r"geometry = 12: must be a file path"):
        rig.read_uff(path, geometry=12)
    with pytest.raises(pam.ModelTypeError, match=r"path = None: must be a file path"):
        rig.read_uff(None)


def _frf_set(response, reference, values, f=np.arange(1.0, 6.0)):
    return pyuff.prepare_58(binary=0, func_type=4, rsp_node=response[0], rsp_dir=response[1],
                            ref_node=reference[0], ref_dir=reference[1], abscissa_spacing=1,
                            abscissa_spec_data_type=18, ordinate_spec_data_type=8,
                            ordinate_len_unit_exp=1, orddenom_spec_data_type=13,
                            orddenom_force_unit_exp=1,
                            data=np.full(f.size, values, dtype=complex), x=f)


def _campaign_sets():
    sets = [MM, _nodes([1, 2], [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]])]
    return sets + [_frf_set((2, d), (1, 3), 1e-3 * (d + 1)) for d in (1, 2, 3, -1, -2, -3)]


@pytest.mark.parametrize("lost", [3, 5, 7])
@pytest.mark.parametrize("where", [0.02, 0.5, 0.98])
def test_a_truncated_file_is_an_error_naming_the_first_dataset_lost(tmp_path, lost, where):
    """The truth by construction: pyuff writes the first ``lost`` datasets alone and the
    whole file; the whole file cut inside dataset ``lost`` has lost it and every later one."""
    sets = _campaign_sets()
    whole = _write(tmp_path / "whole.uff", sets).read_bytes()
    head = _write(tmp_path / "head.uff", sets[:lost]).read_bytes()
    assert whole.startswith(head)
    size = len(_write(tmp_path / "one.uff", sets[:lost + 1]).read_bytes()) - len(head)
    cut = tmp_path / "cut.uff"
    cut.write_bytes(whole[:len(head) + max(1, int(where * size))])
    assert len(pyuff.UFF(str(cut)).read_sets()) == lost    # pyuff alone: a shorter file
    with _refused(f"cut.uff: dataset {lost} (58) has no closing '    -1' line: the file "
                  "ends inside it"):
        rig.read_uff(cut)
    with pytest.warns(pam.PartialFileWarning, match=f"dataset {lost} \\(58\\) has no closing"):
        data = rig.read_uff(cut, partial=True)
    assert len(data.functions) == lost - 2                 # the FRFs before the cut, whole
    assert data.nodes == {1: (0.0, 0.0, 0.0), 2: (0.1, 0.0, 0.0)}


def test_a_dataset_pyuff_cannot_read_or_text_outside_datasets_is_named(tmp_path):
    text = _write(tmp_path / "good.uff", _campaign_sets()).read_text()
    blocks = text.split("    -1\n    -1\n")
    assert len(blocks) == 8
    blocks[1] = blocks[1].replace("1.0000000000000000e+02", "1.00000000000XXXXXe+02")
    (tmp_path / "broken.uff").write_text("    -1\n    -1\n".join(blocks))
    with _refused("broken.uff: dataset 1 (2411) cannot be read by pyuff"):
        rig.read_uff(tmp_path / "broken.uff")
    with pytest.warns(pam.PartialFileWarning, match="dataset 1 \\(2411\\)"):
        assert rig.read_uff(tmp_path / "broken.uff", partial=True).nodes == {}
    stray = text.replace("    -1\n    -1\n", "    -1\nstray line of a lost dataset\n    -1\n", 1)
    (tmp_path / "stray.uff").write_text(stray)
    with _refused("stray.uff: text outside any dataset follows dataset 0 (164)"):
        rig.read_uff(tmp_path / "stray.uff")


def test_a_function_shorter_than_its_header_announces_is_refused(tmp_path):
    path = _write(tmp_path / "short.uff", [MM, _frf_set((2, 3), (1, 3), 1e-3)])
    lines = path.read_text().splitlines(keepends=True)
    k = next(i for i, line in enumerate(lines) if line.split()[:3] == ["6", "5", "1"])
    lines[k] = lines[k].replace("         6         5", "         6         6", 1)
    path.write_text("".join(lines))
    with _refused("short.uff: dataset 1 (58): holds 5 values where its header announces 6"):
        rig.read_uff(path)


def test_each_164_applies_to_the_datasets_after_it(tmp_path):
    """Nodes in mm under a mm 164, then nodes in m under an SI 164: each as its units say
    (the last 164 once applied to the whole file: the mm nodes came out 1000x too far)."""
    si = pyuff.prepare_164(units_code=1, units_description="SI", temp_mode=1, length=1.0,
                           force=1.0, temp=1.0, temp_offset=273.15)
    sets = [MM, _nodes([1], [[300.0, 0.0, 0.0]]), _frf_set((1, 3), (1, 3), 2.0),
            si, _nodes([2], [[-0.3, 0.0, 0.0]]), _frf_set((2, 3), (1, 3), 2.0)]
    data = rig.read_uff(_write(tmp_path / "two.uff", sets))
    assert data.nodes == {1: (0.3, 0.0, 0.0), 2: (-0.3, 0.0, 0.0)}
    first, second = (np.asarray(f.data) for f in data.functions)
    np.testing.assert_allclose(first.real, 2e-3)                 # 2 mm/N is 2e-3 m/N
    np.testing.assert_allclose(second.real, 2.0)
    assert data.units["length"] == 1000.0 and "1 later 164" in data.units["description"]


@pytest.mark.parametrize("value", ["NaN", "Inf", "1.0D+300", "0.0D+00", "-1.0D+03"])
def test_a_164_factor_that_is_not_finite_and_positive_is_refused(tmp_path, value):
    path = _write(tmp_path / "units.uff", [MM, _nodes([1], [[300.0, 0.0, 0.0]])])
    text = path.read_text()
    assert text.count("1.0000000000000000D+03") == 1
    path.write_text(text.replace("1.0000000000000000D+03", f"{value:>24}"))
    with _refused("units.uff: dataset 0 (164): unit factors must be"):
        rig.read_uff(path)


@pytest.mark.parametrize("sets, message", [
    ([_frf_set((2, 3), (1, 3), 1.0), _frf_set((2, 3), (1, 3), 2.0)],
     "dataset 1 (58): the FRF of 2:+Z over 1:+Z is also dataset 0"),
    ([MM, _time_set([1.0, 2.0], 12, direction=3), _time_set([3.0, 4.0], 12, direction=3)],
     "dataset 2 (58): the time channel 7:+Z is also dataset 1"),
    ([_nodes([1], [[0.0, 0.0, 0.0]]), _nodes([1], [[1.0, 0.0, 0.0]])],
     "dataset 1 (2411): node 1 is given twice (also in dataset 0"),
    ([_nodes([1, 1], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])],
     "dataset 0 (2411): node 1 is given twice"),
])
def test_a_duplicate_is_an_error_not_the_last_one_winning(tmp_path, sets, message):
    with _refused(message):
        rig.read_uff(_write(tmp_path / "twice.uff", sets))


def test_a_name_with_line_breaks_is_written_as_one_line_pyuff_reads(tmp_path):
    frd = control.frd(np.full((1, 1, 3), 1e-6 + 0j), 2 * np.pi * np.arange(1.0, 4.0),
                      inputs=["1:+Z"], outputs=["2:+Z"])
    path = rig.write_uff(tmp_path / "n.uff", frf=frd, name="line one\nline two\r\tend" + "x" * 99)
    [header] = [s for s in pyuff.UFF(str(path)).read_sets() if s["type"] == 151]
    assert header["model_name"].strip() == ("line one line two end" + "x" * 99)[:80]
    assert rig.read_uff(path).frf().frdata.shape == (1, 1, 3)


@pytest.mark.parametrize("bad, message", [
    (np.nan, "frf: 2:+Z over 1:+Z is (nan+0j) at 2 Hz; UFF 58 holds finite numbers"),
    (np.inf, "frf: 2:+Z over 1:+Z is (inf+0j) at 2 Hz"),
])
def test_nan_or_inf_in_an_frf_is_refused_and_nothing_written(tmp_path, bad, message):
    data = np.full((1, 1, 3), 1e-6 + 0j)
    data[0, 0, 1] = bad
    frd = control.frd(data, 2 * np.pi * np.arange(1.0, 4.0), inputs=["1:+Z"], outputs=["2:+Z"])
    with expect_error(message):
        rig.write_uff(tmp_path / "nan.uff", frf=frd)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("nodes, message, error", [
    ({1: (np.nan, 0.0, 0.0)}, "nodes: node 1 at (nan, 0.0, 0.0): must be three finite", "value"),
    ({1: (0.0, 0.0)}, "must be three finite coordinates", "value"),
    ({1.5: (0.0, 0.0, 0.0)}, "nodes: node 1.5: must be a whole number >= 1", "value"),
    ([(0.0, 0.0, 0.0)], "nodes = [(0.0, 0.0, 0.0)]: must be a dict", "type"),
])
def test_bad_nodes_are_refused_on_writing(tmp_path, nodes, message, error):
    with (expect_error(message) if error == "value" else
          pytest.raises(pam.ModelTypeError, match=re.escape(message))):
        rig.write_uff(tmp_path / "nodes.uff", nodes=nodes)
    assert list(tmp_path.iterdir()) == []


def test_an_os_error_while_writing_is_an_output_error_and_the_old_file_stays(tmp_path,
                                                                              monkeypatch):
    path = tmp_path / "kept.uff"
    path.write_text("before")
    import errno

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(pyuff.UFF, "write_sets", full)
    with pytest.raises(pam.OutputError, match="kept.uff'.*cannot be written \\(No space left"):
        rig.write_uff(path, nodes={1: (0.0, 0.0, 0.0)})
    assert path.read_text() == "before" and [p.name for p in tmp_path.iterdir()] == ["kept.uff"]
    with pytest.raises(pam.OutputError, match="does not exist"):
        rig.write_uff(tmp_path / "no" / "such.uff", nodes={1: (0.0, 0.0, 0.0)})


def test_negative_directions_are_written_as_given_and_modes_on_positive_axes(tmp_path):
    """pyuff reads what we wrote: an FRF along -Z over -X keeps its data and its signs of
    direction; a mode shape at (1, -3) is written as r3 = -shape (55 holds +x, +y, +z)."""
    f = np.arange(1.0, 4.0)
    data = (np.arange(3.0) + 1j)[None, None, :] * 1e-6
    frd = control.frd(data, 2 * np.pi * f, inputs=["1:-X"], outputs=["2:-Z"])
    modes = rig.MeasuredModes([10.0], [0.02], [[0.5], [-0.25]], [(1, -3), (1, 2)],
                              {1: (0.1, 0.2, 0.3)})
    path = rig.write_uff(tmp_path / "neg.uff", frf=frd, modes=modes)
    sets = pyuff.UFF(str(path)).read_sets()
    [frf] = [s for s in sets if s["type"] == 58]
    assert (frf["rsp_dir"], frf["ref_dir"]) == (-3, -1)
    np.testing.assert_allclose(frf["data"], data[0, 0], rtol=1e-9)
    [mode] = [s for s in sets if s["type"] == 55]
    np.testing.assert_allclose([mode["r1"][0], mode["r2"][0], mode["r3"][0]],
                               [0.0, -0.25, -0.5], rtol=1e-6)
    back = rig.read_uff(path)
    assert back.frf().output_labels == ["2:-Z"]
    np.testing.assert_allclose(back.modes.shapes[[2, 1], 0], [-0.5, -0.25], rtol=1e-6)


def test_an_frf_over_a_moment_reads_in_si_with_its_unit(tmp_path):
    """In a mm-N file: a rotation (rad) over a moment (N mm) and a translation (mm) over a
    moment; SI is rad/(N m) = 1000 x the file's number, m/(N m) = the file's number."""
    f = np.arange(1.0, 4.0)
    rot = {**_frf_set((2, 5), (1, 4), 2e-6, f), "ordinate_len_unit_exp": 0,
           "orddenom_len_unit_exp": 1}
    trans = {**_frf_set((2, 3), (1, 4), 3e-6, f), "orddenom_len_unit_exp": 1}
    data = rig.read_uff(_write(tmp_path / "moment.uff", [MM, rot, trans]))
    first, second = data.functions
    np.testing.assert_allclose(first.data.real, 2e-6 * 1000.0)
    np.testing.assert_allclose(second.data.real, 3e-6)
    assert (first.unit, second.unit) == ("rad/(N m)", "m/(N m)")
    assert data.frf_unit == "SI"


def test_six_component_mode_shapes_read_with_rotations_unscaled(tmp_path):
    w = 2 * np.pi * 15.0
    r = {f"r{k}": np.array([float(k)]) for k in range(1, 7)}
    mode = pyuff.prepare_55(model_type=1, id1="mode", analysis_type=3, data_ch=3,
                            spec_data_type=8, data_type=5, n_data_per_node=6,
                            node_nums=np.array([1]), load_case=1, mode_n=1,
                            eig=complex(-0.01 * w, w), modal_a=1 + 0j, modal_b=0j, **r)
    modes = rig.read_uff(_write(tmp_path / "six.uff", [MM, _nodes([1], [[0.0, 0.0, 0.0]]),
                                                        mode])).modes
    assert modes.dofs == tuple((1, k) for k in range(1, 7))
    np.testing.assert_allclose(modes.shapes[:, 0], [1e-3, 2e-3, 3e-3, 4.0, 5.0, 6.0],
                               rtol=1e-6)


@pytest.mark.parametrize("spec, kind", [(11, "mobility"), (12, "accelerance")])
def test_an_frf_from_0_hz_is_not_silently_nan_as_a_receptance(tmp_path, spec, kind):
    f = np.arange(0.0, 5.0)
    record = {**_frf_set((2, 3), (1, 3), 1e-3, f), "ordinate_spec_data_type": spec}
    data = rig.read_uff(_write(tmp_path / "dc.uff", [record]))
    with expect_error(f"kind = 'receptance': {tmp_path / 'dc.uff'}: dataset 0 (58): the "
                      f"{kind} at 0 Hz has no receptance"):
        data.frf("receptance")
    as_measured = np.asarray(data.frf("as measured").frdata)
    np.testing.assert_allclose(as_measured[0, 0], 1e-3)
    higher = np.asarray(data.frf("accelerance").frdata)[0, 0]    # multiplying is fine at 0
    np.testing.assert_allclose(higher, 1e-3 * (2j * np.pi * f) ** (spec == 11), atol=0)


@pytest.mark.parametrize("response, reference, unit", [
    (1, 1, "m/N"), (3, 3, "m/N"), (-3, 2, "m/N"), (3, -3, "m/N"), (4, 3, "rad/N"),
    (3, 4, "m/(N m)"), (-6, -5, "rad/(N m)"), (2, 6, "m/(N m)"),
])
def test_each_frf_carries_the_unit_of_its_directions(tmp_path, response, reference, unit):
    """Translations 1..3 (either sign) in m and over N; rotations 4..6 in rad, over N m."""
    data = rig.read_uff(_write(tmp_path / "u.uff", [_frf_set((2, response), (1, reference),
                                                             1e-6)]))
    assert data.functions[0].unit == unit and data.frf_unit == unit


def test_the_table_of_a_file_says_what_it_holds(tmp_path):
    sets = _campaign_sets()
    data = rig.read_uff(_write(tmp_path / "t.uff", sets))
    text = data.table()
    assert text == data.tables()[0].text()
    rows = dict(data.tables()[0].rows)
    assert rows["nodes"] == 2 and rows["receptance functions (58)"] == 6
    assert rows["units"] == "mm" and "t.uff" in text
    bare = rig.read_uff(_write(tmp_path / "si.uff", [_frf_set((2, 3), (1, 3), 1.0)]))
    assert dict(bare.tables()[0].rows)["units"] == "SI (no dataset 164: taken as SI)"


def test_spectra_are_written_as_function_type_12_that_pyuff_reads_back(tmp_path):
    """Operational responses: pyuff writes no type 12, so they are written as 0 and retyped;
    pyuff reads the file back as spectra with the data and the signed directions given."""
    import control
    import pyuff
    f = np.linspace(5.0, 80.0, 76)
    y = (np.arange(1, 4)[:, None] * np.exp(1j * f / 10.0)[None]) * 1e-4
    spectra = control.frd(y[:, None], 2 * np.pi * f, inputs=["operation"],
                          outputs=["1:+X", "2:-Z", "3:+Y"])
    path = rig.write_uff(tmp_path / "s.uff", spectra=spectra, spectra_unit="m/s^2",
                         nodes={1: (0, 0, 0), 2: (1, 0, 0), 3: (0, 1, 0)})
    sets = [s for s in pyuff.UFF(str(path)).read_sets() if s["type"] == 58]
    assert [s["func_type"] for s in sets] == [12, 12, 12]
    assert [s["rsp_dir"] for s in sets] == [1, -3, 2] and [s["ref_dir"] for s in sets] == [0] * 3
    assert [s["ordinate_spec_data_type"] for s in sets] == [12] * 3
    np.testing.assert_allclose(np.array([s["data"] for s in sets]), y, rtol=1e-9)
    read = rig.read_uff(path)
    np.testing.assert_allclose(np.asarray(read.spectra().frdata), y[:, None], rtol=1e-9)
    assert read.spectrum_units == {"1:+X": "m/s^2", "2:-Z": "m/s^2", "3:+Y": "m/s^2"}
    assert read.frf_kind is None                       # spectra are not FRFs
    with pytest.raises(pam.SystemFileError, match="holds no FRF"):
        read.frf()
    with pytest.raises(pam.ModelError, match="not in"):
        read.spectra(["9:+Z"])


def test_a_spectrum_given_twice_is_refused(tmp_path):
    import control
    f = np.linspace(5.0, 80.0, 10)
    spectra = control.frd(np.ones((1, 1, 10)) + 0j, 2 * np.pi * f, inputs=["u"],
                          outputs=["1:+X"])
    once = rig.write_uff(tmp_path / "a.uff", spectra=spectra, nodes={1: (0, 0, 0)})
    text = once.read_text()
    block = text[text.index("    -1\n    58"):]
    (tmp_path / "twice.uff").write_text(text + block)
    with pytest.raises(pam.SystemFileError, match="the spectrum 1:[+]X is also dataset"):
        rig.read_uff(tmp_path / "twice.uff")


def test_spectra_in_mm_read_in_metres(tmp_path):
    import pyuff

    from pt_active_mount.rig.uff import _SPECTRUM_ID, _spectrum_types
    f = np.linspace(5.0, 80.0, 10)
    data = (1.0 + 2.0j) * np.ones(10)                                  # mm
    sets = [pyuff.prepare_164(units_code=5, units_description="mm", temp_mode=1,
                              length=1000.0, force=1.0, temp=1.0, temp_offset=273.15),
            pyuff.prepare_58(binary=0, func_type=0, id1=f"{_SPECTRUM_ID} 1:+Z", rsp_node=1,
                             rsp_dir=3, ref_node=0, ref_dir=0, abscissa_spacing=1,
                             abscissa_spec_data_type=18, ordinate_spec_data_type=8,
                             orddenom_spec_data_type=0, data=data, x=f)]
    pyuff.UFF(str(tmp_path / "mm.uff")).write_sets(sets, mode="overwrite")
    (tmp_path / "mm.uff").write_bytes(_spectrum_types((tmp_path / "mm.uff").read_bytes()))
    read = rig.read_uff(tmp_path / "mm.uff")
    np.testing.assert_allclose(np.asarray(read.spectra().frdata)[0, 0], data / 1000.0)
    assert read.spectrum_units == {"1:+Z": "m"}


def test_tpa_reads_channels_and_references_in_either_sense(tmp_path):
    """A -X accelerometer or a force along -Y: the data negated, the motions and FRFs alike."""
    import control
    vehicle = rig.read_uff(rig.sample_campaign()["vehicle"])
    mounts = {"m1": (11, 101), "m2": (12, 102)}
    spectra, frf = vehicle.spectra(), vehicle.frf()
    flip_out = {"11:+X": "11:-X", "101:+Y": "101:-Y"}
    flip_in = {"101:+Y": "101:-Y", "102:+Z": "102:-Z"}
    outputs = [flip_out.get(o, o) for o in spectra.output_labels]
    signs = np.array([-1.0 if o in flip_out else 1.0 for o in spectra.output_labels])
    flipped_spectra = control.frd(np.asarray(spectra.frdata) * signs[:, None, None],
                                  spectra.omega, inputs=["operation"], outputs=outputs)
    inputs = [flip_in.get(i, i) for i in frf.input_labels]
    column = np.array([-1.0 if i in flip_in else 1.0 for i in frf.input_labels])
    flipped_frf = control.frd(np.asarray(frf.frdata) * column[None, :, None], frf.omega,
                              inputs=inputs, outputs=list(frf.output_labels))
    path = rig.write_uff(tmp_path / "flipped.uff", spectra=flipped_spectra, frf=flipped_frf,
                         nodes=vehicle.nodes)
    flipped = rig.read_uff(path)
    for a, b in zip(rig.mount_motions(vehicle, mounts), rig.mount_motions(flipped, mounts)):
        if isinstance(a, dict):
            for mount in a:
                np.testing.assert_allclose(b[mount], a[mount], rtol=1e-9)
    np.testing.assert_allclose(np.asarray(rig.path_frf(flipped, mounts, ["301:+Z"]).frdata),
                               np.asarray(rig.path_frf(vehicle, mounts, ["301:+Z"]).frdata),
                               rtol=1e-9)


def test_what_the_reader_skips_it_says(tmp_path):
    """Coherence and auto spectra (58 types 6 and 2) and elements (2412) are not read; the
    data and its table list them, so nothing is lost silently."""
    import pyuff
    f = np.linspace(1.0, 10.0, 10)
    sets = [pyuff.prepare_2411(node_nums=np.array([1, 2]), def_cs=np.ones(2, dtype=int),
                               disp_cs=np.ones(2, dtype=int), color=np.ones(2, dtype=int),
                               x=np.zeros(2), y=np.zeros(2), z=np.array([0.0, 1.0])),
            pyuff.prepare_2412(element_nums=np.array([1]), fe_descriptor=np.array([11]),
                               phys_table=np.array([1]), mat_table=np.array([1]),
                               color=np.array([1]), num_nodes=np.array([2]),
                               nodes_nums=[np.array([1, 2])])]
    for func_type in (6, 2):
        sets.append(pyuff.prepare_58(binary=0, func_type=func_type, rsp_node=1, rsp_dir=3,
                                     ref_node=2, ref_dir=3, abscissa_spacing=1,
                                     abscissa_spec_data_type=18, ordinate_spec_data_type=1,
                                     orddenom_spec_data_type=0, data=np.ones(10), x=f))
    pyuff.UFF(str(tmp_path / "skip.uff")).write_sets(sets, mode="overwrite")
    data = rig.read_uff(tmp_path / "skip.uff")
    assert data.skipped == ((1, "dataset 2412"), (2, "dataset 58 of function type 6 (coherence)"),
                            (3, "dataset 58 of function type 2 (auto spectrum)"))
    assert "not read: dataset 58 of function type 6 (coherence)" in data.table()
    assert len(data.nodes) == 2 and data.functions == ()
