"""Modes from measured FRFs: LSCF poles, stabilisation, selection, LSFD shapes and scaling,
each against a system whose modes are known in closed form, and the shipped campaign's truth."""

import sys
import pathlib

import control
import numpy as np
import pytest
import scipy.linalg
from conftest import expect_error

import pt_active_mount as pam
from pt_active_mount import rig

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import campaign  # noqa: E402

#: A three-mass chain on springs, proportional damping: the modes are those of (K, M) exactly.
MASSES = np.array([2.0, 1.5, 1.0])
SPRINGS = np.array([4.0e4, 3.0e4, 2.0e4])
NODES = {1: (0.0, 0.0, 0.0), 2: (0.5, 0.0, 0.0), 3: (1.0, 0.0, 0.0)}
F_HZ = np.arange(1.0, 60.0001, 0.1)


def _chain():
    M = np.diag(MASSES)
    k1, k2, k3 = SPRINGS
    K = np.array([[k1 + k2, -k2, 0.0], [-k2, k2 + k3, -k3], [0.0, -k3, k3]])
    C = 2e-4 * K + 0.8 * M                                # Rayleigh: real normal modes
    w2, phi = scipy.linalg.eigh(K, M)                      # phi^T M phi = I
    w_n = np.sqrt(w2)
    zeta = 0.5 * (2e-4 * w_n + 0.8 / w_n)
    return M, C, K, w_n / (2 * np.pi), zeta, phi


def _frd(responses, references, kind="receptance", noise=0.0, seed=0, f_hz=F_HZ):
    """The chain's FRFs, named '<node>:<direction>' (all along +Z, sign from the direction)."""
    M, C, K, *_ = _chain()
    w = 2 * np.pi * f_hz
    H = np.linalg.inv(K[None] - w[:, None, None] ** 2 * M[None] + 1j * w[:, None, None] * C[None])
    data = np.empty((len(responses), len(references), w.size), dtype=complex)
    for a, (n, d) in enumerate(responses):
        for b, (m, e) in enumerate(references):
            data[a, b] = np.sign(d) * np.sign(e) * H[:, n - 1, m - 1]
    data = data * (1j * w) ** {"receptance": 0, "mobility": 1, "accelerance": 2}[kind]
    rng = np.random.default_rng(seed)
    data = data + noise * np.abs(data) / np.sqrt(2) * (rng.standard_normal(data.shape) +
                                                       1j * rng.standard_normal(data.shape))
    return control.frd(data, w, inputs=[rig.dof_name(*r) for r in references],
                       outputs=[rig.dof_name(*r) for r in responses])


RESPONSES = [(1, 3), (2, 3), (3, 3)]


@pytest.mark.parametrize("kind", ["receptance", "mobility", "accelerance"])
def test_noise_free_frfs_give_the_closed_form_modes_scaled_to_unit_modal_mass(kind):
    *_, f_true, zeta_true, phi = _chain()
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)], kind), NODES, kind=kind)
    np.testing.assert_allclose(ema.modes.frequencies_hz, f_true, rtol=1e-8)
    np.testing.assert_allclose(ema.modes.damping_ratios, zeta_true, rtol=1e-6)
    assert ema.scaled and ema.driving_points == ((1, 3),) * 3
    shapes = ema.modes.shapes
    signs = np.sign(phi[0])                                 # the driving point's sense: +
    np.testing.assert_allclose(shapes, phi * signs, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ema.mpc(), 1.0, atol=1e-10)  # real normal modes
    assert ema.error < 1e-8
    check = ema.synthesized()
    np.testing.assert_allclose(np.asarray(check.frdata), np.asarray(ema.frf.frdata), rtol=1e-7)


@pytest.mark.parametrize("response, reference", [((2, -3), (2, 3)), ((2, -3), (2, -3)),
                                                 ((2, 3), (2, -3))])
def test_a_driving_point_measured_in_either_sense_scales_the_same_shapes(response, reference):
    *_, f_true, _, phi = _chain()
    plus = rig.identify_modes(_frd(RESPONSES, [(2, 3)]), NODES, kind="receptance")
    other = rig.identify_modes(_frd([(1, 3), response, (3, 3)], [reference]), NODES,
                               kind="receptance")
    np.testing.assert_allclose(other.modes.frequencies_hz, f_true, rtol=1e-8)
    assert other.modes.dofs == ((1, 3), response, (3, 3)) and other.scaled
    # a row measured along -Z is the +Z row negated, and a reference along -Z turns the
    # whole shape over (each shape's sign is set by its driving point)
    flip = np.array([[1.0], [np.sign(response[1])], [1.0]]) * np.sign(reference[1])
    np.testing.assert_allclose(other.modes.shapes, flip * plus.modes.shapes, rtol=1e-6,
                               atol=1e-9)
    np.testing.assert_allclose(plus.modes.shapes.imag, 0.0, atol=1e-9)   # real normal modes
    np.testing.assert_allclose(np.abs(plus.modes.shapes), np.abs(phi), rtol=1e-6, atol=1e-9)


def test_noisy_frfs_give_the_modes_within_the_noise():
    *_, f_true, zeta_true, phi = _chain()
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3), (3, 3)], noise=0.02, seed=3), NODES,
                             kind="receptance")
    assert ema.modes.frequencies_hz.size == 3
    np.testing.assert_allclose(ema.modes.frequencies_hz, f_true, rtol=1e-3)
    np.testing.assert_allclose(ema.modes.damping_ratios, zeta_true, rtol=0.03)
    assert np.all(np.diag(rig.mac(ema.modes.shapes, phi)) > 0.999)
    np.testing.assert_allclose(np.abs(ema.modes.shapes), np.abs(phi), rtol=0.03, atol=2e-3)
    assert 0.005 < ema.error < 0.03                          # 2 % noise: the fit is the noise


def test_the_campaign_s_frfs_give_the_true_system_s_modes():
    data = rig.read_uff(rig.sample_campaign()["uff"])
    ema = rig.identify_modes(data, band_hz=(3, 60))
    truth = pam.complex_modes(campaign.true_system())
    np.testing.assert_allclose(ema.modes.frequencies_hz, truth.frequencies_hz, rtol=5e-4)
    np.testing.assert_allclose(ema.modes.damping_ratios, truth.damping_ratios, rtol=0.02)
    pairs = rig.correlate_modes(campaign.true_system(), ema.modes)
    assert len(pairs.pairs) == 7 and pairs.pair_mac.min() > 0.998
    assert not ema.scaled                                   # no reference is a response
    assert ema.kind == "accelerance"                        # as measured, fitted as receptance
    np.testing.assert_allclose(np.abs(ema.modes.shapes).max(axis=0), 1.0)


def test_the_stabilisation_marks_a_mode_stable_from_the_order_that_holds_it():
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance")
    assert ema.orders == tuple(range(2, 49, 2))
    f_true = _chain()[3]
    for order, poles, codes in zip(ema.orders, ema.poles, ema.codes):
        if order < 6:                                       # three pairs need order 6
            assert poles.size < 3
            continue
        error = [np.min(np.abs(np.abs(poles) / (2 * np.pi) / f - 1)) for f in f_true]
        nearest = [codes[np.argmin(np.abs(np.abs(poles) / (2 * np.pi) - f))] for f in f_true]
        assert max(error) < (3e-3 if order == 6 else 1e-4 if order <= 10 else 1e-6 if order <= 12
                             else 1e-7), order
        assert nearest == ([0, 0, 0] if order == 6 else [4, 4, 4]) or order == 8, order
    assert min(ema.stable_orders) >= 20


def test_a_mode_below_the_band_is_the_lower_residual():
    """The 11.5 Hz mode below a 20-60 Hz band acts as a mass line, L / (j w)^2."""
    *_, f_true, zeta_true, _ = _chain()
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                             band_hz=(20.0, 60.0))
    np.testing.assert_allclose(ema.modes.frequencies_hz, f_true[1:], rtol=1e-4)
    # phi phi^T / (w1^2 - w^2) ~ -phi_1^2 / w^2 = L / (j w)^2 with L = phi_1^2 > 0 at the
    # driving point; the fit error is 0.5 % (5 % with L / (j w), a wrong residual's)
    assert ema.error < 0.01 and ema.lower[0, 0] > 0


def test_the_stabilisation_asks_frequency_damping_and_shape_of_a_pole():
    from pt_active_mount.rig.modal_analysis import _select, _stability
    tolerances = dict(rig.STABILISATION_TOLERANCES)
    pole = -0.5 + 2j * np.pi * 10.0
    shape, other = np.array([[1.0], [0.0]]), np.array([[0.0], [1.0]])
    found = [(np.array([pole]), shape), (np.array([pole]), other),
             (np.array([pole * 1.001]), other), (np.array([pole.real * 1.5 + 1j * pole.imag]),
                                                 other)]
    codes = _stability(found, tolerances)
    assert [int(c[0]) for c in codes] == [0, 2, 4, 3]     # new; damping, not shape; all; shape
    # a group counts the orders it is stable at, not its poles: two at one order are one
    twice = [(np.array([pole, pole * 1.0005]), np.hstack([shape, shape]))] * 3
    codes = _stability(twice, tolerances)                  # stable at orders 4 and 6
    chosen = _select(twice, codes, (2, 4, 6), (5.0, 20.0), 0.3, 2, tolerances["frequency"])
    assert len(chosen) == 1 and chosen[0][2] == 2
    assert _select(twice, codes, (2, 4, 6), (5.0, 20.0), 0.3, 3, tolerances["frequency"]) == []


def test_pure_noise_has_no_mode():
    rng = np.random.default_rng(1)
    w = 2 * np.pi * F_HZ
    frd = control.frd(rng.standard_normal((2, 1, w.size)) + 1j * rng.standard_normal(
        (2, 1, w.size)), w, inputs=["1:+Z"], outputs=["1:+Z", "2:+Z"])
    with pytest.raises(pam.ModelError, match="no pole is stable"):
        rig.identify_modes(frd, NODES, kind="receptance")


def test_the_modes_go_to_the_uff_file_and_back():
    import pyuff
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance")
    path = rig.write_uff(pathlib.Path(pytest.importorskip("tempfile").mkdtemp()) / "m.uff",
                         modes=ema.modes)
    sets = [s for s in pyuff.UFF(str(path)).read_sets() if s["type"] == 55]
    assert len(sets) == 3
    eig = np.array([s["eig"] for s in sets])                # lambda = -zeta w + j w_d, rad/s
    np.testing.assert_allclose(np.abs(eig) / (2 * np.pi), ema.modes.frequencies_hz, rtol=1e-5)
    np.testing.assert_allclose(-eig.real / np.abs(eig), ema.modes.damping_ratios, rtol=1e-4)


@pytest.mark.parametrize("call, message", [
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES),
     "kind = None: say what the FRFs are"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), kind="receptance"),
     "coordinates = None"),
    (lambda: rig.identify_modes(rig.read_uff(rig.sample_campaign()["uff"]), kind="receptance"),
     "a UffData brings its nodes"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                                max_order=7), "max_order = 7: must be an even"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                                band_hz=(10, 12)), "21 frequencies inside, fewer than"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                                tolerances={"mac": 1.5}), "tolerances['mac'] = 1.5"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                                tolerances={"freq": 0.1}), "['freq'] not known"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance",
                                min_stable=40), "min_stable = 40"),
    (lambda: rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="displacement"),
     "kind = 'displacement'"),
])
def test_bad_input_is_named(call, message):
    with expect_error(message):
        call()


def test_a_zero_frf_is_named():
    frd = _frd(RESPONSES, [(1, 3)])
    data = np.array(frd.frdata)
    data[1, 0] = 0.0
    frd = control.frd(data, frd.omega, inputs=frd.input_labels, outputs=frd.output_labels)
    with expect_error("2:+Z over 1:+Z is zero"):
        rig.identify_modes(frd, NODES, kind="receptance")


def test_the_result_is_read_only_and_shows_one_table():
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance")
    with pytest.raises(ValueError):
        ema.residues[0, 0, 0] = 1.0
    text = ema.table()
    assert text.splitlines()[0].startswith("EMA: 3 modes from 3 x 1 FRFs, 1-60 Hz")
    assert "unit modal mass (1:+Z)" in text
    assert ema.as_dict()["scaled"] is True


# -- the same FRFs through sdypy-EMA (LSCF + LSFD), in the peers' venv -----------------------
_SDYPY = r'''
import json, sys, warnings
import numpy as np
import sdypy.EMA as EMA
warnings.simplefilter("ignore")
data = np.load(sys.argv[1])
ours = json.loads(sys.argv[2])
model = EMA.Model(frf=data["frf"], freq=data["f"], lower=float(data["band"][0]),
                  upper=float(data["band"][1]), pol_order_high=int(data["order"]),
                  frf_form=str(data["kind"]))
model.get_poles(show_progress=False)
# hand-picked at the highest order: the pole nearest each of the package's frequencies
# (sdypy's select_closest_poles returns one pole twice for the 10.24/10.50 Hz pair)
order = len(model.all_poles) - 1
indices = [[order, int(np.argmin(np.abs(model.pole_freq[order] - f)))] for f in ours]
model.pole_ind = np.asarray(indices, dtype=int)
model.nat_freq = np.array([model.pole_freq[o][k] for o, k in indices])
model.nat_xi = np.array([model.pole_xi[o][k] for o, k in indices])
_, A = model.get_constants(whose_poles="own", FRF_ind="all")
print(json.dumps({"f": model.nat_freq.tolist(), "zeta": model.nat_xi.tolist(),
                  "A": [A.real.tolist(), A.imag.tolist()]}))
'''


def test_sdypy_ema_finds_the_same_modes_in_the_campaign(tmp_path):
    import json
    import subprocess

    from conftest import peer_python
    python = peer_python()
    data = rig.read_uff(rig.sample_campaign()["uff"])
    ema = rig.identify_modes(data, band_hz=(3, 60))
    measured = data.frf("as measured")                      # accelerances, as sdypy takes them
    np.savez(tmp_path / "frf.npz", frf=np.asarray(measured.frdata).reshape(-1,
                                                                          measured.omega.size),
             f=measured.omega / (2 * np.pi), band=[3.0, 60.0], order=48, kind="accelerance")
    done = subprocess.run([python, "-c", _SDYPY, str(tmp_path / "frf.npz"),
                           json.dumps(ema.modes.frequencies_hz.tolist())],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    peer = json.loads(done.stdout.strip().splitlines()[-1])
    truth = pam.complex_modes(campaign.true_system())
    # stated in docs/test-modal-analysis.md: sdypy-EMA within 1e-3 in frequency and 4 % in
    # damping of the package (9e-4 and 2.8 % at most), both within 1e-3 and 3 % of the truth
    np.testing.assert_allclose(peer["f"], ema.modes.frequencies_hz, rtol=1e-3)
    np.testing.assert_allclose(peer["zeta"], ema.modes.damping_ratios, rtol=0.04)
    np.testing.assert_allclose(peer["f"], truth.frequencies_hz, rtol=1e-3)
    np.testing.assert_allclose(peer["zeta"], truth.damping_ratios, rtol=0.03)
    A = np.array(peer["A"][0]) + 1j * np.array(peer["A"][1])           # (channels, modes)
    ours = ema.residues.reshape(ema.residues.shape[0], -1).T
    assert np.all(np.diag(rig.mac(A, ours)) > 0.99)          # 0.9916 for the 7 % mode, else > 0.9999


# -- scikit-rf's vector fitting on the same receptances, in the peers' venv ------------------
_SKRF = r'''
import json, sys, warnings
import numpy as np
import skrf
from skrf.vectorFitting import VectorFitting
warnings.simplefilter("ignore")
data = np.load(sys.argv[1])
f, frf = data["f"], data["frf"]                            # (channels, F) receptances
n = frf.shape[0]
s = np.zeros((f.size, n, n), dtype=complex)                # the channels as a diagonal N-port
s[:, np.arange(n), np.arange(n)] = frf.T / np.abs(frf).max(axis=1)
fit = VectorFitting(skrf.Network(frequency=skrf.Frequency.from_f(f, unit="hz"), s=s))
fit.vector_fit(n_poles_real=0, n_poles_cmplx=int(data["pairs"]))
print(json.dumps({"re": fit.poles.real.tolist(), "im": fit.poles.imag.tolist()}))
'''


@pytest.mark.slow
def test_scikit_rf_vector_fitting_finds_the_same_poles(tmp_path):
    import json
    import subprocess

    from conftest import peer_python
    python = peer_python()
    data = rig.read_uff(rig.sample_campaign()["uff"])
    ema = rig.identify_modes(data, band_hz=(3, 60))
    measured = ema.frf                                       # receptances in the band
    f = measured.omega / (2 * np.pi)
    inside = f >= 3.0
    H = np.asarray(measured.frdata)[:, :, inside]
    # 12 of the 24 channels (half of each reference's): scikit-rf fits an N-port's N^2
    # responses, so the 24 as a diagonal 24-port take 2.5 min; these 12 see every mode
    np.savez(tmp_path / "frf.npz", frf=np.concatenate([H[::2, 0], H[1::2, 1]]), f=f[inside],
             pairs=10)
    done = subprocess.run([python, "-c", _SKRF, str(tmp_path / "frf.npz")],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    peer = json.loads(done.stdout.strip().splitlines()[-1])
    poles = np.array(peer["re"]) + 1j * np.array(peer["im"])
    poles = poles[poles.imag > 0]
    f_peer, zeta_peer = np.abs(poles) / (2 * np.pi), -poles.real / np.abs(poles)
    nearest = [int(np.argmin(np.abs(f_peer - f_r))) for f_r in ema.modes.frequencies_hz]
    # stated in docs/test-modal-analysis.md: within 3e-4 in frequency (2.1e-4 for the 7 %
    # damped mode, 1e-4 for the others) and 2 % in damping
    np.testing.assert_allclose(f_peer[nearest], ema.modes.frequencies_hz, rtol=3e-4)
    np.testing.assert_allclose(zeta_peer[nearest], ema.modes.damping_ratios, rtol=0.02)


def test_the_stabilisation_diagram_draws_every_pole_by_its_class_and_the_modes():
    import matplotlib
    matplotlib.use("Agg")
    from pt_active_mount.presentation.rig_plots import _STABILISATION_MARKERS
    ema = rig.identify_modes(_frd(RESPONSES, [(1, 3)]), NODES, kind="receptance")
    axis = rig.plot_stabilisation(ema).axes[0, 0]
    lines = {line.get_label(): line for line in axis.get_lines()}
    for code, (_, _, legend) in _STABILISATION_MARKERS.items():
        f = np.concatenate([np.abs(p[c == code]) / (2 * np.pi)
                            for p, c in zip(ema.poles, ema.codes)])
        n = np.concatenate([[o] * int((c == code).sum()) for o, c in zip(ema.orders, ema.codes)])
        np.testing.assert_allclose(lines[legend].get_xdata(), f)
        np.testing.assert_array_equal(lines[legend].get_ydata(), n)
    # the selected modes: vertical lines across the axes (axvline: y from 0 to 1)
    verticals = [line for line in axis.get_lines() if list(line.get_ydata()) == [0, 1]]
    np.testing.assert_allclose(sorted(line.get_xdata()[0] for line in verticals),
                               ema.modes.frequencies_hz)
