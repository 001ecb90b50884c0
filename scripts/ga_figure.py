"""Snakemake script: GA convergence figure of one problem (logbook of best.nc)."""

from fowtwin.logs import script_logger
from fowtwin.plots.ga import plot_ga_convergence

script_logger(snakemake.log[0])
plot_ga_convergence(snakemake.input.best, snakemake.output.figure)
