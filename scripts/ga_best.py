"""Snakemake script: results/ga/{problem}/best.nc from the last checkpoint, and its figure."""

from fowtwin.ga import write_best
from fowtwin.logs import script_logger
from fowtwin.plots.ga import plot_ga_convergence

script_logger(snakemake.log[0])
write_best(
    snakemake.input.checkpoint,
    snakemake.output.best,
    provenance=snakemake.params.provenance,
)
plot_ga_convergence(snakemake.output.best, snakemake.output.figure)
