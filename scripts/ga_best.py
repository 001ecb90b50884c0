"""Snakemake script: results/ga/{problem}/best.nc from the last checkpoint of a step chain."""

from fowtwin.ga import write_best
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
write_best(
    snakemake.input.checkpoint,
    snakemake.output.best,
    provenance=snakemake.params.provenance,
)
