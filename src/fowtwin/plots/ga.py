"""Figure of the GA stage: convergence of one problem (objective per generation and the best
genes), used for the detection and lookup GAs of the reference study (see
:mod:`fowtwin.plots`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from fowtwin.io import read_dataset
from fowtwin.plots._common import save_figure

__all__ = [
    "fig_ga_convergence",
    "plot_ga_convergence",
]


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


def plot_ga_convergence(path, output):
    """Read a GA result and save its convergence figure."""
    save_figure(fig_ga_convergence(read_dataset(path)), output)
