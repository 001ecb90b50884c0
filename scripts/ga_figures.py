"""Snakemake script: the convergence figure of every GA problem (one job for all)."""

from fowtwin.logs import script_logger
from fowtwin.plots.ga import plot_ga_convergence

script_logger(snakemake.log[0])
for best, figure in zip(snakemake.input.best, snakemake.output.figures, strict=True):
    plot_ga_convergence(best, figure)
