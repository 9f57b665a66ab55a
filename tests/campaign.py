"""The synthetic test campaign shipped in ``pt_active_mount/rig/data`` and what it was made of.

The truth (a perturbed ``park-singh-active``) is known here and to the tests only; the
package, its example and its docs see only the files.  Run ``python tests/campaign.py`` to
write the files again (deterministic: seeded noise); ``tests/test_rig_campaign.py`` checks
that the shipped files are what this makes.

- ``campaign.uff``: header (151), units in mm and N (164), four accelerometer nodes and a
  shaker node (2411, in mm), the six body modes as an EMA would give them (55: frequencies
  with 0.3 % noise, shapes at the 12 accelerometer DOFs with 3 % complex noise) and the
  accelerances of the 12 DOFs over the shaker force at node 5 along +Z and +Y (58,
  2-60 Hz, 2 % complex noise, in mm/s^2/N);
- ``campaign_path.csv``: 60 s at 200 Hz of a random actuator command ``xa_m1`` (mm) and
  the roll ``rx`` (rad, 1 % noise) it produced: the secondary path's measurement;
- ``vehicle_tpa.uff``: the same powertrain in a vehicle, on a made-up body of 16 modes
  (14-190 Hz): nodes at the powertrain side of each mount (11-14), at the body's attachments
  (101-104), six indicator points (201-206) and the seat (301); the body's receptances with
  the powertrain removed (58 FRFs, every response over a force at each attachment along X, Y,
  Z, 1 % noise) and the operational responses under a 100 N m torque at 5-80 Hz (58
  spectra, displacement, 1 % noise): what transfer path analysis needs;
- ``campaign_runup.csv``: a 600-3000 rpm run-up in 6 s at 1 kHz under a 100 N m second
  order and a 30 N m fourth order, with a one-per-revolution tacho (V; a magnetic pickup's
  sine) and the roll.
"""

import pathlib
import sys

import control
import numpy as np

import pt_active_mount as pam
from pt_active_mount import rig

DATA = pathlib.Path(pam.__file__).parent / "rig" / "data"
#: What the test found and the model did not know: the rubber mounts' vertical rates.
TRUTH = {"m2_z.k": 280e3 * 1.12, "m3_z.k": 280e3 * 0.90, "m4_z.k": 280e3 * 1.05}
NODES = {1: (0.35, -0.25, 0.15), 2: (0.35, 0.25, 0.15), 3: (-0.35, -0.25, 0.15),
         4: (-0.35, 0.25, 0.15), 5: (0.20, 0.0, -0.15)}
ACCELEROMETERS = [(n, d) for n in (1, 2, 3, 4) for d in (1, 2, 3)]
REFERENCES = [(5, 3), (5, 2)]
FREQUENCY_NOISE, SHAPE_NOISE, FRF_NOISE, PATH_NOISE = 0.003, 0.03, 0.02, 0.01
F_HZ = np.arange(2.0, 60.0001, 0.2)


def true_system():
    return pam.with_parameters(pam.example("park-singh-active"), TRUTH)


def measured_modes(rng):
    system = true_system()
    modes = pam.complex_modes(system)
    body = [k for k, m in enumerate(modes) if m.kind == "body"]
    shapes = rig.model_shapes(system, ACCELEROMETERS, NODES)[:, body]
    scale = SHAPE_NOISE * np.linalg.norm(shapes, axis=0) / np.sqrt(2)
    noisy = shapes + scale * (rng.standard_normal(shapes.shape)
                              + 1j * rng.standard_normal(shapes.shape))
    frequencies = modes.frequencies_hz[body] * (1 + FREQUENCY_NOISE *
                                                rng.standard_normal(len(body)))
    return rig.MeasuredModes(frequencies, modes.damping_ratios[body], noisy, ACCELEROMETERS,
                             {n: NODES[n] for n in (1, 2, 3, 4)}, name="campaign")


def measured_frfs(rng):
    system = true_system()
    names = dict(outputs=[rig.dof_name(*d) for d in ACCELEROMETERS],
                 inputs=[rig.dof_name(*d) for d in REFERENCES])
    template = control.frd(np.zeros((len(ACCELEROMETERS), len(REFERENCES), F_HZ.size)),
                           2 * np.pi * F_HZ, **names)
    exact = np.asarray(rig.model_frfs(system, template, NODES, "accelerance").frdata)
    noise = FRF_NOISE * np.abs(exact) / np.sqrt(2) * (rng.standard_normal(exact.shape)
                                                      + 1j * rng.standard_normal(exact.shape))
    return exact + noise


def _write_uff(path, rng):
    import pyuff

    modes = measured_modes(rng)
    frfs = measured_frfs(rng)
    sets = [pyuff.prepare_151(model_name="campaign", description="synthetic test campaign",
                              db_app="tests/campaign.py", program="tests/campaign.py"),
            # mm, N: the file's lengths are mm, so SI = value / 1000
            pyuff.prepare_164(units_code=5, units_description="mm (milli-newton)", temp_mode=1,
                              length=1000.0, force=1.0, temp=1.0, temp_offset=273.15)]
    numbers = sorted(NODES)
    sets.append(pyuff.prepare_2411(node_nums=np.array(numbers),
                                   def_cs=np.ones(len(numbers), dtype=int),
                                   disp_cs=np.ones(len(numbers), dtype=int),
                                   color=np.ones(len(numbers), dtype=int),
                                   x=np.array([NODES[n][0] * 1e3 for n in numbers]),
                                   y=np.array([NODES[n][1] * 1e3 for n in numbers]),
                                   z=np.array([NODES[n][2] * 1e3 for n in numbers])))
    for k, (f, zeta) in enumerate(zip(modes.frequencies_hz, modes.damping_ratios)):
        shape = modes.shapes[:, k].reshape(4, 3) * 1e3          # mm, any scaling
        w = 2 * np.pi * f
        sets.append(pyuff.prepare_55(
            model_type=1, id1=f"mode {k + 1}", analysis_type=3, data_ch=2, spec_data_type=8,
            data_type=5, n_data_per_node=3, node_nums=np.array([1, 2, 3, 4]), load_case=1,
            mode_n=k + 1, eig=complex(-zeta * w, w * np.sqrt(1 - zeta ** 2)), modal_a=1 + 0j,
            modal_b=0j, r1=shape[:, 0], r2=shape[:, 1], r3=shape[:, 2]))
    for a, (node, direction) in enumerate(ACCELEROMETERS):
        for b, (ref_node, ref_direction) in enumerate(REFERENCES):
            sets.append(pyuff.prepare_58(
                binary=0, func_type=4, id1=f"{node}:{direction}/{ref_node}:{ref_direction}",
                rsp_node=node, rsp_dir=direction, ref_node=ref_node, ref_dir=ref_direction,
                abscissa_spacing=1, abscissa_spec_data_type=18, ordinate_spec_data_type=12,
                ordinate_len_unit_exp=1, orddenom_spec_data_type=13, orddenom_force_unit_exp=1,
                data=frfs[a, b] * 1e3, x=F_HZ))                # mm/s^2/N
    if path.exists():
        path.unlink()
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")


VEHICLE_F_HZ = np.arange(5.0, 80.0001, 1.0)
VEHICLE_NOISE = 0.01
#: The nodes of the vehicle file: powertrain side, body side of each mount; indicators; seat.
ACTIVE_NODES = {"m1": 11, "m2": 12, "m3": 13, "m4": 14}
PASSIVE_NODES = {"m1": 101, "m2": 102, "m3": 103, "m4": 104}
INDICATOR_NODES = {f"p{k}": 200 + k for k in range(1, 7)}
INDICATOR_XYZ = {201: (0.6, -0.5, -0.3), 202: (0.6, 0.5, -0.3), 203: (0.0, -0.7, -0.35),
                 204: (0.0, 0.7, -0.35), 205: (-0.6, -0.5, -0.3), 206: (-0.6, 0.5, -0.3)}
SEAT = 301


def vehicle_body(seed=7):
    """The made-up body: 16 modes, 14-190 Hz, shapes at the attachments, indicators, seat."""
    rng = np.random.default_rng(seed)
    modes = 16
    attachments = {m: 0.02 * rng.standard_normal((3, modes)) for m in PASSIVE_NODES}
    points = {p: 0.02 * rng.standard_normal((3, modes)) for p in INDICATOR_NODES}
    points["seat"] = 0.02 * rng.standard_normal((3, modes))
    return pam.ModalReceiver(np.geomspace(14.0, 190.0, modes), np.full(modes, 0.03),
                             attachments, points, name="body")


def vehicle():
    return true_system().replace(receiver=vehicle_body(), name="vehicle")


def _write_vehicle(path, rng):
    car = vehicle()
    f = VEHICLE_F_HZ
    w = 2 * np.pi * f

    def noisy(x):
        return x + VEHICLE_NOISE * np.abs(x) / np.sqrt(2) * (
            rng.standard_normal(x.shape) + 1j * rng.standard_normal(x.shape))

    mounts = list(PASSIVE_NODES)
    rows = list(INDICATOR_NODES) + ["seat"]
    R = car.receiver.receptance(f, rows, mounts)                          # (F, 21, 12)
    responses = [rig.dof_name(INDICATOR_NODES.get(p, SEAT), d) for p in rows for d in (1, 2, 3)]
    references = [rig.dof_name(PASSIVE_NODES[m], d) for m in mounts for d in (1, 2, 3)]
    frf = control.frd(noisy(np.moveaxis(R, 0, 2)), w, inputs=references, outputs=responses)
    response = pam.harmonic_response(car, f, method="direct", outputs=list(car.output_names))
    q = np.array([response[n] for n in ("x", "y", "z", "rx", "ry", "rz")])
    names, values = [], []
    for mount in car.mounts:
        active = q[:3] + np.cross(q[3:].T, np.asarray(mount.location)).T
        for d in range(3):
            names.append(rig.dof_name(ACTIVE_NODES[mount.name], d + 1))
            values.append(active[d])
        for d, axis in enumerate("xyz"):
            names.append(rig.dof_name(PASSIVE_NODES[mount.name], d + 1))
            values.append(response[f"b_{mount.name}_{axis}"])
    for p in rows:
        for d, axis in enumerate("xyz"):
            names.append(rig.dof_name(INDICATOR_NODES.get(p, SEAT), d + 1))
            values.append(response[f"b_{p}_{axis}"])
    spectra = control.frd(noisy(np.array(values))[:, None], w, inputs=["operation"],
                          outputs=names)
    nodes = {ACTIVE_NODES[m.name]: tuple(m.location) for m in car.mounts}
    nodes.update({PASSIVE_NODES[m.name]: tuple(m.location) for m in car.mounts})
    nodes.update(INDICATOR_XYZ)
    nodes[SEAT] = (0.9, -0.35, 0.1)
    if path.exists():
        path.unlink()
    rig.write_uff(path, frf=frf, spectra=spectra, nodes=nodes,
                  name="vehicle: the campaign's powertrain on a made-up body (tests/campaign.py)")


def path_record(rng):
    """60 s at 200 Hz: a random command (m) and the roll it made (rad), the roll with noise."""
    dt = 1 / 200.0
    t = np.arange(0.0, 60.0, dt)
    command = 2e-4 * rng.standard_normal(t.size)
    path = control.c2d(pam.secondary_path(true_system(), sensors=["rx"]), dt, "zoh")
    roll = control.forced_response(path, t, command).outputs
    roll = roll + PATH_NOISE * np.std(roll) * rng.standard_normal(t.size)
    return t, command, roll


def runup_record():
    t = np.arange(0.0, 6.0, 1e-3)
    rpm = 600.0 + (3000.0 - 600.0) * t / 6.0
    torque = pam.engine_torque(t, rpm, {2.0: (100.0, 0.0), 4.0: (30.0, 0.0)})
    roll = pam.simulate(true_system(), t, torque=torque).outputs[3]
    theta = pam.crank_angle(t, rpm)
    tacho = 2.5 - 2.5 * np.cos(theta)           # a magnetic pickup: one sine per revolution
    return t, rpm, tacho, roll


def _write_csv(path, header, columns):
    rows = ["# synthetic: tests/campaign.py", ",".join(header)]
    rows += [",".join(f"{v:.9g}" for v in row) for row in zip(*columns)]
    path.write_text("\n".join(rows) + "\n")


def write_campaign(folder=DATA):
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2026)
    _write_uff(folder / "campaign.uff", rng)
    t, command, roll = path_record(rng)
    _write_csv(folder / "campaign_path.csv", ["t [s]", "xa_m1 [mm]", "rx [rad]"],
               [t, command * 1e3, roll])
    t, _, tacho, roll = runup_record()
    _write_csv(folder / "campaign_runup.csv", ["t [s]", "tacho [V]", "rx [rad]"],
               [t, tacho, roll])
    _write_vehicle(folder / "vehicle_tpa.uff", np.random.default_rng(2027))
    return folder


if __name__ == "__main__":
    print(write_campaign(*sys.argv[1:2]))
