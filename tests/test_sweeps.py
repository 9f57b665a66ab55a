"""Batched sweeps: equal to the one-at-a-time path, any chunking, executors, errors."""

import re
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest
from conftest import expect_error, optional_import, random_system

import pt_active_mount as pam


def check_against_single_path(system, result, every=1):
    for k in range(0, len(result.values), every):
        variant = result.variant(system, k)
        modes = pam.complex_modes(variant)
        np.testing.assert_allclose(result.roll_purity[k], pam.core.roll_purity(variant, modes)[1],
                                   rtol=1e-9)
        count = len(modes)
        np.testing.assert_allclose(result.frequencies_hz[k, :count], modes.frequencies_hz,
                                   rtol=1e-9)
        np.testing.assert_allclose(result.damping_ratios[k, :count], modes.damping_ratios,
                                   rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(result.kinetic_energy[k, :count], modes.kinetic_energy,
                                   atol=1e-9)
        assert list(result.is_body[k, :count]) == [m.kind == "body" for m in modes]


def test_grid_of_geometry_and_stiffness_equals_the_single_path():
    system = pam.example("park-singh-coupled")
    parameters = {"m1.angles.x": np.linspace(-20, 30, 6), "m1.location.z": [-0.08, -0.02, 0.01],
                  "m3_z.k": [2.5e5, 3.1e5], "m1_z.k_r": [1.1e5, 1.4e5]}
    result = pam.sweep(system, parameters, grid=True)
    assert result.grid_shape == (6, 3, 2, 2) and result.values.shape == (72, 4)
    check_against_single_path(system, result, every=5)
    reshaped = result.frequencies_hz.reshape(result.grid_shape + (-1,))
    assert reshaped.shape == (6, 3, 2, 2, result.frequencies_hz.shape[1])


@pytest.mark.parametrize("seed", [2, 13])
def test_random_samples_on_random_systems(seed):
    system = random_system(seed)
    rng = np.random.default_rng(seed)
    names = [n for n in pam.parameter_names(system) if ".location." in n or ".angles." in n][:4]
    names += ["body.mass", "body.Ixx"]
    samples = {}
    for name in names:
        nominal = pam.get_parameter(system, name)
        spread = 5.0 if ".angles." in name else 0.02 if ".location." in name else 0.05 * nominal
        samples[name] = nominal + spread * rng.uniform(-1, 1, 12)
    result = pam.sweep(system, samples, grid=False)
    assert result.grid_shape is None and result.values.shape == (12, len(names))
    check_against_single_path(system, result)


def test_stiffness_scale_factors_equal_scaled_elements():
    system = pam.example("park-singh-active")
    rng = np.random.default_rng(5)
    samples = {f"{m}_{a}.scale": rng.uniform(0.9, 1.1, 6) for m in ("m1", "m2") for a in "xz"}
    result = pam.sweep(system, samples, grid=False, f_hz=[4.0, 17.0], inputs=["T", "xa_m1"])
    check_against_single_path(system, result)
    variant = result.variant(system, 3)
    np.testing.assert_allclose(variant.mounts[0].z.static_stiffness,
                               samples["m1_z.scale"][3] * system.mounts[0].z.static_stiffness)
    frd = pam.frf(variant, [4.0, 17.0], inputs=["T", "xa_m1"],
                  outputs=list(pam.DOF_NAMES), method="direct")
    np.testing.assert_allclose(np.moveaxis(result.response[3], 0, 2), frd.frdata, rtol=1e-10)
    assert pam.get_parameter(variant, "m1_z.scale") == 1.0  # relative to the element as it is


def test_repeated_eigenvalues_follow_the_single_path():
    system = pam.example("park-singh-decoupled")  # x and y share an eigenvalue
    result = pam.sweep(system, {"m3_z.k": [2.8e5, 3.0e5]})
    check_against_single_path(system, result)


@pytest.mark.parametrize("chunk_size", [1, 7, 1000])
def test_chunking_gives_identical_results(chunk_size):
    system = pam.example("park-singh-active")
    parameters = {"m1.angles.y": np.linspace(-10, 10, 5), "m2_z.c": [10.0, 30.0, 90.0]}
    reference = pam.sweep(system, parameters, grid=True, chunk_size=2000, f_hz=[5.0, 20.0])
    chunked = pam.sweep(system, parameters, grid=True, chunk_size=chunk_size, f_hz=[5.0, 20.0])
    np.testing.assert_array_equal(chunked.frequencies_hz, reference.frequencies_hz)
    np.testing.assert_array_equal(chunked.kinetic_energy, reference.kinetic_energy)
    np.testing.assert_array_equal(chunked.response, reference.response)


def test_responses_equal_the_direct_method():
    system = pam.example("park-singh-active")
    f = np.array([3.0, 11.0, 29.0])
    result = pam.sweep(system, {"m1.location.x": [0.3, 0.318, 0.34]}, f_hz=f,
                       inputs=["T", "xa_m1"])
    assert result.response.shape == (3, 3, 6, 2)
    for k in range(3):
        frd = pam.frf(result.variant(system, k), f, inputs=["T", "xa_m1"],
                      outputs=list(pam.DOF_NAMES), method="direct")
        np.testing.assert_allclose(np.moveaxis(result.response[k], 0, 2), frd.frdata, rtol=1e-10)


@pytest.mark.parametrize("executor_type", [ThreadPoolExecutor, ProcessPoolExecutor])
def test_executor_path_equals_the_serial_path(executor_type):
    system = pam.example("park-singh-active")
    parameters = {"m1.angles.x": np.linspace(0, 20, 6), "m4_z.k": [2.5e5, 3e5]}
    serial = pam.sweep(system, parameters, grid=True, chunk_size=3)
    with executor_type(max_workers=2) as executor:
        parallel = pam.sweep(system, parameters, grid=True, chunk_size=3, executor=executor)
    np.testing.assert_array_equal(parallel.frequencies_hz, serial.frequencies_hz)
    np.testing.assert_array_equal(parallel.kinetic_energy, serial.kinetic_energy)


def test_dask_distributed_executor_if_installed():
    distributed = optional_import("distributed")
    system = pam.example("park-singh-active")
    parameters = {"m1.angles.x": np.linspace(0, 20, 4)}
    with distributed.Client(processes=False, n_workers=1, dashboard_address=None) as client:
        result = pam.sweep(system, parameters, grid=True, chunk_size=2,
                           executor=client.get_executor())
    np.testing.assert_array_equal(result.frequencies_hz,
                                  pam.sweep(system, parameters, grid=True).frequencies_hz)


# -- a real cluster: two worker processes, one of them killed mid-sweep ----------------------

CLUSTER_PARAMETERS = {"m1.angles.x": np.linspace(-20.0, 20.0, 24_000),
                      "m3_z.k": np.linspace(2.5e5, 3.1e5, 24_000)}


class _KillingExecutor:
    """The client's executor, ending a worker's process (SIGKILL) once ``after`` chunks are in.

    ``killed`` records the pid, and whether the sweep was still running then.
    """

    def __init__(self, client, after):
        self.client, self.after, self.killed = client, after, None

    def map(self, function, *iterables):
        import os
        import signal
        for k, result in enumerate(self.client.get_executor().map(function, *iterables)):
            if k == self.after:
                pids = self.client.run(os.getpid)            # {worker address: pid}
                pid = sorted(pids.values())[0]
                os.kill(pid, signal.SIGKILL)
                self.killed = pid
            yield result


@pytest.fixture(scope="module")
def cluster():
    distributed = optional_import("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as local, \
            distributed.Client(local) as client:
        yield client


@pytest.mark.slow
def test_a_cluster_of_two_processes_gives_the_serial_result_bit_for_bit(cluster):
    system = pam.example("park-singh-active")
    serial = pam.sweep(system, CLUSTER_PARAMETERS, grid=False, chunk_size=1000,
                       executor="serial", progress=False)
    remote = pam.sweep(system, CLUSTER_PARAMETERS, grid=False, chunk_size=1000,
                       executor=cluster.get_executor(), progress=False)
    assert len(cluster.scheduler_info()["workers"]) == 2
    for name in ("frequencies_hz", "damping_ratios", "is_body", "kinetic_energy", "roll_purity"):
        np.testing.assert_array_equal(getattr(remote, name), getattr(serial, name), err_msg=name)


@pytest.mark.slow
def test_a_worker_killed_mid_sweep_is_retried_and_the_result_is_the_same(cluster):
    system = pam.example("park-singh-active")
    serial = pam.sweep(system, CLUSTER_PARAMETERS, grid=False, chunk_size=1000,
                       executor="serial", progress=False)
    before = set(cluster.run(__import__("os").getpid).values())
    killer = _KillingExecutor(cluster, after=3)
    remote = pam.sweep(system, CLUSTER_PARAMETERS, grid=False, chunk_size=1000,
                       executor=killer, progress=False)
    assert killer.killed in before                       # a worker process did end, mid-sweep
    cluster.wait_for_workers(2, timeout=60)
    assert killer.killed not in set(cluster.run(__import__("os").getpid).values())
    for name in ("frequencies_hz", "damping_ratios", "is_body", "kinetic_energy", "roll_purity"):
        np.testing.assert_array_equal(getattr(remote, name), getattr(serial, name), err_msg=name)


@pytest.mark.slow
def test_a_chunk_lost_past_its_retries_is_an_error_naming_it(cluster):
    """With no retries allowed, the chunk the killed worker held is lost: a clear error."""
    system = pam.example("park-singh-active")
    cluster.run_on_scheduler(_no_retries)
    try:
        with pytest.raises(pam.ExecutorError, match=r"sweep: chunk \d+ of 24 \(variants "
                           r"\d+ to \d+\) failed on the executor _KillingExecutor: "
                           r"KilledWorker.*no partial result"):
            pam.sweep(system, CLUSTER_PARAMETERS, grid=False, chunk_size=1000,
                      executor=_KillingExecutor(cluster, after=3), progress=False)
    finally:
        cluster.run_on_scheduler(_retries, 3)
    cluster.wait_for_workers(2, timeout=60)


def _no_retries(dask_scheduler=None):
    dask_scheduler.allowed_failures = 0


def _retries(count, dask_scheduler=None):
    dask_scheduler.allowed_failures = count


@pytest.mark.parametrize("kwargs, message", [
    (dict(parameters={}), "at least one"),
    (dict(parameters={"m1.angles.w": [1.0]}), "is not a parameter"),
    (dict(parameters={"m1.angles.x": [[1.0, 2.0]]}), "non-empty 1-D array"),
    (dict(parameters={"m1.angles.x": []}), "non-empty 1-D array"),
    (dict(parameters={"m1.angles.x": [1.0, np.inf]}), "finite numbers"),
    (dict(parameters={"m1.angles.x": "0:30"}), "must be numbers"),
    (dict(parameters={"m1.angles.x": [0.0, 1.0], "m1.angles.y": [1.0]}, grid=False),
     "samples need equal lengths"),
    (dict(parameters={"m1.angles.x": [0.0]}, chunk_size=0), "chunk_size = 0"),
    (dict(parameters={"m1.angles.x": [0.0]}, f_hz=[1.0], inputs=["Tq"]), "must be inputs"),
    (dict(parameters={"m1.angles.x": [0.0]}, executor="pool"), "must be a concurrent"),
])
def test_bad_sweeps(kwargs, message):
    with expect_error(message):
        pam.sweep(pam.example("park-singh-active"), **kwargs)


def test_frequencies_only_equal_the_full_solution():
    """vectors=False (eigenvalues only) gives the same frequencies and damping, every mode."""
    system = pam.example("park-singh-active")
    parameters = {"m1.angles.x": np.linspace(-10, 10, 7), "m3_z.k": [2.6e5, 3.0e5]}
    full = pam.sweep(system, parameters, grid=True, progress=False)
    fast = pam.sweep(system, parameters, grid=True, progress=False, vectors=False)
    assert fast.is_body is None and fast.kinetic_energy is None and fast.roll_purity is None
    np.testing.assert_allclose(fast.frequencies_hz, full.frequencies_hz, rtol=1e-12)
    np.testing.assert_allclose(fast.damping_ratios, full.damping_ratios, rtol=1e-10, atol=1e-14)
    with pytest.raises(pam.ModelError, match="vectors=False"):
        fast.body_frequencies_hz()
    assert "mode" in fast.table()


@pytest.mark.parametrize("kwargs, message", [
    (dict(parameters={"m1.angles.x": [0.0, 1.0], "m3_z.k": [2.8e5, 3e5]}), "say how they combine"),
    (dict(parameters={"m1.angles.x": np.zeros(4000), "m3_z.k": np.ones(4000) * 3e5,
                      "m2_z.k": np.ones(4000) * 3e5}, grid=True), "more than the 10,000,000 a sweep holds"),
    (dict(parameters={"m1.angles.x": [0.0]}, grid="yes"), "grid = 'yes'"),
])
def test_a_sweep_says_how_its_parameters_combine(kwargs, message):
    """Two sample arrays are not silently turned into their grid (4 million variants)."""
    with pytest.raises((pam.ModelError, pam.ModelTypeError), match=re.escape(message)) as info:
        pam.sweep(pam.example("park-singh-active"), **kwargs)
    expected = pam.ModelTypeError if "grid =" in message else pam.ModelError
    assert type(info.value) is expected


@pytest.mark.parametrize("values, message", [
    ([1.0, -0.5], "parameters['m1_z.scale'][1] = -0.5: a stiffness scale must be finite and > 0"),
    ([1.0, 0.0], "[1] = 0.0: a stiffness scale"),
    ([1.0, np.inf], "[1] = inf: a stiffness scale"),
])
def test_a_bad_scale_is_named_with_its_variant(values, message):
    """The sweep refuses what with_parameters refuses, naming the variant and the value."""
    with pytest.raises(pam.ModelError, match=re.escape(message)):
        pam.sweep(pam.example("park-singh-active"), {"m1_z.scale": values})
    with pytest.raises(pam.ModelError):
        pam.with_parameters(pam.example("park-singh-active"), {"m1_z.scale": values[1]})


BAD_VARIANTS = {"m1_z.k": [2e5, -1e5, 3e5, 2.5e5, 1e5], "body.mass": [100.0, 100.0, 0.0, 90.0,
                                                                      110.0]}


@pytest.mark.parametrize("executor", ["serial", None, ProcessPoolExecutor])
def test_a_failing_variant_is_named_with_its_parameters(executor):
    system = pam.example("park-singh-passive")
    run = executor(2) if isinstance(executor, type) else None
    try:
        with pytest.raises(pam.ModelError) as caught:
            pam.sweep(system, BAD_VARIANTS, grid=False, chunk_size=2,
                      executor=run or executor)
    finally:
        if run is not None:
            run.shutdown()
    message = str(caught.value)
    assert message.startswith("sweep variant 1 (m1_z.k = -100000.0, body.mass = 100.0): element "
                              "m1_z: k = -100000.0, c = 30.0: k and c must be finite, >= 0")
    assert "(2 of 5 variants fail); pass on_error='mask'" in message


@pytest.mark.parametrize("chunk_size", [1, 2], ids=["whole-chunks-fail", "mixed-chunks"])
def test_masked_variants_are_nan_and_listed_and_the_others_unchanged(chunk_size):
    system = pam.example("park-singh-passive")
    result = pam.sweep(system, BAD_VARIANTS, grid=False, chunk_size=chunk_size,
                       executor="serial", on_error="mask")
    assert result.failed_variants == (1, 2) and result.failed.tolist() == [False, True, True,
                                                                           False, False]
    assert result.failures[1] == "variant 2 (m1_z.k = 300000.0, body.mass = 0.0): mass = 0.0: " \
                                 "must be > 0"
    assert np.all(np.isnan(result.body_frequencies_hz()[[1, 2]]))
    assert np.all(np.isnan(result.roll_purity[[1, 2]]))
    for i in (0, 3, 4):  # the same as each variant built alone (the second witness)
        alone = result.variant(system, i)
        np.testing.assert_allclose(result.body_frequencies_hz()[i],
                                   np.sort(pam.complex_modes(alone).frequencies_hz)[:6],
                                   rtol=1e-10)
    assert "2 variants failed and are NaN" in result.table()
    # the same values through with_parameters are refused with the same rule
    with pytest.raises(pam.ModelError, match="must be > 0"):
        pam.with_parameters(system, {"body.mass": 0.0})


def test_every_variant_failing_is_an_error_even_when_masked():
    with pytest.raises(pam.ModelError, match=r"sweep variant 0 .*\(2 of 2 variants fail\)$"):
        pam.sweep(pam.example("park-singh-passive"), {"body.mass": [0.0, -1.0]}, on_error="mask")


def test_on_error_must_be_raise_or_mask():
    with pytest.raises(pam.ModelError, match="on_error = 'skip': must be 'raise' or 'mask'"):
        pam.sweep(pam.example("park-singh-passive"), {"body.mass": [90.0]}, on_error="skip")


MIXED = {"m2_z.scale": 1.7, "m2_z.k": 3.1e5, "m2_z.c": 450.0, "m3.L_k": 2.5, "m3_z.k": 2.4e5,
         "body.mass": 190.0, "m4.location.z": -0.05}


def test_with_parameters_is_independent_of_the_order_of_its_keys():
    """Every permutation of a mixed set (a scale with the k it scales, a shear ratio with the
    k_z it divides) gives the same system, and the sweep's assembly of the same set."""
    import itertools
    system = pam.example("park-singh-passive")
    names = list(MIXED)
    modes = pam.complex_modes(pam.with_parameters(system, MIXED))
    reference = modes.eigenvalues
    swept = pam.sweep(system, {n: [v] for n, v in MIXED.items()}, grid=True)
    np.testing.assert_allclose(swept.frequencies_hz[0], np.sort(modes.frequencies_hz),
                               rtol=1e-10)
    for order in itertools.islice(itertools.permutations(names), 0, None, 37):
        changed = pam.with_parameters(system, {n: MIXED[n] for n in order})
        np.testing.assert_allclose(pam.complex_modes(changed).eigenvalues, reference,
                                   rtol=1e-13)
    scaled = pam.with_parameters(system, {"m2_z.scale": 2.0, "m2_z.k": 3e5})
    assert scaled.mounts[1].z.k == pytest.approx(6e5)          # the scale applies last


def test_a_shear_k_with_its_shear_ratio_is_refused_in_both_paths():
    system = pam.example("park-singh-passive")
    for call in (lambda: pam.with_parameters(system, {"m3_x.k": 1e5, "m3.L_k": 2.0}),
                 lambda: pam.sweep(system, {"m3_x.k": [1e5], "m3.L_k": [2.0]}, grid=True)):
        with pytest.raises(pam.ModelError, match=r"'m3_x.k' and 'm3.L_k' both set the shear"):
            call()


def test_ctrl_c_in_a_threaded_sweep_cancels_the_queued_chunks(monkeypatch):
    """A real SIGINT while the sweep waits for its chunks: it reaches the caller within 2 s
    (the chunks still queued are cancelled, not drained: 200 of 50 ms on two threads)."""
    import os
    import signal
    import threading
    import time

    import pt_active_mount.studies.sweeps as sweeps
    ran = []
    original = sweeps._chunk

    def slow(*args):
        ran.append(args[-1])
        time.sleep(0.05)
        return original(*args)
    monkeypatch.setattr(sweeps, "_chunk", slow)
    monkeypatch.setattr(sweeps.os, "cpu_count", lambda: 2)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    began = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        pam.sweep(pam.example("park-singh-passive"), {"m1_z.k": np.linspace(2e5, 3e5, 400)},
                  chunk_size=2, progress=False)
    elapsed = time.monotonic() - began
    timer.join()
    assert elapsed < 2.0, f"{elapsed:.1f} s: {len(ran)} of 200 chunks ran"
    assert len(ran) < 60
