"""Benchmark for fast sweeps and scale, all in one run, as ratios against python-control.

(a) frequency response of one system at 10^4 and 10^5 frequencies, modal and
    direct, against `control.frequency_response` on `state_space()`;
(b) modes of 10^4 design variants, batched (`sweep`), against a loop that
    rebuilds the system and calls `state_space().poles()` for each variant
    (timed on a subset and scaled up), with the largest frequency difference;
(c) peak memory of the batched sweep (tracemalloc).

    python benchmarks/scale.py [--variants 10000] [--loop-sample 200]
"""

import argparse
import platform
import time
import tracemalloc

import control
import numpy as np

import pt_active_mount as pam


def timed(function, repeat=1):
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def frf_rows(system):
    ss = pam.state_space(system)
    rows = []
    for points in (10_000, 100_000):
        f = np.linspace(0.5, 100.0, points)
        t_ref, reference = timed(lambda: control.frequency_response(ss, 2 * np.pi * f).frdata, 2)
        scale = np.abs(reference).max(axis=2, keepdims=True)
        scale[scale == 0] = 1.0
        for method in ("modal", "direct"):
            t, frd = timed(lambda: pam.frequency_response(system, f, method=method).frdata, 2)
            rows.append((f"(a) FRF {points:,} frequencies, {method}", t, t_ref,
                         float(np.max(np.abs(frd - reference) / scale))))
    return rows


def sweep_rows(system, variants, loop_sample):
    rng = np.random.default_rng(0)
    parameters = {"m1.angles.x": rng.uniform(-30, 30, variants),
                  "m1.location.z": rng.uniform(-0.1, 0.02, variants),
                  "m3_z.k": rng.uniform(2.2e5, 3.4e5, variants)}
    tracemalloc.start()
    t_batch, result = timed(lambda: pam.sweep(system, parameters, grid=False, progress=False))
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    def loop():
        frequencies = []
        for k in range(loop_sample):
            variant = pam.with_parameters(system, {n: float(v[k]) for n, v in parameters.items()})
            poles = pam.state_space(variant).poles()
            kept = poles[(poles.imag > 0) | (np.abs(poles.imag) <= 1e-12 * np.abs(poles))]
            frequencies.append(np.sort(np.abs(kept)) / (2 * np.pi))
        return np.array(frequencies)

    t_loop, looped = timed(loop)
    per_variant = t_loop / loop_sample
    difference = float(np.max(np.abs(np.sort(result.frequencies_hz[:loop_sample], axis=1) - looped)
                              / looped))
    return [(f"(b) modes of {variants:,} variants, batched", t_batch, per_variant * variants,
             difference)], peak


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", type=int, default=10_000)
    parser.add_argument("--loop-sample", type=int, default=200)
    args = parser.parse_args(argv)
    system = pam.example("park-singh-active")
    print(f"machine: {platform.machine()}, {platform.platform()}, python "
          f"{platform.python_version()}, numpy {np.__version__}, control {control.__version__}")
    rows = frf_rows(system)
    more, peak = sweep_rows(system, args.variants, args.loop_sample)
    rows += more
    print(f"{'case':<44} {'pam [s]':>9} {'python-control [s]':>19} {'speed-up':>9} "
          f"{'max rel. diff':>14}")
    for name, t, t_ref, diff in rows:
        print(f"{name:<44} {t:9.4f} {t_ref:19.4f} {t_ref / t:9.1f} {diff:14.2e}")
    print(f"(b) the loop was timed on {args.loop_sample} variants and scaled to {args.variants:,}")
    print(f"(c) peak memory of the batched {args.variants:,}-variant sweep: {peak / 2**20:.1f} MiB")


if __name__ == "__main__":
    main()
