"""Sea-state-varying tests: blocks of sea states joined by linear ramps ([1]_, "SS-Varying Test
Description", fig. 4).

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine): "SS-Varying Test
   Description", fig. 4.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.waves.synthesis import sea_state_train

__all__ = [
    "block_layout",
    "ramp_weights",
    "test_train",
]


def block_layout(block_s, n_blocks, *, ramp_s, dt):
    """Block times and sample spans of a sea-state-varying test.

    Block k starts at T_k (the cumulative block lengths) and its own train runs from sample
    ``i0 = round(T_k / dt)`` to the end of the ramp into the next block, ``i1`` (exclusive,
    clipped to the record).

    Parameters
    ----------
    block_s : float or array-like
        Block lengths. [s]
    n_blocks : int
        Number of blocks.
    ramp_s : float
        Ramp length h. [s]
    dt : float
        Sample step. [s]

    Returns
    -------
    tuple
        ``(starts [s], ends [s], time [s], spans)``, ``spans`` a list of ``(i0, i1)``.
    """
    lengths = np.broadcast_to(np.asarray(block_s, dtype=float), (n_blocks,))
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    ends = starts + lengths
    n = int(round(ends[-1] / dt))
    spans = [
        (int(round(starts[k] / dt)), min(n, int(round((ends[k] + ramp_s) / dt)) + 1))
        for k in range(n_blocks)
    ]
    return starts, ends, np.arange(n) * dt, spans


def ramp_weights(time, block_starts, ramp_s):
    """Shape-function weight of each block: 1 inside it, N1/N2 linear ramps between blocks.

    Block k is active from its start ``T_k`` to the next start ``T_{k+1}``. A ramp of length
    h = ``ramp_s`` begins at each block change t_i = T_{k+1}: the dying block has
    N1 = (t_i − t)/h + 1 and the newly born block N2 = (t − t_i)/h for t_i ≤ t ≤ t_i + h
    (the study's shape functions), so N1 + N2 = 1 everywhere and each weight is continuous.

    Parameters
    ----------
    time : array-like, shape (n,)
        Sample times. [s]
    block_starts : array-like, shape (m,)
        Start times of the blocks, the first 0. [s]
    ramp_s : float
        h, ramp length (0 = sudden change). [s]

    Returns
    -------
    numpy.ndarray, shape (m, n)
        Weights w_k(t). [-]
    """
    t = np.asarray(time, dtype=float)
    starts = np.asarray(block_starts, dtype=float)
    m = starts.size
    # ramp of block k up from its start (k ≥ 1), and down from the next block's start
    up = np.ones((m, t.size))
    for k in range(1, m):
        ti = starts[k]
        up[k] = (
            np.clip((t - ti) / ramp_s, 0, 1) if ramp_s > 0 else (t >= ti).astype(float)
        )
    w = up.copy()
    for k in range(m - 1):
        w[k] = up[k] * (1.0 - up[k + 1])
    return w


def test_train(
    sea_states,
    sequence,
    block_s,
    *,
    ramp_s,
    seed,
    dt,
    n_components=500,
    alpha=320.0,
    cutoff="table",
    cutoff_fraction=0.001,
    apply_c_cal=False,
):
    """A sea-state-varying test: blocks joined by linear N1/N2 ramps and superposed.

    Block k's own train (its sea state, the test's seed) runs from its start T_k to the end
    of the ramp into the next block, T_{k+1} + h; the test elevation is Σ_k w_k(t) η_k(t − T_k)
    with the weights of :func:`ramp_weights`. The designed Hs(t) and Tp(t) are blended with the
    same weights (linear in the ramps). The record's length is the sum of the block lengths.

    Parameters
    ----------
    sea_states : Mapping
        Name -> block (Table 1 keys).
    sequence : list of str
        Block names in order (no repeats).
    block_s : float or list of float
        Block lengths. [s]
    ramp_s : float
        h. [s]
    seed : int
        Wave seed of every block (each block's stream also depends on its sea-state name).
    dt : float
        Sample step. [s]
    n_components, alpha, cutoff, cutoff_fraction, apply_c_cal
        As for :func:`sea_state_train`.

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev`` [m], ``Hs_target`` [m], ``Tp_target`` [s], ``block`` (index into
        ``sea_state``) and ``block_weight`` (sea_state, time) [-] on ``time``; ``block_start``
        and ``block_end`` [s] on ``sea_state``.
    """
    starts, ends, time, spans = block_layout(
        block_s, len(sequence), ramp_s=ramp_s, dt=dt
    )
    w = ramp_weights(time, starts, ramp_s)
    eta = np.zeros(time.size)
    for k, (name, (i0, i1)) in enumerate(zip(sequence, spans, strict=True)):
        train = sea_state_train(
            name,
            sea_states[name],
            seed=seed,
            duration=(i1 - i0) * dt,
            dt=dt,
            n_components=n_components,
            alpha=alpha,
            cutoff=cutoff,
            cutoff_fraction=cutoff_fraction,
            apply_c_cal=apply_c_cal,
        )
        eta[i0:i1] += w[k, i0:i1] * train["Wave1Elev"].values
    hs = np.array([sea_states[s]["Hs"] for s in sequence])
    tp = np.array([sea_states[s]["Tp"] for s in sequence])
    block = np.searchsorted(starts, time, side="right") - 1
    return xr.Dataset(
        {
            "Wave1Elev": ("time", eta),
            "Hs_target": ("time", hs @ w),
            "Tp_target": ("time", tp @ w),
            "block": (
                "time",
                block.astype(np.int32),
                {
                    "flag_values": np.arange(len(sequence), dtype=np.int32),
                    "flag_meanings": " ".join(sequence),
                },
            ),
            "block_weight": (("sea_state", "time"), w),
            "block_start": ("sea_state", starts),
            "block_end": ("sea_state", ends),
        },
        coords={"time": time, "sea_state": list(sequence)},
    )
