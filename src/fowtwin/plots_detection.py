"""Figures of the detection stage: fig 6 (designed Tp vs estimated Te) and GA convergence.

Each ``fig_*`` function takes datasets and returns a matplotlib Figure; the ``plot_*``
functions are the workflow entries that read files and save PNGs through
:func:`fowtwin.plots.save_figure` (atomic, no timestamps).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from fowtwin.io import read_dataset  # noqa: E402
from fowtwin.plots import save_figure  # noqa: E402

__all__ = [
    "fig06_estimated_period",
    "fig_ga_convergence",
    "plot_estimated_period",
    "plot_ga_convergence",
]

_STYLE = {"pssc": ":", "cssc": "-", "fssc": "--"}


def fig06_estimated_period(detections):
    """Fig. 6: designed Tp(t) and the estimated Te(t) of each detector (one test).

    Parameters
    ----------
    detections : sequence of xarray.Dataset
        :func:`fowtwin.detection.detection_dataset` outputs of one test.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    first = detections[0]
    t_h = first["time"].values / 3600.0
    axes[0].plot(t_h, first["Tp_target"], "k", lw=2, label="designed Tp")
    axes[1].plot(t_h, first["Hs_target"], "k", lw=2, label="designed Hs")
    for ds in detections:
        s = ds.attrs["scheme"]
        lab = f"{s.upper()} (Obj {float(ds['detection_objective']):.3g})"
        th = ds["time"].values / 3600.0
        axes[0].plot(th, ds["Te_detected"], _STYLE.get(s, "-"), lw=1.2, label=lab)
        axes[1].plot(th, ds["Hs_detected"], _STYLE.get(s, "-"), lw=1.2, label=lab)
    axes[0].set_ylabel("period [s]")
    axes[1].set_ylabel("significant height [m]")
    axes[1].set_xlabel("time [h]")
    axes[0].set_title(
        f"estimated Te vs designed Tp, test {first.attrs.get('test', '')}"
    )
    for ax in axes:
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def fig_ga_convergence(best):
    """GA convergence: min and mean objective per generation, and the best genes.

    Parameters
    ----------
    best : xarray.Dataset
        ``results/ga/{problem}/best.nc``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    genes = list(best["gene"].values)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    g = best["generation"].values
    axes[0].plot(g, best["ga_fitness_min"], label="min")
    axes[0].plot(g, best["ga_fitness_mean"], label="mean")
    axes[0].set_xlabel("generation")
    axes[0].set_ylabel("objective")
    axes[0].legend()
    axes[0].set_title(best.attrs.get("ga_problem", ""))
    lo = best["ga_gene_lower"].values
    hi = best["ga_gene_upper"].values
    hist = best["ga_best_genes_history"].values
    for j, name in enumerate(genes):
        axes[1].plot(g, (hist[:, j] - lo[j]) / (hi[j] - lo[j]), label=name)
    axes[1].set_ylim(-0.05, 1.05)
    axes[1].set_xlabel("generation")
    axes[1].set_ylabel("best gene, (x - lower) / (upper - lower)")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_estimated_period(paths, output):
    """Read detection datasets and save fig 6."""
    save_figure(fig06_estimated_period([read_dataset(p) for p in paths]), output)


def plot_ga_convergence(path, output):
    """Read a GA result and save its convergence figure."""
    save_figure(fig_ga_convergence(read_dataset(path)), output)
