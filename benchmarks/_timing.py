"""Timing helper shared by the benchmark scripts (``python benchmarks/<script>.py``)."""

import statistics
import time


def median_times(fns, repeats):
    """Median wall and CPU times [s] of callables, interleaved round by round.

    Each round calls every function once, so machine noise hits them alike.

    Returns
    -------
    (list of float, list of float)
        Median wall times and median CPU times (``time.process_time``), one per function.
    """
    wall = [[] for _ in fns]
    cpu = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall[i].append(time.perf_counter() - t0)
            cpu[i].append(time.process_time() - c0)
    return [statistics.median(w) for w in wall], [statistics.median(c) for c in cpu]


def median_time(fn, repeats):
    """Median wall time [s] of ``repeats`` calls of ``fn``."""
    return median_times([fn], repeats)[0][0]
