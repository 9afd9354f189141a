"""Magic Formula 6.1 evaluation speed: batch (vectorized over points) and the scalar kernel path.

Prints evaluations per second of full combined slip (Fx, Fy, Mz, Mx, My) on one core, and ratios against the
issue's targets: 3 million evaluations/s vectorized (3x the fastest open evaluator, MFeval.jl at about 1e6/s)
and at most 0.5 microseconds per scalar evaluation in a compiled loop.

    python benchmarks/tire_eval.py [--tir FILE] [--points 100000] [--threads 1]
"""

import argparse
import time
from pathlib import Path

import numba
import numpy as np

from vdyn.tires import load
from vdyn.tires.magic_formula import N_OUT, mf_batch, mf_point

REFERENCE = (
    Path(__file__).resolve().parents[1].parent / "shared" / "reference" / "tires" / "MagicFormula61_Parameters.tir"
)
TARGET_BATCH = 3.0e6  # evaluations per second per core
TARGET_SCALAR = 0.5e-6  # seconds per evaluation
MFEVAL_JL = 1.0e6  # evaluations per second reported for MFeval.jl


@numba.njit(cache=True)
def scalar_loop(p, fz, kappa, alpha, gamma, vx):
    """Sum of forces over points, one mf_point call each (as a simulation kernel would call it)."""
    total = 0.0
    for i in range(fz.shape[0]):
        values = mf_point(p, fz[i], kappa[i], alpha[i], gamma[i], vx, 0.0, 0.0, False)
        total += values[0] + values[1] + values[2] + values[3] + values[4]
    return total


def best_of(repeats, function):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tir", type=Path, default=REFERENCE)
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    numba.set_num_threads(args.threads)
    tire = load(args.tir)
    rng = np.random.default_rng(1)
    n = args.points
    fz = rng.uniform(0.3, 1.7, n) * tire.parameters["FNOMIN"]
    kappa = rng.uniform(-0.3, 0.3, n)
    alpha = rng.uniform(-0.25, 0.25, n)
    gamma = rng.uniform(-0.05, 0.05, n)
    vx = np.full(n, tire.parameters["LONGVL"])
    zeros = np.zeros(n)
    out = np.empty((N_OUT, n))

    start = time.perf_counter()
    mf_batch(tire.vector, fz, kappa, alpha, gamma, vx, zeros, zeros, False, out)
    scalar_loop(tire.vector, fz[:10], kappa[:10], alpha[:10], gamma[:10], vx[0])
    first = time.perf_counter() - start

    batch = best_of(7, lambda: mf_batch(tire.vector, fz, kappa, alpha, gamma, vx, zeros, zeros, False, out))
    full = best_of(3, lambda: mf_batch(tire.vector, fz, kappa, alpha, gamma, vx, zeros, zeros, True, out))
    scalar = best_of(7, lambda: scalar_loop(tire.vector, fz, kappa, alpha, gamma, vx[0]))

    rate = n / batch
    per_eval = scalar / n
    print(f"tire: {args.tir.name} (MF {tire.version / 10:.1f}), {n} points, {args.threads} thread(s)")
    print(f"first call (compile or cache load): {first:.2f} s")
    print(
        f"batch, forces and moments:        {rate / 1e6:8.2f} M evaluations/s   "
        f"({rate / TARGET_BATCH:.2f}x the 3 M/s target, {rate / MFEVAL_JL:.1f}x MFeval.jl)"
    )
    print(f"batch, with vertical model:       {n / full / 1e6:8.2f} M evaluations/s")
    print(
        f"scalar kernel in a compiled loop: {per_eval * 1e9:8.1f} ns/evaluation "
        f"({TARGET_SCALAR / per_eval:.2f}x faster than the 500 ns target)"
    )
    print(
        f"targets met: batch {'yes' if rate >= TARGET_BATCH else 'NO'}, "
        f"scalar {'yes' if per_eval <= TARGET_SCALAR else 'NO'}"
    )


if __name__ == "__main__":
    main()
