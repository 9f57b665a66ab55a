"""Benchmark: frequency responses, modal and direct methods against python-control.

Times, in one run and on the same model, the modal expansion (Method II) and
the direct inversion (Method I) of `pt_active_mount.frequency_response`
against `control.frequency_response` on `pam.state_space(system)`, for all inputs
and outputs, and prints the speed ratios and the largest relative difference
(per channel, relative to the channel's largest value).

    python benchmarks/frf.py [--points 10000] [--system park-singh-active] [--repeat 3]
"""

import argparse
import platform
import time

import control
import numpy as np

import pt_active_mount as pam


def best_time(function, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10_000)
    parser.add_argument("--system", default="park-singh-active")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)

    system = pam.example(args.system)
    f = np.linspace(0.5, 100.0, args.points)
    omega = 2 * np.pi * f
    ss = pam.state_space(system)

    def reference():
        return control.frequency_response(ss, omega).frdata

    t_ref, h_ref = best_time(reference, args.repeat)
    print(f"{args.system}: {ss.ninputs} inputs x {ss.noutputs} outputs, {ss.nstates} states, "
          f"{args.points} frequencies; best of {args.repeat}")
    print(f"machine: {platform.machine()}, {platform.processor() or platform.platform()}, "
          f"python {platform.python_version()}, numpy {np.__version__}, "
          f"control {control.__version__}")
    print(f"{'method':<32} {'time [s]':>10} {'speed-up':>9} {'max rel. diff':>14}")
    print(f"{'control.frequency_response':<32} {t_ref:10.4f} {1.0:9.1f} {'(reference)':>14}")
    scale = np.abs(h_ref).max(axis=2, keepdims=True)
    scale[scale == 0] = 1.0
    for method in ("modal", "direct", "state-space"):
        t, frd = best_time(lambda: pam.frequency_response(system, f, method=method),
                           args.repeat)
        h = frd.frdata
        difference = np.max(np.abs(h - h_ref) / scale)
        print(f"{'pam ' + method:<32} {t:10.4f} {t_ref / t:9.1f} {difference:14.2e}")


if __name__ == "__main__":
    main()
