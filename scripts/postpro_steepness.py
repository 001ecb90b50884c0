"""Snakemake script: steepness and H-T statistics of a test's zero-crossed waves (fig 17)."""

from fowtwin.io import read_dataset, write_dataset
from fowtwin.logs import script_logger
from fowtwin.postpro import steepness_dataset

script_logger(snakemake.log[0])
ds = steepness_dataset(
    read_dataset(snakemake.input.test), window=snakemake.params.window
)
write_dataset(ds, snakemake.output.steepness, provenance=snakemake.params.provenance)
