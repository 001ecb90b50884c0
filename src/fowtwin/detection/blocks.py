"""Row blocks of the detectors' candidate matrix: compact layouts for fast, exact evaluation.

Part of :mod:`fowtwin.detection` (see its docstring for the equations and references). A
:class:`RowBlock` holds about a hundred evaluation instants of a
:class:`~fowtwin.detection.WindowedWaves` (its work arrays stay in the CPU cache) with only
the candidates that can carry weight, in their height order. The detector weights (eqs 3-6
and the forecast weight), the cumulative weights and the weights of the highest third run on
that compact layout; the sums run on the full rows.

**Bit-identical to the full matrix.** A dropped candidate weighs exactly +0 (τ is clamped to
0 outside the window and a·0 + b ≥ 0), adding +0 leaves every cumulative sum unchanged, and
its top-third weight ``max(min(cum, third) − cum + 0, 0)`` is exactly 0. The top-third
weights are put back at their columns of the full rows, so the row sums (pairwise summation,
``einsum``) see the same numbers in the same places. The GA's objective is therefore
bit-identical whatever the blocks, and so is its path.
"""

from __future__ import annotations

import numpy as np


class RowBlock:
    """Instants ``start:stop`` of a :class:`WindowedWaves` in a compact layout, for speed.

    Kept candidates, in their height order: every measured one (or, with ``past_window``,
    those younger than it, enough for any P1 ≤ ``past_window``) and every forecast one.
    Shorter rows are padded with one of the row's dropped candidates (weight 0). See the
    module notes for why the results are bit-identical to the full matrix.

    Parameters
    ----------
    windows : WindowedWaves
    start, stop : int
        Row range (instants).
    past_window : float, optional
        Longest P1 the block serves. [s]
    full_width : bool
        Keep every column (the layout of :meth:`WindowedWaves.weights`).
    """

    def __init__(self, windows, start, stop, *, past_window=None, full_width=False):
        rows = slice(start, stop)
        n_rows, n_cols = windows.height[rows].shape
        # age of the measured candidates, -inf for the others: τ = max(age + P1, 0) is then
        # 0 exactly wherever a wave is outside the past window (t − P1, t]
        past_age = np.where(windows.past[rows], windows.age[rows], -np.inf)
        if past_window is None:  # the leading columns (inside candidates come first)
            width = (
                n_cols
                if full_width
                else max(int(windows.inside[rows].sum(1).max(initial=0)), 1)
            )
            cols = np.broadcast_to(np.arange(width), (n_rows, width))
            self._flat = None
        else:
            keep = (past_age > -past_window) | windows.future[rows]
            counts = keep.sum(1)
            width = max(int(counts.max(initial=0)), 1)
            cols = np.repeat(
                np.argmin(keep, axis=1)[:, None], width, 1
            )  # a dropped one
            r, c = np.nonzero(keep)  # row by row, in height order
            cols[
                r, np.arange(r.size) - np.repeat(np.cumsum(counts) - counts, counts)
            ] = c
            self._flat = np.arange(n_rows)[:, None] * n_cols + cols
        self.windows = windows
        self.rows = rows
        self.past_age = np.take_along_axis(past_age, cols, 1)
        future = np.take_along_axis(windows.future[rows], cols, 1)
        self.future_index = np.flatnonzero(future)  # flat, in the (rows, width) layout
        self.future_age = np.take_along_axis(windows.age[rows], cols, 1)[future]
        self.height = windows.height[rows]
        self.period = windows.period[rows]
        self.work = np.empty_like(self.past_age)  # a weights buffer for the caller
        self._tau = np.empty_like(self.past_age)
        self._cum = np.empty_like(self.past_age)
        self._eff_compact = np.empty_like(self.past_age)
        self._eff = np.zeros_like(self.height)

    def weights(self, scheme, P1, P2=0.5, P3=0.0, P4=1.0, *, out=None):
        """Weights of eqs 3-6 (past) plus P4 on the forecast waves, shape (rows, width). [-]

        ``out`` is an optional array of that shape to write into.
        """
        self.windows.check_windows(P1, P3 if scheme == "fssc" else 0.0)
        if scheme == "pssc":
            w = np.greater(self.past_age, -P1).astype(float)
        else:
            b = 2.0 * P2 / P1  # eqs 5-6, as polynomial_weight, factored for speed
            a = (1.0 - b * P1) / P1**2
            tau = np.add(self.past_age, P1, out=self._tau)
            np.maximum(tau, 0.0, out=tau)
            w = np.multiply(tau, a, out=out)
            w += b
            w *= tau
        if scheme == "fssc" and P3 > 0:
            # forecast waves weigh 0 so far: 0 + P4
            w.ravel()[self.future_index[self.future_age <= P3]] = float(P4)
        return w

    def sums(self, w):
        """Row sums of the weighted highest third: ``(Σ w_3, n, Σ w_3 H, Σ w_3 T)``.

        ``w`` holds the weights in this block's layout; ``w_3`` is each wave's weight inside
        the highest third of the window's total weight (see
        :func:`fowtwin.waves.significant_wave_statistics`) and ``n`` the number of waves
        with positive weight.
        """
        cum = np.cumsum(w, 1, out=self._cum)
        third = cum[:, -1:] / 3.0
        # weight of each wave inside the top third: min(cum, third) − (cum − w), ≥ 0
        eff = np.minimum(cum, third, out=self._eff_compact)
        eff -= cum
        eff += w
        np.maximum(eff, 0.0, out=eff)
        full = self._eff
        if self._flat is None:
            full[:, : eff.shape[1]] = eff
        else:
            full.ravel()[self._flat] = eff
        return (
            full.sum(1),
            np.count_nonzero(w, axis=1),
            np.einsum("ij,ij->i", full, self.height),
            np.einsum("ij,ij->i", full, self.period),
        )


def block_estimates(norm, n, h_sum, t_sum, *, min_waves):
    """``(Hs, Te, n_waves, held)`` per instant from :meth:`RowBlock.sums` (concatenated over blocks)."""
    ok = (n >= min_waves) & (norm > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        hs = np.where(ok, h_sum / norm, np.nan)
        te = np.where(ok, t_sum / norm, np.nan)
    return _hold(hs, ok), _hold(te, ok), n, ~ok


def _hold(x, ok):
    """Forward-fill invalid entries with the last valid one (leading ones stay NaN)."""
    idx = np.where(ok, np.arange(x.size), -1)
    idx = np.maximum.accumulate(idx)
    return np.where(idx >= 0, x[np.maximum(idx, 0)], np.nan)
