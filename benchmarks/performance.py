"""Benchmark: every speed target in one run, as ratios against python-control on the same model.

Cases (park-singh-active: 8 inputs x 18 outputs, 14 states, unless said):

1. modal FRF (Method II), all channels, as a FrequencyResponseData, against
   ``control.frequency_response`` on ``pam.state_space(system)``;
2. direct FRF (Method I), the same;
3. ``harmonic_response`` (torque + one actuator) against
   ``control.frequency_response`` of the same two-input channels;
4. modes of many design variants (`sweep`), against the loop that rebuilds the
   system and calls ``state_space(system).poles()`` per variant (timed on a
   sample, scaled); also with ``vectors=False`` (frequencies and damping only);
   and the target: the sweep's CPU time on one thread against
   ``numpy.linalg.eig`` alone on the same stack of state matrices (a child
   process with one BLAS thread; pairs interleaved, median ratio);
5. filtered-x LMS: 20 s of a 2 kHz controller with two orders on the 14-state
   plant, against real time;
6. whole processes: ``pt-active-mount report`` and ``modes --json`` against
   ``python -c "import control"`` (medians);
7. growth with the number of mounts (4, 25, 100): ``state_space()``,
   ``complex_modes``, modal FRF and a sweep;
8. peak memory of a 10^6-frequency modal FRF against the size of its result;
9. with the ``distributed`` extra: a modes-only sweep on a ``LocalCluster`` of
   two worker processes (10^6 variants; 10^4 with ``--quick``), its time and
   the peak memory of the client and the workers.

Every ratio is measured in this run, on this machine.  ``--quick`` runs every
case at a small size (CI runs it to check that the script works; its numbers
mean nothing).

    python benchmarks/performance.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc

import control
import numpy as np

import pt_active_mount as pam


def best(function, repeat):
    """Best wall time of ``repeat`` calls, and the last result."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def relative_difference(h, reference):
    scale = np.abs(reference).max(axis=-1, keepdims=True)
    scale[scale == 0] = 1.0
    return float(np.max(np.abs(h - reference) / scale))


def frf_rows(system, points, repeat):
    f = np.linspace(0.5, 100.0, points)
    ss = pam.state_space(system)
    pam.complex_modes(system)
    t_ref, reference = best(lambda: control.frequency_response(ss, 2 * np.pi * f).frdata, repeat)
    rows = []
    for method, label in (("modal", "modal FRF"), ("direct", "direct FRF")):
        t, frd = best(lambda: pam.frf(system, f, method=method), repeat)
        rows.append((f"{label}, {points:,} frequencies", t, t_ref,
                     relative_difference(frd.frdata, reference)))
    sub = ss[list(ss.output_labels), ["T", "xa_m1"]]
    t_ref, reference = best(lambda: control.frequency_response(sub, 2 * np.pi * f).frdata, repeat)
    command = 1.5e-3 * np.exp(1j * np.pi)
    t, response = best(lambda: pam.harmonic_response(system, f, torque=100.0,
                                                     commands={"m1": (1.5e-3, 180.0)}), repeat)
    expected = 100.0 * reference[:, 0] + command * reference[:, 1]
    rows.append((f"harmonic_response, {points:,} frequencies", t, t_ref,
                 relative_difference(response.amplitudes, expected)))
    return rows


def sweep_rows(system, variants, loop_sample, repeat):
    rng = np.random.default_rng(2009)
    parameters = {"m1.angles.x": rng.uniform(-20.0, 20.0, variants),
                  "m1.location.z": rng.uniform(-0.12, -0.07, variants),
                  "m3_z.k": rng.uniform(2.5e5, 3.1e5, variants)}
    t_full, result = best(lambda: pam.sweep(system, parameters, grid=False, progress=False),
                          repeat)
    t_fast, fast = best(lambda: pam.sweep(system, parameters, grid=False, progress=False,
                                          vectors=False), repeat)
    start = time.perf_counter()
    difference = 0.0
    for k in range(loop_sample):
        variant = pam.with_parameters(system, {n: float(v[k]) for n, v in parameters.items()})
        poles = pam.state_space(variant).poles()
        kept = poles[(poles.imag > 0) | (np.abs(poles.imag) <= 1e-12 * np.abs(poles))]
        reference = np.sort(np.abs(kept)) / (2 * np.pi)
        mine = np.sort(result.frequencies_hz[k][np.isfinite(result.frequencies_hz[k])])
        difference = max(difference, float(np.max(np.abs(mine - reference) / reference)))
    t_loop = (time.perf_counter() - start) * variants / loop_sample
    t_eig, t_eigvals, n = lapack_floor(system, parameters, repeat)
    return [(f"modes of {variants:,} variants (sweep)", t_full, t_loop, difference),
            ("  the same, frequencies and damping only", t_fast, t_loop,
             float(np.nanmax(np.abs(fast.frequencies_hz - result.frequencies_hz)
                             / result.frequencies_hz))),
            (f"  floor: LAPACK eig alone, {variants:,} {n}x{n} matrices", t_eig, t_loop, 0.0),
            ("  floor: LAPACK eigvals alone, the same", t_eigvals, t_loop, 0.0)]


def lapack_floor(system, parameters, repeat):
    """numpy's eig / eigvals alone on the sweep's stack of state matrices, on as many
    threads as the sweep uses: no sweep can be faster than its eigensolver."""
    from concurrent.futures import ThreadPoolExecutor

    from pt_active_mount.studies.sweeps import _variants, assemble_variants

    names, values, _ = _variants(system, parameters, False)
    A, B = pam.core.first_order_matrices(assemble_variants(system, names, values))
    S = -np.linalg.solve(A, B)
    workers = os.cpu_count() or 1
    chunks = np.array_split(S, 2 * workers)
    with ThreadPoolExecutor(workers) as pool:
        t_eig, _ = best(lambda: list(pool.map(np.linalg.eig, chunks)), repeat)
        t_eigvals, _ = best(lambda: list(pool.map(np.linalg.eigvals, chunks)), repeat)
    return t_eig, t_eigvals, S.shape[-1]


ONE_THREAD = """
import os, sys, time
import numpy as np
import pt_active_mount as pam
from pt_active_mount.studies.sweeps import _variants, assemble_variants
variants, repeat = int(sys.argv[1]), int(sys.argv[2])
system = pam.example("park-singh-active")
rng = np.random.default_rng(2009)
parameters = {"m1.angles.x": rng.uniform(-20.0, 20.0, variants),
              "m1.location.z": rng.uniform(-0.12, -0.07, variants),
              "m3_z.k": rng.uniform(2.5e5, 3.1e5, variants)}
names, values, _ = _variants(system, parameters, False)
A, B = pam.core.first_order_matrices(assemble_variants(system, names, values))
chunks = np.array_split(-np.linalg.solve(A, B), max(1, variants // 2000))
sweep, eig = [], []
for _ in range(repeat):
    start = time.process_time()
    [np.linalg.eig(c) for c in chunks]
    eig.append(time.process_time() - start)
    start = time.process_time()
    pam.sweep(system, parameters, grid=False, executor="serial", progress=False)
    sweep.append(time.process_time() - start)
print(" ".join(f"{a!r},{b!r}" for a, b in zip(sweep, eig)))
"""


def one_thread_row(variants, repeat):
    """The sweep against ``numpy.linalg.eig`` on its state matrices, CPU time on one thread.

    A child process with one BLAS/OpenMP thread, serial chunks of 2000; each
    repeat times both, back to back, so a slow spell of the machine hits both.
    """
    environment = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                   "MKL_NUM_THREADS": "1"}
    output = subprocess.run([sys.executable, "-c", ONE_THREAD, str(variants), str(repeat)],
                            check=True, capture_output=True, text=True, env=environment).stdout
    pairs = [tuple(map(float, pair.split(","))) for pair in output.split()]
    ratios = [a / b for a, b in pairs]
    return (statistics.median(a for a, _ in pairs), statistics.median(b for _, b in pairs),
            statistics.median(ratios), min(ratios), max(ratios))


def fxlms_row(duration, repeat):
    """Filtered-x LMS, two orders, 2 kHz, on park-singh-active: time against real time."""
    import warnings
    system = pam.example("park-singh-active")
    t = np.arange(0.0, duration, 5e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)   # a --quick run is too short to converge
        seconds, run = best(lambda: pam.fxlms(system, t, 1500.0, {2.0: (100.0, 0.0),
                                                                   4.0: (30.0, 40.0)}), repeat)
    return len(t), duration, seconds, run.diverged


CLUSTER = """
import resource, sys, time, warnings
import numpy as np
import pt_active_mount as pam
from distributed import Client, LocalCluster

def peak():  # peak resident memory of this process, MiB (VmHWM: ru_maxrss survives exec)
    try:
        with open("/proc/self/status") as status:
            return next(int(line.split()[1]) for line in status if line.startswith("VmHWM")) / 1024
    except (OSError, StopIteration):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

if __name__ == "__main__":
    variants = int(sys.argv[1])
    system = pam.example("park-singh-active")
    rng = np.random.default_rng(1)
    parameters = {"m1.angles.x": rng.uniform(-20, 20, variants),
                  "m1.location.z": rng.uniform(-0.12, -0.07, variants),
                  "m3_z.k": rng.uniform(2.5e5, 3.1e5, variants)}
    before = peak()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client, \\
            warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)      # "sending large graph": the values
        start = time.perf_counter()
        result = pam.sweep(system, parameters, grid=False, vectors=False, chunk_size=10_000,
                           executor=client.get_executor(), progress=False)
        seconds = time.perf_counter() - start
        workers = sorted(client.run(peak).values())
    size = (result.frequencies_hz.nbytes + result.damping_ratios.nbytes) / 2**20
    print(variants, seconds, size, before, peak(), *workers)
"""


def cluster_row(variants):
    """A modes-only sweep on a LocalCluster of two worker processes, if dask is installed.

    In a process of its own, so that its peak memory (and its workers') is the study's alone.
    """
    try:
        import distributed  # noqa: F401
    except ImportError:
        return None
    with tempfile.TemporaryDirectory() as folder:
        script = os.path.join(folder, "cluster.py")   # workers may import the main module
        with open(script, "w") as stream:
            stream.write(CLUSTER)
        output = subprocess.run([sys.executable, script, str(variants)], check=True,
                                capture_output=True, text=True).stdout.split()
    variants, seconds, size, before, peak, *workers = output
    return (int(variants), float(seconds), float(size), float(before), float(peak),
            [float(w) for w in workers])


def process_rows(repeat):
    """Medians of whole processes, the three commands interleaved so drift hits all alike.

    The processes run as an installed copy does: with bytecode (an environment that sets
    PYTHONDONTWRITEBYTECODE, with an editable install, would compile every module of the
    package from source in every process; python-control's bytecode was written by pip).
    One unmeasured warm-up of each command writes it.
    """
    cli = shutil.which("pt-active-mount") or os.path.join(os.path.dirname(sys.executable),
                                                           "pt-active-mount")
    environment = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory() as folder:
        commands = {"import": lambda: [sys.executable, "-c", "import control"],
                    "report": lambda: [cli, "report", "park-singh-active", "--out",
                                       os.path.join(folder, f"r{time.perf_counter_ns()}")],
                    "modes": lambda: [cli, "modes", "park-singh-active", "--json"],
                    "version": lambda: [cli, "--version"]}
        times = {name: [] for name in commands}
        for k in range(repeat + 1):
            for name, command in commands.items():
                start = time.perf_counter()
                subprocess.run(command(), check=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, env=environment)
                if k:  # the first round is the warm-up
                    times[name].append(time.perf_counter() - start)
    import importlib.util
    compiled = os.path.exists(importlib.util.cache_from_source(pam.__file__))
    t_import = statistics.median(times["import"])
    return t_import, compiled, [
        ("report, whole process (median)", statistics.median(times["report"]), t_import),
        ("modes --json, whole process (median)", statistics.median(times["modes"]), t_import),
        ("--version, whole process (median; target <= 0.3)",
         statistics.median(times["version"]), t_import)]


def many_mounts(n, seed=0):
    """A body on n mounts around it: one hydraulic, the rest rubber with random inclinations."""
    rng = np.random.default_rng(seed)
    body = pam.RigidBody(150.0, [[6.0, 0.2, 0.1], [0.2, 8.0, 0.3], [0.1, 0.3, 9.0]])
    mounts = []
    for i in range(n):
        angle = 2 * np.pi * i / n
        location = (0.4 * np.cos(angle), 0.3 * np.sin(angle), rng.uniform(-0.15, 0.05))
        if i == 0:
            fluid = pam.HydraulicCoefficients((16.2, 103.0, 2590.0), (2.12e-7, 1.36e-6, 8.18e-4),
                                              A_r=4123e-6, k_r=127.4e3)
            mounts.append(pam.Mount(f"m{i}", location, x=pam.Rubber(5e4, 10.0),
                                    y=pam.Rubber(5e4, 10.0), z=fluid))
        else:
            mounts.append(pam.rubber_mount(f"m{i}", location, k_a=1.1e6 / n, c_a=120.0 / n,
                                           angles_deg=(rng.uniform(-20, 20),
                                                       rng.uniform(-20, 20), 0.0)))
    return pam.MountingSystem(body, mounts, name=f"{n}-mounts")


def scale_rows(counts, points, variants, repeat):
    f = np.linspace(1.0, 100.0, points)
    rows = []
    for n in counts:
        systems = [many_mounts(n) for _ in range(repeat)]
        t_ss = min(best(lambda s=s: pam.state_space(s), 1)[0] for s in systems)
        systems = [many_mounts(n) for _ in range(repeat)]
        t_modes = min(best(lambda s=s: pam.complex_modes(s), 1)[0] for s in systems)
        system = systems[0]
        t_frf, _ = best(lambda: pam.frf(system, f), repeat)
        t_sweep, _ = best(lambda: pam.sweep(system, {"m1_z.k": np.linspace(1e4, 2e5, variants)},
                                            progress=False), repeat)
        rows.append((n, t_ss, t_modes, t_frf, t_sweep))
    return rows


def memory_row(points):
    system = pam.example("park-singh-active")
    pam.complex_modes(system)
    f = np.linspace(0.5, 100.0, points)
    tracemalloc.start()
    frd = pam.frf(system, f)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return points, frd.frdata.nbytes, peak


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="every case at a small size (checks that the script runs)")
    args = parser.parse_args(argv)
    quick = args.quick
    repeat = 1 if quick else 5
    system = pam.example("park-singh-active")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, "
          f"python {platform.python_version()}, numpy {np.__version__}, "
          f"control {control.__version__}, pt_active_mount {pam.__version__}")
    rows = []
    for points in ((500,) if quick else (10_000, 100_000)):
        rows += frf_rows(system, points, 1 if points > 10_000 else repeat)
    rows += sweep_rows(system, 200 if quick else 10_000, 5 if quick else 100,
                       1 if quick else 3)
    print("\n| case | pam [s] | python-control [s] | speed-up | max rel. diff |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name, t, t_ref, difference in rows:
        print(f"| {name} | {t:.4f} | {t_ref:.4f} | {t_ref / t:.1f} | {difference:.2e} |")
    variants = 2000 if quick else 10_000
    t_sweep, t_eig, ratio, low, high = one_thread_row(variants, 2 if quick else 9)
    print(f"\nmodes of {variants:,} variants on one thread (CPU time, medians of "
          f"{2 if quick else 9} interleaved pairs): sweep {t_sweep:.3f} s, numpy.linalg.eig "
          f"alone {t_eig:.3f} s: **{ratio:.2f}x** the eigensolver (pairs {low:.2f}-{high:.2f}; "
          f"target <= 1.35x)")
    samples, duration, seconds, diverged = fxlms_row(2.0 if quick else 20.0, 1 if quick else 5)
    print(f"fxlms, {duration:g} s at 2 kHz ({samples:,} samples), two orders: {seconds:.3f} s, "
          f"**{duration / seconds:.0f}x** faster than real time ({seconds / samples * 1e6:.2f} "
          f"us per sample; target >= 50x){' DIVERGED' if diverged else ''}")
    t_import, compiled, processes = process_rows(1 if quick else 7)
    print(f"\npt_active_mount loaded from bytecode: {'yes' if compiled else 'NO'}")
    print("\n| whole process | median [s] | `python -c \"import control\"` [s] | ratio |")
    print("| --- | ---: | ---: | ---: |")
    for name, t, t_ref in processes:
        print(f"| {name} | {t:.3f} | {t_ref:.3f} | {t / t_ref:.2f} |")
    counts = (4, 25) if quick else (4, 25, 100)
    scale = scale_rows(counts, 200 if quick else 2000, 100 if quick else 1000, 1 if quick else 3)
    print("\n| mounts | state_space() [s] | complex_modes [s] | modal FRF [s] | sweep [s] |")
    print("| ---: | ---: | ---: | ---: | ---: |")
    for n, *times in scale:
        print(f"| {n} | " + " | ".join(f"{t:.4f}" for t in times) + " |")
    first = scale[0]
    print("growth per mount from the first row (1.0 = linear): " + ", ".join(
        f"{n} mounts " + "/".join(f"{(t / t0) / (n / first[0]):.2f}"
                                  for t, t0 in zip(times, first[1:]))
        for n, *times in scale[1:]))
    points, size, peak = memory_row(10_000 if quick else 1_000_000)
    print(f"\nmodal FRF of {points:,} frequencies: result {size / 2**20:.1f} MiB, peak "
          f"{peak / 2**20:.1f} MiB ({peak / size:.3f} x the result)")
    cluster = cluster_row(10_000 if quick else 1_000_000)
    if cluster is None:
        print("\ncluster: the distributed extra is not installed (pip install "
              "\"pt_active_mount[distributed]\")")
    else:
        variants, seconds, size, before, peak, workers = cluster
        print(f"\ncluster (LocalCluster, 2 worker processes, 1 thread each): modes only of "
              f"{variants:,} variants in {seconds:.1f} s ({variants / seconds:,.0f} variants/s); "
              f"result {size:.0f} MiB; client peak RSS {peak:.0f} MiB (before {before:.0f}); "
              f"workers' peak RSS {', '.join(f'{w:.0f}' for w in workers)} MiB")


if __name__ == "__main__":
    main()
